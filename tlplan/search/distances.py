"""Shortest distances for heuristic precomputation.

Small graphs (the heuristic's abstract graph) go to scipy's Dijkstra as CSR
matrices built straight from the arrays, so zero-length arcs stay explicit
entries, which scipy's csgraph treats as arcs.  The distances over the
transition system -- one multi-source Dijkstra per letter, the bulk of the
precomputation on a city graph -- run compiled and without the GIL, one letter
per core: scipy's Dijkstra holds the GIL, so it cannot use the second core.
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from numba import njit
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from tlplan.env.ts import TransitionSystem, csr_from_arcs
from tlplan.search.heap import pop_min, push_min


def arcs_graph(n: int, tails: np.ndarray, heads: np.ndarray, lengths: np.ndarray) -> csr_matrix:
    """The ``n``-node graph of the given arcs (shortest of parallel arcs, no self-loops)."""
    indptr, indices, weights = csr_from_arcs(n, tails, heads, lengths)
    return csr_matrix((weights, indices, indptr), shape=(n, n))


def nearest(graph: csr_matrix, sources: np.ndarray) -> np.ndarray:
    """Distance from the nearest of ``sources`` to every node (``inf`` if unreached or no source)."""
    if len(sources) == 0:
        return np.full(graph.shape[0], np.inf)
    return dijkstra(graph, directed=True, indices=sources, min_only=True)


@njit(cache=True, nogil=True)
def multi_source_dijkstra(indptr, indices, weights, sources, dist):
    """Fill ``dist`` with the distance from the nearest of ``sources`` (``inf`` if unreached).

    A binary heap with lazy deletion (a node may sit in it more than once; stale
    entries are skipped when popped), at most one entry per arc relaxation.
    """
    dist[:] = np.inf
    cap = len(indices) + len(sources) + 1
    key, node = np.empty(cap), np.empty(cap, dtype=np.int64)
    size = 0
    for s in sources:
        if dist[s] > 0.0:
            dist[s] = 0.0
            size = push_min(key, node, size, 0.0, s)
    while size > 0:
        d, u = key[0], node[0]
        size = pop_min(key, node, size)
        if d > dist[u]:
            continue
        for j in range(indptr[u], indptr[u + 1]):
            v, nd = indices[j], d + weights[j]
            if nd < dist[v]:
                dist[v] = nd
                size = push_min(key, node, size, nd, v)


def compile_dijkstra() -> float:
    """Compile :func:`multi_source_dijkstra` (or load it from the JIT cache); its seconds.

    Called before the precomputation clock starts, as the kernel does, so that
    ``precompute_s`` measures the Dijkstras, not numba.
    """
    t0 = time.perf_counter()
    one = np.zeros(2, dtype=np.int64)
    multi_source_dijkstra(one, one[:0], np.zeros(0), one[:1], np.empty(1))
    return time.perf_counter() - t0


def distances_to_sets(ts: TransitionSystem, node_sets: list[np.ndarray]) -> np.ndarray:
    """``D[i, x]``: travel distance from ``x`` to the nearest node of ``node_sets[i]``.

    One multi-source Dijkstra per set on the reversed TS (distance *to* a set =
    distance *from* it with every arc turned round), spread over the cores.
    """
    # The TS's CSR has no parallel arcs or self-loops, so its transpose is the reversed graph.
    reverse = csr_matrix((ts.weights, ts.indices, ts.indptr), shape=(ts.n_nodes, ts.n_nodes)).T.tocsr()
    indptr, indices = reverse.indptr.astype(np.int64), reverse.indices.astype(np.int64)
    weights = reverse.data.astype(np.float64)
    D = np.empty((len(node_sets), ts.n_nodes))

    def fill(i: int) -> None:
        multi_source_dijkstra(indptr, indices, weights, np.asarray(node_sets[i], dtype=np.int64), D[i])

    with ThreadPoolExecutor(max_workers=max(1, min(len(node_sets), os.cpu_count() or 1))) as pool:
        list(pool.map(fill, range(len(node_sets))))
    return D
