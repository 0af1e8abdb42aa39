"""``tlplan bench``: the paper's Table I workloads, measured side by side.

Every measurement is a whole ``tlplan solve`` process (so peak memory and load
time are those a user sees), run one after another on this machine.  The
results are written as a Markdown report next to the paper's own numbers.
"""

from __future__ import annotations

import json
import math
import os
import platform
import resource
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from tlplan.env.cache import default_cache_dir
from tlplan.settings import CITY_ARCS, CITY_NODES

PHI1 = "F (groceries & F (fuel & F bakery))"
PHI2 = "(F lunch & F (groceries | coffee) & F bakery) | (F fuel & F (breakfast & F bookstore))"
PHI3 = "F lunch & F (groceries & F coffee) & F bakery & F (fuel & F (breakfast & F bookstore)) & (!rest U bakery)"
RELAX1 = [{"from": "fuel", "to": "rest", "cost": 5}]
RELAX23 = [{"from": "bakery", "to": "mall", "cost": 5}, {"from": "coffee", "to": "lunch", "cost": 3}]
#: gamma values swept to choose the paper heuristic's best and faster scale, as the paper did.
GAMMA_SWEEP = (10, 30, 100, 300, 1000, 3000, 10000, 30000)
#: The city tasks run on this extract (relative to the current folder: the project's root).
CITY_OSM_FILE = Path("../shared/data/osm/liechtenstein.osm.pbf")
#: Where the city tasks' propositions hold, as OSM tag queries, and where the robot starts (Vaduz).
CITY_TAGS = {
    "groceries": {"shop": "supermarket"},
    "fuel": {"amenity": "fuel"},
    "bakery": {"shop": "bakery"},
    "lunch": {"amenity": "restaurant"},
    "coffee": {"amenity": "cafe"},
    "breakfast": {"amenity": "fast_food"},
    "bookstore": {"shop": "books"},
    "rest": {"tourism": "hotel"},
    "mall": {"shop": "mall"},
}
CITY_START = (47.1410, 9.5209)
#: The paper's Example 1, the warm-start target's problem.
SUPERMARKET = {
    "name": "supermarket",
    "environment": {
        "grid": {
            "size": [20, 20],
            "connectivity": 4,
            "obstacles": [[3, 4], [4, 4], [5, 4], [6, 4], [7, 4], [10, 10], [10, 11], [10, 12], [11, 10], [12, 10]],
        },
        "labels": {"ice_cream_s": [[14, 15]], "bread_bakery": [[2, 9]], "ice_cream_shop": [[9, 2]]},
        "start": [0, 0],
    },
    "formula": "F bread_s & F ice_cream_s",
    "relaxations": [
        {"from": "bread_s", "to": "bread_bakery", "cost": 5},
        {"from": "ice_cream_s", "to": "ice_cream_shop", "cost": 7},
        {"from": "ice_cream_s", "to": None, "cost": 12},
    ],
    "lambda": 1.0,
    "gamma": 15,
}


@dataclass(frozen=True)
class Workload:
    """One row group of Table I: a task, its relaxations and its labelled locations."""

    name: str
    formula: str
    relaxations: list
    present: tuple  # propositions placed in the environment (substituted ones absent)
    locations: int  # how many labelled locations (Table I's |AP| column)
    paper_gammas: tuple
    city_problem: str  # the same task on Liechtenstein, as problems/ ships it (see city_problem)

    def counts(self) -> dict[str, int]:
        """Locations per proposition: one each, the remainder round-robin."""
        counts = {p: 1 for p in self.present}
        for k in range(self.locations - len(self.present)):
            counts[self.present[k % len(self.present)]] += 1
        return counts


WORKLOADS = (
    Workload("phi1", PHI1, [], ("groceries", "fuel", "bakery"), 3, (27000,), "city-phi1.yaml"),
    Workload("phi1-relax", PHI1, RELAX1, ("groceries", "rest", "bakery"), 4, (27000,), "city-phi1-relax.yaml"),
    Workload(
        "phi2",
        PHI2,
        [],
        ("lunch", "groceries", "coffee", "bakery", "fuel", "breakfast", "bookstore"),
        7,
        (500, 800),
        "city-phi2.yaml",
    ),
    Workload(
        "phi2-relax",
        PHI2,
        RELAX23,
        ("lunch", "groceries", "fuel", "breakfast", "bookstore", "mall"),
        9,
        (500, 800),
        "city-phi2-relax.yaml",
    ),
    Workload(
        "phi3",
        PHI3,
        [],
        ("lunch", "groceries", "coffee", "bakery", "fuel", "breakfast", "bookstore", "rest"),
        8,
        (2000, 5000),
        "city-phi3.yaml",
    ),
    Workload(
        "phi3-relax",
        PHI3,
        RELAX23,
        ("lunch", "groceries", "fuel", "breakfast", "bookstore", "rest", "mall"),
        9,
        (2000, 5000),
        "city-phi3-relax.yaml",
    ),
)


@dataclass
class Run:
    """One measured ``tlplan solve`` process."""

    workload: str
    graph: str
    method: str
    heuristic: str
    engine: str
    gamma: float | None
    doc: dict = field(default_factory=dict)
    wall_s: float = math.nan
    error: str | None = None

    @property
    def cost(self) -> float | None:
        cost = self.doc.get("cost")
        return cost["total"] if cost else None

    def stat(self, key: str):
        return self.doc.get("stats", {}).get(key)


def synthetic_graph(workdir: Path, seed: int, n_nodes: int = CITY_NODES) -> tuple[Path, Path]:
    """The DIMACS stand-in for the paper's city graph (its arc/node ratio kept), generated once."""
    from tlplan.env.dimacs import write_dimacs
    from tlplan.env.synthetic import arcs_in_ratio, road_network

    n_arcs = arcs_in_ratio(n_nodes, CITY_NODES, CITY_ARCS)
    gr, co = workdir / f"city-{n_nodes}-{seed}.gr", workdir / f"city-{n_nodes}-{seed}.co"
    if not (gr.exists() and co.exists()):
        write_dimacs(
            road_network(n_nodes, n_arcs, seed=seed),
            gr,
            co,
            comment=f"tlplan synthetic road network, {n_nodes} nodes, seed {seed}",
        )
    return gr, co


def synthetic_problem(workload: Workload, gr: Path, co: Path, workdir: Path, seed: int) -> Path:
    """A problem file for ``workload`` on the synthetic graph, labels placed at random from ``seed``."""
    problem = {
        "name": f"{workload.name}-synthetic",
        "environment": {
            "dimacs": {"graph": str(gr), "coordinates": str(co)},
            "random_labels": {"seed": seed, "counts": workload.counts()},
            "start": 1,
        },
        "formula": workload.formula,
        "lambda": 1.0,
        "gamma": workload.paper_gammas[0],
    }
    if workload.relaxations:
        problem["relaxations"] = workload.relaxations
    path = workdir / f"{workload.name}.yaml"
    path.write_text(yaml.safe_dump(problem, sort_keys=False))
    return path


#: Address space of every process a benchmark starts: the USA-sized map's generator needs
#: about 6 GB and its solves about 4; a runaway child fails instead of taking the machine down.
CHILD_MEMORY_CAP = 16 * 2**30


def run_child(cmd: list[str], timeout: float, **kwargs) -> subprocess.CompletedProcess:
    """``subprocess.run(cmd, ...)`` under :data:`CHILD_MEMORY_CAP` (or a lower cap already set) and
    ``timeout`` seconds."""
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    limit = CHILD_MEMORY_CAP if soft == resource.RLIM_INFINITY else min(soft, CHILD_MEMORY_CAP)

    def cap() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (limit, hard))

    return subprocess.run(cmd, timeout=timeout, preexec_fn=cap, **kwargs)


def run_solve(
    problem: Path,
    heuristic: str,
    engine: str,
    gamma: float | None,
    cache_dir: Path,
    time_limit: float,
    lam: float | None = None,
    env: dict | None = None,
) -> tuple[dict, float, str | None]:
    """One ``tlplan solve`` process (in ``env``, default this one's); its JSON document, wall time and error text."""
    cmd = [
        sys.executable,
        "-m",
        "tlplan.cli",
        "solve",
        str(problem),
        "-q",
        "--heuristic",
        heuristic,
        "--engine",
        engine,
        "--cache-dir",
        str(cache_dir),
        "--time-limit",
        str(time_limit),
    ]
    if gamma is not None:
        cmd += ["--gamma", str(gamma)]
    if lam is not None:
        cmd += ["--lambda", str(lam)]
    t0 = time.perf_counter()
    proc = run_child(cmd, time_limit + 600, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if proc.returncode not in (0, 3, 4):
        return {}, wall, proc.stderr.strip().splitlines()[-1] if proc.stderr.strip() else f"exit {proc.returncode}"
    return json.loads(proc.stdout), wall, None


def methods(gamma_best: float | None, gamma_fast: float | None, reference_gamma: float) -> list[tuple]:
    """(method label, heuristic, engine, gamma) of the runs of one workload besides h0."""
    rows: list[tuple[str, str, str, float | None]] = [("admissible (default)", "admissible", "kernel", None)]
    for label, gamma in (("paper, best gamma", gamma_best), ("paper, faster gamma", gamma_fast)):
        if gamma is not None:
            rows.append((f"{label} = {gamma:g}", "paper", "kernel", gamma))
    rows.append((f"reference engine, paper gamma = {reference_gamma:g}", "paper", "reference", reference_gamma))
    return rows


def choose_gammas(sweep: list[Run], optimal_cost: float) -> tuple[float | None, float | None]:
    """The paper's choice: the largest gamma still optimal, and the next (faster) one."""
    optimal = [r.gamma for r in sweep if r.gamma is not None and r.cost is not None and _same(r.cost, optimal_cost)]
    best = max(optimal) if optimal else None
    faster = [
        r.gamma for r in sweep if best is not None and r.gamma is not None and r.gamma > best and r.cost is not None
    ]
    return best, (min(faster) if faster else None)


def _same(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-9 * max(1.0, abs(b))


def bench_workload(
    workload: Workload, graph: str, problem: Path, cache_dir: Path, time_limit: float, sweep: bool, progress
) -> list[Run]:
    """All runs of one workload on one graph."""

    def measure(method, heuristic, engine, gamma):
        progress(f"{graph} {workload.name}: {method}")
        doc, wall, error = run_solve(problem, heuristic, engine, gamma, cache_dir, time_limit)
        return Run(workload.name, graph, method, heuristic, engine, gamma, doc, wall, error)

    h0 = measure("h0", "zero", "kernel", None)
    best, fast = workload.paper_gammas[0], (workload.paper_gammas[1:] or (None,))[0]
    if sweep and h0.cost is not None:
        swept = [measure(f"sweep gamma = {g:g}", "paper", "kernel", g) for g in GAMMA_SWEEP]
        best, fast = choose_gammas(swept, h0.cost)
    default, *others = [measure(*m) for m in methods(best, fast, workload.paper_gammas[0])]
    return [default, h0, *others]


def city_problem(workload: Workload, osm_file: Path, workdir: Path) -> Path:
    """The workload's task on Liechtenstein (``problems/city-*.yaml``), written into ``workdir``:
    labels from OSM tags, the start in Vaduz.  Generated, so that bench runs from any install."""
    problem = {
        "name": workload.city_problem.removesuffix(".yaml"),
        "environment": {
            "osm": {"file": str(osm_file), "network_type": "drive"},
            "labels": {prop: {"tags": CITY_TAGS[prop]} for prop in CITY_TAGS if prop in workload.present},
            "start": {"point": list(CITY_START)},
        },
        "formula": workload.formula,
        "lambda": 1.0,
        "gamma": workload.paper_gammas[0],
    }
    if workload.relaxations:
        problem["relaxations"] = workload.relaxations
    path = workdir / workload.city_problem
    path.write_text(yaml.safe_dump(problem, sort_keys=False))
    return path


def supermarket_problem(workdir: Path) -> Path:
    """The paper's Example 1 (``problems/supermarket.yaml``), written into ``workdir``."""
    path = workdir / "supermarket.yaml"
    path.write_text(yaml.safe_dump(SUPERMARKET, sort_keys=False))
    return path


def warm_supermarket(cache_dir: Path, workdir: Path) -> float:
    """Wall time of a warm ``tlplan solve supermarket.yaml`` (JIT cache present)."""
    problem = supermarket_problem(workdir)
    cmd = [sys.executable, "-m", "tlplan.cli", "solve", str(problem), "-q", "--cache-dir", str(cache_dir)]
    run_child(cmd, 300, capture_output=True, check=False)
    t0 = time.perf_counter()
    run_child(cmd, 300, capture_output=True, check=False)
    return time.perf_counter() - t0


def run_bench(
    output: Path | None,
    workdir: Path | None,
    seed: int,
    names: list[str] | None,
    city: bool,
    sweep: bool,
    time_limit: float,
    n_nodes: int = CITY_NODES,
    progress=lambda text: None,
    osm_file: Path = CITY_OSM_FILE,
) -> str:
    """Run the benchmark and return (and write) the Markdown report."""
    from tlplan.report.bench import report

    workdir = Path(workdir or default_cache_dir() / "bench")
    workdir.mkdir(parents=True, exist_ok=True)
    cache_dir = workdir / "cache"
    chosen = [w for w in WORKLOADS if names is None or w.name in names]
    progress(f"synthetic {n_nodes:,}-node graph")
    gr, co = synthetic_graph(workdir, seed, n_nodes)
    runs: list[Run] = []
    for w in chosen:
        runs += bench_workload(
            w, "synthetic", synthetic_problem(w, gr, co, workdir, seed), cache_dir, time_limit, sweep, progress
        )
    if city and not osm_file.is_file():
        progress(f"no {osm_file}: the city runs are left out (give --osm-file)")
    elif city:
        for w in chosen:
            problem = city_problem(w, osm_file.resolve(), workdir)
            runs += bench_workload(w, "liechtenstein", problem, cache_dir, time_limit, False, progress)
    progress("warm start of supermarket.yaml")
    warm = warm_supermarket(cache_dir, workdir)
    command = "tlplan bench " + " ".join(sys.argv[2:]) if sys.argv[1:2] == ["bench"] else "tlplan bench"
    text = report(runs, warm, command=command, machine=_machine(), seed=seed, n_nodes=n_nodes)
    if output is not None:
        from tlplan.bench_startup import carry_section
        from tlplan.report.output import write_atomic

        write_atomic(output, carry_section(output, text))
    return text


def _machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}"
