"""GraphML files, as written by osmnx (``save_graphml``) or networkx (``write_graphml``)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from tlplan.env.cache import GraphCache
from tlplan.env.spec import resolve_file
from tlplan.env.tags import TagQuery, matches
from tlplan.env.ts import TransitionSystem, csr_from_arcs
from tlplan.errors import EnvironmentLoadError, ProblemError

if TYPE_CHECKING:  # networkx is imported where used: it costs CLI start-up otherwise
    import networkx as nx

_LATLON_CRS = {"epsg:4326", "wgs84", "wgs 84", "+proj=longlat +datum=wgs84 +no_defs"}


def load_graphml(
    spec: dict, base_dir: Path, cache: GraphCache, path: tuple = ("environment", "graphml")
) -> TransitionSystem:
    """Load a ``graphml: {file: X.graphml, weight: length}`` mapping (through the cache)."""
    file = resolve_file(spec.get("file"), base_dir, path + ("file",))
    weight = spec.get("weight", "length")
    if not isinstance(weight, str) or not weight:
        raise ProblemError(f"weight must name an edge attribute, got {weight!r}", path=path + ("weight",))
    key = cache.key("graphml", [file], weight=weight)
    return cache.transition_system(key, lambda: read_graphml(file, weight), source=str(file))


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
    return ts_from_networkx(_read(file), weight, source=file)


def ts_from_networkx(graph: nx.Graph, weight: str, source: Path | str) -> TransitionSystem:
    """Convert a networkx graph (e.g. one osmnx built) into a transition system."""
    nodes = list(graph.nodes)
    index = {node: i for i, node in enumerate(nodes)}
    tails, heads, lengths = [], [], []
    for u, v, data in graph.edges(data=True):
        tails.append(index[u])
        heads.append(index[v])
        lengths.append(_edge_length(data, weight, u, v, source))
    tails, heads, lengths = np.array(tails, dtype=np.int64), np.array(heads, dtype=np.int64), np.array(lengths)
    if not graph.is_directed():
        tails, heads, lengths = np.concatenate([tails, heads]), np.concatenate([heads, tails]), np.tile(lengths, 2)
    indptr, indices, weights = csr_from_arcs(len(nodes), tails, heads, lengths)
    crs = str(graph.graph.get("crs", "unknown"))
    meta = {"source": str(source), "crs": "EPSG:4326" if crs.lower() in _LATLON_CRS else crs, "weight": weight}
    return TransitionSystem(
        indptr, indices, weights, keys=_keys(nodes), pos=_positions(graph, nodes), kind="graphml", meta=meta
    )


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


def _positions(graph: nx.Graph, nodes: list) -> np.ndarray:
    try:
        return np.array(
            [[float(graph.nodes[n]["y"]), float(graph.nodes[n]["x"])] for n in nodes], dtype=np.float64
        ).reshape(-1, 2)
    except (KeyError, TypeError, ValueError):
        return np.zeros((len(nodes), 2))
