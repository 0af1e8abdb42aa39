"""End-to-end tests: the real ``tlplan`` command in a subprocess."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PROBLEMS = ROOT / "problems"


@dataclass
class Completed:
    code: int
    stdout: str
    stderr: str

    def json(self):
        return json.loads(self.stdout)


@pytest.fixture(scope="session")
def cache_dir(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("tlplan-cache")


@pytest.fixture
def tlplan(cache_dir):
    """Run ``tlplan ARGS...``; returns exit code, stdout, stderr."""

    def run(*args, timeout: float = 300, input: str | None = None) -> Completed:
        env_args = [str(a) for a in args]
        proc = subprocess.run(
            [sys.executable, "-m", "tlplan.cli", *env_args],
            capture_output=True, text=True, timeout=timeout, input=input, cwd=ROOT,
            env=_env(cache_dir),
        )
        return Completed(proc.returncode, proc.stdout, proc.stderr)

    return run


def _env(cache_dir: Path) -> dict:
    import os

    env = dict(os.environ)
    env["XDG_CACHE_HOME"] = str(cache_dir)
    return env


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path
