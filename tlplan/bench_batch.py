"""``tlplan bench --batch``: campaigns of the Table I workloads, ``tlplan batch`` against
one ``tlplan solve`` process per cell.

Two measurements, each of whole processes timed from outside:

* the six 378k workloads x :data:`CAMPAIGN_GAMMAS` (paper heuristic) as one
  campaign in one process (``--workers 0``), on 1 and on 2 Dask workers, and as
  sequential ``tlplan solve`` processes;
* one workload swept over six gammas (paper heuristic) and six lambdas
  (admissible heuristic, whose distance tables a worker keeps): the campaign in
  one process and on one worker, against one solve plus the six searches, and
  against six solves.
"""

from __future__ import annotations

import csv
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from tlplan.bench import WORKLOADS, _machine, run_child, run_solve, synthetic_graph, synthetic_problem

#: The gammas of the workloads campaign: the paper heuristic's fast range on 378k (seconds a search), so
#: that the campaign measures how cells are run more than the searches themselves.
CAMPAIGN_GAMMAS = (30000, 100000, 300000, 1000000)
#: The sweeps on one workload.
SWEEP_WORKLOAD = "phi2-relax"
SWEEP_GAMMAS = (1000, 3000, 10000, 30000, 100000, 300000)
SWEEP_LAMBDAS = (1, 2, 5, 10, 20, 50)


@dataclass
class Timed:
    """One way of running a set of cells: its wall time and the rows it gave."""

    label: str
    wall_s: float
    rows: list[dict] = field(default_factory=list)
    load: tuple = ()  # the 1-minute load average before and after

    def total(self, key: str) -> float:
        return sum(float(r[key]) for r in self.rows if r.get(key) not in (None, ""))


def write_campaign(path: Path, problems: list[Path], heuristic: str, time_limit: float, **axes) -> Path:
    """A campaign file of ``problems`` with one heuristic and the given axes."""
    doc = {"problems": [str(p) for p in problems], "heuristics": [heuristic], "time_limit": time_limit}
    doc.update({key: list(values) for key, values in axes.items()})
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def time_batch(campaign: Path, workers: int, cache_dir: Path, label: str) -> Timed:
    """``tlplan batch`` of ``campaign`` on a new local cluster, into a new results file."""
    results = campaign.with_suffix(f".{workers}w.csv")
    results.unlink(missing_ok=True)
    cmd = [sys.executable, "-m", "tlplan.cli", "batch", str(campaign), "-o", str(results), "-q"]
    cmd += ["--workers", str(workers), "--cache-dir", str(cache_dir)]
    before = os.getloadavg()[0]
    t0 = time.perf_counter()
    proc = run_child(cmd, 3600, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode not in (0, 1):
        raise RuntimeError(f"tlplan batch failed: {proc.stderr.strip()}")
    with open(results, newline="") as fh:
        rows = list(csv.DictReader(fh))
    return Timed(label, wall, rows, (before, os.getloadavg()[0]))


#: ``(problem, heuristic, gamma, lambda)`` of one ``tlplan solve``.
SolveCell = tuple[Path, str, float | None, float | None]


def time_solves(cells: list[SolveCell], cache_dir: Path, time_limit: float, label: str) -> Timed:
    """One ``tlplan solve`` process per ``(problem, heuristic, gamma, lambda)``, one after another."""
    before, rows = os.getloadavg()[0], []
    t0 = time.perf_counter()
    for problem, heuristic, gamma, lam in cells:
        doc, _wall, error = run_solve(problem, heuristic, "kernel", gamma, cache_dir, time_limit, lam=lam)
        stats, cost = doc.get("stats", {}), doc.get("cost") or {}
        rows.append(
            {"problem": problem.name, "gamma": gamma, "lambda": lam, "status": error or doc.get("status")}
            | {"cost": cost.get("total"), "runtime_s": stats.get("runtime_s"), "load_s": stats.get("load_s")}
            | {"precompute_s": stats.get("precompute_s")}
        )
    return Timed(label, time.perf_counter() - t0, rows, (before, os.getloadavg()[0]))


def run_batch_bench(
    output: Path | None, workdir: Path, seed: int, n_nodes: int, time_limit: float, progress=lambda text: None
) -> str:
    """Run both measurements and return (and write) the Markdown report."""
    from tlplan.report.batch_bench import report

    workdir.mkdir(parents=True, exist_ok=True)
    cache_dir = workdir / "cache"
    progress(f"synthetic {n_nodes:,}-node graph")
    gr, co = synthetic_graph(workdir, seed, n_nodes)
    problems = {w.name: synthetic_problem(w, gr, co, workdir, seed) for w in WORKLOADS}
    # one solve first, so that every way starts with the graph converted and the JIT cache warm
    run_solve(problems[SWEEP_WORKLOAD], "admissible", "kernel", None, cache_dir, time_limit)

    campaign = write_campaign(
        workdir / "campaign-workloads.yaml", list(problems.values()), "paper", time_limit, gammas=CAMPAIGN_GAMMAS
    )
    cells: list[SolveCell] = [(p, "paper", g, None) for p in problems.values() for g in CAMPAIGN_GAMMAS]
    workloads = []
    for workers in (0, 1, 2):
        progress(f"workloads campaign, --workers {workers}")
        workloads.append(time_batch(campaign, workers, cache_dir, f"`tlplan batch --workers {workers}`"))
    progress("workloads campaign, sequential tlplan solve")
    workloads.append(time_solves(cells, cache_dir, time_limit, "sequential `tlplan solve` processes"))

    sweeps = {}
    one = problems[SWEEP_WORKLOAD]
    for axis, heuristic, values in (("gammas", "paper", SWEEP_GAMMAS), ("lambdas", "admissible", SWEEP_LAMBDAS)):
        progress(f"{SWEEP_WORKLOAD}: six {axis}")
        path = write_campaign(workdir / f"campaign-{axis}.yaml", [one], heuristic, time_limit, **{axis: values})
        batches = [time_batch(path, n, cache_dir, f"`tlplan batch --workers {n}` (6 cells)") for n in (0, 1)]
        cells = [(one, heuristic, v if axis == "gammas" else None, v if axis == "lambdas" else None) for v in values]
        solves = time_solves(cells, cache_dir, time_limit, "six `tlplan solve` processes")
        single = time_solves(cells[:1], cache_dir, time_limit, "one `tlplan solve`")
        sweeps[axis] = (heuristic, values, batches, solves, single)

    text = report(
        workloads,
        sweeps,
        command=_command(),
        machine=_machine(),
        n_nodes=n_nodes,
        seed=seed,
        campaign_gammas=CAMPAIGN_GAMMAS,
        sweep_workload=SWEEP_WORKLOAD,
    )
    if output is not None:
        from tlplan.report.output import write_atomic

        write_atomic(output, text)
    return text


def _command() -> str:
    return "tlplan bench " + " ".join(sys.argv[2:]) if sys.argv[1:2] == ["bench"] else "tlplan bench --batch"
