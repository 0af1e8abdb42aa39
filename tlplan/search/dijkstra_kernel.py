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


def compile_dijkstra() -> bool:
    """Compile the Dijkstra for its one signature, or load it from the cache; whether compiled."""
    indptr, indices, weights = np.zeros(2, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0)
    multi_source_dijkstra(indptr, indices, weights, np.zeros(1, dtype=np.int64), np.empty(1))
    return compiled_now(multi_source_dijkstra)
