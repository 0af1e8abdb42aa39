"""``tlplan bench --scale``: Table I's phi1 on a map the size of the DIMACS USA road network.

The generator (:func:`tlplan.env.synthetic.road_network`, a seed) writes a
jittered-lattice graph with the USA graph's 23,947,347 nodes and 58,333,344
arcs as DIMACS ``.gr`` + ``.co`` (1.4 GB of text) once; then every measurement
is a whole ``tlplan solve`` process (default engine and heuristic, numba's
cache warmed first, as ``tlplan warmup`` leaves it):

* **first load**: country-wide phi1 with an empty graph cache (parse + convert + cache);
* **cached**: country-wide phi1 (one random place per proposition) and a
  *local* phi1 (places within 5 km of the start), ``runs`` times each;
* **h0 (local)**: the zero heuristic on the local task, whose J the default must equal;
* **cold JIT**: country-wide phi1 with an empty numba cache (a fresh container);
* the country-wide J is checked against the chain of shortest paths start -> groceries ->
  fuel -> bakery computed by scipy (:func:`chain_cost`).

The report, its own file (``docs/benchmarks-scale.md``), sets the figures
against issue 15's targets, with the machine's load average at each run.
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from tlplan.bench import PHI1, _machine, run_child, run_solve
from tlplan.settings import USA_ARCS, USA_NODES

#: The local task's places lie within this distance of its start, metres.
LOCAL_RADIUS_M = 5000.0
COUNTS = {"groceries": 1, "fuel": 1, "bakery": 1}


@dataclass
class ScaleRun:
    """One measured ``tlplan solve`` process."""

    task: str  # "country-wide" or "local"
    kind: str  # "first load", "cached" or "h0"
    doc: dict = field(default_factory=dict)
    wall_s: float = float("nan")
    load: tuple = ()
    error: str | None = None

    def stat(self, key: str):
        return self.doc.get("stats", {}).get(key)

    @property
    def cost(self) -> float | None:
        cost = self.doc.get("cost")
        return cost["total"] if cost else None

    @property
    def after_load_s(self) -> float | None:
        """What the process spent once the map was loaded: automata, precomputation, search."""
        parts = [self.stat("automaton_s"), self.stat("runtime_s")]
        return None if None in parts else sum(parts)


def scale_graph(workdir: Path, seed: int, n_nodes: int, progress) -> tuple[Path, Path]:
    """The USA-sized DIMACS files (arcs in the USA graph's ratio), generated once per seed and size."""
    from tlplan.env.synthetic import arcs_in_ratio

    n_arcs = arcs_in_ratio(n_nodes, USA_NODES, USA_ARCS)
    gr, co = workdir / f"usa-{n_nodes}-{seed}.gr", workdir / f"usa-{n_nodes}-{seed}.co"
    if not (gr.exists() and co.exists()):
        progress(f"generating the {n_nodes:,}-node, {n_arcs:,}-arc graph (seed {seed}) and writing it as DIMACS")
        # In a process of its own: a child inherits its parent's peak RSS, which would be the generator's.
        args = [str(gr), str(co), str(n_nodes), str(n_arcs), str(seed)]
        run_child([sys.executable, "-m", "tlplan.bench_scale", *args], 3600, check=True)
    return gr, co


def _write_graph(gr: str, co: str, n_nodes: str, n_arcs: str, seed: str) -> None:
    from tlplan.env.dimacs import write_dimacs
    from tlplan.env.synthetic import road_network

    ts = road_network(int(n_nodes), int(n_arcs), seed=int(seed))
    write_dimacs(ts, Path(gr), Path(co), comment=f"tlplan synthetic road network, {n_nodes} nodes, seed {seed}")


def scale_problems(gr: Path, co: Path, n_nodes: int, workdir: Path, seed: int) -> dict[str, Path]:
    """phi1 with random places over the whole map (start: node 1), and with places near the map's centre."""
    from tlplan.env.synthetic import lattice_neighbourhood

    rng = np.random.default_rng(seed)
    centre = n_nodes // 2 + int(np.ceil(np.sqrt(n_nodes))) // 2  # the middle of the lattice
    near = lattice_neighbourhood(n_nodes, centre, LOCAL_RADIUS_M)
    places = rng.choice(near[near != centre], size=len(COUNTS), replace=False) + 1  # DIMACS ids
    environments = {
        "country-wide": {"random_labels": {"seed": seed, "counts": COUNTS}, "start": 1},
        "local": {"labels": {p: [int(i)] for p, i in zip(COUNTS, places)}, "start": int(centre) + 1},
    }
    paths = {}
    for name, env in environments.items():
        problem = {
            "name": f"phi1-{name}-usa",
            "environment": {"dimacs": {"graph": str(gr), "coordinates": str(co)}, **env},
            "formula": PHI1,
        }
        paths[name] = workdir / f"phi1-{name}.yaml"
        paths[name].write_text(yaml.safe_dump(problem, sort_keys=False))
    return paths


def run_scale_bench(
    output: Path | None, workdir: Path, seed: int, n_nodes: int, runs: int, time_limit: float, progress=print
) -> str:
    """Run the scale benchmark; return (and write) its Markdown report."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    gr, co = scale_graph(workdir, seed, n_nodes, progress)
    problems = scale_problems(gr, co, n_nodes, workdir, seed)
    progress("warming numba's cache (tlplan warmup)")
    run_child([sys.executable, "-m", "tlplan.cli", "warmup", "-q"], 900, capture_output=True, check=False)
    cache = workdir / f"cache-{time.time_ns()}"  # empty: the first run loads from the text

    def measure(task: str, kind: str, cache_dir: Path, heuristic="admissible", engine="auto", env=None):
        progress(f"{task} phi1: {kind}")
        before = os.getloadavg()[0]
        doc, wall, error = run_solve(problems[task], heuristic, engine, None, cache_dir, time_limit, env=env)
        return ScaleRun(task, kind, doc, wall, (before, os.getloadavg()[0]), error)

    measured = [measure("country-wide", "first load", cache)]
    for _ in range(runs):
        measured += [measure("country-wide", "cached", cache), measure("local", "cached", cache)]
    measured.append(measure("local", "h0", cache, heuristic="zero", engine="kernel"))
    cold = workdir / f"xdg-{time.time_ns()}"  # an empty numba cache, as in a fresh container
    measured.append(measure("country-wide", "cold JIT", cache, env={**os.environ, "XDG_CACHE_HOME": str(cold)}))
    progress("country-wide phi1: the chain of shortest paths, by scipy")
    reference = chain_cost(problems["country-wide"], cache)
    _remove_tree(cache)  # 2.3 GB for the USA size
    _remove_tree(cold)
    from tlplan.report.scale import report

    command = "tlplan bench " + " ".join(sys.argv[2:]) if sys.argv[1:2] == ["bench"] else "tlplan bench --scale"
    text = report(
        measured,
        command=command,
        machine=_machine(),
        seed=seed,
        n_nodes=n_nodes,
        usa=n_nodes == USA_NODES,
        country_reference=reference,
    )
    if output is not None:
        from tlplan.report.output import write_atomic

        write_atomic(output, text)
    return text


def chain_cost(problem_path: Path, cache_dir: Path) -> float:
    """The optimal J of phi1 with one place per proposition, independently of the planner:
    start -> groceries -> fuel -> bakery along shortest paths (scipy's Dijkstra, three searches)."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra

    from tlplan import load_problem
    from tlplan.planner import load_env

    ts = load_env(load_problem(problem_path), cache_dir)
    stops = [ts.start] + [int(ts.labels[p][0]) for p in COUNTS]  # COUNTS is in phi1's order
    graph = csr_matrix((ts.weights, ts.indices, ts.indptr), shape=(ts.n_nodes, ts.n_nodes))
    legs = dijkstra(graph, indices=stops[:-1])
    return float(sum(legs[i, stops[i + 1]] for i in range(len(stops) - 1)))


def _remove_tree(folder: Path) -> None:
    import shutil

    shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    _write_graph(*sys.argv[1:])
