"""One cell of a campaign, run where it lands: on a Dask worker or in this process.

A worker keeps what a map costs to prepare: the last few built problems
(graph, automata, product task) by file and seed, reused by every cell that
differs only in heuristic, gamma, lambda or engine, and -- through
:mod:`tlplan.search.heuristics.memo` -- the heuristic's distance tables by the
content of the graph and labels.  A cell's ``load_s`` and ``precompute_s`` are
what that cell paid: 0 and a fraction of a solve's when the work was shared.
"""

from __future__ import annotations

import dataclasses
import os
import socket
import time
from collections import OrderedDict
from pathlib import Path
from typing import TYPE_CHECKING

from tlplan.batch.campaign import Cell
from tlplan.errors import TlplanError
from tlplan.report.rows import COLUMNS

if TYPE_CHECKING:  # the planner imports the search layer; a worker imports it on its first cell
    from tlplan.planner import Planning

#: Built problems a worker keeps (least recently used dropped first).
MAX_PLANNINGS = 4

_plannings: OrderedDict[tuple, tuple[Planning, tuple]] = OrderedDict()
_warm_engines: set[str] = set()


def run_cell(cell: Cell, cache_dir: str | None = None) -> dict:
    """The results row of one cell (:data:`tlplan.report.rows.COLUMNS`).

    Never raises for the cell's own failure: a problem that does not load, a
    bad seed or an unexpected error gives a row with status ``error`` and the
    message, so that one bad cell never stops a campaign.
    """
    from tlplan.search.heuristics import memo

    memo.enable()
    row = dict.fromkeys(COLUMNS) | cell.params()
    if cell.error is not None:  # its problem did not load: no worker ran it
        return row | {"status": "error", "error": cell.error}
    row["worker"] = worker_name()
    try:
        return row | _search(cell, cache_dir)
    except TlplanError as err:
        return row | {"status": "error", "error": str(err)}
    except MemoryError:
        return row | {"status": "error", "error": "out of memory (set memory_limit: in the campaign)"}
    except Exception as err:  # a bug: recorded with its type, the campaign goes on
        return row | {"status": "error", "error": f"{type(err).__name__}: {err}"}


def _search(cell: Cell, cache_dir: str | None) -> dict:
    from tlplan.api import search
    from tlplan.search.limits import Limits

    planning, load_s = _planning(cell, cache_dir)
    _warm_up(planning, cell.engine)
    limits = Limits(time_s=cell.time_limit, max_expanded=cell.max_expanded, memory_mb=cell.memory_limit)
    doc = search(planning, heuristic=cell.heuristic, engine=cell.engine, gamma=cell.gamma, limits=limits).to_dict()
    cost, stats = doc["cost"] or {}, doc["stats"]
    return {
        "lambda": planning.task.lam,
        "states": planning.ts.n_nodes,
        "status": doc["status"],
        "cost": cost.get("total"),
        "travel": cost.get("travel"),
        "penalty": cost.get("penalty"),
        "expanded": stats["expanded"],
        "pushed": stats["pushed"],
        "runtime_s": stats["runtime_s"],
        "precompute_s": stats["precompute_s"],
        "load_s": round(load_s, 6),
        "error": f"{doc['limit']} limit reached" if doc["status"] == "limit" else None,
    }


def _planning(cell: Cell, cache_dir: str | None) -> tuple[Planning, float]:
    """The built problem of the cell's file and seed, with the cell's lambda; and the
    seconds this cell spent building it (0 when an earlier cell did)."""
    from tlplan.planner import build
    from tlplan.problem import load_problem, with_overrides

    key = (cell.path, cell.seed, cell.side, cache_dir)
    kept = _plannings.get(key)
    load_s = 0.0
    if kept is not None and kept[1] == _stamp(kept[0].problem):
        planning = kept[0]
    else:
        t0 = time.perf_counter()
        problem = load_problem(cell.path)
        if cell.seed is not None or cell.side is not None:
            from tlplan.studies import vary_problem

            problem = vary_problem(problem, seed=cell.seed, side=cell.side)
        planning = build(problem, Path(cache_dir) if cache_dir else None)
        load_s = time.perf_counter() - t0
        _plannings[key] = (planning, _stamp(problem))
        while len(_plannings) > MAX_PLANNINGS:
            _plannings.popitem(last=False)
    _plannings.move_to_end(key)
    if cell.lam is None or cell.lam == planning.task.lam:
        return planning, load_s
    problem = with_overrides(planning.problem, lam=cell.lam)
    task = dataclasses.replace(planning.task, lam=problem.lam)
    return dataclasses.replace(planning, problem=problem, task=task), load_s


def _stamp(problem) -> tuple:
    """Modification times and sizes of the problem file and the files it names: a
    long-lived worker must not reuse a problem or map edited since it was built."""
    stamps: list[tuple[int, int] | None] = []
    for file in (problem.path, *problem.files.values()):
        try:
            stat = Path(file).stat()
            stamps.append((stat.st_mtime_ns, stat.st_size))
        except OSError:
            stamps.append(None)
    return tuple(stamps)


def _warm_up(planning, engine: str) -> None:
    """Load the compiled code once per process and engine, so that the first cell's
    runtime is not the JIT's (as ``sweep-gamma`` does before its first row)."""
    if engine in _warm_engines:
        return
    from tlplan.studies import warm_up

    warm_up(planning, engine)
    _warm_engines.add(engine)


def worker_name() -> str:
    """The Dask worker's address, or ``host:pid`` outside a worker."""
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        return f"{socket.gethostname()}:{os.getpid()}"
