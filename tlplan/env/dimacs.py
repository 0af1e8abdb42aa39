"""Graphs in the format of the 9th DIMACS implementation challenge (shortest paths).

``X.gr``: ``c`` comment lines, one ``p sp n m`` problem line and ``m`` arc lines
``a u v w`` (1-based node ids).  ``X.co``: ``p aux sp co n`` and ``v id x y``
lines.  Parsing goes through :func:`numpy.loadtxt`'s C reader, which skips the
``c``/``p`` lines as comments; a million arcs take about half a second.
"""

from __future__ import annotations

import io
import re
from pathlib import Path

import numpy as np

from tlplan.env.cache import GraphCache
from tlplan.env.spec import resolve_file
from tlplan.env.ts import TransitionSystem, csr_from_arcs
from tlplan.errors import EnvironmentLoadError

_PROBLEM_GR = re.compile(rb"^p\s+sp\s+(\d+)\s+(\d+)\s*$", re.M)
_PROBLEM_CO = re.compile(rb"^p\s+aux\s+sp\s+co\s+(\d+)\s*$", re.M)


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
    data = _read(graph)
    n, m = _problem_line(_PROBLEM_GR, data, graph, "p sp <nodes> <arcs>")
    arcs = _numbers(data, graph, n_cols=3)
    if len(arcs) != m:
        raise EnvironmentLoadError(
            f"{graph}: the problem line declares {m} arcs, the file has {len(arcs)} (truncated?)"
        )
    tails, heads = _ids(arcs[:, 0], n, graph), _ids(arcs[:, 1], n, graph)
    if np.any(arcs[:, 2] < 0) or not np.all(np.isfinite(arcs[:, 2])):
        raise EnvironmentLoadError(f"{graph}: arc lengths must be finite and >= 0")
    indptr, indices, weights = csr_from_arcs(n, tails, heads, arcs[:, 2])
    pos = np.zeros((n, 2)) if coordinates is None else _read_coordinates(coordinates, n)
    meta = {"source": str(graph), "crs": "dimacs"}
    if coordinates is not None:
        meta["coordinates"] = str(coordinates)
    return TransitionSystem(indptr, indices, weights, keys=list(range(1, n + 1)), pos=pos, kind="dimacs", meta=meta)


def write_dimacs(ts: TransitionSystem, graph: Path, coordinates: Path | None = None, comment: str = "") -> None:
    """Write ``ts`` as a ``.gr`` file (node ``i`` gets id ``i + 1``) and optionally a ``.co`` file.

    Lengths that are all integers are written as integers, as DIMACS files
    usually are; otherwise with full float precision.
    """
    tails = np.repeat(np.arange(1, ts.n_nodes + 1), np.diff(ts.indptr))
    heads = ts.indices.astype(np.int64) + 1
    header = "".join(f"c {line}\n" for line in comment.splitlines())
    _write_lines(graph, header + f"p sp {ts.n_nodes} {ts.n_arcs}\n", "a", [tails, heads, ts.weights])
    if coordinates is not None:
        ids = np.arange(1, ts.n_nodes + 1)
        _write_lines(coordinates, header + f"p aux sp co {ts.n_nodes}\n", "v", [ids, ts.pos[:, 0], ts.pos[:, 1]])


def _write_lines(file: Path, header: str, tag: str, columns: list[np.ndarray]) -> None:
    fields = [_format_column(col) for col in columns]
    with open(file, "w", encoding="ascii") as out:
        out.write(header)
        out.writelines(f"{tag} {' '.join(row)}\n" for row in zip(*fields))


def _format_column(values: np.ndarray) -> list[str]:
    values = np.asarray(values)
    if values.dtype.kind in "iu" or np.all(values == np.round(values)):
        return [str(v) for v in values.astype(np.int64).tolist()]
    return [repr(v) for v in values.tolist()]


def _read(file: Path) -> bytes:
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


def _ids(column: np.ndarray, n: int, file: Path) -> np.ndarray:
    ids = column.astype(np.int64)
    if len(ids) and (ids.min() < 1 or ids.max() > n or np.any(ids != column)):
        raise EnvironmentLoadError(f"{file}: node ids must be integers in 1..{n}")
    return ids - 1


def _read_coordinates(file: Path, n: int) -> np.ndarray:
    data = _read(file)
    (n_co,) = _problem_line(_PROBLEM_CO, data, file, "p aux sp co <nodes>")
    if n_co != n:
        raise EnvironmentLoadError(f"{file}: has {n_co} nodes, the graph has {n}")
    rows = _numbers(data, file, n_cols=3)
    ids = _ids(rows[:, 0], n, file)
    if len(np.unique(ids)) != n:
        raise EnvironmentLoadError(f"{file}: expected one 'v' line for each of the {n} nodes")
    pos = np.empty((n, 2))
    pos[ids] = rows[:, 1:]
    return pos


def load_dimacs(
    spec: dict, base_dir: Path, cache: GraphCache, path: tuple = ("environment", "dimacs")
) -> TransitionSystem:
    """Load a ``dimacs: {graph: X.gr, coordinates: X.co}`` mapping (through the cache)."""
    graph = resolve_file(spec.get("graph"), base_dir, path + ("graph",))
    coordinates = spec.get("coordinates")
    files = [graph]
    if coordinates is not None:
        coordinates = resolve_file(coordinates, base_dir, path + ("coordinates",))
        files.append(coordinates)
    paths = {"source": str(graph)} | ({"coordinates": str(coordinates)} if coordinates else {})
    return cache.transition_system(cache.key("dimacs", files), lambda: read_dimacs(graph, coordinates), **paths)
