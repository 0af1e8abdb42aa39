"""Ctrl-C (SIGINT) during a search: exit 130 and no partial output file."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

from cli_support import LONG_SEARCH, ROOT, write


def test_sigint_exits_130_without_partial_output(tmp_path):
    problem = write(tmp_path / "big.yaml", LONG_SEARCH)
    out = tmp_path / "plan.json"
    env = dict(os.environ, XDG_CACHE_HOME=str(tmp_path / "cache"))
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "tlplan.cli",
            "solve",
            str(problem),
            "--engine",
            "reference",
            "--heuristic",
            "zero",
            "-o",
            str(out),
        ],
        cwd=ROOT,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(4)
    assert proc.poll() is None, "the search finished before it could be interrupted"
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert "Traceback" not in stderr
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".plan.json")]
