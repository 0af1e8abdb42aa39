"""A per-process memo of the heuristic's distance tables, keyed by content.

The admissible heuristic's costly part is ``D``: one Dijkstra over the whole
graph per target node set.  ``D`` depends on the graph and on those node sets
only -- not on gamma, lambda or the engine -- so cells of a campaign that
search the same map with the same labels compute it once per worker process.

Entries are keyed by a BLAKE2b digest of the graph's CSR arrays and of the
node sets, so two independently loaded copies of one map share an entry and
an edited map never sees a stale one.  The memo is off unless a process turns
it on (:func:`enable`, as ``tlplan batch`` workers do): a single ``tlplan
solve`` would only pay for the hashing.  It holds at most ``max_bytes`` of
tables, dropping the least recently used.
"""

from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict
from collections.abc import Callable, Sequence

import numpy as np

from tlplan.env.ts import TransitionSystem

#: Default bound of the tables one process keeps (a 378k-node map with 9 targets takes 27 MB).
DEFAULT_MAX_BYTES = 1 << 30

_DIGEST = "_content_digest"  # ts.meta key; "_" keys are never written to the graph cache


class DistanceMemo:
    """Least-recently-used tables ``D`` keyed by (graph, node sets) content.

    Parameters
    ----------
    max_bytes : int
        Bound on the bytes of the tables kept; 0 keeps none (a pass-through).
    """

    def __init__(self, max_bytes: int = 0):
        self.max_bytes = max_bytes
        self.hits = self.misses = 0
        self._tables: OrderedDict[str, np.ndarray] = OrderedDict()
        self._lock = threading.Lock()

    def distances(
        self,
        ts: TransitionSystem,
        node_sets: Sequence[np.ndarray],
        compute: Callable[[TransitionSystem, list[np.ndarray]], np.ndarray],
    ) -> tuple[np.ndarray, bool]:
        """``compute(ts, node_sets)``, or the table computed before for the same content.

        Returns the table and whether it came from the memo.  Callers only read it
        (a read-only flag would make numba compile the kernel again for that array type).
        """
        if self.max_bytes <= 0:
            return compute(ts, list(node_sets)), False
        key = _key(ts, node_sets)
        with self._lock:
            table = self._tables.get(key)
            if table is not None:
                self._tables.move_to_end(key)
                self.hits += 1
                return table, True
        table = compute(ts, list(node_sets))
        with self._lock:
            self.misses += 1
            if table.nbytes <= self.max_bytes:
                self._tables[key] = table
                while sum(t.nbytes for t in self._tables.values()) > self.max_bytes:
                    self._tables.popitem(last=False)
        return table, False

    def clear(self) -> None:
        with self._lock:
            self._tables.clear()
            self.hits = self.misses = 0


def graph_digest(ts: TransitionSystem) -> str:
    """Hex digest of the graph's arcs (computed once per loaded graph)."""
    digest = ts.meta.get(_DIGEST)
    if digest is None:
        h = hashlib.blake2b(digest_size=20)
        for array, dtype in ((ts.indptr, np.int64), (ts.indices, np.int64), (ts.weights, np.float64)):
            h.update(np.ascontiguousarray(array, dtype=dtype).tobytes())
        digest = ts.meta[_DIGEST] = h.hexdigest()
    return digest


def _key(ts: TransitionSystem, node_sets: Sequence[np.ndarray]) -> str:
    h = hashlib.blake2b(graph_digest(ts).encode(), digest_size=20)
    for nodes in node_sets:
        block = np.ascontiguousarray(nodes, dtype=np.int64)
        h.update(len(block).to_bytes(8, "little"))
        h.update(block.tobytes())
    return h.hexdigest()


#: The process's memo, used by the admissible heuristic; off until :func:`enable`.
MEMO = DistanceMemo()


def enable(max_bytes: int = DEFAULT_MAX_BYTES) -> DistanceMemo:
    """Keep distance tables in this process (bounded by ``max_bytes``); returns the memo."""
    MEMO.max_bytes = max_bytes
    return MEMO
