"""numba's cache: where it is, whether it holds our code (never failing to say), warming it."""

from __future__ import annotations

import json
import logging
import os
from pathlib import Path

import pytest
from numba.core import config

from tlplan import jitcache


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


@pytest.fixture
def markers(monkeypatch, tmp_path):
    """Markers in a folder of their own (numba's compiled files stay where numba put them)."""
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    return tmp_path


@pytest.mark.parametrize("part", jitcache.PARTS)
def test_a_part_is_cached_once_compiled_or_loaded(markers, part):
    assert not jitcache.is_cached(part)
    seconds, compiled = jitcache.compile_part(part)
    assert seconds >= 0 and isinstance(compiled, bool)
    assert jitcache.is_cached(part)
    assert json.loads((markers / f"tlplan-{part}.json").read_text())["fingerprint"] == jitcache.fingerprint()


@pytest.mark.parametrize(
    "content", [b"", b"\xff\xfe garbage", b"[1, 2]", b'{"fingerprint": 3}', b'{"fingerprint": "stale"}']
)
def test_a_corrupt_or_stale_marker_reads_as_not_cached(markers, content):
    (markers / "tlplan-kernel.json").write_bytes(content)
    assert not jitcache.is_cached("kernel")


def test_a_marker_that_is_a_folder_reads_as_not_cached(markers):
    (markers / "tlplan-kernel.json").mkdir()
    assert not jitcache.is_cached("kernel")
    jitcache.compile_part("kernel")  # cannot write the marker: no error either
    assert not jitcache.is_cached("kernel")


def test_another_numba_or_an_edited_source_is_not_cached(markers, monkeypatch):
    jitcache.compile_part("dijkstra")
    monkeypatch.setattr(jitcache, "fingerprint", lambda: "another numba, Python, CPU or source")
    assert not jitcache.is_cached("dijkstra")


def test_an_unwritable_cache_leaves_no_marker_and_no_error(monkeypatch, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(blocker / "numba"))  # below a file: cannot be created
    jitcache.compile_part("dijkstra")
    assert not jitcache.is_cached("dijkstra")


def test_a_compile_is_announced_before_it_starts(markers, caplog):
    with caplog.at_level(logging.INFO, logger="tlplan"):
        jitcache.compile_part("dijkstra")
        assert "compiling the heuristic's Dijkstra, once" in caplog.text
        caplog.clear()
        jitcache.compile_part("dijkstra")  # cached now: nothing to say
    assert caplog.text == ""


def test_warmup_covers_every_part(markers):
    done = jitcache.warmup()
    assert set(done) == set(jitcache.PARTS)
    assert all(jitcache.is_cached(part) for part in jitcache.PARTS)
