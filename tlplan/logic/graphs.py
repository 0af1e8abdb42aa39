"""Plain graph searches shared by the automata (states are ints ``0 .. n-1``)."""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable

import numpy as np


def backward_distances(n: int, arcs: Iterable[tuple[int, int]], targets: Iterable[int]) -> np.ndarray:
    """Fewest arcs from each state to a target (``inf`` if none is reachable).

    >>> backward_distances(3, [(0, 1), (1, 2)], [2]).tolist()
    [2.0, 1.0, 0.0]
    """
    preds: list[list[int]] = [[] for _ in range(n)]
    for src, dst in arcs:
        preds[dst].append(src)
    dist = np.full(n, np.inf)
    queue = deque(sorted(set(targets)))
    dist[list(queue)] = 0.0
    while queue:
        q = queue.popleft()
        for p in preds[q]:
            if dist[p] == np.inf:
                dist[p] = dist[q] + 1
                queue.append(p)
    return dist


def coreachable(n: int, arcs: Iterable[tuple[int, int]], targets: Iterable[int]) -> set[int]:
    """The states from which some target is reachable (targets included)."""
    return set(np.flatnonzero(np.isfinite(backward_distances(n, arcs, targets))).tolist())
