"""Occupancy grids: free cells are nodes, moves go to the 4 or 8 neighbours.

Cells are ``[row, col]``; node ``i`` is the ``i``-th free cell in row-major
order, so the CSR is built directly, without sorting: for a node, the heads of
its moves, enumerated in the order of ``_OFFSETS``, are already ascending.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from tlplan.env.spec import require_int, require_list, require_pair
from tlplan.env.ts import TransitionSystem
from tlplan.errors import ProblemError

# Row-major order of the neighbours, so heads come out sorted per node.
_OFFSETS_8 = ((-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1))
_OFFSETS_4 = ((-1, 0), (0, -1), (0, 1), (1, 0))


def load_grid(spec: dict, path: tuple = ("environment", "grid")) -> TransitionSystem:
    """Build the transition system of a ``grid:`` mapping.

    Parameters
    ----------
    spec : dict
        ``size: [rows, cols]``, optional ``connectivity: 4 | 8`` (default 4),
        ``obstacles: [[row, col], ...]`` and
        ``obstacle_rects: [[r0, c0, r1, c1], ...]`` (inclusive corners).
    path : tuple
        Key path of ``spec`` in the problem, for error messages.

    Returns
    -------
    TransitionSystem
        ``kind="grid"``; keys are ``(row, col)`` tuples, ``pos`` is
        ``[row, col]``; 8-connected diagonal moves have length sqrt(2) and may
        cut corners.  ``meta`` holds ``shape`` and ``obstacles`` (a list of
        ``[row, col]``).
    """
    shape = _size(spec.get("size"), path + ("size",))
    connectivity = spec.get("connectivity", 4)
    if connectivity not in (4, 8) or isinstance(connectivity, bool):
        raise ProblemError(f"connectivity must be 4 or 8, got {connectivity!r}", path=path + ("connectivity",))
    blocked = np.zeros(shape, dtype=bool)
    for i, cell in enumerate(require_list(spec.get("obstacles"), path + ("obstacles",))):
        blocked[check_cell(cell, shape, path + ("obstacles", i))] = True
    for i, rect in enumerate(require_list(spec.get("obstacle_rects"), path + ("obstacle_rects",))):
        r0, c0, r1, c1 = _rect(rect, shape, path + ("obstacle_rects", i))
        blocked[r0 : r1 + 1, c0 : c1 + 1] = True
    return grid_ts(blocked, connectivity)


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


def check_cell(value: Any, shape: tuple[int, int], path: tuple) -> tuple[int, int]:
    """A ``[row, col]`` inside a grid of ``shape``, as a tuple."""
    row, col = require_pair(value, path)
    if not (0 <= row < shape[0] and 0 <= col < shape[1]):
        raise ProblemError(f"cell [{row}, {col}] is outside the {shape[0]}x{shape[1]} grid", path=path)
    return row, col


def _size(value: Any, path: tuple) -> tuple[int, int]:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise ProblemError(f"size must be [rows, cols], got {value!r}", path=path)
    return require_int(value[0], path, minimum=1), require_int(value[1], path, minimum=1)


def _rect(value: Any, shape: tuple[int, int], path: tuple) -> tuple[int, int, int, int]:
    if not isinstance(value, (list, tuple)) or len(value) != 4:
        raise ProblemError(f"a rectangle is [r0, c0, r1, c1], got {value!r}", path=path)
    r0, c0 = check_cell(value[:2], shape, path)
    r1, c1 = check_cell(value[2:], shape, path)
    if r1 < r0 or c1 < c0:
        raise ProblemError(f"rectangle {list(value)} has r1 < r0 or c1 < c0", path=path)
    return r0, c0, r1, c1
