"""The compiled multi-source Dijkstra (or A*) behind :mod:`tlplan.search.distances` (numba).

It runs without the GIL, so :func:`tlplan.search.distances.distances_to_sets`
spreads the targets over the machine's cores; scipy's Dijkstra holds the GIL.
It pauses at a radius or once given nodes are reached, and resumes later
(:class:`tlplan.search.distances.Reach`).
Used once numba's cache holds it (``tlplan warmup``); compiling it costs about
1.5 s, more than scipy needs for a city graph's heuristic.
"""

from __future__ import annotations

import numpy as np

from tlplan.jitcache import compiled_now, njit
from tlplan.search.heap import pop_min, push_min


@njit(cache=True, nogil=True)
def advance(indptr, indices, weights, dist, key, node, size, radius, stop_indptr, stop_nodes, pos, aim, alpha, cancel):
    """Resume a paused search (heap ``key``/``node`` of ``size`` entries, distances ``dist``).

    Settles nodes in order of ``key = dist + potential`` while the least key is
    within ``radius``; when ``stop_indptr`` has groups, it stops as soon as each
    group ``stop_nodes[stop_indptr[k]:stop_indptr[k + 1]]`` has a settled node.
    The potential (:func:`potential`) is 0 without ``aim`` points: Dijkstra; with
    them, A* towards the nearest of them.  A binary heap with lazy deletion (an
    entry is stale when its key is no longer its node's).  It also pauses, within
    a few thousand nodes, once another thread sets ``cancel[0]`` (an interrupted run
    need not wait for a whole-map search).  Returns ``(size, key, node)``: the heap
    doubles when full.
    """
    pops, every = 0, max(64, len(stop_nodes))  # checks cost O(1) a pop, overshoot is a few settled nodes
    while size > 0 and key[0] <= radius:
        if pops & 4095 == 0 and cancel[0]:
            break
        if len(stop_indptr) > 1 and pops % every == 0 and _groups_reached(dist, key[0], stop_indptr, stop_nodes):
            break
        pops += 1
        f, u = key[0], node[0]
        size = pop_min(key, node, size)
        d = dist[u]
        if f > d + potential(pos, aim, alpha, u):
            continue
        for j in range(indptr[u], indptr[u + 1]):
            v, nd = indices[j], d + weights[j]
            if nd < dist[v]:
                dist[v] = nd
                if size == len(key):
                    key, node = np.concatenate((key, np.empty_like(key))), np.concatenate((node, np.empty_like(node)))
                size = push_min(key, node, size, nd + potential(pos, aim, alpha, v), v)
    return size, key, node


@njit(cache=True, inline="always")
def potential(pos, aim, alpha, x):
    """``alpha`` times the straight-line distance from node ``x`` to the nearest ``aim`` point (0 without any).

    Written as :func:`tlplan.search.distances.aim_potential` computes it, operation for
    operation, so both give the same floats.
    """
    if len(aim) == 0:
        return 0.0
    best = np.inf
    for a in range(len(aim)):
        dx, dy = pos[x, 0] - aim[a, 0], pos[x, 1] - aim[a, 1]
        e = dx * dx + dy * dy
        if e < best:
            best = e
    return alpha * np.sqrt(best)


@njit(cache=True, inline="always")
def _groups_reached(dist, frontier, stop_indptr, stop_nodes):
    """Whether every group has a node whose distance is final (at most the frontier).

    Stop nodes are aim points (potential 0) or the search has no potential, so the
    test is the same for A*.
    """
    for k in range(len(stop_indptr) - 1):
        found = False
        for i in range(stop_indptr[k], stop_indptr[k + 1]):
            if dist[stop_nodes[i]] <= frontier:
                found = True
                break
        if not found:
            return False
    return True


def compile_dijkstra() -> bool:
    """Compile the Dijkstra for its one signature, or load it from the cache; whether compiled.

    :func:`advance` reads int32 heads (as a map stores them: no copy of a continental one).
    """
    indptr, indices, weights = np.zeros(2, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0)
    groups, nodes = np.zeros(2, dtype=np.int64), np.zeros(1, dtype=np.int64)
    heap = np.zeros(1), np.zeros(1, dtype=np.int64)
    pos, aim = np.zeros((1, 2)), np.zeros((0, 2))
    cancel = np.zeros(1, dtype=np.int8)
    advance(
        indptr, indices.astype(np.int32), weights, np.zeros(1), *heap, 1, np.inf, groups, nodes, pos, aim, 0.0, cancel
    )
    return compiled_now(advance)
