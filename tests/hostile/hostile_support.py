"""Helpers of the hostile-input suite: every CLI run in a subprocess under a memory cap and a timeout.

A regression that allocates without bound then fails its test (MemoryError, a
non-matching exit status) instead of taking the machine down.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PROBLEMS = ROOT / "problems"
#: Address space of one run; numba and LLVM reserve about 1 GiB of it.
MEMORY_CAP_BYTES = 3 << 30
TIMEOUT_S = 120


def capped(limit: int = MEMORY_CAP_BYTES):
    """A ``preexec_fn`` that caps the child's address space at ``limit`` bytes."""

    def apply() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    return apply


@dataclass
class Run:
    code: int
    stdout: str
    stderr: str


def tlplan_command(*args) -> list[str]:
    return [sys.executable, "-m", "tlplan.cli", *map(str, args)]


def run_tlplan(*args, cache: Path, input: str | None = None, timeout: float = TIMEOUT_S, **popen) -> Run:
    """``tlplan ARGS`` with its caches under ``cache``, capped; stdout and stderr as text."""
    proc = subprocess.run(
        tlplan_command(*args),
        capture_output="stdout" not in popen,
        text=True,
        input=input,
        timeout=timeout,
        cwd=ROOT,
        env=environment(cache),
        preexec_fn=capped(),
        **popen,
    )
    return Run(proc.returncode, proc.stdout or "", proc.stderr or "")


def environment(cache: Path) -> dict:
    return dict(os.environ, XDG_CACHE_HOME=str(cache), NUMBA_CACHE_DIR="")


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


GRID = """\
environment:
  grid: {size: [6, 6]}
  labels: {a: [[5, 5]], b: [[0, 5]]}
  start: [0, 0]
formula: "F (a & F b)"
"""
