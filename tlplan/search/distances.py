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
* ``compiled`` too, cached or not, from :data:`COMPILE_MIN_WORK` (a continental
  map): compiling it costs less than scipy's whole-map searches, and only it can
  stop early (:class:`Reach`);
* ``scipy`` (``scipy.sparse.csgraph.dijkstra`` with ``min_only``) otherwise: no
  compile, about 60 ms per target on a 378,040-node graph (1.1 million arcs).

:func:`backend` says which, so a caller can load the compiled one before its clock
starts (:func:`tlplan.jitcache.compile_part`) and report the choice.
"""

from __future__ import annotations

import heapq
import mmap
import os
import sys
from dataclasses import dataclass

import numpy as np

from tlplan import jitcache
from tlplan.env.ts import TransitionSystem, csr_from_arcs

#: Up to this many arc relaxations (arcs x sources) plain Python is faster than importing scipy.
PYTHON_MAX_WORK = 100_000
#: From this many, the compiled Dijkstra on two cores (~27 ns an arc) saves what loading numba
#: costs (~0.45 s) against scipy (~53 ns an arc, 0.14 s to import): some ten targets on 378k nodes.
COMPILED_MIN_WORK = 12_000_000
#: From this many, compiling the Dijkstra first (about 2 s with numba's import, once) beats scipy's
#: whole-map searches even when nothing is cached: a continental map's targets, not a city's.
COMPILE_MIN_WORK = 100_000_000
BACKENDS = ("python", "compiled", "scipy")


@dataclass
class Graph:
    """A directed graph in CSR arrays (int64 offsets, int32 or int64 heads, float64 lengths)."""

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
    return "compiled" if work >= COMPILE_MIN_WORK else "scipy"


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
    D = unpaged_table(len(sets), graph.n_nodes)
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
    reaches = [Reach(graph, sources, D[i]) for i, sources in enumerate(sets)]
    advance_all(reaches, [np.inf] * len(reaches))
    return D


class Reach:
    """A compiled Dijkstra from a node set, run only as far as asked, and resumable; or an A*
    aimed at a few points, when given them.

    Without ``aim``, ``dist[x]`` is exact wherever ``dist[x] <= frontier``, and
    every node not yet settled is at least ``frontier`` away, so
    ``min(dist, frontier)`` is a lower bound on the distance everywhere and exact
    within the frontier.  With ``aim`` points the keys are ``dist + p(x)``,
    ``p(x) = alpha * |pos[x] - nearest aim point|`` (a lower bound on the travel
    from there when ``alpha`` is :meth:`~tlplan.env.ts.TransitionSystem.length_per_distance`):
    a node not yet settled is at least ``frontier - p(x)`` away, and the lower bound
    is :func:`capped` (``docs/heuristics.md``, "Bounded precomputation").  Once
    the search has run dry the frontier is ``inf`` and ``dist`` exact (``inf`` where
    unreachable).

    Parameters
    ----------
    graph : Graph
    sources : array-like of int
        At distance 0.
    dist : ndarray of float64, shape (n,), optional
        Where the distances live (e.g. a row of a table); filled here.
    aim : ndarray of float64, shape (k, 2), optional
        Points (in ``pos`` coordinates) the search heads for; none: Dijkstra.
    pos : ndarray of float64, shape (n, 2), optional
        Node coordinates (needed with ``aim``).
    alpha : float
        Travel per unit of straight-line distance, at least, on every arc.
    """

    def __init__(self, graph: Graph, sources, dist=None, aim=None, pos=None, alpha: float = 0.0):
        from tlplan.search import dijkstra_kernel  # loads (or compiles) it

        self._advance = dijkstra_kernel.advance
        self.indptr = np.asarray(graph.indptr, dtype=np.int64)
        self.indices = np.asarray(graph.indices, dtype=np.int32)  # the signature it is compiled for
        self.weights = np.asarray(graph.weights, dtype=np.float64)
        aimed = aim is not None and len(aim) > 0 and alpha > 0
        self.aim = np.ascontiguousarray(aim if aimed else np.zeros((0, 2)), dtype=np.float64)
        self.pos = np.ascontiguousarray(pos if aimed else np.zeros((1, 2)), dtype=np.float64)
        self.alpha = float(alpha) if aimed else 0.0
        self.cancel = np.zeros(1, dtype=np.int8)  # set from another thread: pause now (advance_all)
        self.dist = np.empty(graph.n_nodes) if dist is None else dist
        self.dist[:] = np.inf
        sources = np.unique(np.asarray(sources, dtype=np.int64))
        self.dist[sources] = 0.0
        keys = aim_potential(self.pos, self.aim, self.alpha, sources)
        order = np.argsort(keys, kind="stable")
        self.key = np.zeros(max(1024, 2 * len(sources)))  # a sorted array is a heap
        self.node = np.zeros(len(self.key), dtype=np.int64)
        self.key[: len(sources)] = keys[order]
        self.node[: len(sources)] = sources[order]
        self.size = len(sources)

    @property
    def frontier(self) -> float:
        """The least key not yet settled (``inf``: all are settled)."""
        return float(self.key[0]) if self.size else np.inf

    def advance(self, radius: float = np.inf, stop: list | None = None) -> None:
        """Settle every key within ``radius``; with ``stop`` (node sets), only until each set has a settled node.

        With ``aim``, every stop node must be an aim point (so that it is settled once its
        distance is at most the frontier).
        """
        groups = [np.asarray(g, dtype=np.int64) for g in stop or []]
        stop_indptr = np.cumsum([0] + [len(g) for g in groups], dtype=np.int64) if groups else np.zeros(0, np.int64)
        stop_nodes = np.concatenate(groups) if groups else np.zeros(0, dtype=np.int64)
        self.size, self.key, self.node = self._advance(
            self.indptr,
            self.indices,
            self.weights,
            self.dist,
            self.key,
            self.node,
            self.size,
            float(radius),
            stop_indptr,
            stop_nodes,
            self.pos,
            self.aim,
            self.alpha,
            self.cancel,
        )


def aim_potential(pos: np.ndarray, aim: np.ndarray, alpha: float, nodes) -> np.ndarray:
    """``alpha * |pos[x] - nearest aim point|`` for each of ``nodes`` (0 without aim points).

    The compiled search's :func:`~tlplan.search.dijkstra_kernel.potential`, the same
    operations in the same order, so both give the same floats.
    """
    nodes = np.asarray(nodes, dtype=np.int64)
    if len(aim) == 0:
        return np.zeros(len(nodes))
    dx = pos[nodes, 0][:, None] - aim[None, :, 0]
    dy = pos[nodes, 1][:, None] - aim[None, :, 1]
    return alpha * np.sqrt((dx * dx + dy * dy).min(axis=1))


def capped(dist: np.ndarray, frontier: float, nodes, aim: np.ndarray, pos: np.ndarray, alpha: float) -> np.ndarray:
    """What a paused :class:`Reach` proves about the distance of each of ``nodes``: a lower bound, exact
    where the node is settled.

    ``min(dist, frontier)`` for a Dijkstra; ``min(dist, max(frontier - p(x), 0))``
    for an A* with potential ``p`` (:func:`aim_potential`).
    """
    nodes = np.asarray(nodes, dtype=np.int64)
    if len(aim) == 0 or frontier == np.inf:
        return np.minimum(dist[nodes], frontier)
    return np.minimum(dist[nodes], np.maximum(frontier - aim_potential(pos, aim, alpha, nodes), 0.0))


def advance_all(reaches: list[Reach], radii, stops: list | None = None) -> None:
    """``reaches[i].advance(radii[i], stops[i])`` for every ``i`` that has work left, one per core.

    The searches run in worker threads, even a single one, so that the main thread
    keeps taking signals and time limits; when one interrupts it, the searches are
    cancelled and it goes on at once (an interrupted reach stays paused, not finished).
    """
    stops = stops or [None] * len(reaches)
    work = [
        (r, radius, stop) for r, radius, stop in zip(reaches, radii, stops) if r.size and (stop or radius >= r.frontier)
    ]
    if not work:
        return
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=max(1, min(len(work), os.cpu_count() or 1))) as pool:
        try:
            list(pool.map(lambda item: item[0].advance(item[1], item[2]), work))
        except BaseException:
            for reach, _, _ in work:
                reach.cancel[0] = 1
            raise


def reaches_to_sets(ts: TransitionSystem, node_sets: list, aims: list | None = None) -> tuple[np.ndarray, list[Reach]]:
    """Paused searches towards each of ``node_sets``, and the table ``D`` their distances live in.

    Row ``i`` of ``D`` belongs to ``reaches[i]``, a search on the reversed TS
    that has settled nothing but its sources yet; with ``aims[i]`` (node indices,
    possibly none) an A* heading for those nodes, at
    :meth:`~tlplan.env.ts.TransitionSystem.length_per_distance`.
    """
    D = unpaged_table(len(node_sets), ts.n_nodes)
    reverse = reversed_graph(ts)
    aims = aims or [[]] * len(node_sets)
    alpha = ts.length_per_distance() if any(len(a) for a in aims) else 0.0
    pos = np.asarray(ts.pos, dtype=np.float64)
    return D, [
        Reach(reverse, nodes, D[i], aim=pos[np.asarray(aim, dtype=np.int64)], pos=pos, alpha=alpha)
        for i, (nodes, aim) in enumerate(zip(node_sets, aims))
    ]


def unpaged_table(rows: int, columns: int) -> np.ndarray:
    """``numpy.empty((rows, columns))`` in anonymous memory of its own, without transparent huge pages.

    numpy asks Linux for huge pages on large arrays; where the kernel then compacts
    memory on the first touch (``defrag=madvise``, common), filling a 24-million-node
    row took 0.5 s instead of 0.06 s, more than the whole search of a local task.
    """
    size = rows * columns
    return np.frombuffer(mmap.mmap(-1, max(8 * size, 1)), dtype=np.float64, count=size).reshape(rows, columns)


def reversed_graph(ts: TransitionSystem) -> Graph:
    """The TS with every arc turned round, as a map's cache stores it (no transpose per solve)."""
    indptr, indices, weights = ts.reversed()
    return Graph(np.asarray(indptr, dtype=np.int64), np.asarray(indices), np.asarray(weights, dtype=np.float64))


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
    return nearest_to_each(reversed_graph(ts), node_sets, how or backend(ts.n_arcs, len(node_sets)))
