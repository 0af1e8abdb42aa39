"""Shortest distances for heuristic precomputation: the one place they are computed.

One multi-source Dijkstra serves both the distances over the transition system
(one per target, the bulk of the precomputation on a city graph) and the small
graphs of the heuristic's construction.  Three implementations give the same
distances (zero-length arcs are arcs like any other); which one runs depends on
the work, ``arcs x sources``, and on what is already compiled:

* ``python`` (``heapq``) up to :data:`PYTHON_MAX_WORK`: a small grid's
  heuristic costs milliseconds and imports neither scipy nor numba;
* ``compiled`` (:mod:`tlplan.search.dijkstra_kernel`) once numba's cache holds
  it (``tlplan warmup``) and the work pays for loading numba and it (about
  0.45 s; :data:`COMPILED_MIN_WORK`), or numba is loaded already: it runs
  without the GIL, one target per core;
* ``scipy`` (``scipy.sparse.csgraph.dijkstra`` with ``min_only``) otherwise: no
  compile, about 60 ms per target on a 378,040-node graph (1.1 million arcs).

:func:`backend` says which, so a caller can load the compiled one before its clock
starts (:func:`tlplan.search.jitcache.compile_part`) and report the choice.
"""

from __future__ import annotations

import heapq
import os
import sys
from dataclasses import dataclass

import numpy as np

from tlplan.env.ts import TransitionSystem, csr_from_arcs
from tlplan.search import jitcache

#: Up to this many arc relaxations (arcs x sources) plain Python is faster than importing scipy.
PYTHON_MAX_WORK = 100_000
#: From this many, the compiled Dijkstra on two cores (~27 ns an arc) saves what loading numba
#: costs (~0.45 s) against scipy (~53 ns an arc, 0.14 s to import): some ten targets on 378k nodes.
COMPILED_MIN_WORK = 12_000_000
BACKENDS = ("python", "compiled", "scipy")


@dataclass
class Graph:
    """A directed graph in CSR arrays (int64 offsets and heads, float64 lengths)."""

    indptr: np.ndarray
    indices: np.ndarray
    weights: np.ndarray

    @property
    def n_nodes(self) -> int:
        return len(self.indptr) - 1

    @property
    def n_arcs(self) -> int:
        return len(self.indices)


def arcs_graph(n: int, tails: np.ndarray, heads: np.ndarray, lengths: np.ndarray) -> Graph:
    """The ``n``-node graph of the given arcs (shortest of parallel arcs, no self-loops)."""
    indptr, indices, weights = csr_from_arcs(n, tails, heads, lengths)
    return Graph(indptr, indices.astype(np.int64), weights)


def backend(n_arcs: int, n_searches: int) -> str:
    """The implementation for ``n_searches`` Dijkstras on a graph of ``n_arcs`` arcs."""
    work = n_arcs * n_searches
    if work <= PYTHON_MAX_WORK:
        return "python"
    if (work >= COMPILED_MIN_WORK or "numba" in sys.modules) and jitcache.is_cached("dijkstra"):
        return "compiled"
    return "scipy"


def nearest_to_each(graph: Graph, source_sets: list, how: str | None = None) -> np.ndarray:
    """``D[i, v]``: the distance from the nearest node of ``source_sets[i]`` to ``v``.

    Parameters
    ----------
    graph : Graph
    source_sets : list of array-like of int
        One Dijkstra per set (``inf`` everywhere for an empty set).
    how : str, optional
        One of :data:`BACKENDS`; default :func:`backend`'s choice.

    Returns
    -------
    ndarray of float64, shape (len(source_sets), graph.n_nodes)
    """
    how = how or backend(graph.n_arcs, len(source_sets))
    sets = [np.asarray(s, dtype=np.int64) for s in source_sets]
    D = np.empty((len(sets), graph.n_nodes))
    if how == "python":
        lists = graph.indptr.tolist(), graph.indices.tolist(), graph.weights.tolist()
        for i, sources in enumerate(sets):
            D[i] = _heapq_dijkstra(*lists, sources.tolist())
        return D
    if how == "scipy":
        from scipy.sparse import csr_matrix  # imported here: scipy costs start-up, and small problems skip it
        from scipy.sparse.csgraph import dijkstra

        matrix = csr_matrix((graph.weights, graph.indices, graph.indptr), shape=(graph.n_nodes,) * 2)
        for i, sources in enumerate(sets):
            D[i] = dijkstra(matrix, directed=True, indices=sources, min_only=True) if len(sources) else np.inf
        return D
    from concurrent.futures import ThreadPoolExecutor

    from tlplan.search.dijkstra_kernel import multi_source_dijkstra  # loads (or compiles) it

    def fill(i: int) -> None:
        multi_source_dijkstra(graph.indptr, graph.indices, graph.weights, sets[i], D[i])

    with ThreadPoolExecutor(max_workers=max(1, min(len(sets), os.cpu_count() or 1))) as pool:
        list(pool.map(fill, range(len(sets))))
    return D


def _heapq_dijkstra(indptr: list, indices: list, weights: list, sources: list) -> list:
    inf = float("inf")
    dist = [inf] * (len(indptr) - 1)
    heap = []
    for s in sources:
        dist[s] = 0.0
        heap.append((0.0, s))
    heapq.heapify(heap)
    while heap:
        d, u = heapq.heappop(heap)
        if d > dist[u]:
            continue
        for j in range(indptr[u], indptr[u + 1]):
            v, nd = indices[j], d + weights[j]
            if nd < dist[v]:
                dist[v] = nd
                heapq.heappush(heap, (nd, v))
    return dist


def nearest(graph: Graph, sources) -> np.ndarray:
    """Distance from the nearest of ``sources`` to every node (``inf`` if unreached or no source)."""
    return nearest_to_each(graph, [sources])[0]


def all_pairs(graph: Graph) -> np.ndarray:
    """``d[u, v]``, the distance from ``u`` to ``v`` (for small graphs)."""
    return nearest_to_each(graph, [[u] for u in range(graph.n_nodes)])


def distances_to_sets(ts: TransitionSystem, node_sets: list, how: str | None = None) -> np.ndarray:
    """``D[i, x]``: travel distance from ``x`` to the nearest node of ``node_sets[i]``.

    One multi-source Dijkstra per set on the reversed TS (distance *to* a set =
    distance *from* it with every arc turned round); ``how`` as in
    :func:`nearest_to_each`, default ``backend(ts.n_arcs, len(node_sets))``.
    """
    # The reversed CSR is stored with a cached map: no transpose per solve.
    indptr, indices, weights = ts.reversed()
    reverse = Graph(np.asarray(indptr, dtype=np.int64), np.asarray(indices, dtype=np.int64), np.asarray(weights))
    return nearest_to_each(reverse, node_sets, how or backend(ts.n_arcs, len(node_sets)))
