"""GraphML files, as written by osmnx (``save_graphml``) or networkx (``write_graphml``)."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from tlplan.env.cache import GraphCache
from tlplan.env.tags import TagQuery, matches
from tlplan.env.ts import TransitionSystem, csr_from_arcs, select_arcs
from tlplan.errors import EnvironmentLoadError
from tlplan.inputs import check_regular
from tlplan.specs import GraphmlSpec

if TYPE_CHECKING:  # networkx is imported where used: it costs CLI start-up otherwise
    import networkx as nx

_LATLON_CRS = {"epsg:4326", "wgs84", "wgs 84", "+proj=longlat +datum=wgs84 +no_defs"}


def load_graphml(spec: GraphmlSpec, cache: GraphCache, path: tuple = ("environment", "graphml")) -> TransitionSystem:
    """Load a ``graphml: {file: X.graphml, weight: length}`` spec (through the cache)."""
    check_regular(spec.file, "file", EnvironmentLoadError)
    key = cache.key("graphml", [spec.file], weight=spec.weight)
    return cache.transition_system(key, lambda: read_graphml(spec.file, spec.weight), source=str(spec.file))


def read_graphml(file: Path, weight: str = "length") -> TransitionSystem:
    """Read a GraphML file into a transition system.

    Parameters
    ----------
    file : Path
    weight : str
        The edge attribute holding arc lengths (must be on every edge, >= 0).

    Returns
    -------
    TransitionSystem
        ``kind="graphml"``; keys are the file's node ids (ints if they all
        look like ints); ``pos`` is ``[y, x]`` from the node attributes (for
        osmnx files ``[lat, lon]``), zeros when absent.  Parallel edges keep
        the shortest; an undirected graph gets both directions.
    """
    graph = _read(file)
    return ts_from_networkx(graph, weight, source=file, keys=_keys(list(graph.nodes)))


def ts_from_networkx(
    graph: nx.Graph, weight: str | None, source: Path | str, keys: list | None = None
) -> TransitionSystem:
    """Convert a networkx graph (e.g. one osmnx built) into a transition system.

    Edges keep what osmnx gives them: their ``geometry`` (a shapely LineString,
    or its WKT text in GraphML) as street geometry, ``length`` (metres) and
    ``travel_time`` (seconds) when every edge has them.  ``weight`` None gives
    every edge length 1; ``keys`` are the node keys (default: the graph's node
    ids as they are).
    """
    nodes = list(graph.nodes)
    index = {node: i for i, node in enumerate(nodes)}
    pos = _positions(graph, nodes, source)
    edges = list(graph.edges(data=True))
    tails = np.array([index[u] for u, _, _ in edges], dtype=np.int64)
    heads = np.array([index[v] for _, v, _ in edges], dtype=np.int64)
    lengths = np.array(
        [1.0 if weight is None else _edge_length(data, weight, u, v, source) for u, v, data in edges], dtype=np.float64
    )
    streets = _street_fields(edges, pos[tails], pos[heads])
    if not graph.is_directed():
        tails, heads, lengths = np.concatenate([tails, heads]), np.concatenate([heads, tails]), np.tile(lengths, 2)
        streets = _both_ways(streets)
    indptr, indices, weights, arcs = csr_from_arcs(len(nodes), tails, heads, lengths, with_arcs=True)
    crs = str(graph.graph.get("crs", "unknown"))
    meta = {"source": str(source), "crs": "EPSG:4326" if crs.lower() in _LATLON_CRS else crs, "weight": weight}
    return TransitionSystem(
        indptr,
        indices,
        weights,
        keys=nodes if keys is None else keys,
        pos=pos,
        kind="graphml",
        meta=meta,
        **select_arcs(streets, arcs),
    )


def _street_fields(edges: list, tail_pos: np.ndarray, head_pos: np.ndarray) -> dict[str, np.ndarray]:
    """Per-edge geometry (points between the ends, ``[y, x]``), ``length`` and ``travel_time``."""
    fields: dict[str, np.ndarray] = {}
    for name, attribute in (("arc_length_m", "length"), ("arc_time_s", "travel_time")):
        values = [_number(data.get(attribute)) for _, _, data in edges]
        if edges and all(v is not None for v in values):
            fields[name] = np.array(values, dtype=np.float64)
    between = [_interior(data.get("geometry"), t, h) for (_, _, data), t, h in zip(edges, tail_pos, head_pos)]
    if any(len(points) for points in between):
        fields["geometry_indptr"] = np.concatenate([[0], np.cumsum([len(points) for points in between])])
        fields["geometry_points"] = np.concatenate([np.reshape(points, (-1, 2)) for points in between])
    return fields


def _interior(geometry: Any, tail: np.ndarray, head: np.ndarray) -> np.ndarray:
    """The points of an edge's LineString between its ends, ``[y, x]``, oriented tail to head."""
    if isinstance(geometry, str):
        import shapely

        try:
            geometry = shapely.from_wkt(geometry)
        except shapely.errors.GEOSException:
            return np.zeros((0, 2))
    coords = getattr(geometry, "coords", None) if getattr(geometry, "geom_type", None) == "LineString" else None
    if coords is None or len(coords) < 3:
        return np.zeros((0, 2))
    points = np.asarray(coords, dtype=np.float64)[:, 1::-1]  # (x, y) -> [y, x]
    if np.sum((points[0] - head) ** 2) < np.sum((points[0] - tail) ** 2):
        points = points[::-1]
    return points[1:-1]


def _both_ways(fields: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The fields of an undirected graph's edges, then of their reverses (geometry reversed)."""
    out: dict[str, np.ndarray] = {
        name: np.tile(fields[name], 2) for name in ("arc_length_m", "arc_time_s") if name in fields
    }
    if "geometry_indptr" in fields:
        indptr, points = fields["geometry_indptr"], fields["geometry_points"]
        reversed_points = np.concatenate([points[lo:hi][::-1] for lo, hi in zip(indptr[:-1], indptr[1:])])
        out["geometry_indptr"] = np.concatenate([indptr, indptr[-1] + indptr[1:]])
        out["geometry_points"] = np.concatenate([points, reversed_points.reshape(-1, 2)])
    return out


def _number(value: Any) -> float | None:
    try:
        number = float(value)
    except (TypeError, ValueError):
        return None
    return number if math.isfinite(number) and number >= 0 else None


def feature_points(source: str, queries: list[TagQuery]) -> list[np.ndarray]:
    """For each query, the ``[y, x]`` of the nodes whose attributes match it."""
    graph = _read(Path(source))
    found: list[list[list[float]]] = [[] for _ in queries]
    for _, data in graph.nodes(data=True):
        tags = {k: str(v) for k, v in data.items()}
        for i, query in enumerate(queries):
            if matches(tags, query) and "x" in data and "y" in data:
                found[i].append([float(data["y"]), float(data["x"])])
    return [np.array(points, dtype=np.float64).reshape(-1, 2) for points in found]


def _read(file: Path) -> nx.Graph:
    import networkx as nx

    check_regular(file, "GraphML file", EnvironmentLoadError)
    try:
        return nx.read_graphml(file)
    except (ET.ParseError, nx.NetworkXError, ValueError, KeyError, TypeError) as exc:
        raise EnvironmentLoadError(f"{file}: not a readable GraphML file ({exc})") from exc
    except OSError as exc:
        raise EnvironmentLoadError(f"{file}: cannot read ({exc.strerror or exc})") from exc


def _edge_length(data: dict, weight: str, u: Any, v: Any, source: Path | str) -> float:
    if weight not in data:
        raise EnvironmentLoadError(
            f"{source}: edge ({u}, {v}) has no '{weight}' attribute (set weight: to another one)"
        )
    try:
        length = float(data[weight])
    except (TypeError, ValueError):
        raise EnvironmentLoadError(
            f"{source}: edge ({u}, {v}) has a non-numeric '{weight}': {data[weight]!r}"
        ) from None
    if not length >= 0 or length == float("inf"):
        raise EnvironmentLoadError(
            f"{source}: edge ({u}, {v}) has '{weight}' {length}; lengths must be finite and >= 0"
        )
    return length


def _keys(nodes: list) -> list:
    as_text = [str(n) for n in nodes]
    if all(t.lstrip("-").isdigit() for t in as_text):
        return [int(t) for t in as_text]
    return as_text


def _positions(graph: nx.Graph, nodes: list, source: Path | str) -> np.ndarray:
    try:
        pos = np.array(
            [[float(graph.nodes[n]["y"]), float(graph.nodes[n]["x"])] for n in nodes], dtype=np.float64
        ).reshape(-1, 2)
    except (KeyError, TypeError, ValueError):
        return np.zeros((len(nodes), 2))
    bad = np.flatnonzero(~np.isfinite(pos).all(axis=1))
    if len(bad):
        raise EnvironmentLoadError(f"{source}: node {nodes[bad[0]]}: its x or y is not a finite number")
    return pos
