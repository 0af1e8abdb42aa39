"""Occupancy grids: free cells are nodes, moves go to the 4 or 8 neighbours.

Cells are ``[row, col]``; node ``i`` is the ``i``-th free cell in row-major
order, so the CSR is built directly, without sorting: for a node, the heads of
its moves, enumerated in the order of ``_OFFSETS``, are already ascending.
"""

from __future__ import annotations

import math

import numpy as np

from tlplan.env.ts import TransitionSystem
from tlplan.errors import ProblemError
from tlplan.specs import Cell, GridSpec

# Row-major order of the neighbours, so heads come out sorted per node.
_OFFSETS_8 = ((-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1))
_OFFSETS_4 = ((-1, 0), (0, -1), (0, 1), (1, 0))


def load_grid(spec: GridSpec, path: tuple = ("environment", "grid")) -> TransitionSystem:
    """Build the transition system of a ``grid:`` spec.

    Parameters
    ----------
    spec : GridSpec
        Size, connectivity, obstacle cells and rectangles (inclusive corners).
    path : tuple
        Key path of ``spec`` in the problem, for error messages.

    Returns
    -------
    TransitionSystem
        ``kind="grid"``; keys are ``(row, col)`` tuples, ``pos`` is
        ``[row, col]``; 8-connected diagonal moves have length sqrt(2) and may
        cut corners.  ``meta`` holds ``shape`` and ``obstacles`` (a list of
        ``[row, col]``).

    Raises
    ------
    ProblemError
        An obstacle outside the grid (the problem layer checks this too; a spec
        changed afterwards, e.g. a smaller grid of a study, is checked here).
    """
    shape = spec.size
    blocked = np.zeros(shape, dtype=bool)
    for i, cell in enumerate(spec.obstacles):
        blocked[check_cell(cell, shape, path + ("obstacles", i))] = True
    for i, (r0, c0, r1, c1) in enumerate(spec.obstacle_rects):
        for corner in ((r0, c0), (r1, c1)):
            check_cell(corner, shape, path + ("obstacle_rects", i))
        blocked[r0 : r1 + 1, c0 : c1 + 1] = True
    return grid_ts(blocked, spec.connectivity)


def grid_ts(blocked: np.ndarray, connectivity: int = 4) -> TransitionSystem:
    """The transition system of a boolean obstacle mask (True = blocked)."""
    rows, cols = blocked.shape
    free = ~blocked
    # A border of -1 ("no node") around the grid makes every shift in range.
    padded = np.full((rows + 2, cols + 2), -1, dtype=np.int64)
    free_r, free_c = np.nonzero(free)
    padded[free_r + 1, free_c + 1] = np.arange(len(free_r))
    offsets = _OFFSETS_8 if connectivity == 8 else _OFFSETS_4
    heads = np.stack([padded[1 + dr : 1 + dr + rows, 1 + dc : 1 + dc + cols][free] for dr, dc in offsets], axis=1)
    lengths = np.array([math.hypot(dr, dc) for dr, dc in offsets])
    valid = heads >= 0
    indptr = np.zeros(len(free_r) + 1, dtype=np.int64)
    np.cumsum(valid.sum(axis=1), out=indptr[1:])
    weights = np.broadcast_to(lengths, heads.shape)[valid]
    obstacles = np.argwhere(blocked).tolist()
    return TransitionSystem(
        indptr=indptr,
        indices=heads[valid].astype(np.int32),
        weights=np.ascontiguousarray(weights, dtype=np.float64),
        keys=list(zip(free_r.tolist(), free_c.tolist())),
        pos=np.column_stack([free_r, free_c]).astype(np.float64),
        kind="grid",
        meta={"shape": [rows, cols], "obstacles": obstacles, "connectivity": connectivity, "crs": "grid"},
    )


def check_cell(cell: Cell, shape: tuple[int, int], path: tuple) -> Cell:
    """``cell`` if it lies inside a grid of ``shape``."""
    row, col = cell
    if not (0 <= row < shape[0] and 0 <= col < shape[1]):
        raise ProblemError(f"cell [{row}, {col}] is outside the {shape[0]}x{shape[1]} grid", path=path)
    return row, col
