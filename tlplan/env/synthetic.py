"""A synthetic road network of a requested size, to stand in for the paper's NYC graph.

The paper's largest benchmark is the DIMACS New York City graph (264,346
nodes there, 378,040 / 1,131,664 in the challenge's other release); it is
not redistributable here, so ``tlplan bench`` generates a street-like graph
with exactly the same node and arc counts.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import minimum_spanning_tree

from tlplan.env.ts import TransitionSystem, csr_from_arcs
from tlplan.settings import CITY_ARCS, CITY_NODES

#: Block length of the lattice, in metres.
SPACING = 100.0
#: Fraction of the arcs beyond the spanning tree that are one-way streets.
ONE_WAY_SHARE = 0.1


def road_network(n_nodes: int = CITY_NODES, n_arcs: int = CITY_ARCS, seed: int = 0) -> TransitionSystem:
    """A strongly connected, jittered-lattice street graph with exactly ``n_nodes`` and ``n_arcs``.

    Nodes fill a near-square lattice row by row (the last row may be partial),
    each moved by up to 30% of the block length (coordinates in whole metres).  A random spanning tree of
    the lattice streets is two-way (so the graph is strongly connected); the
    remaining arc budget goes to further lattice streets, about 90% two-way
    and 10% one-way with a random direction.  Arc lengths are the Euclidean
    distances between the endpoints, rounded to whole metres (at least 1), as
    in the DIMACS files.

    Parameters
    ----------
    n_nodes, n_arcs : int
        Exact sizes: ``2 (n_nodes - 1) <= n_arcs <= 2 * (lattice streets)``
        (about ``4 n_nodes``); a ``ValueError`` otherwise.
    seed : int
        The result is a function of ``(n_nodes, n_arcs, seed)``.

    Returns
    -------
    TransitionSystem
        ``kind="dimacs"``; keys ``1 .. n_nodes``, ``pos`` ``(x, y)`` in metres.
    """
    if n_nodes < 2:
        raise ValueError("a road network needs at least 2 nodes")
    rng = np.random.default_rng(seed)
    cols = math.ceil(math.sqrt(n_nodes))
    ends = _lattice_streets(n_nodes, cols)
    tree = _spanning_tree(n_nodes, ends, rng)
    extra_budget = n_arcs - 2 * (n_nodes - 1)
    others = np.flatnonzero(~tree)
    if not 0 <= extra_budget <= 2 * len(others):
        raise ValueError(f"{n_nodes} nodes take between {2 * (n_nodes - 1)} and {2 * len(ends)} arcs, not {n_arcs}")
    # One-way streets spend a lattice street on one arc; near the maximum there is no room for them.
    n_one_way = min(round(extra_budget * ONE_WAY_SHARE), 2 * len(others) - extra_budget)
    n_one_way += (extra_budget - n_one_way) % 2  # two-way streets take an even number; the cap has its parity
    n_two_way = (extra_budget - n_one_way) // 2
    chosen = rng.permutation(others)[: n_one_way + n_two_way]
    one_way, two_way = chosen[:n_one_way], np.concatenate([np.flatnonzero(tree), chosen[n_one_way:]])
    flip = rng.random(n_one_way) < 0.5
    one_way_ends = np.where(flip[:, None], ends[one_way][:, ::-1], ends[one_way])
    tails = np.concatenate([ends[two_way, 0], ends[two_way, 1], one_way_ends[:, 0]])
    heads = np.concatenate([ends[two_way, 1], ends[two_way, 0], one_way_ends[:, 1]])
    pos = _jittered_positions(n_nodes, cols, rng)
    lengths = np.maximum(1.0, np.round(np.linalg.norm(pos[tails] - pos[heads], axis=1)))
    indptr, indices, weights = csr_from_arcs(n_nodes, tails, heads, lengths)
    meta = {"crs": "synthetic", "generator": {"n_nodes": n_nodes, "n_arcs": n_arcs, "seed": seed}}
    return TransitionSystem(
        indptr,
        indices,
        weights,
        keys=np.arange(1, n_nodes + 1, dtype=np.int32 if n_nodes < 2**31 else np.int64),
        pos=pos,
        kind="dimacs",
        meta=meta,
    )


def _lattice_streets(n: int, cols: int) -> np.ndarray:
    """``(k, 2)`` node pairs of the horizontal and vertical lattice neighbours."""
    node = np.arange(n)
    right = node[(node % cols != cols - 1) & (node + 1 < n)]
    down = node[node + cols < n]
    return np.concatenate([np.column_stack([right, right + 1]), np.column_stack([down, down + cols])])


def _spanning_tree(n: int, ends: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Mask of the streets in a random spanning tree (minimum tree under random weights)."""
    weights = rng.random(len(ends)) + 1.0  # > 0: scipy treats 0 as "no edge"
    graph = coo_matrix((weights, (ends[:, 0], ends[:, 1])), shape=(n, n)).tocsr()
    tree = minimum_spanning_tree(graph).tocoo()
    low, high = np.minimum(tree.row, tree.col), np.maximum(tree.row, tree.col)
    tree_codes = low.astype(np.int64) * n + high
    codes = ends[:, 0].astype(np.int64) * n + ends[:, 1]
    return np.isin(codes, tree_codes, assume_unique=True)


def _jittered_positions(n: int, cols: int, rng: np.random.Generator) -> np.ndarray:
    node = np.arange(n)
    grid = np.column_stack([node % cols, node // cols]).astype(np.float64) * SPACING
    # Whole metres, as DIMACS coordinate files hold integers.
    return np.round(grid + rng.uniform(-0.3, 0.3, size=(n, 2)) * SPACING)


def arcs_in_ratio(n_nodes: int, nodes: int, arcs: int) -> int:
    """Arcs for an ``n_nodes`` graph in the ratio of a ``nodes``-node, ``arcs``-arc one (exactly ``arcs`` at that size)."""
    return arcs if n_nodes == nodes else round(n_nodes * arcs / nodes)


def lattice_neighbourhood(n_nodes: int, centre: int, radius_m: float) -> np.ndarray:
    """Nodes of :func:`road_network` (``n_nodes``) that lie within ``radius_m`` of node ``centre``
    in a straight line, whatever the jitter: found from the lattice alone, without the graph.

    Each node moves at most 30% of a block along each axis, so two nodes are at most
    ``0.6 * sqrt(2)`` blocks further apart than their lattice places; only lattice
    places within ``radius_m`` less that margin are returned.
    """
    cols = math.ceil(math.sqrt(n_nodes))
    reach = radius_m / SPACING - 0.6 * math.sqrt(2)
    if reach < 0:
        return np.zeros(0, dtype=np.int64)
    span = int(reach)
    row, col = divmod(centre, cols)
    dr, dc = np.meshgrid(np.arange(-span, span + 1), np.arange(-span, span + 1), indexing="ij")
    inside = (dr**2 + dc**2 <= reach**2) & (0 <= row + dr) & (0 <= col + dc) & (col + dc < cols)
    nodes = ((row + dr) * cols + (col + dc))[inside]
    return np.sort(nodes[nodes < n_nodes]).astype(np.int64)
