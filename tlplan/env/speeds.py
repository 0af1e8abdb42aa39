"""Free-flow travel times of street arcs, by osmnx's rules (``osmnx.routing.add_edge_speeds``).

A way's ``maxspeed`` tag gives its speed (km/h; ``mph`` converted, ``50|30``
per-lane values averaged, implicit values such as ``DE:urban`` looked up);
arcs without one get the mean speed of their highway type over the graph,
or the user's speed for that type; a type with no speed at all gets the
fallback, else the mean over all types.  osmnx computes this itself here: the
arcs are handed to it as a small graph.

A simplified arc stands for a chain of segments, possibly of several ways;
as in ``osmnx.simplify_graph`` its ``highway`` is the first of their distinct
values (here in the order of travel, so the result is deterministic) and its
``maxspeed`` the mean of their distinct values.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from tlplan.errors import EnvironmentLoadError


def chain_travel_times(
    lengths: np.ndarray,
    segment_tags: Sequence[Mapping[str, str]],
    chain_indptr: np.ndarray,
    speeds: Mapping[str, float] | None = None,
    fallback_speed: float | None = None,
) -> np.ndarray:
    """Travel time in seconds of each arc (a chain of segments).

    Parameters
    ----------
    lengths : ndarray, shape (m,)
        Arc lengths in metres.
    segment_tags : sequence of mappings
        The tags of the way of each segment, all chains concatenated in order.
    chain_indptr : ndarray, shape (m + 1,)
        Arc ``e``'s segments are ``segment_tags[chain_indptr[e]:chain_indptr[e + 1]]``.
    speeds : mapping, optional
        km/h per highway type, for arcs without ``maxspeed`` (osmnx's ``hwy_speeds``).
    fallback_speed : float, optional
        km/h for highway types with no speed at all (osmnx's ``fallback``).

    Raises
    ------
    EnvironmentLoadError
        No arc has a usable ``maxspeed`` and neither ``speeds`` nor
        ``fallback_speed`` gives one.
    """
    highway, maxspeed = [], []
    bounds = chain_indptr.tolist()
    for lo, hi in zip(bounds[:-1], bounds[1:]):
        chain = segment_tags[lo:hi]
        highway.append(_collapse([t.get("highway") for t in chain]))
        maxspeed.append(_collapse([t.get("maxspeed") for t in chain]))
    speed_kph = edge_speeds(highway, maxspeed, speeds, fallback_speed)
    # osmnx.routing.add_edge_travel_times, to the last bit: km over km per second.
    return (np.asarray(lengths, dtype=np.float64) / 1000) / (speed_kph / (60 * 60))


def edge_speeds(
    highway: list,
    maxspeed: list,
    speeds: Mapping[str, float] | None = None,
    fallback_speed: float | None = None,
) -> np.ndarray:
    """km/h of each edge given its ``highway`` and ``maxspeed`` values, as osmnx imputes them."""
    import networkx as nx
    import osmnx  # lazy: importing osmnx costs a second

    graph = nx.MultiDiGraph(crs="epsg:4326")
    graph.add_nodes_from(range(len(highway) + 1), x=0.0, y=0.0)
    for e, (hwy, limit) in enumerate(zip(highway, maxspeed)):
        data = {"highway": hwy if hwy is not None else "unclassified"}
        if limit is not None:
            data["maxspeed"] = limit
        graph.add_edge(e, e + 1, key=0, **data)
    if not graph.number_of_edges():
        return np.zeros(0)
    try:
        osmnx.add_edge_speeds(graph, hwy_speeds=dict(speeds) if speeds else None, fallback=fallback_speed)
    except ValueError as exc:
        raise EnvironmentLoadError(
            f"no street has a usable maxspeed tag; give speeds: {{highway type: km/h}} or fallback_speed: ({exc})"
        ) from exc
    speed = np.array([graph.edges[e, e + 1, 0]["speed_kph"] for e in range(len(highway))], dtype=np.float64)
    # A "maxspeed=0" (or a type imputed from one) would make the arc take forever: use the mean instead.
    usable = np.isfinite(speed) & (speed > 0)
    speed[~usable] = speed[usable].mean() if usable.any() else np.nan
    return speed


def _collapse(values: list) -> object:
    """osmnx's merge of an attribute along a chain: one value, or the list of distinct ones."""
    distinct = list(dict.fromkeys(v for v in values if v is not None))
    if not distinct:
        return None
    return distinct[0] if len(distinct) == 1 else distinct
