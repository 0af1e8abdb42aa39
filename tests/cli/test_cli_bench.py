"""``tlplan bench`` end to end, on a small synthetic graph."""

from __future__ import annotations

import resource
import subprocess
import sys

import pytest

from tlplan.bench import CHILD_MEMORY_CAP, run_child


def test_bench_writes_a_report_with_targets(tlplan, tmp_path):
    report = tmp_path / "bench.md"
    run = tlplan(
        "bench",
        "--nodes",
        "3000",
        "--workload",
        "phi1-relax",
        "--no-city",
        "--no-sweep",
        "--time-limit",
        "60",
        "--workdir",
        tmp_path / "work",
        "--output",
        report,
        timeout=600,
    )
    assert run.code == 0, run.stderr
    text = report.read_text()
    assert "## Targets" in text and "## synthetic" in text
    rows = [line for line in text.splitlines() if line.startswith("| phi1-relax |")]
    methods = " ".join(rows)
    assert "admissible" in methods and "h0" in methods and "reference engine" in methods
    assert all("optimal" in row or "feasible" in row for row in rows)


def test_benchmark_children_run_under_a_memory_cap_and_a_timeout():
    probe = [sys.executable, "-c", "import resource; print(resource.getrlimit(resource.RLIMIT_AS)[0])"]
    cap = int(run_child(probe, 60, capture_output=True, text=True, check=True).stdout)
    soft = resource.getrlimit(resource.RLIMIT_AS)[0]
    assert cap == (CHILD_MEMORY_CAP if soft == resource.RLIM_INFINITY else min(soft, CHILD_MEMORY_CAP))
    with pytest.raises(subprocess.TimeoutExpired):
        run_child([sys.executable, "-c", "import time; time.sleep(30)"], 0.5)
