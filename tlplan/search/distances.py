"""Shortest distances for heuristic precomputation, compiled.

One multi-source Dijkstra serves both the distances over the transition system
(one per target, the bulk of the precomputation on a city graph) and the small
graphs of the heuristic's construction.  It runs without the GIL, so the
targets are spread over the machine's cores -- scipy's Dijkstra holds the GIL
and cannot use the second one -- and it keeps scipy out of the start-up of a
small problem.  Zero-length arcs are arcs like any other.
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
from numba import njit

from tlplan.env.ts import TransitionSystem, csr_from_arcs
from tlplan.search.heap import pop_min, push_min


@dataclass
class Graph:
    """CSR arrays with the dtypes :func:`multi_source_dijkstra` is compiled for."""

    indptr: np.ndarray  # int64
    indices: np.ndarray  # int64
    weights: np.ndarray  # float64

    @property
    def n_nodes(self) -> int:
        return len(self.indptr) - 1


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
def _transpose(indptr, indices, weights):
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


def compile_dijkstra() -> float:
    """Compile the Dijkstra (or load it from the JIT cache); its seconds.

    Called before the precomputation clock starts, as the kernel does, so that
    ``precompute_s`` measures the Dijkstras, not numba.
    """
    t0 = time.perf_counter()
    one = Graph(np.zeros(2, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0))
    nearest(one, np.zeros(1, dtype=np.int64))
    _transpose(one.indptr, one.indices, one.weights)
    return time.perf_counter() - t0


def arcs_graph(n: int, tails: np.ndarray, heads: np.ndarray, lengths: np.ndarray) -> Graph:
    """The ``n``-node graph of the given arcs (shortest of parallel arcs, no self-loops)."""
    indptr, indices, weights = csr_from_arcs(n, tails, heads, lengths)
    return Graph(indptr, indices.astype(np.int64), weights)


def nearest(graph: Graph, sources: np.ndarray) -> np.ndarray:
    """Distance from the nearest of ``sources`` to every node (``inf`` if unreached or no source)."""
    dist = np.empty(graph.n_nodes)
    multi_source_dijkstra(graph.indptr, graph.indices, graph.weights, np.asarray(sources, dtype=np.int64), dist)
    return dist


def all_pairs(graph: Graph) -> np.ndarray:
    """``d[u, v]``, the distance from ``u`` to ``v`` (for small graphs)."""
    return np.array([nearest(graph, [u]) for u in range(graph.n_nodes)]).reshape(graph.n_nodes, graph.n_nodes)


def distances_to_sets(ts: TransitionSystem, node_sets: list[np.ndarray]) -> np.ndarray:
    """``D[i, x]``: travel distance from ``x`` to the nearest node of ``node_sets[i]``.

    One multi-source Dijkstra per set on the reversed TS (distance *to* a set =
    distance *from* it with every arc turned round), spread over the cores.
    """
    reverse = Graph(*_transpose(ts.indptr.astype(np.int64), ts.indices.astype(np.int64), ts.weights.astype(np.float64)))
    D = np.empty((len(node_sets), ts.n_nodes))

    def fill(i: int) -> None:
        D[i] = nearest(reverse, node_sets[i])

    with ThreadPoolExecutor(max_workers=max(1, min(len(node_sets), os.cpu_count() or 1))) as pool:
        list(pool.map(fill, range(len(node_sets))))
    return D
