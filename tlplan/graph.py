"""Planning on a networkx graph a user already has (``tlplan.plan_on_graph``).

osmnx graphs work as they come: a ``MultiDiGraph`` whose parallel edges are
reduced to the shortest, node attributes ``x``/``y`` as coordinates and the
graph's ``crs``.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Collection, Hashable, Iterable, Mapping
from typing import TYPE_CHECKING, Any

from tlplan.errors import ProblemError
from tlplan.plan import Plan
from tlplan.schema import format_path

if TYPE_CHECKING:
    import networkx as nx

    from tlplan.env.ts import TransitionSystem
    from tlplan.search.limits import Limits

__all__ = ["TaskWarning", "plan_on_graph"]

#: What ``labels`` may be: proposition -> nodes, or the name of a node attribute.
Labels = Mapping[str, Iterable[Hashable]] | str


class TaskWarning(UserWarning):
    """A task that cannot mean what it says (a proposition that holds nowhere, an unused rule...)."""


def plan_on_graph(
    graph: nx.DiGraph,
    formula: str,
    *,
    labels: Labels,
    start: Hashable,
    relaxations: Iterable[Any] | Mapping[str, Any] = (),
    weight: str | None = "length",
    lam: float | None = None,
    heuristic: str | None = None,
    engine: str | None = None,
    gamma: float | None = None,
    limits: Limits | None = None,
    name: str = "graph",
) -> Plan:
    """Plan a temporal-logic task on a networkx graph.

    Parameters
    ----------
    graph : networkx.DiGraph or MultiDiGraph (or an undirected Graph: both directions)
        Edge lengths are the ``weight`` attribute; of parallel edges the
        shortest counts.  Node attributes ``x`` and ``y``, when every node has
        them, are the coordinates (``graph.graph["crs"]`` says which; osmnx
        graphs are in ``epsg:4326``, so :meth:`Plan.to_geojson` works).
    formula : str
        A co-safe LTL formula over propositions, e.g. ``"F (a & F b)"``.
    labels : dict or str
        ``{proposition: [node, ...]}``, or the name of a node attribute whose
        value at a node is a proposition or a collection of them.
    start : node
        Where the robot starts (a node of ``graph``).
    relaxations : iterable or dict, optional
        Rules as ``"a->b:5"`` (substitution), ``"a->~:12"`` (deletion),
        ``"~->b:3"`` (insertion), :class:`tlplan.relax.wfse.Rule` or
        ``{"from", "to", "cost"}`` mappings; or ``{"wfse": {...}}``.
    weight : str or None
        The edge attribute holding lengths (>= 0, on every edge); None makes
        every edge length 1.
    lam, heuristic, engine, gamma, limits
        As for :func:`tlplan.solve`.
    name : str
        The plan's ``problem`` name.

    Returns
    -------
    Plan
        ``Plan.nodes`` are the graph's own node ids.

    Raises
    ------
    ProblemError
        A bad formula, rule, start or label (``labels.a[0]: node 7 is not in the graph``).
    EnvironmentLoadError
        An edge without a usable length.
    """
    from tlplan.api import search
    from tlplan.planner import build
    from tlplan.problem import task_problem

    ts = graph_ts(graph, weight)
    label_nodes = _label_nodes(graph, labels)
    problem = task_problem(
        formula,
        relaxations=_relaxation_spec(relaxations),
        lam=lam,
        gamma=gamma,
        heuristic=heuristic,
        name=name,
        labels={prop: list(nodes) for prop, nodes in label_nodes.items()},
        warn_unused=not isinstance(labels, str),  # an attribute labels every node it has, used or not
    )
    for warning in problem.warnings:
        warnings.warn(warning, TaskWarning, stacklevel=2)
    ts = dataclasses.replace(ts, start=_index(ts, start, ("start",)), labels=_label_indices(ts, label_nodes))
    return search(build(problem, ts=ts), heuristic=heuristic, engine=engine, gamma=gamma, limits=limits)


def graph_ts(graph: nx.DiGraph, weight: str | None) -> TransitionSystem:
    """The transition system of ``graph`` (no labels, start 0), node ids kept as they are."""
    import networkx as nx

    from tlplan.env.graphml import ts_from_networkx

    if not isinstance(graph, nx.Graph):
        raise TypeError(f"expected a networkx graph, got {type(graph).__name__}")
    return ts_from_networkx(graph, weight, source="the graph")


def _label_nodes(graph: nx.DiGraph, labels: Labels) -> dict[str, list]:
    """``labels`` as proposition -> list of nodes."""
    if isinstance(labels, str):
        found: dict[str, list] = {}
        for node, value in graph.nodes(data=labels):
            for prop in _props(value, node, labels):
                found.setdefault(prop, []).append(node)
        if not found:
            raise ProblemError(f"labels: no node has the attribute {labels!r}", path=("labels",))
        return found
    if not isinstance(labels, Mapping):
        raise ProblemError(
            f"labels: expected {{proposition: [node, ...]}} or a node attribute name, got {labels!r}", path=("labels",)
        )
    out = {}
    for prop, nodes in labels.items():
        if not isinstance(prop, str):
            raise ProblemError(f"labels: a proposition is a string, got {prop!r}", path=("labels",))
        single = not isinstance(nodes, (list, set, frozenset, tuple)) or (isinstance(nodes, tuple) and nodes in graph)
        out[prop] = [nodes] if single else list(nodes)
    return out


def _props(value: Any, node: Hashable, attribute: str) -> Collection[str]:
    if value is None:
        return ()
    if isinstance(value, str):
        return (value,)
    if isinstance(value, Iterable) and all(isinstance(v, str) for v in value):
        return tuple(value)
    raise ProblemError(
        f"labels: node {node!r} has {attribute}={value!r}; expected a proposition or a list of them", path=("labels",)
    )


def _label_indices(ts: TransitionSystem, label_nodes: dict[str, list]):
    import numpy as np

    return {
        prop: np.unique(np.array([_index(ts, n, ("labels", prop, i)) for i, n in enumerate(nodes)], dtype=np.int32))
        for prop, nodes in label_nodes.items()
    }


def _index(ts: TransitionSystem, node: Hashable, path: tuple) -> int:
    try:
        return ts.index_of(node)
    except (KeyError, TypeError):
        raise ProblemError(f"{format_path(path)}: node {node!r} is not in the graph", path=path) from None


def _relaxation_spec(relaxations: Iterable[Any] | Mapping[str, Any]) -> Any:
    """Rules in any accepted spelling as the rule dicts of a problem file."""
    from tlplan.relax.wfse import Rule, parse_rule

    if isinstance(relaxations, Mapping):
        return dict(relaxations)
    rules = []
    for rule in relaxations:
        if isinstance(rule, str):
            rule = parse_rule(rule)
        if isinstance(rule, Rule):
            rule = {"from": rule.from_prop, "to": rule.to_prop, "cost": rule.cost}
        rules.append(rule)
    return rules or None
