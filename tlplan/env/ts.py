"""The one form every environment is converted to: a weighted transition system in CSR."""

from __future__ import annotations

from collections.abc import Hashable, Sequence
from dataclasses import dataclass, field

import numpy as np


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
    keys : list
        Node keys, JSON-serialisable (tuples become lists in JSON).
    pos : ndarray of float64, shape (n, 2)
    labels : dict of str -> ndarray of int32
        For each proposition, the sorted node indices where it holds.
    start : int
        Index of the initial node.
    kind : str
        ``"grid"``, ``"osm"``, ``"graphml"`` or ``"dimacs"``.
    meta : dict
        Loader-specific facts (grid shape and obstacles, CRS, source file...).
    """

    indptr: np.ndarray
    indices: np.ndarray
    weights: np.ndarray
    keys: list
    pos: np.ndarray
    labels: dict[str, np.ndarray] = field(default_factory=dict)
    start: int = 0
    kind: str = "graph"
    meta: dict = field(default_factory=dict)

    @property
    def n_nodes(self) -> int:
        return len(self.indptr) - 1

    @property
    def n_arcs(self) -> int:
        return len(self.indices)

    def index_of(self, key: Hashable) -> int:
        """Node index of an environment key; raises ``KeyError`` if absent."""
        lookup = self.meta.get("_index")
        if lookup is None:
            lookup = {k: i for i, k in enumerate(self.keys)}
            self.meta["_index"] = lookup
        return lookup[key]

    def neighbours(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """Arc heads and lengths leaving node ``i`` (without the implicit self-loop)."""
        lo, hi = self.indptr[i], self.indptr[i + 1]
        return self.indices[lo:hi], self.weights[lo:hi]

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
        bits = np.zeros(self.n_nodes, dtype=np.int64)
        for b, p in enumerate(props):
            bits[self.labels[p]] |= 1 << b
        uniq, inverse = np.unique(bits, return_inverse=True)
        letter_sets = [frozenset(p for b, p in enumerate(props) if code >> b & 1) for code in uniq]
        order = sorted(range(len(uniq)), key=lambda c: (len(letter_sets[c]) > 0, sorted(letter_sets[c])))
        rank = np.empty(len(uniq), dtype=np.int32)
        rank[order] = np.arange(len(uniq), dtype=np.int32)
        return rank[inverse].astype(np.int32), [letter_sets[c] for c in order]


def _contains(sorted_nodes: np.ndarray, i: int) -> bool:
    j = np.searchsorted(sorted_nodes, i)
    return bool(j < len(sorted_nodes) and sorted_nodes[j] == i)


def csr_from_arcs(n: int, tails: np.ndarray, heads: np.ndarray, lengths: np.ndarray):
    """Build CSR arrays from arc lists, keeping the shortest of parallel arcs and
    dropping self-loops (the search adds zero-cost waiting itself).

    Returns ``(indptr, indices, weights)``; arcs of a node are sorted by head,
    which makes expansion order, and so tie-breaking, deterministic.  Arcs that
    come sorted (as files written from a CSR do) are not sorted again.
    """
    tails, heads = np.asarray(tails, dtype=np.int64), np.asarray(heads, dtype=np.int64)
    lengths = np.asarray(lengths, dtype=np.float64)
    code = tails * n + heads  # one sort key: (tail, head)
    if not (keep := tails != heads).all():
        code, lengths = code[keep], lengths[keep]
    del tails, heads, keep
    if len(code) > 1 and np.any(code[1:] < code[:-1]):
        order = np.argsort(code, kind="stable")
        code, lengths = code[order], lengths[order]
        del order
    if len(code) > 1 and np.any(parallel := code[1:] == code[:-1]):
        first = np.flatnonzero(np.concatenate([[True], ~parallel]))
        code, lengths = code[first], np.minimum.reduceat(lengths, first)
    tails, heads = np.divmod(code, n) if n else (code, code)
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(tails, minlength=n), out=indptr[1:])
    return indptr, heads.astype(np.int32), lengths
