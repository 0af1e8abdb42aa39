"""SIGINT and SIGTERM at any phase of a run with the default engine (the compiled
kernel): exit 130 / 143, "interrupted", no traceback, no output, no temporary file."""

from __future__ import annotations

import signal
import subprocess
import time

import pytest
from hostile_support import ROOT, capped, environment, tlplan_command, write

#: A search of several seconds with the default engine (h0 expands ~1.5 million states).
BIG = """\
environment:
  grid: {size: [700, 700], connectivity: 8}
  labels: {a: [[699, 699]], b: [[0, 699]], c: [[699, 0]], d: [[350, 350]]}
  start: [0, 0]
formula: "F (a & F (b & F (c & F d)))"
"""


@pytest.fixture(scope="module")
def warm_cache(tmp_path_factory):
    """A cache with the kernel compiled, so the delays below fall in the search."""
    cache = tmp_path_factory.mktemp("signals-cache")
    small = write(cache / "small.yaml", BIG.replace("[700, 700]", "[8, 8]").replace("699", "7").replace("350", "4"))
    subprocess.run(
        tlplan_command("solve", small, "-q", "--heuristic", "zero"),
        env=environment(cache),
        cwd=ROOT,
        check=True,
        capture_output=True,
        timeout=300,
    )
    return cache


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
@pytest.mark.parametrize("delay", [0.4, 3.0], ids=["starting", "searching"])
def test_signal_ends_the_run_cleanly(signum, delay, warm_cache, tmp_path):
    problem = write(tmp_path / "big.yaml", BIG)
    out = tmp_path / "plan.json"
    proc = subprocess.Popen(
        tlplan_command("solve", problem, "--heuristic", "zero", "-o", out),
        cwd=ROOT,
        env=environment(warm_cache),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=capped(),
    )
    time.sleep(delay)
    assert proc.poll() is None, "the run finished before it could be interrupted"
    proc.send_signal(signum)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 128 + signum, stderr
    assert "interrupted" in stderr and "Traceback" not in stderr and "SystemError" not in stderr
    assert stdout == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.yaml"]
