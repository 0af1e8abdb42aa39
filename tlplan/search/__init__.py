"""Search: engines and heuristics over the implicit product of a TS and a relaxed PA.

``solve(task)`` runs the default (compiled kernel, admissible heuristic);
``ENGINES`` and ``HEURISTICS`` name the alternatives.  See ``docs/search.md``.
"""

from __future__ import annotations

from tlplan.search import jitcache

jitcache.configure()  # before numba is imported by the modules below

import time  # noqa: E402
from collections.abc import Callable  # noqa: E402

import numpy as np  # noqa: E402

from tlplan.search import explicit, kernel, reference  # noqa: E402
from tlplan.search.heuristics import HeuristicTable, admissible, paper, zero  # noqa: E402
from tlplan.search.limits import Limits, LimitWatch  # noqa: E402
from tlplan.search.task import ProductTask, SearchResult, Step  # noqa: E402

#: Engine name -> ``search(task, heuristic_table, watch) -> SearchResult``.
ENGINES: dict[str, Callable[[ProductTask, HeuristicTable, LimitWatch], SearchResult]] = {
    "kernel": kernel.search,
    "reference": reference.search,
    "explicit": explicit.search,
}
#: Heuristic name -> builder ``(task) -> HeuristicTable`` (``paper`` also takes gamma and d_min).
HEURISTICS: dict[str, Callable[..., HeuristicTable]] = {
    "admissible": admissible.build,
    "zero": zero.build,
    "paper": paper.build,
}

__all__ = ["ENGINES", "HEURISTICS", "HeuristicTable", "Limits", "ProductTask", "SearchResult", "Step", "solve"]


def solve(
    task: ProductTask,
    heuristic: str | HeuristicTable = "admissible",
    engine: str = "kernel",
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
        (default :data:`tlplan.search.heuristics.paper.DEFAULT_GAMMA`) and the
        PA's distances to acceptance.
    limits : Limits, optional
        Time (heuristic precomputation included), expansions, memory.

    Returns
    -------
    SearchResult
        ``runtime_s`` is precomputation plus search; ``extra`` holds
        ``heuristic``, ``engine``, ``optimal`` (the cost is provably the least)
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
    result = ENGINES[engine](task, table, watch)
    result.precompute_s = table.precompute_s
    result.runtime_s += table.precompute_s
    result.extra.update(heuristic=table.name, engine=engine)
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
