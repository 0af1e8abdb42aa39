"""A plan on a road map as GeoJSON (RFC 7946), for QGIS or geojson.io.

One FeatureCollection: the trajectory (a LineString ``[lon, lat]`` along the
streets: every trajectory node and, between them, the street geometry of each
arc, so its geodesic length is the route's length), the start, every labelled
node (a Point with its propositions) and every relaxation (a Point with the
rule and its cost).  Each feature's ``kind`` property says which.  Features of
OpenStreetMap data carry its attribution (ODbL).
"""

from __future__ import annotations

from pathlib import Path

from tlplan.env.ts import TransitionSystem
from tlplan.errors import SolutionError, TlplanError
from tlplan.plan import json_key
from tlplan.report.output import emit
from tlplan.report.solution import dumps

#: The attribution the ODbL asks for wherever OpenStreetMap data is shown.
OSM_ATTRIBUTION = "© OpenStreetMap contributors (ODbL)"


def attribution(ts: TransitionSystem) -> str | None:
    """The data attribution a map needs (OpenStreetMap's), or ``None``."""
    return OSM_ATTRIBUTION if ts.kind == "osm" else None


class GeoJSONError(TlplanError):
    """GeoJSON asked for an environment without geographic coordinates."""


def check_geographic(ts: TransitionSystem) -> None:
    """Raise :class:`GeoJSONError` unless the nodes have WGS84 latitude/longitude."""
    if ts.kind not in ("osm", "graphml") or ts.meta.get("crs") != "EPSG:4326":
        crs = ts.meta.get("crs", "unknown")
        raise GeoJSONError(
            f"--geojson needs an OSM map or a GraphML graph in latitude/longitude; "
            f"this {ts.kind} environment has no geographic coordinates (crs: {crs})"
        )


def lon_lat(ts: TransitionSystem, i: int) -> list[float]:
    """Node ``i`` as a GeoJSON position ``[lon, lat]`` (``pos`` is ``[lat, lon]``)."""
    lat, lon = ts.pos[i]
    return [float(lon), float(lat)]


def trajectory_indices(ts, doc: dict) -> list[int]:
    """The environment node indices of a plan's trajectory.

    Raises
    ------
    SolutionError
        When a trajectory node is not in the environment (the plan is for another problem).
    """
    indices = []
    for i, entry in enumerate(doc.get("trajectory") or []):
        node = entry.get("node") if isinstance(entry, dict) else None
        key = tuple(node) if isinstance(node, list) else node
        try:
            indices.append(ts.index_of(key))
        except (KeyError, TypeError):
            raise SolutionError(
                f"trajectory[{i}]: node {node!r} is not in the environment (is the plan for this problem?)"
            ) from None
    return indices


def relaxation_indices(doc: dict, steps: list[int]) -> list[int]:
    """The node index of each relaxation of a plan (``steps`` from :func:`trajectory_indices`).

    Raises
    ------
    SolutionError
        When a relaxation's ``step`` is not a trajectory index.
    """
    indices = []
    for j, relaxation in enumerate(doc.get("relaxations") or []):
        step = relaxation.get("step") if isinstance(relaxation, dict) else None
        if not isinstance(step, int) or not 0 <= step < len(steps):
            raise SolutionError(f"relaxations[{j}]: step {step!r} is not a trajectory index")
        indices.append(steps[step])
    return indices


def feature_collection(planning, doc: dict) -> dict:
    """The GeoJSON FeatureCollection of a ``tlplan solve`` document."""
    ts = planning.ts
    check_geographic(ts)
    steps = trajectory_indices(ts, doc)
    features = []
    if len(steps) >= 2:
        features.append(
            _feature(
                "LineString",
                [[float(lon), float(lat)] for lat, lon in ts.path_points(steps)],
                kind="trajectory",
                problem=doc.get("problem"),
                status=doc.get("status"),
                heuristic=doc.get("heuristic"),
                cost=doc.get("cost"),
                **({"route": doc["route"]} if doc.get("route") else {}),
            )
        )
    features.append(_feature("Point", lon_lat(ts, ts.start), kind="start", node=json_key(ts.keys[ts.start])))
    for i, props in sorted(_labelled_nodes(ts).items()):
        features.append(
            _feature("Point", lon_lat(ts, i), kind="label", node=json_key(ts.keys[i]), propositions=sorted(props))
        )
    for relaxation, i in zip(doc.get("relaxations") or [], relaxation_indices(doc, steps)):
        features.append(_feature("Point", lon_lat(ts, i), kind="relaxation", **relaxation))
    credit = attribution(ts)
    if credit is not None:
        for feature in features:
            feature["properties"]["attribution"] = credit
    return {"type": "FeatureCollection", "features": features}


def write_geojson(planning, doc: dict, path: str | Path) -> None:
    """Write :func:`feature_collection` to ``path`` atomically (``-``: stdout).

    Raises
    ------
    GeoJSONError
        For a grid or DIMACS problem (or a GraphML graph in projected coordinates).
    """
    emit(dumps(feature_collection(planning, doc)), path)


def _labelled_nodes(ts: TransitionSystem) -> dict[int, set[str]]:
    nodes: dict[int, set[str]] = {}
    for prop, where in ts.labels.items():
        for i in where:
            nodes.setdefault(int(i), set()).add(prop)
    return nodes


def _feature(geometry: str, coordinates: list, **properties) -> dict:
    return {"type": "Feature", "geometry": {"type": geometry, "coordinates": coordinates}, "properties": properties}
