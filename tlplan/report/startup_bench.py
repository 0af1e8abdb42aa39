"""The start-up section of ``docs/benchmarks.md`` (``tlplan bench --startup``)."""

from __future__ import annotations

import datetime
import math
import os
import platform
import statistics

#: The targets of the first-run issue: wall seconds of supermarket, search seconds of a 378k workload.
COLD_SUPERMARKET_S, WARM_SUPERMARKET_S, COLD_WORKLOAD_S = 1.0, 0.5, 1.5


def _fmt(value, spec: str) -> str:
    return "–" if value is None or (isinstance(value, float) and math.isnan(value)) else format(value, spec)


def _spread(values: list[float]) -> str:
    if not values:
        return "–"
    return f"{statistics.median(values):.2f} ({min(values):.2f}–{max(values):.2f})"


def _load(m) -> str:
    return f"{m.load[0]:.1f} → {m.load[1]:.1f}" if m.load else "–"


def _median_wall(m) -> float:
    return statistics.median(m.walls) if m.walls else math.nan


def _same(a, b) -> bool:
    return a is not None and b is not None and abs(a - b) <= 1e-9 * max(1.0, abs(b))


def _ratio(a, b) -> float:
    return a / b if a is not None and b else math.nan


def _range(values, spec: str = ".2f") -> str:
    values = [v for v in values if v is not None and not math.isnan(v)]
    return f"{min(values):{spec}}–{max(values):{spec}}" if values else "–"


def startup_table(rows) -> list[str]:
    lines = [
        "| problem | JIT cache | engine that ran | J | expanded | runtime s | jit s | runtime + jit s | load s "
        "| wall s, median (min–max) | CPU s, median (min–max) | load average |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for m in rows:
        lines.append(
            f"| {m.problem} | {m.start} | {m.error or m.engines} | {_fmt(m.cost, '.2f')} "
            f"| {_fmt(m.median('expanded'), ',.0f')} | {_fmt(m.median('runtime_s'), '.3f')} "
            f"| {_fmt(m.median('jit_s'), '.3f')} | {_fmt(m.startup_s(), '.3f')} | {_fmt(m.median('load_s'), '.2f')} "
            f"| {_spread(m.walls)} | {_spread(m.cpus)} | {_load(m)} |"
        )
    return lines


def compiled_table(pairs) -> list[str]:
    lines = [
        "| workload | heuristic | J (auto / kernel) | expanded | auto: engine, runtime s, jit s "
        "| kernel: runtime s, jit s | auto / kernel (runtime + jit) |",
        "|---|---|---|---|---|---|---|",
    ]
    for auto, kernel in pairs:
        lines.append(
            f"| {auto.problem} | {auto.heuristic} | {_fmt(auto.cost, '.2f')} / {_fmt(kernel.cost, '.2f')} "
            f"| {_fmt(auto.median('expanded'), ',.0f')} | {auto.engines}, {_fmt(auto.median('runtime_s'), '.3f')}, "
            f"{_fmt(auto.median('jit_s'), '.3f')} | {_fmt(kernel.median('runtime_s'), '.3f')}, "
            f"{_fmt(kernel.median('jit_s'), '.3f')} | {_fmt(_ratio(auto.startup_s(), kernel.startup_s()), '.2f')} |"
        )
    return lines


def targets_table(rows, baselines, pairs) -> list[str]:
    by = {(m.problem, m.start): m for m in rows}
    out = ["| target | measured | met |", "|---|---|---|"]

    def row(text, measured, ok):
        out.append(f"| {text} | {measured} | {'yes' if ok else '**no**'} |")

    for start, limit in (("cold", COLD_SUPERMARKET_S), ("warm", WARM_SUPERMARKET_S)):
        m = by.get(("supermarket", start))
        wall = _median_wall(m) if m else math.nan
        row(
            f"{start} `tlplan solve problems/supermarket.yaml` ≤ {limit} s wall (median)",
            f"{wall:.2f} s",
            wall <= limit,
        )
    names = list(baselines)
    cold = [by.get((n, "cold")) for n in names]
    worst = max((m.startup_s() or math.inf for m in cold if m), default=math.nan)
    same = [n for n, m in zip(names, cold) if m and _same(m.cost, baselines[n]["h0"].cost)]
    row(
        f"cold default on each 378k workload: runtime_s + jit_s ≤ {COLD_WORKLOAD_S} s, J equal to h0's",
        f"max {worst:.3f} s; J = h0's on {len(same)}/{len(names)}",
        worst <= COLD_WORKLOAD_S and len(same) == len(names),
    )
    warm = [(by[(n, "warm")], baselines[n]["kernel"]) for n in names if (n, "warm") in by]
    waits = [_ratio(m.startup_s(), k.startup_s()) for m, k in warm]
    runtimes = [_ratio(m.median("runtime_s"), k.median("runtime_s")) for m, k in warm]
    row(
        "warm default on the 378k workloads: no regression against the kernel (the previous default):"
        " runtime_s + jit_s, what a run waits for",
        f"default / kernel {_range(waits)} (runtime_s alone: {_range(runtimes)}; default runtime_s "
        f"{_range([m.median('runtime_s') for m, _ in warm], '.3f')} s)",
        bool(waits) and max(waits) <= 1.1,
    )
    speed = [_ratio(a.startup_s(), k.startup_s()) for a, k in pairs]
    row(
        "zero and paper heuristics keep the compiled speed once warm: auto / kernel, runtime_s + jit_s",
        f"{_range(speed)} (runtime_s alone: "
        f"{_range([_ratio(a.median('runtime_s'), k.median('runtime_s')) for a, k in pairs])})",
        bool(speed) and max(speed) <= 1.1,
    )
    return out


def section(rows, baselines, pairs, command: str, runs: int, minutes: float) -> str:
    """The whole start-up section, Markdown."""
    lines = [
        "## Start-up: cold and warm JIT cache",
        "",
        f"Generated by `{command}` ({minutes:.0f} min; `make bench-startup`) on {datetime.date.today().isoformat()},"
        f" {platform.python_version()}, {os.cpu_count()} cores. Every run is a fresh `tlplan solve` process with the"
        " default options (`--engine auto`, `--heuristic admissible`). **cold**: a new, empty `XDG_CACHE_HOME`"
        " (nothing compiled, as in a fresh CI container; the 378k graph already converted in the bench's graph cache,"
        " so `load s` is the `.npz` load); **warm**: the JIT cache filled by `tlplan warmup`. "
        f"{runs} runs each: medians (J must be the same in every run). `runtime s` is precompute + search,"
        " `jit s` loading or compiling numba code; `CPU s` the process's user + system time, which a busy machine"
        " inflates far less than wall time; the load average (1 min, before → after) says how busy the shared"
        " machine (2 cores) was.",
        "",
        "### Targets",
        "",
        *targets_table(rows, baselines, pairs),
        "",
        "### Runs",
        "",
        *startup_table(rows),
        "",
        "J of h0 and runtime of the kernel with the admissible heuristic (the previous default), warm, one run each:",
        "",
        "| workload | h0 J | h0 expanded | kernel + admissible: runtime s | jit s |",
        "|---|---|---|---|---|",
        *[
            f"| {n} | {_fmt(b['h0'].cost, '.2f')} | {_fmt(b['h0'].median('expanded'), ',.0f')} "
            f"| {_fmt(b['kernel'].median('runtime_s'), '.3f')} | {_fmt(b['kernel'].median('jit_s'), '.3f')} |"
            for n, b in baselines.items()
        ],
        "",
        "### Uninformed heuristics once warm: `auto` against the kernel",
        "",
        *compiled_table(pairs),
        "",
    ]
    return "\n".join(lines)
