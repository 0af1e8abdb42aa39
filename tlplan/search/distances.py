"""Shortest distances used by heuristic precomputation."""

from __future__ import annotations

import numpy as np
from numba import njit

from tlplan.env.ts import TransitionSystem, csr_from_arcs
from tlplan.search.heap import heap_pop, heap_push


@njit(cache=True)
def multi_source_dijkstra(indptr, indices, weights, sources, source_dist):
    """Distances from the nearest source (each starting at its ``source_dist``) in a CSR graph.

    Unreached nodes get ``inf``.  Zero-length arcs are fine.
    """
    n = len(indptr) - 1
    dist = np.full(n, np.inf)
    cap = len(indices) + len(sources) + 1
    ka = np.empty(cap)
    kb = np.zeros(cap)
    kc = np.zeros(cap, dtype=np.int64)
    val = np.empty(cap, dtype=np.int64)
    size = 0
    for i in range(len(sources)):
        s = sources[i]
        if source_dist[i] < dist[s]:
            dist[s] = source_dist[i]
            size = heap_push(ka, kb, kc, val, size, source_dist[i], 0.0, 0, s)
    while size > 0:
        d, u = ka[0], val[0]
        size = heap_pop(ka, kb, kc, val, size)
        if d > dist[u]:
            continue  # a stale entry: u was reached more cheaply since
        for k in range(indptr[u], indptr[u + 1]):
            v = indices[k]
            nd = d + weights[k]
            if nd < dist[v]:
                dist[v] = nd
                size = heap_push(ka, kb, kc, val, size, nd, 0.0, 0, v)
    return dist


def reversed_csr(ts: TransitionSystem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The CSR of the TS with every arc turned round: distances *to* a set become distances *from* it."""
    tails = np.repeat(np.arange(ts.n_nodes, dtype=np.int64), np.diff(ts.indptr))
    return csr_from_arcs(ts.n_nodes, ts.indices, tails, ts.weights)


def distances_to_letters(ts: TransitionSystem, node_letter: np.ndarray, letters: np.ndarray) -> np.ndarray:
    """``D[i, x]``: travel distance from ``x`` to the nearest node of letter ``letters[i]``."""
    indptr, indices, weights = reversed_csr(ts)
    D = np.empty((len(letters), ts.n_nodes))
    for i, c in enumerate(letters):
        sources = np.flatnonzero(node_letter == c)
        D[i] = multi_source_dijkstra(indptr, indices, weights, sources, np.zeros(len(sources)))
    return D
