"""The paper's heuristic (eq. 3): ``h(x, q) = gamma * d_min(q)``.

``d_min(q)`` is the fewest PA transitions from ``q`` to acceptance.  One PA
transition may cost nothing (a zero-penalty move while waiting), so for any
``gamma > 0`` this overestimates: fast, but not optimal.
"""

from __future__ import annotations

import time

import numpy as np

from tlplan.logic.graphs import backward_distances
from tlplan.relax.tables import LetterTables
from tlplan.search.heuristics.table import HeuristicTable
from tlplan.search.task import ProductTask
from tlplan.settings import DEFAULT_GAMMA

__all__ = ["DEFAULT_GAMMA", "build", "d_min_from_tables"]


def build(task: ProductTask, gamma: float | None = None, d_min: np.ndarray | None = None) -> HeuristicTable:
    """``gamma * d_min`` as a heuristic table.

    Parameters
    ----------
    task : ProductTask
    gamma : float, optional
        Scale; :data:`DEFAULT_GAMMA` when omitted.
    d_min : ndarray, shape (n_states,), optional
        Fewest PA transitions to acceptance (``inf`` if none), as the relax
        layer computes it; else computed from ``task.tables`` with only the
        environment's letters.
    """
    t0 = time.perf_counter()
    gamma = DEFAULT_GAMMA if gamma is None else float(gamma)
    if gamma < 0:
        raise ValueError(f"gamma must be >= 0, got {gamma}")
    d = d_min_from_tables(task.tables) if d_min is None else np.asarray(d_min, dtype=np.float64)
    if d.shape != (task.n_states,):
        raise ValueError(f"d_min has shape {d.shape}, expected ({task.n_states},)")
    # gamma * inf stays inf (prune), but 0 * inf would be nan: multiply the finite ones only.
    c0 = np.full_like(d, np.inf)
    np.multiply(gamma, d, out=c0, where=np.isfinite(d))
    return HeuristicTable.constant(
        "paper",
        c0,
        task.ts.n_nodes,
        admissible=gamma == 0,
        consistent=gamma == 0,
        precompute_s=time.perf_counter() - t0,
        extra={"gamma": gamma},
    )


def d_min_from_tables(tables: LetterTables) -> np.ndarray:
    """Fewest PA moves (letter or deletion) from each state to an accepting one."""
    rows = np.repeat(np.arange(tables.n_states * tables.n_letters), np.diff(tables.step_indptr))
    tails = np.concatenate(
        [rows // max(tables.n_letters, 1), np.repeat(np.arange(tables.n_states), np.diff(tables.eps_indptr))]
    )
    heads = np.concatenate([tables.step_dst, tables.eps_dst]).astype(np.int64)
    return backward_distances(tables.n_states, zip(tails.tolist(), heads.tolist()), np.flatnonzero(tables.accepting))
