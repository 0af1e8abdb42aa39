"""The hostile-input suite (helpers in hostile_support.py)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hostile_support import run_tlplan


@pytest.fixture(scope="session")
def cache(tmp_path_factory) -> Path:
    """One cache for the suite, so the compiled kernel is built once."""
    return tmp_path_factory.mktemp("hostile-cache")


@pytest.fixture
def tlplan(cache):
    def run(*args, **kwargs):
        return run_tlplan(*args, cache=cache, **kwargs)

    return run
