"""End-to-end tests: the real ``tlplan`` command in a subprocess (helpers in cli_support.py)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from cli_support import ROOT, Completed


@pytest.fixture(scope="session")
def cache_dir(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("tlplan-cache")


@pytest.fixture
def tlplan(cache_dir):
    """Run ``tlplan ARGS...`` with its own cache; returns exit code, stdout, stderr."""

    def run(*args, timeout: float = 300, input: str | None = None) -> Completed:
        proc = subprocess.run(
            [sys.executable, "-m", "tlplan.cli", *map(str, args)],
            capture_output=True,
            text=True,
            timeout=timeout,
            input=input,
            cwd=ROOT,
            env=dict(os.environ, XDG_CACHE_HOME=str(cache_dir)),
        )
        return Completed(proc.returncode, proc.stdout, proc.stderr)

    return run
