"""Environments: grids, OpenStreetMap extracts, GraphML and DIMACS graphs.

Every loader returns a :class:`~tlplan.env.ts.TransitionSystem`;
:func:`load_environment` builds the environment of a problem (its typed
:class:`~tlplan.specs.EnvironmentSpec`).
"""

from __future__ import annotations

import dataclasses
import importlib
from collections.abc import Callable
from pathlib import Path

from tlplan.env.cache import GraphCache
from tlplan.env.labels import (
    MAX_SNAP_M,
    FeatureReader,
    LabelWarning,
    NodeResolver,
    SnapWarning,
    random_labels,
    resolve_labels,
    snap_summary,
)
from tlplan.env.ts import TransitionSystem, structure_problem
from tlplan.errors import EnvironmentLoadError
from tlplan.specs import EnvironmentSpec, MapSpec

__all__ = ["LabelWarning", "SnapWarning", "TransitionSystem", "load_environment"]

_PATH = ("environment",)


def load_environment(spec: EnvironmentSpec, cache_dir: Path | None = None, use_cache: bool = True) -> TransitionSystem:
    """Build the labelled transition system of a problem's environment.

    Parameters
    ----------
    spec : EnvironmentSpec
        The typed ``environment:`` of a problem (:attr:`tlplan.problem.Problem.environment`,
        see :mod:`tlplan.specs` and ``docs/environments.md``).
    cache_dir : Path, optional
        Where converted graphs are cached; default ``$XDG_CACHE_HOME/tlplan``.
    use_cache : bool
        False reads every file from its source and stores nothing (``tlplan verify``).

    Returns
    -------
    TransitionSystem
        With ``labels`` and ``start`` set.

    Raises
    ------
    ProblemError
        A reference the map does not have (a cell outside the grid or on an obstacle,
        an unknown node id, a tag query on a grid...); ``.path`` is its key path.
    EnvironmentLoadError
        A missing, corrupt or unusable map file.
    """
    cache = GraphCache(cache_dir, enabled=use_cache)
    ts = _load_map(spec.map, cache, _PATH + (spec.kind,))
    problem = structure_problem(ts)
    if problem is not None:
        raise EnvironmentLoadError(f"{ts.meta.get('source', spec.kind)}: {problem}")
    max_snap_m = MAX_SNAP_M if spec.max_snap_m is None else spec.max_snap_m
    resolver = NodeResolver(ts, _feature_readers().get(spec.kind), cache, max_snap_m)
    # The loaded graph is never changed (a cache may hand the same one out again): the
    # labelled transition system is a new one sharing its arrays.
    ts = dataclasses.replace(ts, start=resolver.node(spec.start, _PATH + ("start",)))
    labels = resolve_labels(resolver, spec.labels, _PATH + ("labels",))
    if spec.random_labels is not None:
        labels = random_labels(ts, spec.random_labels, labels, _PATH + ("random_labels",))
    ts = dataclasses.replace(ts, labels=labels)
    if ts.meta.get("crs") == "EPSG:4326":
        ts = dataclasses.replace(ts, snapping=snap_summary(resolver, ts, _PATH + ("labels",), _PATH + ("start",)))
    return ts


def _load_map(spec: MapSpec, cache: GraphCache, path: tuple) -> TransitionSystem:
    """The unlabelled transition system of the map (a grid needs no cache)."""
    if spec.kind == "grid":
        return _loader("grid", "load_grid")(spec, path)
    return _loader(spec.kind, f"load_{spec.kind}")(spec, cache, path)


def _feature_readers() -> dict[str, FeatureReader]:
    return {"osm": _loader("osm", "feature_points"), "graphml": _loader("graphml", "feature_points")}


def _loader(module: str, name: str) -> Callable:
    """``tlplan.env.<module>.<name>``, imported when called: a grid problem never loads pyosmium."""

    def call(*args, **kwargs):
        return getattr(importlib.import_module(f"tlplan.env.{module}"), name)(*args, **kwargs)

    return call
