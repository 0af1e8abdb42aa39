"""The Markdown report of ``tlplan bench``: measured runs beside the paper's Table I."""

from __future__ import annotations

import datetime
import math

#: The paper's Table I (Python 3.9, i9 desktop, NYC graph): runtime s, nodes searched, cost.
PAPER_TABLE: dict[str, dict[str | float, tuple[float, int, float]]] = {
    "phi1": {"h0": (8.34, 689193, 43151.37), 27000: (3.83, 326860, 43151.37)},
    "phi1-relax": {"h0": (147, 844181, 67546), 27000: (114, 649860, 67546)},
    "phi2": {"h0": (28, 1643956, 28996), 500: (10.8, 669695, 28996), 800: (6.58, 460877, 33654)},
    "phi2-relax": {"h0": (233.8, 1364344, 22746.3), 500: (68.3, 611298, 22766.5), 800: (44.98, 422999, 29973.8)},
    "phi3": {"h0": (237.17, 13941839, 81844), 2000: (53.04, 3757966, 81850), 5000: (16.87, 1216287, 84446)},
    "phi3-relax": {
        "h0": (2957.40, 20333049, 78199),
        2000: (520.96, 4493701, 94626.48),
        5000: (269.6, 2507799, 94626.48),
    },
}


def _fmt(value, spec: str = ".4g") -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    return format(value, spec) if isinstance(value, (int, float)) else str(value)


def _paper_cell(run) -> str:
    paper = PAPER_TABLE.get(run.workload, {})
    key = "h0" if run.heuristic == "zero" else run.gamma if run.heuristic == "paper" else None
    if run.graph != "synthetic" or key not in paper or run.engine == "reference":
        return ""
    seconds, nodes, cost = paper[key]
    return f"{seconds:g} s, {nodes:,} nodes, J = {cost:g}"


def runs_table(runs) -> list[str]:
    lines = [
        "| workload | method | status | J | expanded | pushed | runtime s | precompute s | load s "
        "| peak RSS MB | wall s | paper (Table I) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in runs:
        status = r.error or r.doc.get("status", "–") + (f" ({r.doc['limit']})" if r.doc.get("limit") else "")
        lines.append(
            f"| {r.workload} | {r.method} | {status} | {_fmt(r.cost, '.2f')} | {_fmt(r.stat('expanded'), ',')} "
            f"| {_fmt(r.stat('pushed'), ',')} | {_fmt(r.stat('runtime_s'), '.3f')} "
            f"| {_fmt(r.stat('precompute_s'), '.3f')} | {_fmt(r.stat('load_s'), '.2f')} "
            f"| {_fmt(r.stat('peak_rss_mb'), '.0f')} | {_fmt(r.wall_s, '.2f')} | {_paper_cell(r)} |"
        )
    return lines


def _by(runs, graph: str, heuristic: str, engine: str = "kernel") -> dict:
    picked: dict = {}
    for r in runs:
        if r.graph == graph and r.heuristic == heuristic and r.engine == engine and not r.method.startswith("sweep"):
            picked.setdefault(r.workload, r)
    return picked


def targets(runs, warm_s: float) -> list[str]:
    """The performance issue's targets, checked on the synthetic 378k workloads."""
    adm, h0 = _by(runs, "synthetic", "admissible"), _by(runs, "synthetic", "zero")
    ref = _by(runs, "synthetic", "paper", "reference")
    names = [w for w in adm if w in h0]
    rows = ["| target | measured | met |", "|---|---|---|"]

    def row(text, measured, ok):
        rows.append(f"| {text} | {measured} | {'yes' if ok else 'no'} |")

    same = [
        w
        for w in names
        if adm[w].cost is not None
        and h0[w].cost is not None
        and abs(adm[w].cost - h0[w].cost) <= 1e-9 * max(1.0, abs(h0[w].cost))
    ]
    row(
        "admissible J equals h0's J (rel. diff < 1e-9)",
        f"{len(same)}/{len(names)} workloads",
        bool(names) and len(same) == len(names),
    )
    ratios = [
        adm[w].stat("expanded") / h0[w].stat("expanded")
        for w in names
        if adm[w].stat("expanded") and h0[w].stat("expanded")
    ]
    geo = math.exp(sum(map(math.log, ratios)) / len(ratios)) if ratios else math.nan
    row("expanded(admissible) / expanded(h0), geometric mean ≤ 1 %", f"{100 * geo:.3f} %", geo <= 0.01)
    worst = max((adm[w].stat("runtime_s") or math.inf for w in adm), default=math.nan)
    row("runtime_s (precompute + search) ≤ 1 s, every workload (default)", f"max {worst:.3f} s", worst <= 1.0)
    speedups = [
        ref[w].stat("runtime_s") / adm[w].stat("runtime_s")
        for w in adm
        if w in ref and ref[w].stat("runtime_s") and adm[w].stat("runtime_s")
    ]
    limited = [w for w in ref if ref[w].doc.get("status") == "limit"]
    note = f" ({len(limited)} reference runs hit the time limit: lower bounds)" if limited else ""
    row(
        "default ≥ 30× faster than reference engine + paper heuristic",
        f"min {min(speedups, default=math.nan):.0f}×{note}",
        bool(speedups) and min(speedups) >= 30,
    )
    rss = max((r.stat("peak_rss_mb") or 0 for r in adm.values()), default=0)
    h0_rss = max((r.stat("peak_rss_mb") or 0 for r in h0.values()), default=0)
    row(
        "peak RSS of a whole `tlplan solve` process ≤ 1 GB (default)",
        f"max {rss:.0f} MB (h0: {h0_rss:.0f} MB)",
        bool(adm) and rss <= 1024,
    )
    loads = [r.stat("load_s") for r in runs if r.graph == "synthetic" and r.stat("load_s") is not None][1:]
    row(
        "load time of the 378k DIMACS graph, cached ≤ 3 s",
        f"max {max(loads, default=math.nan):.2f} s",
        bool(loads) and max(loads) <= 3,
    )
    row("warm `tlplan solve problems/supermarket.yaml` ≤ 1 s wall", f"{warm_s:.2f} s", warm_s <= 1.0)
    return rows


def report(runs, warm_s: float, command: str, machine: str, seed: int, n_nodes: int) -> str:
    """The whole ``docs/benchmarks.md``."""
    lines = [
        "# Benchmarks",
        "",
        "Generated by `tlplan bench` (`make bench`); do not edit by hand — rerun it.",
        "",
        f"- command: `{command}`",
        f"- machine: {machine}",
        f"- date: {datetime.date.today().isoformat()}",
        f"- synthetic graph: {n_nodes:,} nodes (the paper's city graph: 378,040 nodes, 1,131,664 arcs), seed {seed};"
        " labels placed at random from the same seed; relaxed variants without the substituted propositions",
        "- `make bench` runs the same with the default work folder; the whole run takes about 30 minutes",
        "- every row is one whole `tlplan solve` process; `runtime s` is precompute + search"
        " with the graph already loaded, `wall s` the whole process",
        "- campaigns (`tlplan batch`) are measured apart, by `tlplan bench --batch`: [batch-benchmarks.md](batch-benchmarks.md)",
        "- continental maps (φ1 on a USA-sized DIMACS graph) are measured apart, by `tlplan bench --scale`:"
        " [benchmarks-scale.md](benchmarks-scale.md)",
        "- first runs, with an empty and a warm JIT cache, by `tlplan bench --startup`:"
        " [its section](#start-up-cold-and-warm-jit-cache) at the end (kept when this report is regenerated)",
        "",
        "## Targets",
        "",
        *targets(runs, warm_s),
        "",
    ]
    for graph in dict.fromkeys(r.graph for r in runs):
        lines += [f"## {graph}", "", *runs_table([r for r in runs if r.graph == graph]), ""]
    lines += [
        "The paper's column is its Table I (Python 3.9 on an i9 desktop, the 378,040-node NYC graph,",
        "its own random labels); costs are not comparable across graphs, expansions and runtimes are.",
        "",
    ]
    return "\n".join(lines)
