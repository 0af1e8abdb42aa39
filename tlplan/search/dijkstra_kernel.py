"""The compiled multi-source Dijkstra behind :mod:`tlplan.search.distances` (numba).

It runs without the GIL, so :func:`tlplan.search.distances.distances_to_sets`
spreads the targets over the machine's cores; scipy's Dijkstra holds the GIL.
Used once numba's cache holds it (``tlplan warmup``); compiling it costs about
1.5 s, more than scipy needs for a city graph's heuristic.
"""

from __future__ import annotations

import numpy as np

from tlplan.search.heap import pop_min, push_min
from tlplan.search.jitcache import compiled_now, njit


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


@njit(cache=True)
def transpose(indptr, indices, weights):
    """The CSR of the reversed graph, by counting sort (arcs of a node stay in tail order)."""
    n = len(indptr) - 1
    rev_indptr = np.zeros(n + 1, dtype=np.int64)
    for j in range(len(indices)):
        rev_indptr[indices[j] + 1] += 1
    for i in range(n):
        rev_indptr[i + 1] += rev_indptr[i]
    fill = rev_indptr[:-1].copy()
    rev_indices, rev_weights = np.empty(len(indices), dtype=np.int64), np.empty(len(indices))
    for u in range(n):
        for j in range(indptr[u], indptr[u + 1]):
            k = fill[indices[j]]
            rev_indices[k], rev_weights[k] = u, weights[j]
            fill[indices[j]] = k + 1
    return rev_indptr, rev_indices, rev_weights


def compile_dijkstra() -> bool:
    """Compile both functions for their one signature, or load them from the cache; whether compiled."""
    indptr, indices, weights = np.zeros(2, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0)
    multi_source_dijkstra(indptr, indices, weights, np.zeros(1, dtype=np.int64), np.empty(1))
    transpose(indptr, indices, weights)
    return compiled_now(multi_source_dijkstra, transpose)
