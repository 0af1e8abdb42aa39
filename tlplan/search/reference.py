"""The paper's Alg. 1 as written: plain Python, ``heapq`` and dicts.

The side-by-side baseline for the compiled kernel and a differential test.
Like Alg. 1 it never re-opens an explored state, so it is optimal only with a
consistent heuristic (zero, admissible); with the paper heuristic it may
return a costlier plan, as the paper's would.  Alg. 1 pushes a successor
again when its g ties the stored one; we keep that, and also record g for a
state seen for the first time (the algorithm's evident intent).  States with
``h = inf`` are not pushed: they cannot reach acceptance.
"""

from __future__ import annotations

import heapq
import itertools
import math
import time

from tlplan.search.heuristics.table import HeuristicTable
from tlplan.search.limits import BOUND, BUDGET, EXHAUSTED, FOUND, STATUS, LimitWatch, run_in_chunks
from tlplan.search.task import ProductTask, SearchResult, Step

#: Expansions between two limit checks.
CHUNK = 4096


class _Alg1:
    """The state of one run of Alg. 1, advanced a chunk at a time."""

    def __init__(self, task: ProductTask, h: HeuristicTable):
        self.task, self.h = task, h
        self.queue: list = []
        self.counter = itertools.count()
        self.g_scores: dict[tuple[int, int], float] = {}
        self.parents: dict[tuple[int, int], tuple] = {}
        self.explored: set[tuple[int, int]] = set()
        self.expanded = self.pushed = 0
        self.goal: tuple | None = None
        for x, q, g, e in task.initial_states():
            self._push((x, q), g, None, e, False)

    def _push(self, s: tuple[int, int], g: float, parent, edge: int, eps: bool) -> None:
        old = self.g_scores.get(s)
        if old is not None and old < g:
            return
        hv = self.h(*s)
        if math.isinf(hv):
            return
        self.g_scores[s] = g
        heapq.heappush(self.queue, (g + hv, -g, next(self.counter), s, g, parent, edge, eps))
        self.pushed += 1

    def step(self, budget: int) -> int:
        """Expand at most ``budget`` states (see :func:`run_in_chunks`)."""
        task, queue, explored = self.task, self.queue, self.explored
        done = 0
        while queue:
            f, _, _, s, g, parent, edge, eps = item = heapq.heappop(queue)
            if task.is_goal(s[1]):
                self.goal = item
                return FOUND
            if s in explored:
                continue
            if f > self.h.bound or done == budget:
                heapq.heappush(queue, item)  # popped one too many: put it back for the next chunk
                return BUDGET if f <= self.h.bound else BOUND
            explored.add(s)
            self.parents[s] = (parent, edge, eps)
            done += 1
            self.expanded += 1
            for x2, q2, cost, e2, eps2 in task.successors(*s):
                if (x2, q2) not in explored:
                    self._push((x2, q2), g + cost, s, e2, eps2)
        return EXHAUSTED

    def path(self) -> list[Step]:
        assert self.goal is not None  # called once a goal was popped
        _, _, _, s, _, parent, edge, eps = self.goal
        steps = [Step(s[0], s[1], edge, eps)]
        while parent is not None:
            s = parent
            parent, edge, eps = self.parents[s]
            steps.append(Step(s[0], s[1], edge, eps))
        return steps[::-1]


def search(task: ProductTask, h: HeuristicTable, watch: LimitWatch) -> SearchResult:
    """Run Alg. 1 on ``task`` with heuristic ``h`` under ``watch``'s limits."""
    t0 = time.perf_counter()
    run = _Alg1(task, h)
    code, limit = run_in_chunks(run.step, lambda: (run.expanded, 0), watch, CHUNK)
    result = SearchResult(
        status=STATUS[code],
        expanded=run.expanded,
        pushed=run.pushed,
        limit="bound" if code == BOUND else limit,
        runtime_s=time.perf_counter() - t0,
    )
    if code == BOUND:
        result.extra["bound_f"] = run.queue[0][0]
    if code == FOUND:
        assert run.goal is not None  # FOUND: a goal was popped
        result.path, result.cost = run.path(), run.goal[4]
    result.extra["optimal"] = h.admissible and h.consistent
    return result
