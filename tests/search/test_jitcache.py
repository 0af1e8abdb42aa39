"""The numba cache directory."""

from __future__ import annotations

import os
from pathlib import Path

from numba.core import config

from tlplan.search import jitcache


def test_cache_dir_follows_xdg(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert jitcache.numba_cache_dir() == tmp_path / "tlplan" / "numba"
    monkeypatch.delenv("XDG_CACHE_HOME")
    assert jitcache.numba_cache_dir() == Path.home() / ".cache" / "tlplan" / "numba"


def test_configure_sets_the_cache_dir_unless_chosen(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("NUMBA_CACHE_DIR", "/somewhere/else")
    jitcache.configure()
    assert os.environ["NUMBA_CACHE_DIR"] == "/somewhere/else"
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    jitcache.configure()
    assert os.environ["NUMBA_CACHE_DIR"] == str(tmp_path / "tlplan" / "numba")
    monkeypatch.undo()
    config.reload_config()  # numba re-read the variable: point it back for the tests that follow
