"""The kernel's A* in plain Python: no compile, the same states, order and result.

:mod:`tlplan.search.kernel` keeps its search in arrays; this engine keeps the
same store in lists and a dict -- entries (state ``s = x * n_states + q``, g,
parent entry, PA edge, flags), an open list keyed ``(f, -g, insertion
counter)``, re-opening a closed state whose g strictly improves -- and does the
same floating-point operations in the same order.  So it expands the same
states, pushes the same entries and returns the same path as the kernel, and
a search can start here and continue in the kernel (:func:`kernel.search`'s
``resume``), which is what the ``auto`` engine does.

It pays on small searches: no numba to import or load (about 0.45 s) and no
compile (10-20 s); per expanded state it is some 10-30x slower than the kernel.
"""

from __future__ import annotations

import heapq
import math
import time

import numpy as np

from tlplan.search.heuristics.table import HeuristicTable
from tlplan.search.limits import BOUND, BUDGET, EXHAUSTED, FOUND, STATUS, LimitWatch, run_in_chunks
from tlplan.search.task import ProductTask, SearchResult, Step

#: Expansions between two limit checks.
CHUNK = 4096
#: Bits of an entry's flags (the kernel's too).
CLOSED, EPS = 1, 2


def _moves(indptr: np.ndarray, dst: np.ndarray, weight: np.ndarray, edge: np.ndarray) -> list[list[tuple]]:
    """Per row of a PA table, its moves as ``(dst, weight, edge)`` in row order."""
    moves = list(zip(dst.tolist(), weight.tolist(), edge.tolist()))
    bounds = indptr.tolist()
    return [moves[lo:hi] for lo, hi in zip(bounds, bounds[1:])]


class Search:
    """One search on ``task`` with heuristic ``h``, advanced a chunk at a time by :meth:`step`."""

    def __init__(self, task: ProductTask, h: HeuristicTable):
        t = task.tables
        self.task, self.h = task, h
        self.n_states, self.n_letters, self.lam = t.n_states, t.n_letters, float(task.lam)
        self.steps = _moves(t.step_indptr, t.step_dst, t.step_weight, t.step_edge)
        self.eps = _moves(t.eps_indptr, t.eps_dst, t.eps_weight, t.eps_edge)
        self.accepting = t.accepting.tolist()
        # memoryviews, not lists: indexing gives Python ints as fast, and a continental map is not copied
        self.indptr = np.ascontiguousarray(task.ts.indptr, dtype=np.int64).data
        self.node_letter = np.ascontiguousarray(task.node_letter, dtype=np.int32).data
        self.indices, self.weights = task.ts.indices, task.ts.weights
        self.c0 = np.asarray(h.c0, dtype=np.float64).tolist()
        D = np.ascontiguousarray(h.D, dtype=np.float64)
        targets, consts, bounds = h.row_target.tolist(), h.row_const.tolist(), h.row_indptr.tolist()
        caps = np.asarray(h.cap, dtype=np.float64).tolist()
        # memoryview rows: indexing one gives a Python float, ten times faster than numpy's scalars
        views = [memoryview(D[i]) for i in range(len(D))]
        aims = [[tuple(a) for a in h.aims(t).tolist()] if caps[t] < math.inf else [] for t in range(len(D))]
        self.rows = [
            [(views[targets[j]], caps[targets[j]], consts[j], aims[targets[j]]) for j in range(lo, hi)]
            for lo, hi in zip(bounds, bounds[1:])
        ]
        self.pos, self.alpha = np.ascontiguousarray(h.pos, dtype=np.float64), float(h.alpha)
        self.bound = float(h.bound)
        self.bound_f: float | None = None
        self.index: dict[int, int] = {}  # state -> entry
        self.ent_state: list[int] = []
        self.ent_g: list[float] = []
        self.ent_parent: list[int] = []
        self.ent_edge: list[int] = []
        self.ent_flags: list[int] = []
        self.heap: list[tuple[float, float, int, int]] = []  # (f, -g, counter, entry)
        self.counter = self.expanded = self.pushed = self.reopened = 0
        self.goal = -1
        start = task.start
        for q, w, e in self.steps[t.initial * self.n_letters + self.node_letter[start]]:
            self._relax(start, q, self.lam * w, -1, e, 0)

    def _h(self, x: int, q: int) -> float:
        best = self.c0[q]
        for row, cap, const, aims in self.rows[q]:
            if aims:
                cap = max(cap - self._potential(x, aims), 0.0)
            v = min(row[x], cap) + const
            if v < best:
                best = v
        return best

    def _potential(self, x: int, aims: list) -> float:
        """:func:`tlplan.search.dijkstra_kernel.potential`, the same operations in the same order."""
        px, py = float(self.pos[x, 0]), float(self.pos[x, 1])
        best = math.inf
        for ax, ay in aims:
            dx, dy = px - ax, py - ay
            e = dx * dx + dy * dy
            if e < best:
                best = e
        return self.alpha * math.sqrt(best)

    def _relax(self, x: int, q: int, g: float, parent: int, edge: int, flags: int) -> None:
        """Record ``(x, q)`` reached at cost ``g`` if that is new or strictly better, and push it."""
        key = x * self.n_states + q
        e = self.index.get(key)
        if e is not None:
            if g >= self.ent_g[e]:
                return
            if self.ent_flags[e] & CLOSED:
                self.reopened += 1
        h = self._h(x, q)
        if h == math.inf:
            return  # cannot reach acceptance
        if e is None:
            e = len(self.ent_state)
            self.index[key] = e
            self.ent_state.append(key)
            self.ent_g.append(g)
            self.ent_parent.append(parent)
            self.ent_edge.append(edge)
            self.ent_flags.append(flags)
        else:
            self.ent_g[e], self.ent_parent[e], self.ent_edge[e], self.ent_flags[e] = g, parent, edge, flags
        heapq.heappush(self.heap, (g + h, -g, self.counter, e))
        self.counter += 1
        self.pushed += 1

    def step(self, budget: int) -> int:
        """Expand at most ``budget`` states; FOUND, EXHAUSTED or BUDGET (see :func:`run_in_chunks`)."""
        heap, ent_g, ent_flags, n_states, L, lam = (
            self.heap,
            self.ent_g,
            self.ent_flags,
            self.n_states,
            self.n_letters,
            self.lam,
        )
        steps, relax, node_letter = self.steps, self._relax, self.node_letter
        done = 0
        while heap:
            f, neg_g, _, e = heap[0]
            g = ent_g[e]
            if -neg_g > g or ent_flags[e] & CLOSED:
                heapq.heappop(heap)  # stale entry
                continue
            x, q = divmod(self.ent_state[e], n_states)
            if self.accepting[q]:
                self.goal = e
                return FOUND
            if f > self.bound:
                self.bound_f = f
                return BOUND
            if done == budget:
                return BUDGET
            heapq.heappop(heap)
            ent_flags[e] |= CLOSED
            done += 1
            self.expanded += 1
            lo, hi = self.indptr[x], self.indptr[x + 1]
            heads, lengths = self.indices[lo:hi].tolist(), self.weights[lo:hi].tolist()
            for x2, w_ts in zip([x, *heads], [0.0, *lengths]):
                for q2, w, edge in steps[q * L + node_letter[x2]]:
                    relax(x2, q2, g + (w_ts + lam * w), e, edge, 0)
            for q2, w, edge in self.eps[q]:
                relax(x, q2, g + lam * w, e, edge, EPS)
        return EXHAUSTED

    def progress(self) -> tuple[int, int]:
        """``(expanded, nbytes)`` for the limits: the heuristic's arrays (the process's growth covers the rest)."""
        return self.expanded, self.h.nbytes

    def result(self, code: int, limit: str | None, runtime_s: float) -> SearchResult:
        """The :class:`SearchResult` of a search that ended here with ``code``."""
        result = SearchResult(
            status=STATUS[code],
            expanded=self.expanded,
            pushed=self.pushed,
            limit="bound" if code == BOUND else limit,
            runtime_s=runtime_s,
        )
        if code == BOUND:
            result.extra["bound_f"] = self.bound_f
        if code == FOUND:
            result.path = path_of(
                self.ent_state, self.ent_parent, self.ent_edge, self.ent_flags, self.goal, self.n_states
            )
            result.cost = float(self.ent_g[self.goal])
        result.extra.update(optimal=self.h.admissible, reopened=self.reopened, states_stored=len(self.ent_state))
        return result


def path_of(ent_state, ent_parent, ent_edge, ent_flags, goal: int, n_states: int) -> list[Step]:
    """The product path to entry ``goal``, following parents (lists or the kernel's arrays)."""
    steps = []
    e = int(goal)
    while e >= 0:
        x, q = divmod(int(ent_state[e]), n_states)
        steps.append(Step(x, q, int(ent_edge[e]), bool(ent_flags[e] & EPS)))
        e = int(ent_parent[e])
    return steps[::-1]


def search(task: ProductTask, h: HeuristicTable, watch: LimitWatch) -> SearchResult:
    """A* with heuristic ``h`` on ``task`` in plain Python, under ``watch``'s limits."""
    t0 = time.perf_counter()
    run = Search(task, h)
    code, limit = run_in_chunks(run.step, run.progress, watch, CHUNK)
    return run.result(code, limit, time.perf_counter() - t0)
