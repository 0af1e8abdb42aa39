"""The one array form of every heuristic, evaluable by the kernel and by plain Python.

The compiled evaluation is :func:`tlplan.search.kernel.evaluate`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class HeuristicTable:
    """``h(x, q) = min(c0[q], min_j D[row_target[j], x] + row_const[j])`` over the rows ``j`` of ``q``.

    The rows of PA state ``q`` are ``row_indptr[q]:row_indptr[q+1]``.  ``h = inf``
    means ``(x, q)`` cannot reach acceptance; engines prune such states.

    Attributes
    ----------
    name : str
    c0 : ndarray of float64, shape (n_states,)
    row_indptr : ndarray of int64, shape (n_states + 1,)
    row_target : ndarray of int64, shape (n_rows,)
        Row of ``D`` each heuristic row reads.
    row_const : ndarray of float64, shape (n_rows,)
    D : ndarray of float64, shape (n_targets, n_nodes)
    admissible : bool
        Never overestimates the cost-to-go (the search is then optimal).
    consistent : bool
        ``h(s) <= cost(s, s') + h(s')`` on every move (no re-opening needed).
    precompute_s : float
    extra : dict
        Construction facts for reports (sizes, parameters).
    """

    name: str
    c0: np.ndarray
    row_indptr: np.ndarray
    row_target: np.ndarray
    row_const: np.ndarray
    D: np.ndarray
    admissible: bool
    consistent: bool
    precompute_s: float = 0.0
    extra: dict = field(default_factory=dict)

    @classmethod
    def constant(
        cls,
        name: str,
        c0: np.ndarray,
        n_nodes: int,
        *,
        admissible: bool,
        consistent: bool,
        precompute_s: float = 0.0,
        extra: dict | None = None,
    ) -> HeuristicTable:
        """A heuristic that depends on the PA state only: ``h(x, q) = c0[q]``."""
        return cls(
            name=name,
            c0=np.ascontiguousarray(c0, dtype=np.float64),
            row_indptr=np.zeros(len(c0) + 1, dtype=np.int64),
            row_target=np.zeros(0, dtype=np.int64),
            row_const=np.zeros(0, dtype=np.float64),
            D=np.zeros((0, n_nodes), dtype=np.float64),
            admissible=admissible,
            consistent=consistent,
            precompute_s=precompute_s,
            extra=extra or {},
        )

    def __call__(self, x: int, q: int) -> float:
        lo, hi = self.row_indptr[q], self.row_indptr[q + 1]
        best = float(self.c0[q])
        if hi > lo:
            best = min(best, float(np.min(self.D[self.row_target[lo:hi], x] + self.row_const[lo:hi])))
        return best

    def arrays(self) -> tuple:
        """The arrays the kernel reads, in :func:`tlplan.search.kernel.evaluate`'s order."""
        return self.c0, self.row_indptr, self.row_target, self.row_const, self.D

    @property
    def nbytes(self) -> int:
        return sum(a.nbytes for a in self.arrays())
