"""Environments: grids, OpenStreetMap extracts, GraphML and DIMACS graphs.

Every loader returns a :class:`~tlplan.env.ts.TransitionSystem`;
:func:`load_environment` reads the ``environment:`` mapping of a problem file.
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
    resolve_start,
    snap_summary,
)
from tlplan.env.spec import require_mapping
from tlplan.env.ts import TransitionSystem, structure_problem
from tlplan.errors import EnvironmentLoadError, ProblemError
from tlplan.settings import ENV_KINDS as KINDS

__all__ = ["LabelWarning", "SnapWarning", "TransitionSystem", "load_environment"]

_PATH = ("environment",)


def load_environment(
    spec: dict, base_dir: Path, cache_dir: Path | None = None, use_cache: bool = True
) -> TransitionSystem:
    """Build the labelled transition system of a problem's ``environment:`` mapping.

    Parameters
    ----------
    spec : dict
        Exactly one of ``grid``, ``osm``, ``graphml``, ``dimacs``; ``labels``,
        optional ``random_labels``, ``start`` and ``max_snap_m`` (see ``docs/environments.md``).
    base_dir : Path
        Relative file names are relative to it (the problem file's folder).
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
        A semantic mistake in ``spec``; ``.path`` is its key path.
    EnvironmentLoadError
        A missing, corrupt or unusable map file.
    """
    spec = require_mapping(spec, _PATH)
    kinds = [k for k in KINDS if k in spec]
    if len(kinds) != 1:
        found = ", ".join(kinds) or "none"
        raise ProblemError(f"give exactly one of {', '.join(KINDS)} (found: {found})", path=_PATH)
    kind = kinds[0]
    cache = GraphCache(cache_dir, enabled=use_cache)
    options = require_mapping(spec[kind], _PATH + (kind,))
    ts = _loaders()[kind](options, Path(base_dir), cache, _PATH + (kind,))
    problem = structure_problem(ts)
    if problem is not None:
        raise EnvironmentLoadError(f"{ts.meta.get('source', kind)}: {problem}")
    max_snap_m = spec.get("max_snap_m", MAX_SNAP_M)
    resolver = NodeResolver(ts, _feature_readers().get(kind), cache, max_snap_m)
    # The loaded graph is never changed (a cache may hand the same one out again): the
    # labelled transition system is a new one sharing its arrays.
    start = resolve_start(resolver, spec.get("start"), _PATH + ("start",))
    ts = dataclasses.replace(ts, start=start)
    labels = resolve_labels(resolver, spec.get("labels"), _PATH + ("labels",))
    if spec.get("random_labels") is not None:
        labels = random_labels(ts, spec["random_labels"], labels, _PATH + ("random_labels",))
    ts = dataclasses.replace(ts, labels=labels)
    if ts.meta.get("crs") == "EPSG:4326":
        ts = dataclasses.replace(ts, snapping=snap_summary(resolver, ts, _PATH + ("labels",), _PATH + ("start",)))
    return ts


def _loaders() -> dict[str, Callable[..., TransitionSystem]]:
    def grid(options, base_dir, cache, path):
        return _loader("grid", "load_grid")(options, path)

    return {
        "grid": grid,
        "osm": _loader("osm", "load_osm"),
        "graphml": _loader("graphml", "load_graphml"),
        "dimacs": _loader("dimacs", "load_dimacs"),
    }


def _feature_readers() -> dict[str, FeatureReader]:
    return {"osm": _loader("osm", "feature_points"), "graphml": _loader("graphml", "feature_points")}


def _loader(module: str, name: str) -> Callable:
    """``tlplan.env.<module>.<name>``, imported when called: a grid problem never loads pyosmium."""

    def call(*args, **kwargs):
        return getattr(importlib.import_module(f"tlplan.env.{module}"), name)(*args, **kwargs)

    return call
