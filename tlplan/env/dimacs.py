"""Graphs in the format of the 9th DIMACS implementation challenge (shortest paths).

``X.gr``: ``c`` comment lines, one ``p sp n m`` problem line and ``m`` arc lines
``a u v w`` (1-based node ids).  ``X.co``: ``p aux sp co n`` and ``v id x y``
lines.

Reading runs at about disk speed: the file is memory-mapped, the header (the
``c``/``p`` lines before the first data line) is matched by a regular
expression, the data lines are counted and checked against the problem line
*before* anything of their size is allocated, and a compiled scanner
(:mod:`tlplan.env.dimacs_lines`) reads the integer lines straight into the
arrays.  A file of any other shape -- comments between the arcs, blank lines,
non-integer lengths, stray words -- is read by the general
:func:`numpy.loadtxt` path instead, which reports what is wrong.
"""

from __future__ import annotations

import io
import mmap
import re
from pathlib import Path

import numpy as np

from tlplan.env.cache import GraphCache
from tlplan.env.ts import TransitionSystem, csr_from_arcs
from tlplan.errors import EnvironmentLoadError
from tlplan.inputs import check_regular
from tlplan.specs import DimacsSpec

_PROBLEM_GR = re.compile(rb"^p\s+sp\s+(\d+)\s+(\d+)\s*$", re.M)
_PROBLEM_CO = re.compile(rb"^p\s+aux\s+sp\s+co\s+(\d+)\s*$", re.M)
#: Rows written at a time by :func:`write_dimacs`.
_WRITE_ROWS = 1 << 20
#: Nodes a graph may declare beyond those its arcs can touch (2 per arc): isolated ones.
MAX_ISOLATED_NODES = 1000


def read_dimacs(graph: Path, coordinates: Path | None = None) -> TransitionSystem:
    """Read a ``.gr`` file and, optionally, its ``.co`` coordinates.

    Parameters
    ----------
    graph : Path
        The arcs.  Parallel arcs keep the shortest; self-loops are dropped.
    coordinates : Path, optional
        Node coordinates; without it every ``pos`` is ``(0, 0)``.

    Returns
    -------
    TransitionSystem
        ``kind="dimacs"``, node ``i`` has key ``i + 1`` (the file's id) and
        ``pos`` ``(x, y)`` as written in the ``.co`` file.

    Raises
    ------
    EnvironmentLoadError
        A missing or malformed file (the message names the file and the line
        kind at fault).
    """
    (n, m), ids, lengths = _read_table(graph, _PROBLEM_GR, "p sp <nodes> <arcs>", b"a", (2, 1))
    if len(ids) != m:
        raise EnvironmentLoadError(f"{graph}: the problem line declares {m} arcs, the file has {len(ids)} (truncated?)")
    if n > 2 * m + MAX_ISOLATED_NODES:  # before the per-node arrays (and keys) are sized by n
        raise EnvironmentLoadError(
            f"{graph}: the problem line declares {n} nodes, but its {m} arcs touch at most {2 * m} "
            f"(at most {MAX_ISOLATED_NODES} isolated nodes are allowed)"
        )
    lengths = lengths[:, 0]
    bad = np.flatnonzero(~(np.isfinite(lengths) & (lengths >= 0)))
    if len(bad):
        line = _line_of_row(graph, b"a", int(bad[0]))
        raise EnvironmentLoadError(f"{graph}:{line}: arc lengths must be finite and >= 0, got {lengths[bad[0]]!r}")
    indptr, indices, weights = csr_from_arcs(n, ids[:, 0], ids[:, 1], lengths)
    del ids, lengths
    pos = np.zeros((n, 2)) if coordinates is None else _read_coordinates(coordinates, n)
    meta = {"source": str(graph), "crs": "dimacs"}
    if coordinates is not None:
        meta["coordinates"] = str(coordinates)
    keys = np.arange(1, n + 1, dtype=np.int32 if n < 2**31 else np.int64)
    return TransitionSystem(indptr, indices, weights, keys=keys, pos=pos, kind="dimacs", meta=meta)


def write_dimacs(ts: TransitionSystem, graph: Path, coordinates: Path | None = None, comment: str = "") -> None:
    """Write ``ts`` as a ``.gr`` file (node ``i`` gets id ``i + 1``) and optionally a ``.co`` file.

    Lengths that are all integers are written as integers, as DIMACS files
    usually are; otherwise with full float precision.  Rows are formatted a
    million at a time, so memory stays flat for graphs of any size.
    """
    header = "".join(f"c {line}\n" for line in comment.splitlines())
    tails = np.repeat(np.arange(1, ts.n_nodes + 1, dtype=np.int64), np.diff(ts.indptr))
    heads = np.asarray(ts.indices, dtype=np.int64) + 1
    _write_lines(graph, header + f"p sp {ts.n_nodes} {ts.n_arcs}\n", "a", [tails, heads, ts.weights])
    if coordinates is not None:
        ids = np.arange(1, ts.n_nodes + 1)
        _write_lines(coordinates, header + f"p aux sp co {ts.n_nodes}\n", "v", [ids, ts.pos[:, 0], ts.pos[:, 1]])


def _write_lines(file: Path, header: str, tag: str, columns: list[np.ndarray]) -> None:
    integral = [_integral(col) for col in columns]
    line = " ".join([tag] + ["{}" if i else "{!r}" for i in integral]) + "\n"
    with open(file, "w", encoding="ascii") as out:
        out.write(header)
        for lo in range(0, len(columns[0]), _WRITE_ROWS):
            rows = [_as_written(col[lo : lo + _WRITE_ROWS], i) for col, i in zip(columns, integral)]
            out.write("".join(map(line.format, *rows)))


def _integral(values: np.ndarray) -> bool:
    values = np.asarray(values)
    return values.dtype.kind in "iu" or bool(np.all(values == np.round(values)))


def _as_written(values: np.ndarray, integral: bool) -> list:
    return np.asarray(values).astype(np.int64 if integral else np.float64).tolist()


def _read_table(
    file: Path, pattern: re.Pattern, form: str, tag: bytes, shape: tuple[int, int]
) -> tuple[tuple[int, ...], np.ndarray, np.ndarray]:
    """The problem line's numbers and the ``tag`` lines' columns: ``shape = (id columns, value columns)``.

    Returns ``(numbers, ids, values)``: ``ids`` 0-based (int32 where the node
    count allows), checked to lie in ``0 .. n-1`` (``n`` is the problem line's
    first number); ``values`` float64.
    """
    with _mapped(file) as data:
        first = data.find(b"\n" + tag)
        body = 0 if data[:1] == tag else (first + 1 if first >= 0 else len(data))
        match = pattern.search(data, 0, body)
        if match is None:  # no problem line in the header: let the general reader say what is wrong
            return _read_table_general(file, pattern, form, shape)
        numbers = tuple(int(g) for g in match.groups())
        n = numbers[0]
        lines = _compiled()
        buf = np.frombuffer(data, dtype=np.uint8)
        # Rows are counted before anything their size is allocated; more lines than the
        # problem line declares (comments among them, or too many) go to the general reader.
        rows = lines.count_lines(buf, body)
        if rows > numbers[-1]:
            del buf
            return _read_table_general(file, pattern, form, shape)
        ids = np.empty((rows, shape[0]), dtype=np.int32 if n < 2**31 else np.int64)
        values = np.empty((rows, shape[1]))
        done = lines.parse_rows(buf, body, tag[0], ids, values)
        del buf  # the map cannot close while an array views it
        if done != rows:
            return _read_table_general(file, pattern, form, shape)
    if rows and (ids.min() < 0 or ids.max() >= n):
        raise EnvironmentLoadError(f"{file}: node ids must be integers in 1..{n}")
    return numbers, ids, values


def _compiled():
    """The compiled line reader, imported once numba's cache location is set."""
    from tlplan import jitcache

    jitcache.configure()
    jitcache.heal_numba_cache()
    from tlplan.env import dimacs_lines

    return dimacs_lines


class _mapped:
    """``with _mapped(file) as data``: the file's bytes, memory-mapped (``b""`` when empty)."""

    def __init__(self, file: Path):
        self.file = file

    def __enter__(self):
        check_regular(self.file, "DIMACS file", EnvironmentLoadError)  # a FIFO would block, a device never end
        try:
            self._handle = open(self.file, "rb")
        except OSError as exc:
            raise EnvironmentLoadError(f"{self.file}: cannot read ({exc.strerror or exc})") from exc
        try:
            self._map = mmap.mmap(self._handle.fileno(), 0, access=mmap.ACCESS_READ)
        except ValueError:  # an empty file cannot be mapped
            self._map = None
        except OSError as exc:
            self._handle.close()
            raise EnvironmentLoadError(f"{self.file}: cannot read ({exc.strerror or exc})") from exc
        return self._map if self._map is not None else b""

    def __exit__(self, *exc_info):
        if self._map is not None:
            try:
                self._map.close()
            except BufferError:  # an error left an array viewing the map; it closes when collected
                pass
        self._handle.close()


def _read_table_general(
    file: Path, pattern: re.Pattern, form: str, shape: tuple[int, int]
) -> tuple[tuple[int, ...], np.ndarray, np.ndarray]:
    """:func:`_read_table` for files of any layout, through :func:`numpy.loadtxt` (slower)."""
    data = _read(file)
    numbers = _problem_line(pattern, data, file, form)
    table = _numbers(data, file, n_cols=sum(shape))
    return numbers, _ids(table[:, : shape[0]], numbers[0], file), table[:, shape[0] :]


def _read(file: Path) -> bytes:
    check_regular(file, "DIMACS file", EnvironmentLoadError)
    try:
        return Path(file).read_bytes()
    except OSError as exc:
        raise EnvironmentLoadError(f"{file}: cannot read ({exc.strerror or exc})") from exc


def _problem_line(pattern: re.Pattern, data: bytes, file: Path, form: str) -> tuple[int, ...]:
    match = pattern.search(data)
    if match is None:
        raise EnvironmentLoadError(f"{file}: no problem line '{form}' (is this a DIMACS file?)")
    return tuple(int(g) for g in match.groups())


def _numbers(data: bytes, file: Path, n_cols: int) -> np.ndarray:
    """The numeric columns of the ``a``/``v`` lines (the leading letter is skipped)."""
    try:
        return np.loadtxt(
            io.BytesIO(data), comments=("c", "p"), usecols=range(1, n_cols + 1), dtype=np.float64, ndmin=2
        )
    except ValueError as exc:
        raise EnvironmentLoadError(f"{file}: malformed line ({exc})") from exc


def _ids(columns: np.ndarray, n: int, file: Path) -> np.ndarray:
    """0-based node ids from 1-based ``columns`` (integers in ``1..n``, else an error)."""
    ids = columns.astype(np.int64)
    if ids.size and (ids.min() < 1 or ids.max() > n or (columns.dtype.kind == "f" and np.any(ids != columns))):
        raise EnvironmentLoadError(f"{file}: node ids must be integers in 1..{n}")
    ids -= 1
    return ids.astype(np.int32) if n < 2**31 else ids


def _read_coordinates(file: Path, n: int) -> np.ndarray:
    (n_co,), ids, xy = _read_table(file, _PROBLEM_CO, "p aux sp co <nodes>", b"v", (1, 2))
    if n_co != n:
        raise EnvironmentLoadError(f"{file}: has {n_co} nodes, the graph has {n}")
    ids = ids[:, 0]
    seen = np.zeros(n, dtype=bool)
    seen[ids] = True
    if len(ids) != n or not seen.all():  # n ids in 0..n-1, all present: each exactly once
        raise EnvironmentLoadError(f"{file}: expected one 'v' line for each of the {n} nodes")
    bad = np.flatnonzero(~np.isfinite(xy).all(axis=1))
    if len(bad):
        line = _line_of_row(file, b"v", int(bad[0]))
        raise EnvironmentLoadError(f"{file}:{line}: node {int(ids[bad[0]]) + 1} has a coordinate that is not finite")
    pos = np.empty((n, 2))
    pos[ids] = xy
    return pos


def _line_of_row(file: Path, tag: bytes, k: int) -> int:
    """The 1-based line number of the ``k``-th ``tag`` line of ``file`` (for error messages)."""
    for i, match in enumerate(re.finditer(rb"^" + tag + rb"\s", _read(file), re.M)):
        if i == k:
            return _read(file).count(b"\n", 0, match.start()) + 1
    return 1


def load_dimacs(spec: DimacsSpec, cache: GraphCache, path: tuple = ("environment", "dimacs")) -> TransitionSystem:
    """Load a ``dimacs: {graph: X.gr, coordinates: X.co}`` spec (through the cache)."""
    graph, coordinates = spec.graph, spec.coordinates
    check_regular(graph, "file", EnvironmentLoadError)
    files = [graph]
    if coordinates is not None:
        check_regular(coordinates, "file", EnvironmentLoadError)
        files.append(coordinates)
    paths = {"source": str(graph)} | ({"coordinates": str(coordinates)} if coordinates else {})
    return cache.transition_system(cache.key("dimacs", files), lambda: read_dimacs(graph, coordinates), **paths)
