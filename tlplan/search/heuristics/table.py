"""The one array form of every heuristic, evaluable by the kernel and by plain Python.

The compiled evaluation is :func:`tlplan.search.kernel.evaluate`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from tlplan.search.distances import capped


@dataclass
class HeuristicTable:
    """``h(x, q) = min(c0[q], min_j capped_{t_j}(x) + row_const[j])``, ``t_j = row_target[j]``,
    over the rows ``j`` of ``q``, where ``capped_t(x) = min(D[t, x], cap[t])``, or
    ``min(D[t, x], max(cap[t] - p_t(x), 0))`` for a row with aim points
    (:func:`tlplan.search.distances.capped`).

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
    aim_indptr : ndarray of int64, shape (n_targets + 1,)
        Row ``t``'s search was an A* towards the points ``aim_xy[aim_indptr[t]:aim_indptr[t+1]]``
        (none: a Dijkstra); ``p_t(x) = alpha * |pos[x] - nearest of them|``.  Default: none.
    aim_xy : ndarray of float64, shape (k, 2)
    pos : ndarray of float64, shape (n_nodes, 2) or (1, 2)
        Node coordinates, read only by rows with aim points.
    alpha : float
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
    aim_indptr: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    aim_xy: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    pos: np.ndarray = field(default_factory=lambda: np.zeros((1, 2)), repr=False)
    alpha: float = 0.0

    def __post_init__(self):
        if self.cap.size == 0 and len(self.D):
            self.cap = np.full(len(self.D), np.inf)
        if self.aim_indptr.size == 0:
            self.aim_indptr = np.zeros(len(self.D) + 1, dtype=np.int64)

    def aims(self, t: int) -> np.ndarray:
        """Row ``t``'s aim points (``(0, 2)``: its distances came from a Dijkstra)."""
        return self.aim_xy[self.aim_indptr[t] : self.aim_indptr[t + 1]]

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
        best = float(self.c0[q])
        for j in range(self.row_indptr[q], self.row_indptr[q + 1]):
            t = self.row_target[j]
            lower = capped(self.D[t], float(self.cap[t]), [x], self.aims(t), self.pos, self.alpha)[0]
            best = min(best, float(lower + self.row_const[j]))
        return best

    def arrays(self) -> tuple:
        """The arrays the kernel reads, in :func:`tlplan.search.kernel.evaluate`'s order."""
        heads = self.c0, self.row_indptr, self.row_target, self.row_const, self.D, self.cap
        return (*heads, self.aim_indptr, self.aim_xy, self.pos, np.array([self.alpha]))

    @property
    def nbytes(self) -> int:
        """The table's own arrays (``pos`` is the map's)."""
        return sum(a.nbytes for a in self.arrays() if a is not self.pos)
