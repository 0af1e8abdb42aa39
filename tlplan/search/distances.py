"""Shortest distances for heuristic precomputation (scipy's Dijkstra).

Graphs are handed to scipy as CSR matrices built straight from the arrays, so
zero-length arcs stay explicit entries, which scipy's csgraph treats as arcs.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from tlplan.env.ts import TransitionSystem, csr_from_arcs


def arcs_graph(n: int, tails: np.ndarray, heads: np.ndarray, lengths: np.ndarray) -> csr_matrix:
    """The ``n``-node graph of the given arcs (shortest of parallel arcs, no self-loops)."""
    indptr, indices, weights = csr_from_arcs(n, tails, heads, lengths)
    return csr_matrix((weights, indices, indptr), shape=(n, n))


def nearest(graph: csr_matrix, sources: np.ndarray) -> np.ndarray:
    """Distance from the nearest of ``sources`` to every node (``inf`` if unreached or no source)."""
    if len(sources) == 0:
        return np.full(graph.shape[0], np.inf)
    return dijkstra(graph, directed=True, indices=sources, min_only=True)


def distances_to_letters(ts: TransitionSystem, node_letter: np.ndarray, letters: np.ndarray) -> np.ndarray:
    """``D[i, x]``: travel distance from ``x`` to the nearest node of letter ``letters[i]``.

    One multi-source Dijkstra per letter on the reversed TS (distance *to* a
    set = distance *from* it with every arc turned round).
    """
    # The TS's CSR has no parallel arcs or self-loops, so its transpose is the reversed graph.
    forward = csr_matrix((ts.weights, ts.indices, ts.indptr), shape=(ts.n_nodes, ts.n_nodes))
    reverse = forward.T.tocsr()
    D = np.empty((len(letters), ts.n_nodes))
    for i, c in enumerate(letters):
        D[i] = nearest(reverse, np.flatnonzero(node_letter == c))
    return D
