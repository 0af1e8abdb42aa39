"""Labels and the start node: from the ``labels:``, ``random_labels:`` and ``start:`` keys.

A node reference (:data:`tlplan.specs.NodeRef`) is a cell ``(row, col)`` on
grids, a node id on graphs, or a :class:`~tlplan.specs.PointRef` (the nearest
node) on maps; a label entry may also be a :class:`~tlplan.specs.TagRef`: the
features of the map's source file that match its query, each snapped to its
nearest node.  The problem layer has checked the shapes; what is checked here
needs the map (cells inside the grid and free, ids in the graph, points in
degrees on a lat/lon map, enough free nodes for random labels).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, cast

import numpy as np

from tlplan.env.cache import GraphCache
from tlplan.env.graphs import great_circle
from tlplan.env.grid import check_cell
from tlplan.env.ts import TransitionSystem
from tlplan.errors import ProblemError
from tlplan.specs import Cell, LabelRef, NodeId, NodeRef, PointRef, RandomLabelsSpec, TagQuery, TagRef

#: ``reader(source_file, queries) -> one (k, 2) array of feature positions per query``.
FeatureReader = Callable[[str, list[TagQuery]], list[np.ndarray]]


#: Snapping farther than this many metres warns (``environment.max_snap_m`` overrides it).
MAX_SNAP_M = 250.0


class LabelWarning(UserWarning):
    """A label that ends up on no node (e.g. a tag query that matches nothing)."""


class SnapWarning(LabelWarning):
    """A point or feature far from the nearest node of the map (farther than ``max_snap_m``)."""


class NodeResolver:
    """Turns node references of a problem into node indices of ``ts``.

    Parameters
    ----------
    ts : TransitionSystem
    feature_reader : FeatureReader, optional
        How to find tagged features in ``ts.meta["source"]``; maps without one
        refuse tag queries.
    cache : GraphCache, optional
        Where matched feature positions are cached.
    """

    def __init__(
        self,
        ts: TransitionSystem,
        feature_reader: FeatureReader | None = None,
        cache: GraphCache | None = None,
        max_snap_m: float = MAX_SNAP_M,
    ):
        self.ts = ts
        self.feature_reader = feature_reader
        self.cache = cache
        self.max_snap_m = max_snap_m
        #: Metres from each snapped point to its node, by the key path of its reference (maps in lat/lon).
        self.snap_distances: dict[tuple, np.ndarray] = {}
        self._tree: Any = None  # a scipy cKDTree, built (and scipy.spatial imported) on first use

    def node(self, value: NodeRef, path: tuple) -> int:
        """The index of one node reference (a cell, an id or a :class:`PointRef`)."""
        if isinstance(value, PointRef):
            return int(self.snap(np.array([self._point(value.point, path + ("point",))]), path)[0])
        if self.ts.kind == "grid":
            return self._cell(cast(Cell, value), path)
        return self._node_id(cast(NodeId, value), path)

    def tagged(self, queries: list[TagQuery], path: tuple, query_paths: list[tuple] | None = None) -> list[np.ndarray]:
        """For each tag query, the nodes nearest to its matching features (snap distances
        recorded under ``query_paths[i]``, else ``path``)."""
        source = self.ts.meta.get("source")
        if self.feature_reader is None or source is None:
            raise ProblemError(f"tag queries need an OSM or GraphML map, not a {self.ts.kind} environment", path=path)
        points = [self._cached_features(source, query) for query in queries]
        missing = [i for i, p in enumerate(points) if p is None]
        if missing:
            found = self.feature_reader(source, [queries[i] for i in missing])
            for i, pts in zip(missing, found):
                points[i] = pts
                self._store_features(source, queries[i], pts)
        found_points = cast(list[np.ndarray], points)  # every missing entry was filled in above
        return [self.snap(pts, where) for pts, where in zip(found_points, query_paths or [path] * len(points))]

    def snap(self, points: np.ndarray, path: tuple) -> np.ndarray:
        """:meth:`nearest`, recording each point's snap distance under ``path`` and warning
        (:class:`SnapWarning`) about those farther than ``max_snap_m``."""
        if not len(points):
            return np.zeros(0, dtype=np.int64)
        nodes = self.nearest(points, path)
        if self.ts.meta.get("crs") == "EPSG:4326":
            near = self.ts.pos[nodes]
            metres = great_circle(points[:, 0], points[:, 1], near[:, 0], near[:, 1])
            self.snap_distances[path] = np.concatenate([self.snap_distances.get(path, np.zeros(0)), metres])
            far = np.flatnonzero(metres > self.max_snap_m)
            if len(far):
                warnings.warn(_far_message(points, metres, far, self.max_snap_m, path), SnapWarning, stacklevel=3)
        return nodes

    def nearest(self, points: np.ndarray, path: tuple) -> np.ndarray:
        """Index of the node nearest to each ``[lat, lon]`` (or ``[y, x]``) point."""
        if self.ts.kind == "grid":
            raise ProblemError("point: is for maps; on a grid give a cell [row, col]", path=path)
        if self._tree is None:
            from scipy.spatial import cKDTree

            self._tree = cKDTree(self._embed(self.ts.pos))
        _, idx = self._tree.query(self._embed(points))
        return np.asarray(idx, dtype=np.int64)

    def _embed(self, pos: np.ndarray) -> np.ndarray:
        # Nearest on the sphere = nearest chord between unit vectors; planar maps stay planar.
        if self.ts.meta.get("crs") != "EPSG:4326":
            return pos
        lat, lon = np.radians(pos[:, 0]), np.radians(pos[:, 1])
        return np.column_stack([np.cos(lat) * np.cos(lon), np.cos(lat) * np.sin(lon), np.sin(lat)])

    def _point(self, value: tuple[float, float], path: tuple) -> list[float]:
        if self.ts.meta.get("crs") == "EPSG:4326" and not (-90 <= value[0] <= 90 and -180 <= value[1] <= 180):
            raise ProblemError(f"point {list(value)} is not a [lat, lon] in degrees", path=path)
        return [float(value[0]), float(value[1])]

    def _cell(self, value: Cell, path: tuple) -> int:
        cell = check_cell(value, tuple(self.ts.meta["shape"]), path)
        try:
            return self.ts.index_of(cell)
        except KeyError:
            raise ProblemError(f"cell [{cell[0]}, {cell[1]}] is an obstacle", path=path) from None

    def _node_id(self, value: NodeId, path: tuple) -> int:
        # YAML may hand over 123 for a graph whose ids are strings, or "123" for int ids.
        candidates: list[int | str] = [value, str(value)] if isinstance(value, int) else [value]
        if isinstance(value, str) and value.lstrip("-").isdigit():
            candidates.append(int(value))
        for key in candidates:
            try:
                return self.ts.index_of(key)
            except KeyError:
                continue
        hint = " (use {point: [lat, lon]} to snap to the nearest node)" if self.ts.kind in ("osm", "graphml") else ""
        raise ProblemError(f"node {value!r} is not in the graph{hint}", path=path)

    def _feature_key(self, cache: GraphCache, source: str, query: TagQuery) -> str:
        return cache.key("features", [Path(source)], query=query, kind=self.ts.kind)

    def _cached_features(self, source: str, query: TagQuery) -> np.ndarray | None:
        if self.cache is None:
            return None
        entry = self.cache.load(self._feature_key(self.cache, source, query))
        return None if entry is None or "points" not in entry else entry["points"]

    def _store_features(self, source: str, query: TagQuery, points: np.ndarray) -> None:
        if self.cache is not None:
            self.cache.store(
                self._feature_key(self.cache, source, query), {"points": np.asarray(points, dtype=np.float64)}
            )


def _far_message(points: np.ndarray, metres: np.ndarray, far: np.ndarray, limit: float, path: tuple) -> str:
    where = ".".join(map(str, path))
    worst = far[np.argmax(metres[far])]
    point = f"[{points[worst, 0]:.6g}, {points[worst, 1]:.6g}]"
    if len(points) == 1:
        return (
            f"{where}: {point} is {_distance(metres[worst])} from the nearest node of the map (max_snap_m: {limit:g})"
        )
    return (
        f"{where}: {len(far)} of {len(points)} features are farther than {limit:g} m from the nearest node "
        f"of the map (farthest {_distance(metres[worst])}, at {point})"
    )


def _distance(metres: float) -> str:
    return f"{metres / 1000:.1f} km" if metres >= 1000 else f"{metres:.0f} m"


def snap_summary(resolver: NodeResolver, ts: TransitionSystem, labels_path: tuple, start_path: tuple) -> dict:
    """How far points and features were moved onto nodes, for the ``snapping`` section of the JSON.

    ``{"max_snap_m": ..., "start": {"snap_distance_m": d}, "labels": {prop: {"features": k,
    "nodes": n, "snap_distance_m": {"mean": ..., "max": ...}, "beyond_max": f}}}``; only snapped
    references appear (a start or label given as a node id is not snapped).
    """
    summary: dict[str, Any] = {"max_snap_m": resolver.max_snap_m}
    if start_path in resolver.snap_distances:
        summary["start"] = {"snap_distance_m": round(float(resolver.snap_distances[start_path][0]), 2)}
    by_prop: dict[str, list[np.ndarray]] = {}
    for path, metres in resolver.snap_distances.items():
        if path[: len(labels_path)] == labels_path and len(path) > len(labels_path):
            by_prop.setdefault(path[len(labels_path)], []).append(metres)
    labels = {}
    for prop in sorted(by_prop):
        metres = np.concatenate(by_prop[prop])
        labels[prop] = {
            "features": len(metres),
            "nodes": len(ts.labels.get(prop, ())),
            "snap_distance_m": {"mean": round(float(metres.mean()), 2), "max": round(float(metres.max()), 2)},
            "beyond_max": int(np.sum(metres > resolver.max_snap_m)),
        }
    if labels:
        summary["labels"] = labels
    return summary


def resolve_labels(
    resolver: NodeResolver, labels: Mapping[str, Sequence[LabelRef]], path: tuple
) -> dict[str, np.ndarray]:
    """The labels as proposition -> sorted node indices.

    All tag queries are resolved together, so a map file is read at most once.
    """
    parts: dict[str, list[np.ndarray]] = {prop: [] for prop in labels}
    queries: list[tuple[str, tuple, TagQuery]] = []
    for prop, entries in labels.items():
        for i, entry in enumerate(entries):
            where = path + (prop, i)
            if isinstance(entry, TagRef):
                queries.append((prop, where, entry.tags))
            else:
                parts[prop].append(np.array([resolver.node(entry, where)], dtype=np.int64))
    if queries:
        found = resolver.tagged([q for _, _, q in queries], path, [where for _, where, _ in queries])
        for (prop, where, query), nodes in zip(queries, found):
            if len(nodes) == 0:
                warnings.warn(
                    f"{'.'.join(map(str, where))}: no feature matches tags {query}", LabelWarning, stacklevel=2
                )
            parts[prop].append(nodes)
    return {prop: _sorted_nodes(chunks) for prop, chunks in parts.items()}


def random_labels(
    ts: TransitionSystem, spec: RandomLabelsSpec, labels: dict[str, np.ndarray], path: tuple
) -> dict[str, np.ndarray]:
    """Add the labels of ``random_labels: {seed, counts, exclude_start}``.

    Each proposition (in sorted order) gets a count (an int, or drawn
    uniformly from an inclusive ``(min, max)``) of distinct nodes drawn
    uniformly from the free nodes: those carrying no label yet and, unless
    ``exclude_start`` is False, not the start.  Deterministic from ``seed``.
    """
    rng = np.random.default_rng(spec.seed)
    taken = np.zeros(ts.n_nodes, dtype=bool)
    for nodes in labels.values():
        taken[nodes] = True
    if spec.exclude_start:
        taken[ts.start] = True
    result = dict(labels)
    for prop in sorted(spec.counts):
        count = _draw_count(rng, spec.counts[prop])
        free = np.flatnonzero(~taken)
        if count > len(free):
            raise ProblemError(
                f"cannot place {count} '{prop}' labels: only {len(free)} free nodes left", path=path + ("counts", prop)
            )
        chosen = rng.choice(free, size=count, replace=False)
        taken[chosen] = True
        result[prop] = _sorted_nodes([result.get(prop, np.zeros(0, dtype=np.int64)), chosen])
    return result


def _draw_count(rng: np.random.Generator, count: int | tuple[int, int]) -> int:
    if isinstance(count, tuple):
        low, high = count
        return int(rng.integers(low, high + 1))
    return count


def _sorted_nodes(chunks: list[np.ndarray]) -> np.ndarray:
    if not chunks:
        return np.zeros(0, dtype=np.int32)
    return np.unique(np.concatenate(chunks)).astype(np.int32)
