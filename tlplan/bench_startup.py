"""``tlplan bench --startup``: what a first run costs, cold against warm.

Every measurement is a fresh ``tlplan solve`` process with the default options
(``auto`` engine, admissible heuristic), repeated ``runs`` times:

* **cold**: an empty JIT cache (a new ``XDG_CACHE_HOME``, as in a fresh CI
  container) -- the 378k graph already converted in the bench's graph cache,
  so that ``load_s`` stays the ``.npz`` load;
* **warm**: a JIT cache filled by ``tlplan warmup`` beforehand.

on ``problems/supermarket.yaml`` and the six 378,040-node Table I workloads.
Beside them, once each with the warm cache: h0 with the kernel (the J the
default must equal), the admissible heuristic with the kernel (the previous
default, the "no regression" baseline), and the zero and paper heuristics
with ``auto`` against the kernel on three workloads.  The report is a section
of ``docs/benchmarks.md``, replaced in place.
"""

from __future__ import annotations

import os
import resource
import statistics
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from tlplan.bench import WORKLOADS, run_child, run_solve, supermarket_problem, synthetic_graph, synthetic_problem

#: Workloads whose h0 and paper searches also run with ``auto`` against the kernel (the smaller h0s).
COMPILED_SPEED_WORKLOADS = ("phi1", "phi1-relax", "phi2-relax")
#: Marks of the report's section in ``docs/benchmarks.md``.
BEGIN, END = "<!-- startup: tlplan bench --startup -->", "<!-- /startup -->"


@dataclass
class Measured:
    """The runs of one ``tlplan solve`` command: each run's document and wall time."""

    problem: str
    start: str  # "cold" or "warm"
    heuristic: str = "admissible"
    engine: str = "auto"
    docs: list[dict] = field(default_factory=list)
    walls: list[float] = field(default_factory=list)
    cpus: list[float] = field(default_factory=list)  # user + system seconds of each process
    load: tuple = ()
    error: str | None = None

    def median(self, key: str) -> float | None:
        values = [d["stats"][key] for d in self.docs if d.get("stats", {}).get(key) is not None]
        return statistics.median(values) if values else None

    @property
    def cost(self) -> float | None:
        costs = {d["cost"]["total"] for d in self.docs if d.get("cost")}
        return costs.pop() if len(costs) == 1 else None

    @property
    def engines(self) -> str:
        return ", ".join(sorted({d["stats"].get("engine") or "–" for d in self.docs})) or "–"

    def startup_s(self) -> float | None:
        """Median of ``runtime_s + jit_s``: the search as the user waits for it."""
        values = [d["stats"]["runtime_s"] + d["stats"]["jit_s"] for d in self.docs if d.get("stats")]
        return statistics.median(values) if values else None


def measure(
    problem: Path,
    start: str,
    runs: int,
    graph_cache: Path,
    warm_home: Path,
    time_limit: float,
    heuristic: str = "admissible",
    engine: str = "auto",
    gamma: float | None = None,
) -> Measured:
    """``runs`` fresh processes of one solve; cold ones each in a new, empty XDG_CACHE_HOME."""
    m = Measured(problem.stem, start, heuristic, engine)
    before = os.getloadavg()[0]
    for _ in range(runs):
        with tempfile.TemporaryDirectory(prefix="tlplan-cold-") as fresh:
            home = Path(fresh) if start == "cold" else warm_home
            env = {**os.environ, "XDG_CACHE_HOME": str(home)}
            env.pop("NUMBA_CACHE_DIR", None)
            cpu0 = _children_cpu()
            doc, wall, error = run_solve(problem, heuristic, engine, gamma, graph_cache, time_limit, env=env)
        if error:
            m.error = error
            break
        m.docs.append(doc)
        m.walls.append(wall)
        m.cpus.append(_children_cpu() - cpu0)
    m.load = (before, os.getloadavg()[0])
    return m


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def warm_up(home: Path) -> None:
    """``tlplan warmup`` into ``home``'s cache."""
    env = {**os.environ, "XDG_CACHE_HOME": str(home)}
    env.pop("NUMBA_CACHE_DIR", None)
    run_child([sys.executable, "-m", "tlplan.cli", "warmup", "-q"], 900, env=env, capture_output=True, check=True)


def run_startup_bench(
    output: Path | None,
    workdir: Path,
    seed: int,
    n_nodes: int,
    runs: int,
    time_limit: float,
    names: list[str] | None = None,
    progress=lambda text: None,
) -> str:
    """Measure (``names``: these workloads only), and return (and write into ``output``) the report's section."""
    from tlplan.report.startup_bench import section

    workdir.mkdir(parents=True, exist_ok=True)
    graph_cache = workdir / "cache"
    warm_home = workdir / "warm-home"
    progress(f"synthetic {n_nodes:,}-node graph")
    gr, co = synthetic_graph(workdir, seed, n_nodes)
    problems = {w.name: synthetic_problem(w, gr, co, workdir, seed) for w in WORKLOADS if not names or w.name in names}
    supermarket = supermarket_problem(workdir)
    progress("tlplan warmup, and each graph converted once")
    warm_up(warm_home)
    for problem in (supermarket, *problems.values()):
        measure(problem, "warm", 1, graph_cache, warm_home, time_limit)
    t0 = time.perf_counter()
    rows = []
    for problem in (supermarket, *problems.values()):
        for start in ("cold", "warm"):
            progress(f"{problem.stem}: {start}, {runs} runs")
            rows.append(measure(problem, start, runs, graph_cache, warm_home, time_limit))
    baselines = {}
    for name, problem in problems.items():
        progress(f"{name}: h0 and the admissible heuristic with the kernel (warm)")
        baselines[name] = {
            "h0": measure(problem, "warm", 1, graph_cache, warm_home, time_limit, "zero", "kernel"),
            "kernel": measure(problem, "warm", 1, graph_cache, warm_home, time_limit, "admissible", "kernel"),
        }
    compiled = []
    for name in (n for n in COMPILED_SPEED_WORKLOADS if n in problems):
        workload = next(w for w in WORKLOADS if w.name == name)
        for heuristic, gamma in (("zero", None), ("paper", workload.paper_gammas[0])):
            progress(f"{name}: {heuristic} with auto and with the kernel (warm)")
            pair = [
                measure(problems[name], "warm", 1, graph_cache, warm_home, time_limit, heuristic, engine, gamma)
                for engine in ("auto", "kernel")
            ]
            compiled.append(pair)
    text = section(rows, baselines, compiled, command=_command(), runs=runs, minutes=(time.perf_counter() - t0) / 60)
    if output is not None:
        from tlplan.report.output import write_atomic

        write_atomic(output, replace_section(output.read_text() if output.exists() else "", text))
    return text


def replace_section(document: str, text: str) -> str:
    """``document`` with its startup section (between :data:`BEGIN` and :data:`END`) replaced, or appended."""
    block = f"{BEGIN}\n{text.rstrip()}\n{END}\n"
    if BEGIN in document and END in document:
        head, rest = document.split(BEGIN, 1)
        return head + block + rest.split(END, 1)[1].lstrip("\n")
    return (document.rstrip() + "\n\n" if document.strip() else "") + block


def carry_section(output: Path, text: str) -> str:
    """``text`` (a whole new report) with the startup section of the report at ``output`` kept, if it has one."""
    old = output.read_text() if output.exists() else ""
    if BEGIN not in old or END not in old:
        return text
    return replace_section(text, old.split(BEGIN, 1)[1].split(END, 1)[0].strip() + "\n")


def _command() -> str:
    return "tlplan bench " + " ".join(sys.argv[2:]) if sys.argv[1:2] == ["bench"] else "tlplan bench --startup"
