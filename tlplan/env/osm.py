"""OpenStreetMap street networks: local extracts (``.osm``, ``.osm.bz2``, ``.osm.pbf``) or a place name.

Extracts are read with pyosmium, one reader for all three formats, so the
XML and PBF forms of an extract give the same graph.  The graph is built the
way osmnx builds it, without its per-edge Python objects:

1. ways with a ``highway`` tag pass osmnx's own network filter for the
   network type (its Overpass QL filter string, parsed into conditions);
2. consecutive way nodes give edges with great-circle lengths, in both
   directions unless the way is one-way (``oneway=yes|true|1|-1|reverse``,
   ``junction=roundabout``); walking networks are fully bidirectional;
3. **the largest strongly connected component is kept** (osmnx keeps the
   largest *weakly* connected one; the planner wants every node reachable
   from every start);
4. the topology is simplified with osmnx's endpoint rules: interior nodes of
   chains disappear and chain lengths add up; each arc keeps its chain's
   coordinates (street geometry) and gets osmnx's free-flow travel time.

osmnx itself is imported lazily (it takes over a second) and only for the
network filter, the speeds (:mod:`tlplan.env.speeds`) and downloading places.
"""

from __future__ import annotations

import contextlib
import importlib.metadata
import re
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import osmium

from tlplan.env.cache import GraphCache
from tlplan.env.graphs import great_circle, largest_strong_component, strong_part
from tlplan.env.speeds import chain_travel_times
from tlplan.env.tags import TagQuery, Tags, matches, query_keys
from tlplan.env.ts import TransitionSystem, csr_from_arcs, select_arcs
from tlplan.errors import EnvironmentLoadError, ProblemError
from tlplan.inputs import check_regular
from tlplan.specs import OsmSpec

if TYPE_CHECKING:
    from osmium.osm.types import OSMEntity

#: Seconds before an unanswered OpenStreetMap request counts as offline.
REQUEST_TIMEOUT = 10
# osmnx's values of the oneway tag (see osmnx.graph._add_paths).
_ONEWAY = {"yes", "true", "1", "-1", "reverse", "T", "F"}
_REVERSED = {"-1", "reverse", "T"}
_CONDITION = re.compile(r'\["([^"]+)"(?:(=|!=|~|!~)"([^"]*)")?\]')


def load_osm(spec: OsmSpec, cache: GraphCache, path: tuple = ("environment", "osm")) -> TransitionSystem:
    """Load an ``osm:`` spec: a local extract or a place downloaded (through the cache)."""
    network_type, weight, speeds, fallback_speed = spec.network_type, spec.weight, spec.speeds, spec.fallback_speed
    if spec.file is None:
        assert spec.place is not None  # the problem layer gives exactly one of file and place
        return download_place(spec.place, network_type, cache, path + ("place",), weight, speeds, fallback_speed)
    file = spec.file
    check_regular(file, "file", EnvironmentLoadError)
    options = {"network_type": network_type, "weight": weight, "speeds": speeds, "fallback_speed": fallback_speed}
    key = cache.key("osm", [file], osmnx=importlib.metadata.version("osmnx"), **options)
    return cache.transition_system(
        key, lambda: read_osm(file, network_type, weight, speeds, fallback_speed), source=str(file)
    )


def read_osm(
    file: Path,
    network_type: str = "drive",
    weight: str = "length",
    speeds: Mapping[str, float] | None = None,
    fallback_speed: float | None = None,
) -> TransitionSystem:
    """Build the street network of an OSM extract.

    Parameters
    ----------
    file : Path
        ``.osm``, ``.osm.bz2`` or ``.osm.pbf``.
    network_type : str
        One of :data:`tlplan.settings.NETWORK_TYPES`, filtered as osmnx filters it.
    weight : str
        ``"length"`` (metres) or ``"travel_time"`` (seconds at free-flow speed,
        :mod:`tlplan.env.speeds`): what the arc weights are.
    speeds, fallback_speed
        km/h per highway type for streets without ``maxspeed``, and for types
        without any speed (osmnx's ``hwy_speeds`` and ``fallback``).

    Returns
    -------
    TransitionSystem
        ``kind="osm"``, keys are OSM node ids, ``pos`` is ``[lat, lon]``; the
        largest strongly connected component, simplified.  Every arc keeps the
        street geometry of the chain it replaced, its length in metres and
        (when speeds are known) its travel time in seconds.

    Raises
    ------
    EnvironmentLoadError
        The file is unreadable, has no streets of that type, or is clipped
        (ways reference nodes the file does not contain).
    """
    conditions = network_conditions(network_type)
    bidirectional = _bidirectional_types()
    ways = list(_highway_ways(file, lambda tags: all(_holds(c, tags) for c in conditions)))
    if not ways:
        raise EnvironmentLoadError(f"{file}: no '{network_type}' streets in this extract")
    ids, lat, lon, tails, heads, seg_way = _segments(ways, network_type in bidirectional)
    keep = largest_strong_component(len(ids), tails, heads)
    arc_in = keep[tails] & keep[heads]
    tails, heads, seg_way = tails[arc_in], heads[arc_in], seg_way[arc_in]
    lengths = great_circle(lat[tails], lon[tails], lat[heads], lon[heads])
    nodes, new_tails, new_heads, new_lengths, chain_ptr, chain = simplify(len(ids), tails, heads, lengths)
    segment_tags = [ways[w].tags for w in seg_way[chain]]
    try:
        times = chain_travel_times(new_lengths, segment_tags, chain_ptr, speeds, fallback_speed)
    except EnvironmentLoadError as exc:
        if weight == "travel_time":
            raise EnvironmentLoadError(f"{file}: {exc}") from None
        times = None  # a length-weighted map without speed data reports no travel time
    indptr, indices, weights, arcs = csr_from_arcs(
        len(nodes),
        new_tails,
        new_heads,
        times if weight == "travel_time" and times is not None else new_lengths,
        with_arcs=True,
    )
    # The nodes between an arc's ends: the heads of its chain's segments but the last.
    interior = np.ones(len(chain), dtype=bool)
    interior[chain_ptr[1:] - 1] = False
    between = heads[chain[interior]]
    streets = {
        "geometry_indptr": chain_ptr - np.arange(len(chain_ptr)),
        "geometry_points": np.column_stack([lat[between], lon[between]]),
        "arc_length_m": new_lengths,
        "arc_time_s": times,
    }
    return TransitionSystem(
        indptr,
        indices,
        weights,
        keys=np.asarray(ids[nodes], dtype=np.int64),
        pos=np.column_stack([lat[nodes], lon[nodes]]),
        kind="osm",
        meta={"source": str(file), "crs": "EPSG:4326", "network_type": network_type, "weight": weight},
        **select_arcs(streets, arcs),
    )


def network_conditions(network_type: str) -> list[tuple[str, str | None, str | None]]:
    """osmnx's network filter for ``network_type`` as ``(key, operator, value)`` conditions.

    The filter is Overpass QL, e.g. ``["highway"]["area"!~"yes"]...``; operators
    are ``None`` (key present), ``=``, ``!=``, ``~`` and ``!~`` (regular
    expressions, unanchored, as in Overpass).
    """
    from osmnx._overpass import _get_network_filter  # lazy: importing osmnx costs a second

    text = _get_network_filter(network_type)
    conditions = [(key, op or None, value if op else None) for key, op, value in _CONDITION.findall(text)]
    if not conditions or _CONDITION.sub("", text).strip():
        raise EnvironmentLoadError(f"cannot interpret osmnx's '{network_type}' filter: {text}")
    return conditions


def _holds(condition: tuple[str, str | None, str | None], tags: Tags) -> bool:
    key, op, value = condition
    actual = tags.get(key)
    if op is None:
        return actual is not None
    if op == "=":
        return actual == value
    if op == "!=":
        return actual != value
    found = actual is not None and value is not None and re.search(value, actual) is not None  # ~ has a value
    return found if op == "~" else not found


class _Way:
    """The parts of an OSM way the graph needs (osmium objects die with the iteration)."""

    __slots__ = ("tags", "refs", "lat", "lon")

    def __init__(self, way: osmium.osm.Way, tags: dict[str, str], file: Path):
        self.tags = tags
        nodes = list(way.nodes)  # one pass: each access is a call into pyosmium
        self.refs = [n.ref for n in nodes]
        locations = [n.location for n in nodes]
        if not all(loc.valid() for loc in locations):
            raise EnvironmentLoadError(
                f"{file}: way {way.id} references nodes missing from the file: the extract was clipped "
                "(re-extract with `osmium extract --strategy complete_ways`, or use a larger area)"
            )
        self.lat = [loc.lat for loc in locations]
        self.lon = [loc.lon for loc in locations]


def _highway_ways(file: Path, wanted: Callable[[dict[str, str]], bool]) -> Iterator[_Way]:
    """The highway ways whose tags are ``wanted``; only those have their nodes copied out
    (most of the read's time: the network type's filter drops, e.g., every footway first)."""
    for obj in _objects(file, osmium.filter.KeyFilter("highway")):
        if isinstance(obj, osmium.osm.Way):  # what obj.is_way() tests
            tags = dict(obj.tags)
            if wanted(tags):
                yield _Way(obj, tags, file)


def _objects(file: Path, *filters: object, areas: bool = False) -> Iterator[OSMEntity]:
    """The objects of ``file`` with node locations, turning reader failures into EnvironmentLoadError."""
    try:
        processor = osmium.FileProcessor(str(file)).with_locations()
        if areas:
            processor = processor.with_areas()
        for f in filters:
            processor = processor.with_filter(f)
        yield from processor
    except RuntimeError as exc:  # libosmium reports corrupt input as RuntimeError
        raise EnvironmentLoadError(f"{file}: not a readable OSM file ({exc})") from exc


def _segments(ways: list[_Way], bidirectional: bool):
    """Node ids/coordinates, the directed node-to-node segments of ``ways`` and the way of each."""
    refs, lat, lon, way_of, forward, backward = [], [], [], [], [], []
    for w, way in enumerate(ways):
        one_way = not bidirectional and (way.tags.get("oneway") in _ONEWAY or way.tags.get("junction") == "roundabout")
        reverse = one_way and way.tags.get("oneway") in _REVERSED
        refs += way.refs[::-1] if reverse else way.refs
        lat += way.lat[::-1] if reverse else way.lat
        lon += way.lon[::-1] if reverse else way.lon
        way_of += [w] * len(way.refs)
        forward.append(True)
        backward.append(not one_way)
    way_index = np.array(way_of, dtype=np.int64)
    ids, node = np.unique(np.array(refs, dtype=np.int64), return_inverse=True)
    node_lat, node_lon = np.zeros(len(ids)), np.zeros(len(ids))
    node_lat[node], node_lon[node] = lat, lon
    # A segment joins consecutive nodes of one way; repeated nodes (as osmnx's groupby) are skipped.
    seg = (way_index[1:] == way_index[:-1]) & (node[1:] != node[:-1])
    u, v, w = node[:-1][seg], node[1:][seg], way_index[1:][seg]
    two_way = np.array(backward)[w]
    tails = np.concatenate([u, v[two_way]])
    heads = np.concatenate([v, u[two_way]])
    return ids, node_lat, node_lon, tails, heads, np.concatenate([w, w[two_way]])


def simplify(n: int, tails: np.ndarray, heads: np.ndarray, lengths: np.ndarray):
    """Contract chains of interior nodes, as ``osmnx.simplify_graph`` does.

    A node is an endpoint (osmnx's rules) if it has a self-loop, no incoming
    or no outgoing edge, or not exactly two neighbours with degree 2 or 4
    (counting parallel edges).  Every other node is interior to a chain;
    each chain from an endpoint to the next becomes one edge whose length is
    the sum of its segments.  Nodes without edges are dropped.

    Returns
    -------
    nodes : ndarray of int64
        The kept (endpoint) nodes, ascending, as indices into ``0 .. n-1``.
    tails, heads : ndarray of int64
        The contracted edges, renumbered into ``nodes``.
    lengths : ndarray of float64
    chain_indptr, chain_segments : ndarray of int64
        The input segments each contracted edge replaced, in the order of
        travel: edge ``e``'s are ``chain_segments[chain_indptr[e]:chain_indptr[e + 1]]``
        (indices into ``tails``/``heads``).
    """
    endpoint = _endpoints(n, tails, heads)
    order = np.lexsort((lengths, heads, tails))
    out_ptr = np.searchsorted(tails[order], np.arange(n + 1))
    out_head, out_len, out_seg = heads[order].tolist(), lengths[order].tolist(), order.tolist()
    ptr, is_end = out_ptr.tolist(), endpoint.tolist()
    new_t, new_h, new_l, chain_ptr, chain = [], [], [], [0], []
    for u in np.flatnonzero(endpoint).tolist():
        for e in range(ptr[u], ptr[u + 1]):
            prev, cur, total = u, out_head[e], out_len[e]
            chain.append(out_seg[e])
            for _ in range(n):  # a chain is at most n long; the bound guards against rings
                if is_end[cur]:
                    break
                # Heads are sorted and the shortest parallel edge comes first.
                nxt = next((e2 for e2 in range(ptr[cur], ptr[cur + 1]) if out_head[e2] != prev), None)
                if nxt is None:
                    break
                prev, cur, total = cur, out_head[nxt], total + out_len[nxt]
                chain.append(out_seg[nxt])
            new_t.append(u)
            new_h.append(cur)
            new_l.append(total)
            chain_ptr.append(len(chain))
    new_tails, new_heads = np.array(new_t, dtype=np.int64), np.array(new_h, dtype=np.int64)
    kept = np.zeros(n, dtype=bool)
    kept[new_tails] = kept[new_heads] = True
    nodes = np.flatnonzero(kept)
    renumber = np.cumsum(kept) - 1
    return (
        nodes,
        renumber[new_tails],
        renumber[new_heads],
        np.array(new_l, dtype=np.float64),
        np.array(chain_ptr, dtype=np.int64),
        np.array(chain, dtype=np.int64),
    )


def _endpoints(n: int, tails: np.ndarray, heads: np.ndarray) -> np.ndarray:
    in_deg = np.bincount(heads, minlength=n)
    out_deg = np.bincount(tails, minlength=n)
    self_loop = np.zeros(n, dtype=bool)
    self_loop[tails[tails == heads]] = True
    # Distinct neighbours in either direction: unique unordered pairs, counted at both ends.
    pairs = np.unique(np.column_stack([np.minimum(tails, heads), np.maximum(tails, heads)]), axis=0)
    pairs = pairs[pairs[:, 0] != pairs[:, 1]]
    neighbours = np.bincount(pairs.ravel(), minlength=n)
    degree = in_deg + out_deg
    chain_like = (neighbours == 2) & ((degree == 2) | (degree == 4))
    return self_loop | (in_deg == 0) | (out_deg == 0) | ~chain_like


def _bidirectional_types() -> list[str]:
    import osmnx  # lazy, see the module docstring

    return list(osmnx.settings.bidirectional_network_types)


def feature_points(source: str, queries: list[TagQuery]) -> list[np.ndarray]:
    """For each tag query, the ``[lat, lon]`` of the matching features of an OSM file.

    Features are tagged nodes (at their location), areas (closed ways and
    multipolygon relations) and open ways, each at its shapely centroid in
    longitude/latitude as osmnx places them (``features_from_*(...).centroid``):
    an area's is the centroid of its surface (holes cut out), a way's the
    length-weighted middle of its line.
    """
    keys = query_keys(queries)
    found: list[list[tuple[float, float]]] = [[] for _ in queries]
    for obj in _objects(Path(source), osmium.filter.KeyFilter(*keys), areas=True):
        if isinstance(obj, osmium.osm.Relation) or (isinstance(obj, osmium.osm.Way) and obj.is_closed()):
            continue  # it comes again as an area (a multipolygon), or is not a feature (a route)
        assert not isinstance(obj, osmium.osm.Changeset)  # a map file holds none
        hits = [i for i, q in enumerate(queries) if matches(obj.tags, q)]
        if hits and (point := _feature_point(obj)) is not None:
            for i in hits:
                found[i].append(point)
    return [np.array(points, dtype=np.float64).reshape(-1, 2) for points in found]


def _feature_point(obj: osmium.osm.Node | osmium.osm.Way | osmium.osm.Area) -> tuple[float, float] | None:
    if isinstance(obj, osmium.osm.Node):
        return (obj.location.lat, obj.location.lon) if obj.location.valid() else None
    import shapely  # lazy, with osmnx (which depends on it)

    is_area = isinstance(obj, osmium.osm.Area)
    if isinstance(obj, osmium.osm.Area):
        rings = [(outer, list(obj.inner_rings(outer))) for outer in obj.outer_rings()]
        points = [_lon_lat(outer) for outer, _ in rings]
    else:
        rings, points = [], [_lon_lat(obj.nodes)]
    try:
        if is_area:
            shape = shapely.MultiPolygon([(_lon_lat(outer), [_lon_lat(i) for i in inners]) for outer, inners in rings])
        else:
            shape = shapely.LineString(points[0])
        centroid = shape.centroid
    except (ValueError, shapely.errors.GEOSException):  # too few nodes for a ring or a line
        centroid = shapely.Point()
    if centroid.is_empty:  # degenerate (all nodes at one place): their mean
        coords = [c for ring in points for c in ring]
        return (float(np.mean([c[1] for c in coords])), float(np.mean([c[0] for c in coords]))) if coords else None
    return float(centroid.y), float(centroid.x)


def _lon_lat(nodes) -> list[tuple[float, float]]:
    return [(n.location.lon, n.location.lat) for n in nodes if n.location.valid()]


def download_place(
    place: str,
    network_type: str,
    cache: GraphCache,
    path: tuple,
    weight: str = "length",
    speeds: Mapping[str, float] | None = None,
    fallback_speed: float | None = None,
) -> TransitionSystem:
    """The street network of a named place, downloaded by osmnx (with osmnx's HTTP cache).

    Speeds and travel times are osmnx's own (``add_edge_speeds``,
    ``add_edge_travel_times``); arcs keep osmnx's edge geometry.

    osmnx's cache lives in ``<cache dir>/osmnx``, so a place downloaded once
    loads offline later.  Without a network the request fails within
    :data:`REQUEST_TIMEOUT` seconds with an :class:`EnvironmentLoadError`.
    """
    if not place.strip():
        raise ProblemError(f"place must be a place name like 'Vaduz, Liechtenstein', got {place!r}", path=path)
    import osmnx
    import requests

    from tlplan.env.graphml import ts_from_networkx

    with _osmnx_settings(cache):
        try:
            graph = osmnx.graph_from_place(place, network_type=network_type, simplify=True, retain_all=False)
        except (requests.ConnectionError, requests.Timeout) as exc:
            raise EnvironmentLoadError(
                f"could not reach OpenStreetMap to download {place!r} (offline?); use `file:` with a local extract"
            ) from exc
        except (
            osmnx._errors.InsufficientResponseError,
            osmnx._errors.ResponseStatusCodeError,
            ValueError,
            TypeError,
        ) as exc:
            raise EnvironmentLoadError(
                f"OpenStreetMap has no usable '{network_type}' network for {place!r}: {exc}"
            ) from exc
        try:
            osmnx.add_edge_travel_times(
                osmnx.add_edge_speeds(graph, hwy_speeds=dict(speeds) if speeds else None, fallback=fallback_speed)
            )
        except (ValueError, KeyError) as exc:  # no maxspeed (or no highway) anywhere and no speeds given
            if weight == "travel_time":
                raise EnvironmentLoadError(f"place:{place}: {exc} (give speeds: or fallback_speed:)") from exc
    ts = strong_part(ts_from_networkx(graph, weight, source=f"place:{place}"))
    ts.kind = "osm"
    ts.meta.update(crs="EPSG:4326", network_type=network_type)
    return ts


@contextlib.contextmanager
def _osmnx_settings(cache: GraphCache) -> Iterator[None]:
    """osmnx's HTTP cache under ours and a short timeout, restored afterwards."""
    import osmnx

    names = ("use_cache", "cache_folder", "requests_timeout")
    saved = {name: getattr(osmnx.settings, name) for name in names}
    osmnx.settings.use_cache = True
    osmnx.settings.cache_folder = str(cache.directory / "osmnx")
    osmnx.settings.requests_timeout = REQUEST_TIMEOUT
    try:
        yield
    finally:
        for name, value in saved.items():
            setattr(osmnx.settings, name, value)
