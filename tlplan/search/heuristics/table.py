"""The one array form of every heuristic, evaluable by the kernel and by plain Python.

The compiled evaluation is :func:`tlplan.search.kernel.evaluate`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np


@dataclass
class HeuristicTable:
    """``h(x, q) = min(c0[q], min_j min(D[t_j, x], cap[t_j]) + row_const[j])``, ``t_j = row_target[j]``,
    over the rows ``j`` of ``q``.

    The rows of PA state ``q`` are ``row_indptr[q]:row_indptr[q+1]``.  ``h = inf``
    means ``(x, q)`` cannot reach acceptance; engines prune such states.  Row
    ``t`` of ``D`` is exact up to ``cap[t]`` and only known to be at least
    ``cap[t]`` beyond: a distance computed only as far as the search needs it
    (``cap = inf``: computed everywhere).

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
    cap : ndarray of float64, shape (n_targets,)
        Default all ``inf``.
    bound : float
        The table guides as well as an uncapped one every state whose ``f``
        stays within ``bound``.  An engine that would expand a state of larger
        ``f`` stops first with ``limit="bound"`` (and ``extra["bound_f"]``), and
        :func:`tlplan.search.solve` searches again with ``widen(f)``.
    widen : callable, optional
        ``widen(f) -> HeuristicTable``, the table for a bound above ``f``
        (``None`` when ``bound`` is ``inf``).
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
    cap: np.ndarray = field(default_factory=lambda: np.zeros(0))
    bound: float = np.inf
    widen: Callable[[float], HeuristicTable] | None = field(default=None, repr=False)

    def __post_init__(self):
        if self.cap.size == 0 and len(self.D):
            self.cap = np.full(len(self.D), np.inf)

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
            rows = self.row_target[lo:hi]
            best = min(best, float(np.min(np.minimum(self.D[rows, x], self.cap[rows]) + self.row_const[lo:hi])))
        return best

    def arrays(self) -> tuple:
        """The arrays the kernel reads, in :func:`tlplan.search.kernel.evaluate`'s order."""
        return self.c0, self.row_indptr, self.row_target, self.row_const, self.D, self.cap

    @property
    def nbytes(self) -> int:
        return sum(a.nbytes for a in self.arrays())
