"""The explicit engine: build the product TS x PA with networkx (as LOMAP does), then Dijkstra.

For differential tests on small problems.  A virtual source links to the
initial states (at their initial cost) and every accepting state links to a
virtual sink; the plan is the shortest source-sink path.  Only the part of the
product reachable from the source is built, and accepting states get no
successors (a plan stops at the first one).  The heuristic is ignored, so the
result is always optimal.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Iterable
from typing import TYPE_CHECKING

from tlplan.search.heuristics.table import HeuristicTable
from tlplan.search.limits import BUDGET, EXHAUSTED, Limits, LimitWatch, run_in_chunks
from tlplan.search.task import ProductTask, SearchResult, Step

if TYPE_CHECKING:  # networkx is imported where used: it costs CLI start-up otherwise
    import networkx as nx

SOURCE, SINK = "source", "sink"
#: States built between two limit checks.
CHUNK = 4096


def _link(graph: nx.DiGraph, u, v, weight: float, edge: int, eps: bool) -> None:
    """Add ``u -> v`` unless an arc at least as cheap is there (the first of equals stays)."""
    if not graph.has_edge(u, v) or graph[u][v]["weight"] > weight:
        graph.add_edge(u, v, weight=weight, edge=edge, eps=eps)


class _Builder:
    """Breadth-first construction of the reachable product, a chunk at a time."""

    def __init__(self, task: ProductTask, roots: Iterable[tuple[int, int]] | None):
        self.task = task
        import networkx as nx

        self.graph = nx.DiGraph()
        self.graph.add_node(SOURCE)
        if roots is None:
            for x, q, g, e in task.initial_states():
                _link(self.graph, SOURCE, (x, q), g, e, False)
            roots = [v for v in self.graph.successors(SOURCE)]
        self.seen = set(roots)
        self.frontier = deque(roots)
        self.built = 0

    def step(self, budget: int) -> int:
        task, graph = self.task, self.graph
        for _ in range(budget):
            if not self.frontier:
                return EXHAUSTED
            x, q = u = self.frontier.popleft()
            self.built += 1
            graph.add_node(u)
            if task.is_goal(q):
                graph.add_edge(u, SINK, weight=0.0, edge=-1, eps=False)
                continue
            for x2, q2, cost, e, eps in task.successors(x, q):
                _link(graph, u, (x2, q2), cost, e, eps)
                if (x2, q2) not in self.seen:
                    self.seen.add((x2, q2))
                    self.frontier.append((x2, q2))
        return EXHAUSTED if not self.frontier else BUDGET


def build_product(
    task: ProductTask, roots: Iterable[tuple[int, int]] | None = None, watch: LimitWatch | None = None
) -> tuple[nx.DiGraph, str | None]:
    """The product reachable from ``roots`` (default: the virtual source), with the sink.

    Arcs carry ``weight`` (the move's cost), ``edge`` (PA edge id) and ``eps``;
    ``graph.graph["built"]`` counts the states whose moves were added.
    Returns the graph and the limit that stopped the construction (or ``None``).
    """
    builder = _Builder(task, roots)
    watch = watch or LimitWatch(Limits(), time.perf_counter())
    _, limit = run_in_chunks(builder.step, lambda: (builder.built, 0), watch, CHUNK)
    builder.graph.graph["built"] = builder.built
    return builder.graph, limit


def search(task: ProductTask, h: HeuristicTable, watch: LimitWatch) -> SearchResult:
    """Shortest source-sink path in the explicit product (``h`` is not used)."""
    import networkx as nx

    t0 = time.perf_counter()
    graph, limit = build_product(task, watch=watch)
    states = graph.number_of_nodes() - 1 - (SINK in graph)
    result = SearchResult(status="limit", expanded=graph.graph["built"], pushed=states, limit=limit)
    if limit is None:
        result.status = "infeasible"
        if SINK in graph and nx.has_path(graph, SOURCE, SINK):
            cost, nodes = nx.single_source_dijkstra(graph, SOURCE, SINK)
            result.status, result.cost = "found", cost
            result.path = [
                Step(v[0], v[1], graph[u][v]["edge"], graph[u][v]["eps"]) for u, v in zip(nodes[:-2], nodes[1:-1])
            ]
    result.runtime_s = time.perf_counter() - t0
    result.extra.update(optimal=True, solution_space={"nodes": states, "edges": graph.number_of_edges()})
    return result
