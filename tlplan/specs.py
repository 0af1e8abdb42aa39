"""Typed environment specs: what a validated ``environment:`` mapping says.

:mod:`tlplan.problem` builds them from the mapping it has validated (every
shape, type and default settled there, file names joined to the problem's
folder); the loaders of :mod:`tlplan.env` read them and check only what needs
the map: cells inside the grid and off obstacles, files present and readable,
node ids in the graph, points snapping to nodes.  This module imports nothing
but the standard library and :mod:`tlplan.settings`.

>>> from pathlib import Path
>>> spec = EnvironmentSpec(map=GridSpec(size=(3, 3)), start=(0, 0), labels={"a": ((2, 2),)})
>>> spec.kind, spec.map.connectivity, spec.random_labels is None
('grid', 4, True)
>>> EnvironmentSpec(map=DimacsSpec(graph=Path("town.gr")), start=1, labels={"a": (PointRef((3.0, 4.0)),)}).kind
'dimacs'
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

from tlplan.settings import ARC_WEIGHTS, DEFAULT_NETWORK_TYPE

__all__ = [
    "Cell",
    "NodeId",
    "PointRef",
    "TagQuery",
    "TagRef",
    "NodeRef",
    "LabelRef",
    "GridSpec",
    "OsmSpec",
    "GraphmlSpec",
    "DimacsSpec",
    "MapSpec",
    "RandomLabelsSpec",
    "EnvironmentSpec",
]

#: A grid cell ``(row, col)``.
Cell = tuple[int, int]
#: A node id of a graph file (an OSM id, a GraphML or DIMACS id).
NodeId = int | str
#: A tag query ``{key: value}``: a value is a string, a list of strings or True (osmnx's
#: ``features_from_*`` semantics, :mod:`tlplan.env.tags`).
TagQuery = dict[str, str | list[str] | bool]


@dataclass(frozen=True)
class PointRef:
    """The node nearest to a point, ``{point: [lat, lon]}`` (``[y, x]`` on a planar map).

    Attributes
    ----------
    point : tuple of float
        The two coordinates as written (integers stay integers in messages).
    """

    point: tuple[float, float]


@dataclass(frozen=True)
class TagRef:
    """The nodes nearest to the map's features that match a tag query, ``{tags: {amenity: fuel}}``.

    Attributes
    ----------
    tags : TagQuery
        The query as written (its values are also what the feature cache is keyed by).
    """

    tags: TagQuery


#: A start or label node: a cell on grids, a node id on graphs, or the node nearest to a point.
NodeRef = Cell | NodeId | PointRef
#: A label entry: a node reference, or a tag query (OSM and GraphML maps).
LabelRef = NodeRef | TagRef


@dataclass(frozen=True)
class GridSpec:
    """An occupancy grid, ``grid: {size: [rows, cols], ...}``.

    Attributes
    ----------
    size : tuple of int
        ``(rows, cols)``, both >= 1.
    connectivity : {4, 8}
        Moves to the 4 or the 8 neighbours.
    obstacles : tuple of Cell
        Blocked cells.
    obstacle_rects : tuple of (r0, c0, r1, c1)
        Blocked rectangles, corners inclusive, ``r0 <= r1`` and ``c0 <= c1``.
    """

    kind: ClassVar[str] = "grid"
    size: tuple[int, int]
    connectivity: int = 4
    obstacles: tuple[Cell, ...] = ()
    obstacle_rects: tuple[tuple[int, int, int, int], ...] = ()


@dataclass(frozen=True)
class OsmSpec:
    """An OpenStreetMap street network, ``osm: {file: X.osm.pbf}`` or ``osm: {place: NAME}``.

    Attributes
    ----------
    file : Path or None
        A local extract (``.osm``, ``.osm.bz2``, ``.osm.pbf``); exactly one of ``file`` and ``place``.
    place : str or None
        A place name osmnx downloads.
    network_type : str
        One of :data:`tlplan.settings.NETWORK_TYPES`.
    weight : str
        One of :data:`tlplan.settings.ARC_WEIGHTS`: metres or seconds at free-flow speed.
    speeds : mapping of str to float, optional
        km/h per highway type for streets without ``maxspeed`` (each > 0).
    fallback_speed : float, optional
        km/h for highway types without any speed (> 0).
    """

    kind: ClassVar[str] = "osm"
    file: Path | None = None
    place: str | None = None
    network_type: str = DEFAULT_NETWORK_TYPE
    weight: str = ARC_WEIGHTS[0]
    speeds: Mapping[str, float] | None = None
    fallback_speed: float | None = None


@dataclass(frozen=True)
class GraphmlSpec:
    """A GraphML file (osmnx's ``save_graphml``, networkx's ``write_graphml``), ``graphml: {file: X}``.

    Attributes
    ----------
    file : Path
    weight : str
        The edge attribute holding arc lengths.
    """

    kind: ClassVar[str] = "graphml"
    file: Path
    weight: str = "length"


@dataclass(frozen=True)
class DimacsSpec:
    """A 9th DIMACS challenge graph, ``dimacs: {graph: X.gr, coordinates: X.co}``.

    Attributes
    ----------
    graph : Path
        The ``.gr`` arcs.
    coordinates : Path or None
        The ``.co`` node coordinates.
    """

    kind: ClassVar[str] = "dimacs"
    graph: Path
    coordinates: Path | None = None


#: The map of an environment: exactly one of these.
MapSpec = GridSpec | OsmSpec | GraphmlSpec | DimacsSpec


@dataclass(frozen=True)
class RandomLabelsSpec:
    """Labels drawn at random, ``random_labels: {seed: N, counts: {...}}``.

    Attributes
    ----------
    counts : mapping of str to int or (int, int)
        Nodes per proposition: a count, or an inclusive ``(min, max)`` range to draw it from.
    seed : int
    exclude_start : bool
        False lets labels fall on the start node.
    """

    counts: Mapping[str, int | tuple[int, int]]
    seed: int = 0
    exclude_start: bool = True


@dataclass(frozen=True)
class EnvironmentSpec:
    """A problem's ``environment:``, validated and typed (see ``docs/environments.md``).

    Attributes
    ----------
    map : MapSpec
        The grid or graph.
    start : NodeRef
        The start node.
    labels : mapping of str to tuple of LabelRef
        Proposition -> where it holds (a single entry in the file becomes a one-entry tuple).
    random_labels : RandomLabelsSpec or None
    max_snap_m : float or None
        Snapping farther than this warns (None: :data:`tlplan.env.labels.MAX_SNAP_M`); maps only.
    """

    map: MapSpec
    start: NodeRef
    labels: Mapping[str, tuple[LabelRef, ...]] = field(default_factory=dict)
    random_labels: RandomLabelsSpec | None = None
    max_snap_m: float | None = None

    @property
    def kind(self) -> str:
        """``"grid"``, ``"osm"``, ``"graphml"`` or ``"dimacs"`` (:data:`tlplan.settings.ENV_KINDS`)."""
        return self.map.kind
