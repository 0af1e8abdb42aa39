"""Search: engines and heuristics over the implicit product of a TS and a relaxed PA.

``solve(task)`` runs the default (``auto`` engine, admissible heuristic);
``ENGINES`` and ``HEURISTICS`` name the alternatives.  See ``docs/search.md``.
Importing this package imports neither numba nor scipy: the compiled kernel
is imported when a search first needs it.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from tlplan.search import auto, explicit, python_astar, reference
from tlplan.search.heuristics import HeuristicTable, admissible, paper, zero
from tlplan.search.limits import Limits, LimitWatch
from tlplan.search.task import ProductTask, SearchResult, Step
from tlplan.settings import DEFAULT_ENGINE, DEFAULT_HEURISTIC


def _kernel(task: ProductTask, h: HeuristicTable, watch: LimitWatch) -> SearchResult:
    from tlplan.search import kernel  # imports numba: only when asked for

    return kernel.search(task, h, watch)


#: Engine name (:data:`tlplan.settings.ENGINES`) -> ``search(task, heuristic_table, watch) -> SearchResult``.
ENGINES: dict[str, Callable[[ProductTask, HeuristicTable, LimitWatch], SearchResult]] = {
    "auto": auto.search,
    "kernel": _kernel,
    "python": python_astar.search,
    "reference": reference.search,
    "explicit": explicit.search,
}
#: Heuristic name (:data:`tlplan.settings.HEURISTICS`) -> builder ``(task) -> HeuristicTable`` (``paper`` also takes gamma and d_min).
HEURISTICS: dict[str, Callable[..., HeuristicTable]] = {
    "admissible": admissible.build,
    "zero": zero.build,
    "paper": paper.build,
}

__all__ = ["ENGINES", "HEURISTICS", "HeuristicTable", "Limits", "ProductTask", "SearchResult", "Step", "solve"]


def solve(
    task: ProductTask,
    heuristic: str | HeuristicTable = DEFAULT_HEURISTIC,
    engine: str = DEFAULT_ENGINE,
    gamma: float | None = None,
    d_min: np.ndarray | None = None,
    limits: Limits | None = None,
) -> SearchResult:
    """Plan on ``task``: build the heuristic, run the engine, collect the statistics.

    Parameters
    ----------
    task : ProductTask
    heuristic : str or HeuristicTable
        A name in :data:`HEURISTICS`, or a table built beforehand (its
        ``precompute_s`` is then counted as it stands).
    engine : str
        A name in :data:`ENGINES`.
    gamma, d_min
        For the ``paper`` heuristic only (ignored otherwise): the scale
        (default :data:`tlplan.settings.DEFAULT_GAMMA`) and the
        PA's distances to acceptance.
    limits : Limits, optional
        Time (heuristic precomputation included, compiling not), expansions, memory.

    Returns
    -------
    SearchResult
        ``runtime_s`` is precomputation plus search; ``extra`` holds
        ``heuristic``, ``engine`` (what ran: for ``auto``, ``"python"`` or
        ``"python+kernel"``), ``optimal`` (the cost is provably the least),
        ``jit_s`` (loading or compiling numba code, kept out of ``runtime_s``)
        and, for ``paper``, ``gamma``.

    Raises
    ------
    ValueError
        An unknown engine or heuristic name, or a bad ``gamma`` / ``d_min``.
    """
    if engine not in ENGINES:
        raise ValueError(f"unknown engine {engine!r}; choose one of {', '.join(ENGINES)}")
    watch = LimitWatch(limits or Limits(), time.perf_counter())
    table = _heuristic(task, heuristic, gamma, d_min)
    watch.exclude(table.extra.get("jit_s", 0.0))
    result = ENGINES[engine](task, table, watch)
    expanded, pushed, searched, rounds = result.expanded, result.pushed, result.runtime_s, 1
    while result.limit == "bound" and table.widen is not None:
        # The search went past the distances the heuristic has: widen them and search again.
        table = table.widen(result.extra["bound_f"])
        result = ENGINES[engine](task, table, watch)
        expanded, pushed, searched, rounds = (
            expanded + result.expanded,
            pushed + result.pushed,
            searched + result.runtime_s,
            rounds + 1,
        )
    result.expanded, result.pushed, result.runtime_s = expanded, pushed, searched
    if "bound" in table.extra:
        bound = table.bound if np.isfinite(table.bound) else None  # JSON has no infinity
        radii = [r if np.isfinite(r) else None for r in table.extra["radii"]]  # None: the whole map
        result.extra.update(bound_rounds=rounds, bound=bound, radii=radii)
    result.precompute_s = table.precompute_s
    result.runtime_s += table.precompute_s
    result.extra["heuristic"] = table.name
    result.extra.setdefault("engine", engine)
    # Compiling (or loading) numba code is reported apart from the search as jit_s.
    result.extra["jit_s"] = result.extra.get("jit_s", 0.0) + table.extra.get("jit_s", 0.0)
    if "gamma" in table.extra:
        result.extra["gamma"] = table.extra["gamma"]
    return result


def _heuristic(
    task: ProductTask, heuristic: str | HeuristicTable, gamma: float | None, d_min: np.ndarray | None
) -> HeuristicTable:
    if isinstance(heuristic, HeuristicTable):
        return heuristic
    if heuristic == "paper":
        return paper.build(task, gamma, d_min)
    if heuristic not in HEURISTICS:
        raise ValueError(f"unknown heuristic {heuristic!r}; choose one of {', '.join(HEURISTICS)}")
    return HEURISTICS[heuristic](task)
