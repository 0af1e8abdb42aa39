"""The compiled reader of canonical DIMACS data lines (``a 1 2 803``, ``v 1 -73530767 41085396``).

A DIMACS file is a few hundred million short integer lines; numba reads them at
about disk speed, ten times numpy's text readers.  Imported by
:mod:`tlplan.env.dimacs` only once numba's cache location is configured.
"""

from __future__ import annotations

import numpy as np
from numba import njit

_NL, _CR, _SP, _TAB, _MINUS, _ZERO, _NINE = 10, 13, 32, 9, 45, 48, 57
#: Longest integer token read here (18 digits always fit in int64).
_DIGITS = 18


@njit(cache=True, nogil=True)
def count_lines(buf, start):
    """Lines in ``buf[start:]`` (a last line without a newline counts)."""
    k = 0
    for i in range(start, len(buf)):
        if buf[i] == _NL:
            k += 1
    if len(buf) > start and buf[len(buf) - 1] != _NL:
        k += 1
    return k


@njit(cache=True, nogil=True)
def parse_rows(buf, start, tag, ids, values):
    """Read the lines of ``buf[start:]`` into ``ids`` (minus one) and ``values``; the rows read.

    Every line must be ``tag`` followed by ``ids.shape[1] + values.shape[1]``
    integers separated by blanks (trailing blanks and ``\\r`` allowed).  At the
    first line of any other form, or when more lines than rows come, it
    returns ``-1``: the caller then uses a general reader.
    """
    n_ids, width = ids.shape[1], ids.shape[1] + values.shape[1]
    i, r, end = start, 0, len(buf)
    while i < end:
        if buf[i] != tag or r == len(ids):
            return -1
        i += 1
        for c in range(width):
            if i >= end or (buf[i] != _SP and buf[i] != _TAB):
                return -1
            while i < end and (buf[i] == _SP or buf[i] == _TAB):
                i += 1
            negative = i < end and buf[i] == _MINUS
            if negative:
                i += 1
            first, v = i, 0
            while i < end and _ZERO <= buf[i] <= _NINE:
                v = v * 10 + (buf[i] - _ZERO)
                i += 1
            if i == first or i - first > _DIGITS:
                return -1
            v = -v if negative else v
            if c < n_ids:
                ids[r, c] = v - 1
            else:
                values[r, c - n_ids] = v
        while i < end and (buf[i] == _SP or buf[i] == _TAB or buf[i] == _CR):
            i += 1
        if i < end:
            if buf[i] != _NL:
                return -1
            i += 1
        r += 1
    return r


def compile_scanner() -> bool:
    """Compile both readers for the types the loader passes (or load them from numba's cache); whether compiled.

    For ``tlplan warmup``: a read-only byte buffer (a memory map), int32 node ids, float64 values.
    """
    from tlplan.jitcache import compiled_now

    buf = np.frombuffer(b"a 1 1 7\n", dtype=np.uint8)
    count_lines(buf, 0)
    parse_rows(buf, 0, int(buf[0]), np.empty((1, 2), dtype=np.int32), np.empty((1, 1)))
    return compiled_now(count_lines, parse_rows)
