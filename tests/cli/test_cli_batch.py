"""``tlplan batch`` end to end: a campaign on a local cluster, its rerun, Ctrl-C, no Dask."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from cli_support import LONG_SEARCH, PROBLEMS, ROOT, write

from tlplan.batch import load_campaign, pending_cells
from tlplan.report.rows import read_rows

pytestmark = pytest.mark.timeout(300)

CAMPAIGN = f"""\
problems: [{PROBLEMS / "grid20-relax.yaml"}]
heuristics: [admissible, paper]
gammas: [15]
"""


def test_batch_rows_equal_tlplan_solve_and_a_rerun_skips_them(tlplan, tmp_path):
    campaign, results = write(tmp_path / "campaign.yaml", CAMPAIGN), tmp_path / "results.csv"
    run = tlplan("batch", campaign, "-o", results, "--json", "--workers", "2")
    assert run.code == 0, run.stderr
    assert "Warning" not in run.stderr  # Dask's own chatter (a busy port 8787, ...) stays quiet
    rows = run.json()
    assert [(r["heuristic"], r["gamma"], r["status"]) for r in rows] == [
        ("admissible", None, "optimal"),
        ("paper", 15.0, "feasible"),
    ]
    for row in rows:
        args = ["--gamma", row["gamma"]] if row["gamma"] is not None else []
        solved = tlplan("solve", PROBLEMS / "grid20-relax.yaml", "-q", "--heuristic", row["heuristic"], *args).json()
        assert row["cost"] == solved["cost"]["total"] and row["travel"] == solved["cost"]["travel"]
        assert (row["expanded"], row["pushed"]) == (solved["stats"]["expanded"], solved["stats"]["pushed"])
    assert sorted(read_rows(results), key=lambda r: r["heuristic"]) == rows  # the file: in the order cells finish
    again = tlplan("batch", campaign, "-o", results)
    assert again.code == 0 and "2 cells, 0 run, 2 already recorded, 0 failed" in again.stderr


def test_batch_without_dask_exits_2_unless_in_process_and_a_bad_campaign_exits_2(tlplan, tmp_path):
    campaign = write(tmp_path / "campaign.yaml", CAMPAIGN)
    no_dask = "import sys; sys.modules['distributed'] = None; from tlplan.cli import main; main()"
    proc = subprocess.run(
        [sys.executable, "-c", no_dask, "batch", str(campaign), "--json"], capture_output=True, text=True, cwd=ROOT
    )
    assert proc.returncode == 2 and "pip install 'tlplan[batch]'" in proc.stderr and "Traceback" not in proc.stderr
    proc = subprocess.run(  # --workers 0: in this process, no Dask needed
        [sys.executable, "-c", no_dask, "batch", str(campaign), "--json", "--workers", "0"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stderr
    assert [r["status"] for r in json.loads(proc.stdout)] == ["optimal", "feasible"]
    bad = tlplan("batch", write(tmp_path / "bad.yaml", "problems: [none*.yaml]\n"), "--json")
    assert bad.code == 2 and "bad.yaml:1: problems[0]: 'none*.yaml' matches no file" in bad.stderr
    assert tlplan("batch", campaign, "-o", tmp_path / "results.txt").code == 2


def test_ctrl_c_stops_the_campaign_keeping_finished_rows(tmp_path, cache_dir):
    write(tmp_path / "big.yaml", LONG_SEARCH)
    campaign = write(
        tmp_path / "campaign.yaml",
        f"problems: [{PROBLEMS / 'grid20.yaml'}]\ncells:\n  - {{problem: big.yaml, heuristic: zero, engine: reference}}\n",
    )
    results = tmp_path / "results.csv"
    proc = subprocess.Popen(
        [sys.executable, "-m", "tlplan.cli", "batch", str(campaign), "-o", str(results), "--workers", "2"],
        cwd=ROOT,
        env=dict(os.environ, XDG_CACHE_HOME=str(cache_dir)),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # Ctrl-C at a terminal signals the whole process group, workers too
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if results.exists() and len(read_rows(results)) == 1:
            break
        time.sleep(0.2)
    assert proc.poll() is None and len(read_rows(results)) == 1, "the big cell finished before Ctrl-C"
    os.killpg(proc.pid, signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr and "every finished cell is in" in stderr
    (pending,) = pending_cells(load_campaign(campaign), read_rows(results))
    assert pending.problem == "big.yaml"


def test_batch_on_a_cluster_started_with_dask_scheduler_and_dask_worker(tlplan, tmp_path, cache_dir):
    dask = Path(sys.executable).with_name("dask")
    address_file = tmp_path / "scheduler.json"
    env = dict(os.environ, XDG_CACHE_HOME=str(cache_dir))
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "env": env, "cwd": tmp_path}
    loopback = ["--host", "127.0.0.1", "--no-dashboard"]
    started = [
        subprocess.Popen([dask, "scheduler", "--port", "0", "--scheduler-file", address_file, *loopback], **quiet)
    ]
    try:
        deadline = time.monotonic() + 60
        while not (address_file.exists() and address_file.stat().st_size) and time.monotonic() < deadline:
            time.sleep(0.2)
        worker = [dask, "worker", "--scheduler-file", address_file, "--nworkers", "1", "--nthreads", "1", *loopback]
        started.append(subprocess.Popen(worker, **quiet))
        address = json.loads(address_file.read_text())["address"]
        campaign = write(tmp_path / "campaign.yaml", CAMPAIGN)
        run = tlplan("batch", campaign, "--json", "-q", "--scheduler", address)
        assert run.code == 0, run.stderr
        assert [r["status"] for r in run.json()] == ["optimal", "feasible"]
        assert tlplan("batch", campaign, "--json", "--scheduler", address, "--workers", "2").code == 2
    finally:
        for proc in reversed(started):
            proc.terminate()
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
