"""An array binary heap for compiled code, ordered by the key triple ``(a, b, c)``.

The open list of the kernel uses ``(f, -g, insertion counter)``.  Callers own
the arrays and make room before pushing.  Everything is inlined into the
kernel, which saves a call (and reference counting) per heap operation.
"""

from __future__ import annotations

from tlplan.jitcache import njit


@njit(cache=True, inline="always")
def _before(ka, kb, kc, i, j):
    if ka[i] != ka[j]:
        return ka[i] < ka[j]
    if kb[i] != kb[j]:
        return kb[i] < kb[j]
    return kc[i] < kc[j]


@njit(cache=True, inline="always")
def _swap(ka, kb, kc, val, i, j):
    ka[i], ka[j] = ka[j], ka[i]
    kb[i], kb[j] = kb[j], kb[i]
    kc[i], kc[j] = kc[j], kc[i]
    val[i], val[j] = val[j], val[i]


@njit(cache=True, inline="always")
def heap_push(ka, kb, kc, val, size, a, b, c, v):
    """Insert ``v`` with key ``(a, b, c)`` into a heap of ``size`` items; returns the new size."""
    i = size
    ka[i], kb[i], kc[i], val[i] = a, b, c, v
    while i > 0:
        parent = (i - 1) >> 1
        if not _before(ka, kb, kc, i, parent):
            break
        _swap(ka, kb, kc, val, i, parent)
        i = parent
    return size + 1


@njit(cache=True, inline="always")
def heap_pop(ka, kb, kc, val, size):
    """Remove the smallest item (read it at index 0 first); returns the new size."""
    size -= 1
    _swap(ka, kb, kc, val, 0, size)
    i = 0
    while True:
        child = 2 * i + 1
        if child >= size:
            break
        if child + 1 < size and _before(ka, kb, kc, child + 1, child):
            child += 1
        if not _before(ka, kb, kc, child, i):
            break
        _swap(ka, kb, kc, val, i, child)
        i = child
    return size


@njit(cache=True, inline="always")
def push_min(key, val, size, k, v):
    """Insert ``v`` with the single key ``k`` (a plain min-heap, for Dijkstra); returns the new size."""
    i = size
    while i > 0:
        parent = (i - 1) >> 1
        if key[parent] <= k:
            break
        key[i], val[i] = key[parent], val[parent]
        i = parent
    key[i], val[i] = k, v
    return size + 1


@njit(cache=True, inline="always")
def pop_min(key, val, size):
    """Remove the smallest item of a plain min-heap (read it at index 0 first); returns the new size."""
    size -= 1
    k, v = key[size], val[size]
    i = 0
    while True:
        child = 2 * i + 1
        if child >= size:
            break
        if child + 1 < size and key[child + 1] < key[child]:
            child += 1
        if k <= key[child]:
            break
        key[i], val[i] = key[child], val[child]
        i = child
    key[i], val[i] = k, v
    return size
