"""``tlplan sweep-gamma`` and ``tlplan study`` as campaigns: their cells, run in this process
or on Dask workers (``--workers N``) by the same cell runner as ``tlplan batch``, and
their rows (:data:`tlplan.settings.ROW_KEYS`) from the cells' results.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterator
from pathlib import Path

from tlplan.batch.campaign import Cell
from tlplan.errors import TlplanError

#: ``rows_of(cells)`` yields ``(cell, row)`` as each cell finishes (see :mod:`tlplan.batch.runner`).
RowsOf = Callable[[list[Cell]], Iterator[tuple[Cell, dict]]]
Progress = Callable[[str], None]


def sweep_cells(problem, gammas, engine: str) -> list[Cell]:
    """h0, then the paper heuristic at each gamma, on ``problem`` (a loaded Problem)."""
    h0 = Cell(
        problem=str(problem.path),
        path=str(Path(problem.path).resolve()),
        heuristic="zero",
        engine=engine,
        gamma=None,
        lam=problem.lam,
        seed=None,
    )
    return [h0] + [dataclasses.replace(h0, heuristic="paper", gamma=float(g)) for g in gammas]


def study_cells(problem, key: str, values: list[int], gamma: float, engine: str) -> list[Cell]:
    """h0 and the paper heuristic at ``gamma`` on each variant: ``key`` is ``seed`` or ``side``."""
    return [_variant(cell, key, value) for value in values for cell in sweep_cells(problem, [gamma], engine)]


def _variant(cell: Cell, key: str, value: int) -> Cell:
    return dataclasses.replace(cell, seed=value) if key == "seed" else dataclasses.replace(cell, side=value)


def sweep_rows(cells: list[Cell], rows_of: RowsOf, progress: Progress | None = None, variant: str | None = None):
    """Run ``cells`` -- groups of an h0 cell and its paper cells -- and give their sweep rows in
    cell order; ``variant`` (``seed`` or ``side``) adds the ``variant`` and ``states`` columns.

    A group whose h0 search is infeasible gives its h0 row alone (every heuristic would
    agree).  A cell that fails raises its message as a :class:`TlplanError`.
    """
    from tlplan.studies import relative_error

    progress = progress or (lambda _msg: None)
    results: dict[int, dict] = {}
    for cell, row in rows_of(cells):
        if row["status"] == "error":
            raise TlplanError(row["error"])
        results[id(cell)] = row
        progress("h0" if cell.heuristic == "zero" else f"gamma={cell.gamma:g}")
    out: list[dict] = []
    reference: dict | None = None
    for cell in cells:
        row = _sweep_row(results[id(cell)])
        if cell.heuristic == "zero":
            reference = row
            row["rel_error"] = 0.0 if row["cost"] is not None else None
        elif reference is None or reference["cost"] is None:
            continue
        else:
            row["rel_error"] = relative_error(row["cost"], reference["cost"])
        if variant is not None:
            row = {"variant": getattr(cell, variant), "states": results[id(cell)]["states"], **row}
        out.append(row)
    return out


def _sweep_row(row: dict) -> dict:
    """A results row in the sweep's columns (a plan found is ``found``, as the search says)."""
    status = "found" if row["status"] in ("optimal", "feasible") else row["status"]
    return {
        "heuristic": row["heuristic"],
        "gamma": row["gamma"],
        "status": status,
        "cost": row["cost"],
        "rel_error": None,
        "expanded": row["expanded"],
        "pushed": row["pushed"],
        "runtime_s": row["runtime_s"],
    }
