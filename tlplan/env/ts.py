"""The one form every environment is converted to: a weighted transition system in CSR."""

from __future__ import annotations

import math
from collections.abc import Hashable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: Up to this many arcs :meth:`TransitionSystem.reversed` sorts with numpy; above, scipy's C transpose.
NUMPY_REVERSE_MAX = 200_000


@dataclass
class TransitionSystem:
    """A weighted transition system (the paper's Definition 1) in compressed sparse rows.

    Nodes are the integers ``0 .. n-1``; ``keys[i]`` is node ``i``'s own name in
    the environment (a ``(row, col)`` cell, an OSM or DIMACS id) and ``pos[i]``
    its coordinates (row/col for grids, lat/lon for OSM, the file's x/y
    otherwise).  The arcs leaving node ``i`` are ``indices[indptr[i]:indptr[i+1]]``
    with lengths ``weights[...]``.  Self-loops are *not* stored: every node has
    an implicit zero-cost self-loop (waiting), which the search adds.

    Attributes
    ----------
    indptr : ndarray of int64, shape (n + 1,)
    indices : ndarray of int32, shape (m,)
    weights : ndarray of float64, shape (m,), all >= 0
    keys : list or ndarray of int
        Node keys, JSON-serialisable (tuples become lists in JSON); integer
        ids (DIMACS, cached maps) as an array, which large maps need.
    pos : ndarray of float64, shape (n, 2)
    labels : dict of str -> ndarray of int32
        For each proposition, the sorted node indices where it holds.
    start : int
        Index of the initial node.
    kind : str
        ``"grid"``, ``"osm"``, ``"graphml"`` or ``"dimacs"``.
    meta : dict
        Loader-specific facts (grid shape and obstacles, CRS, source file...).
    geometry_indptr, geometry_points : ndarray, optional
        Street geometry of maps whose arcs stand for chains of road segments
        (OSM): the points *between* the tail and the head of arc ``e`` are
        ``geometry_points[geometry_indptr[e]:geometry_indptr[e + 1]]``, in the
        order of travel, in the same coordinates as ``pos``.  ``None`` when arcs
        are straight.
    arc_length_m, arc_time_s : ndarray of float64, shape (m,), optional
        Each arc's length in metres and free-flow travel time in seconds (OSM);
        ``weights`` is one of them.
    snapping : dict
        How far the start and the label features were moved onto nodes
        (:func:`tlplan.env.labels.snap_summary`; maps in lat/lon only).
    """

    indptr: np.ndarray
    indices: np.ndarray
    weights: np.ndarray
    keys: list | np.ndarray
    pos: np.ndarray
    labels: dict[str, np.ndarray] = field(default_factory=dict)
    start: int = 0
    kind: str = "graph"
    meta: dict = field(default_factory=dict)
    geometry_indptr: np.ndarray | None = None
    geometry_points: np.ndarray | None = None
    arc_length_m: np.ndarray | None = None
    arc_time_s: np.ndarray | None = None
    snapping: dict = field(default_factory=dict)

    @property
    def n_nodes(self) -> int:
        return len(self.indptr) - 1

    @property
    def n_arcs(self) -> int:
        return len(self.indices)

    def index_of(self, key: Hashable) -> int:
        """Node index of an environment key; raises ``KeyError`` if absent."""
        if isinstance(self.keys, np.ndarray):
            return self._array_index(key)
        lookup = self.meta.get("_index")
        if lookup is None:
            lookup = {k: i for i, k in enumerate(self.keys)}
            self.meta["_index"] = lookup
        return lookup[key]

    def _array_index(self, key: Hashable) -> int:
        # Binary search: a dict of 24 million keys would take seconds and gigabytes.
        if isinstance(key, bool) or not isinstance(key, (int, np.integer)):
            raise KeyError(key)
        order = self.meta.get("_key_order")
        if order is None:
            keys = self.keys
            if len(keys) < 2 or bool(np.all(keys[1:] > keys[:-1])):
                order = (keys, None)
            else:
                permutation = np.argsort(keys, kind="stable")
                order = (keys[permutation], permutation)
            self.meta["_key_order"] = order
        sorted_keys, positions = order
        j = int(np.searchsorted(sorted_keys, key))
        if j == len(sorted_keys) or sorted_keys[j] != key:
            raise KeyError(key)
        return j if positions is None else int(positions[j])

    def reversed(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(indptr, indices, weights)`` of the graph with every arc turned round.

        Distances *to* a place are distances *from* it in this graph.  Arcs of a
        node come in tail order; computed once (O(arcs)) and stored by the cache.
        """
        reverse = self.meta.get("_reverse")
        if reverse is None:
            index = np.int32 if self.n_nodes < 2**31 else np.int64
            if self.n_arcs <= NUMPY_REVERSE_MAX:  # a small graph: no scipy to import (a grid solve needs none)
                order = np.argsort(self.indices, kind="stable")
                tails = np.repeat(np.arange(self.n_nodes, dtype=index), np.diff(self.indptr))
                indptr = np.zeros(self.n_nodes + 1, dtype=np.int64)
                np.cumsum(np.bincount(self.indices, minlength=self.n_nodes), out=indptr[1:])
                reverse = (indptr, tails[order], self.weights[order].astype(np.float64))
            else:
                from scipy.sparse import csr_matrix

                forward = csr_matrix((self.weights, self.indices, self.indptr), shape=(self.n_nodes, self.n_nodes))
                rev = forward.tocsc()  # the CSC of the graph is the CSR of its reverse; explicit zeros kept
                reverse = (rev.indptr.astype(np.int64), rev.indices.astype(index), rev.data.astype(np.float64))
            self.meta["_reverse"] = reverse
        return reverse

    def length_per_distance(self) -> float:
        """``alpha``: every arc is at least ``alpha`` times as long as the straight line between
        its ends (in ``pos`` coordinates), so every path is too, and ``alpha * |pos[x] - pos[y]|``
        is a lower bound on the travel from ``x`` to ``y``.

        The least ratio over the arcs whose ends differ, less ``1e-9`` of it for rounding
        (0 when no arc has distinct ends).  Computed once, in chunks (O(arcs)), and stored
        by the cache.
        """
        alpha = self.meta.get("_length_per_distance")
        if alpha is None:
            alpha = self.meta["_length_per_distance"] = _length_per_distance(
                self.indptr, self.indices, self.weights, self.pos
            )
        return float(alpha)

    def neighbours(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """Arc heads and lengths leaving node ``i`` (without the implicit self-loop)."""
        lo, hi = self.indptr[i], self.indptr[i + 1]
        return self.indices[lo:hi], self.weights[lo:hi]

    def arc_index(self, i: int, j: int) -> int:
        """The index of the arc ``i -> j``; ``KeyError`` if there is none (arcs are unique per pair)."""
        lo, hi = int(self.indptr[i]), int(self.indptr[i + 1])
        k = lo + int(np.searchsorted(self.indices[lo:hi], j))
        if k == hi or self.indices[k] != j:
            raise KeyError((i, j))
        return k

    def path_points(self, nodes: Sequence[int]) -> np.ndarray:
        """The coordinates (as ``pos``) of a walk through ``nodes``, following the street
        geometry of each arc; waiting (a repeated node) adds nothing.  Shape ``(k, 2)``."""
        points = [self.pos[nodes[0]]] if len(nodes) else []
        geometry_indptr, geometry_points = self.geometry_indptr, self.geometry_points  # set together (ARC_FIELDS)
        for i, j in zip(nodes[:-1], nodes[1:]):
            if i == j:
                continue
            if geometry_indptr is not None and geometry_points is not None:
                e = self.arc_index(i, j)
                points.extend(geometry_points[geometry_indptr[e] : geometry_indptr[e + 1]])
            points.append(self.pos[j])
        return np.array(points, dtype=np.float64).reshape(-1, 2)

    def arc_length(self, x: int, y: int) -> float:
        """Length of the arc ``x -> y`` (0 for waiting, ``x == y``); ``inf`` if there is none."""
        if x == y:
            return 0.0
        try:
            return float(self.weights[self.arc_index(x, y)])
        except KeyError:
            return math.inf

    def label_of(self, i: int) -> frozenset[str]:
        """The set of propositions that hold at node ``i``."""
        return frozenset(p for p, nodes in self.labels.items() if _contains(nodes, i))

    def node_letters(self, props: Sequence[str]) -> tuple[np.ndarray, list[frozenset[str]]]:
        """Letter classes of the nodes, restricted to ``props``.

        Returns
        -------
        letter_of_node : ndarray of int32, shape (n,)
            The letter id of each node.
        letters : list of frozenset of str
            ``letters[c]`` is the set of propositions of letter id ``c``; letter
            ids are numbered in order of the sorted tuple of their propositions,
            so the empty letter (if it occurs) is 0.  Deterministic.
        """
        props = sorted(set(props) & set(self.labels))
        # Only labelled nodes are looked at: on a continental map they are a handful.
        chunks = [np.asarray(self.labels[p], dtype=np.int64) for p in props]
        labelled = np.unique(np.concatenate(chunks)) if chunks else np.zeros(0, dtype=np.int64)
        bits = np.zeros(len(labelled), dtype=np.int64)
        for b, nodes in enumerate(chunks):
            bits[np.searchsorted(labelled, nodes)] |= 1 << b
        codes = np.append(bits, 0) if len(labelled) < self.n_nodes else bits  # the unlabelled nodes' letter
        uniq, inverse = np.unique(codes, return_inverse=True)
        letter_sets = [frozenset(p for b, p in enumerate(props) if code >> b & 1) for code in uniq]
        order = sorted(range(len(uniq)), key=lambda c: (len(letter_sets[c]) > 0, sorted(letter_sets[c])))
        rank = np.empty(len(uniq), dtype=np.int32)
        rank[order] = np.arange(len(uniq), dtype=np.int32)
        letter_of_node = np.zeros(self.n_nodes, dtype=np.int32)  # the empty letter, 0 whenever it occurs
        letter_of_node[labelled] = rank[inverse[: len(labelled)]]
        return letter_of_node, [letter_sets[c] for c in order]


#: Arcs per chunk of :func:`_length_per_distance` (bounds its temporary arrays to some 50 MB).
_RATIO_CHUNK = 1 << 20


def _length_per_distance(indptr: np.ndarray, indices: np.ndarray, weights: np.ndarray, pos: np.ndarray) -> float:
    pos = np.asarray(pos, dtype=np.float64)
    least = np.inf
    n = len(indptr) - 1
    tail = 0
    while tail < n:
        # whole nodes' arcs, about _RATIO_CHUNK at a time
        end = max(tail + 1, int(np.searchsorted(indptr, indptr[tail] + _RATIO_CHUNK, side="right")) - 1)
        end = min(end, n)
        lo, hi = int(indptr[tail]), int(indptr[end])
        tails = np.repeat(np.arange(tail, end), np.diff(indptr[tail : end + 1]))
        heads = np.asarray(indices[lo:hi])
        straight = np.hypot(pos[tails, 0] - pos[heads, 0], pos[tails, 1] - pos[heads, 1])
        apart = straight > 0
        if apart.any():
            least = min(least, float((np.asarray(weights[lo:hi])[apart] / straight[apart]).min()))
        tail = end
    return 0.0 if least == np.inf else least * (1 - 1e-9)


def structure_problem(ts: TransitionSystem) -> str | None:
    """The first thing wrong with the arrays of ``ts``, or None when they form a graph.

    Checked, vectorised, for the CSR and (when present) its stored reverse:
    ``indptr`` starts at 0, never decreases and ends at the number of arcs;
    ``indices`` are node indices; ``weights`` are finite and ``>= 0``; and ``pos``
    is ``(n, 2)`` and finite, with one key per node.  Run on every graph read
    from the cache (a damaged entry is rebuilt) and on every loaded environment,
    so that compiled code never indexes out of bounds.
    """
    if ts.meta.get("_structure_checked"):  # the cache checks what it reads, and the loader again
        return None
    indptr = np.asarray(ts.indptr)
    if indptr.ndim != 1 or len(indptr) < 1 or indptr.dtype.kind not in "iu":
        return "the offset array (indptr) is not a list of integers"
    n = len(indptr) - 1
    problem = _csr_problem(indptr, np.asarray(ts.indices), np.asarray(ts.weights), n, "")
    reverse = ts.meta.get("_reverse")
    if problem is None and reverse is not None:
        reverse_indptr, reverse_indices, reverse_weights = (np.asarray(a) for a in reverse)
        problem = _csr_problem(reverse_indptr, reverse_indices, reverse_weights, n, "reversed ")
        if problem is None and len(reverse[1]) != len(ts.indices):
            problem = "the reversed graph has another number of arcs"
    if problem is not None:
        return problem
    pos = np.asarray(ts.pos)
    if pos.shape != (n, 2) or pos.dtype.kind not in "iuf":
        return "there is not one [y, x] position per node"
    if len(pos) and not (-np.inf < pos.min() and pos.max() < np.inf):  # NaN fails too
        return f"node {int(np.flatnonzero(~np.isfinite(pos).all(axis=1))[0])} has a position that is not finite"
    if len(ts.keys) != n:
        return "there is not one key per node"
    ts.meta["_structure_checked"] = True  # a memo: the arrays are never changed after loading
    return None


def _csr_problem(indptr: np.ndarray, indices: np.ndarray, weights: np.ndarray, n: int, what: str) -> str | None:
    if indptr.ndim != 1 or len(indptr) != n + 1 or indptr.dtype.kind not in "iu":
        return f"the {what}offset array (indptr) is not n + 1 integers"
    if indices.ndim != 1 or (len(indices) and indices.dtype.kind not in "iu"):
        return f"the {what}arc heads (indices) are not a list of integers"
    if indptr[0] != 0 or indptr[-1] != len(indices) or not np.all(indptr[1:] >= indptr[:-1]):
        return f"the {what}offset array (indptr) is not monotone from 0 to the number of arcs"
    if len(indices) and (indices.min() < 0 or indices.max() >= n):
        return f"a {what}arc head is not a node index in 0..{n - 1}"
    if weights.shape != indices.shape or (len(weights) and weights.dtype.kind not in "iuf"):
        return f"there is not one numeric length per {what}arc"
    if len(weights) and not (weights.min() >= 0 and weights.max() < np.inf):  # NaN fails both
        return f"a {what}arc length is negative or not finite"
    return None


def _contains(sorted_nodes: np.ndarray, i: int) -> bool:
    j = np.searchsorted(sorted_nodes, i)
    return bool(j < len(sorted_nodes) and sorted_nodes[j] == i)


def csr_from_arcs(
    n: int, tails: np.ndarray, heads: np.ndarray, lengths: np.ndarray, *, with_arcs: bool = False
) -> tuple[np.ndarray, ...]:
    """Build CSR arrays from arc lists, keeping the shortest of parallel arcs and
    dropping self-loops (the search adds zero-cost waiting itself).

    Returns ``(indptr, indices, weights)``; arcs of a node are sorted by head,
    which makes expansion order, and so tie-breaking, deterministic.  Arcs that
    come sorted (as files written from a CSR do) are not sorted again.  With
    ``with_arcs=True`` also the index (into the input lists) of each kept arc,
    so that per-arc data can follow it (:func:`select_arcs`).
    """
    tails, heads = np.asarray(tails, dtype=np.int64), np.asarray(heads, dtype=np.int64)
    lengths = np.asarray(lengths, dtype=np.float64)
    code = tails * n + heads  # one sort key: (tail, head)
    arcs = np.arange(len(code)) if with_arcs else None  # not None exactly when with_arcs
    if not (keep := tails != heads).all():
        code, lengths = code[keep], lengths[keep]
        arcs = arcs[keep] if arcs is not None else None
    del tails, heads, keep
    if arcs is not None:  # the shortest parallel arc first, so that its index is the one kept
        order = np.lexsort((lengths, code))
        code, lengths, arcs = code[order], lengths[order], arcs[order]
    elif len(code) > 1 and np.any(code[1:] < code[:-1]):
        order = np.argsort(code, kind="stable")
        code, lengths = code[order], lengths[order]
        del order
    if len(code) > 1 and np.any(parallel := code[1:] == code[:-1]):
        first = np.flatnonzero(np.concatenate([[True], ~parallel]))
        code, lengths = code[first], np.minimum.reduceat(lengths, first)
        arcs = arcs[first] if arcs is not None else None
    tails, heads = np.divmod(code, n) if n else (code, code)
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(tails, minlength=n), out=indptr[1:])
    csr = indptr, heads.astype(np.int32), lengths
    return (*csr, arcs) if arcs is not None else csr


#: The optional per-arc fields of a :class:`TransitionSystem` (street geometry, lengths, times).
ARC_FIELDS = ("geometry_indptr", "geometry_points", "arc_length_m", "arc_time_s")


def arc_fields(ts: TransitionSystem) -> dict[str, np.ndarray]:
    """The per-arc fields ``ts`` has (those not ``None``), by name."""
    return {name: getattr(ts, name) for name in ARC_FIELDS if getattr(ts, name) is not None}


def select_arcs(fields: dict[str, np.ndarray], arcs: np.ndarray) -> dict[str, Any]:
    """Per-arc fields (as :func:`arc_fields`) of the arcs ``arcs`` (indices, in their new order)."""
    out = {name: fields[name][arcs] for name in ("arc_length_m", "arc_time_s") if fields.get(name) is not None}
    if fields.get("geometry_indptr") is not None:
        out["geometry_indptr"], out["geometry_points"] = take_ragged(
            fields["geometry_indptr"], fields["geometry_points"], arcs
        )
    return out


def take_ragged(indptr: np.ndarray, values: np.ndarray, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows ``rows`` of a ragged array (row ``r`` is ``values[indptr[r]:indptr[r + 1]]``), as a new
    ``(indptr, values)`` pair.

    >>> take_ragged(np.array([0, 1, 3]), np.array([7, 8, 9]), np.array([1, 0]))
    (array([0, 2, 3]), array([8, 9, 7]))
    """
    sizes = np.diff(indptr)[rows]
    new_indptr = np.zeros(len(rows) + 1, dtype=np.int64)
    np.cumsum(sizes, out=new_indptr[1:])
    starts = np.repeat(indptr[rows] - new_indptr[:-1], sizes)
    return new_indptr, values[starts + np.arange(new_indptr[-1])]
