"""A plan: what one search found, as a typed value (``tlplan.Plan``).

:meth:`Plan.to_dict` is the JSON document ``tlplan solve`` prints (keys in
the order of ``docs/output.md``) and :meth:`Plan.from_dict` reads one back, so
a plan survives a round trip through a file:

>>> doc = {"problem": "p", "status": "infeasible", "heuristic": "zero", "engine": "kernel",
...        "gamma": None, "lambda": 1.0, "cost": None, "trajectory": [], "relaxations": [],
...        "visits": [], "spec_word": [], "robot_word": [], "stats": {"expanded": 3}}
>>> plan = Plan.from_dict(doc)
>>> plan.found, plan.to_dict() == doc
(False, True)
"""

from __future__ import annotations

import numbers
from collections.abc import Hashable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tlplan.errors import SolutionError

if TYPE_CHECKING:  # the plan module stays light: numpy and the pipeline are imported where used
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from tlplan.env.ts import TransitionSystem
    from tlplan.planner import Planning
    from tlplan.problem import Problem
    from tlplan.search.task import SearchResult

__all__ = ["Cost", "Plan", "Relaxation", "Verdict", "Visit"]

#: Statuses of a plan; the first two carry a trajectory.
STATUSES = ("optimal", "feasible", "infeasible", "limit")


@dataclass(frozen=True)
class Cost:
    """``total = travel + lambda * penalty``."""

    total: float
    travel: float
    penalty: float


@dataclass(frozen=True)
class Relaxation:
    """One use of a relaxation rule: at trajectory index ``step`` (node ``node``), rule ``rule``."""

    step: int
    node: Hashable
    rule: str
    cost: float


@dataclass(frozen=True)
class Visit:
    """A trajectory index ``step`` (node ``node``) where the task's automaton moved on,
    with the propositions the robot found there."""

    step: int
    node: Hashable
    propositions: tuple[str, ...]


@dataclass
class Plan:
    """The result of :func:`tlplan.solve` or :func:`tlplan.plan_on_graph`.

    Attributes
    ----------
    problem : str
        The problem's name.
    status : str
        ``"optimal"``, ``"feasible"`` (a plan the heuristic does not prove
        least), ``"infeasible"`` or ``"limit"`` (then ``limit`` says which:
        ``"time"``, ``"expanded"`` or ``"memory"``).
    heuristic, engine : str
        What searched.
    gamma : float or None
        The paper heuristic's scale, else None.
    lam : float
        The weight of the relaxation penalty (``"lambda"`` in the document).
    cost : Cost or None
        None without a plan.
    nodes : list
        The trajectory as the environment's own node ids (``(row, col)``
        cells on grids, a graph's node ids as they are, tuples included).
    positions : list of tuple
        Each node's coordinates (``(row, col)``, ``(lat, lon)`` on maps, the
        graph's ``(y, x)``).
    relaxations : list of Relaxation
    visits : list of Visit
        Where the task progressed (numbered on figures).
    spec_word, robot_word : list of tuple of str
        What the specification read and the trajectory's labels, one sorted
        letter per entry.
    stats : dict
        Search effort and timings (``docs/output.md``).
    limit : str or None
    route : dict or None
        On maps that know them: what the arc weights are and the route's
        ``length_m`` and ``travel_time_s``.
    snapping : dict or None
        On maps: how far the start and labels given as points or tags were
        moved onto nodes.
    """

    problem: str
    status: str
    heuristic: str
    engine: str
    gamma: float | None
    lam: float
    cost: Cost | None
    nodes: list = field(default_factory=list)
    positions: list = field(default_factory=list)
    relaxations: list[Relaxation] = field(default_factory=list)
    visits: list[Visit] = field(default_factory=list)
    spec_word: list[tuple[str, ...]] = field(default_factory=list)
    robot_word: list[tuple[str, ...]] = field(default_factory=list)
    stats: dict = field(default_factory=dict)
    limit: str | None = None
    route: dict | None = None
    snapping: dict | None = None
    #: The built problem this plan was found on (None for a plan read from a document).
    _planning: Planning | None = field(default=None, repr=False, compare=False)

    @property
    def found(self) -> bool:
        """Whether there is a trajectory (status ``optimal`` or ``feasible``)."""
        return self.status in STATUSES[:2]

    # -- the JSON document -------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """The ``tlplan solve`` JSON document of this plan (``docs/output.md``)."""
        doc: dict[str, Any] = {
            "problem": self.problem,
            "status": self.status,
            "heuristic": self.heuristic,
            "engine": self.engine,
            "gamma": self.gamma,
            "lambda": self.lam,
        }
        if self.limit is not None:
            doc["limit"] = self.limit
        doc["cost"] = None if self.cost is None else vars(self.cost).copy()
        if self.route is not None:
            doc["route"] = self.route
        doc["trajectory"] = [{"node": json_key(n), "pos": list(p)} for n, p in zip(self.nodes, self.positions)]
        doc["relaxations"] = [
            {"step": r.step, "node": json_key(r.node), "rule": r.rule, "cost": r.cost} for r in self.relaxations
        ]
        doc["visits"] = [
            {"step": v.step, "node": json_key(v.node), "propositions": list(v.propositions)} for v in self.visits
        ]
        doc["spec_word"] = [list(letter) for letter in self.spec_word]
        doc["robot_word"] = [list(letter) for letter in self.robot_word]
        if self.snapping:
            doc["snapping"] = self.snapping
        doc["stats"] = self.stats
        return doc

    @classmethod
    def from_dict(cls, doc: Mapping[str, Any]) -> Plan:
        """Read a ``tlplan solve`` document back (node lists become tuples).

        Raises
        ------
        SolutionError
            When ``doc`` is not shaped like a ``tlplan solve`` document.
        """
        try:
            cost = doc["cost"]
            trajectory = doc["trajectory"]
            return cls(
                problem=doc["problem"],
                status=doc["status"],
                heuristic=doc["heuristic"],
                engine=doc["engine"],
                gamma=doc["gamma"],
                lam=doc["lambda"],
                cost=None if cost is None else Cost(cost["total"], cost["travel"], cost["penalty"]),
                nodes=[node_id(entry["node"]) for entry in trajectory],
                positions=[tuple(entry["pos"]) for entry in trajectory],
                relaxations=[
                    Relaxation(r["step"], node_id(r["node"]), r["rule"], r["cost"]) for r in doc["relaxations"]
                ],
                visits=[Visit(v["step"], node_id(v["node"]), tuple(v["propositions"])) for v in doc.get("visits", [])],
                spec_word=[tuple(letter) for letter in doc["spec_word"]],
                robot_word=[tuple(letter) for letter in doc["robot_word"]],
                stats=dict(doc["stats"]),
                limit=doc.get("limit"),
                route=doc.get("route"),
                snapping=doc.get("snapping"),
            )
        except (KeyError, TypeError, ValueError) as err:
            raise SolutionError(f"not a `tlplan solve` document ({type(err).__name__}: {err})") from None

    # -- renderings --------------------------------------------------------

    def to_geojson(self, problem: Problem | str | Path | None = None, *, cache_dir: Path | None = None) -> dict:
        """The plan on its map as a GeoJSON FeatureCollection (``tlplan solve --geojson``).

        ``problem`` is needed only for a plan read with :meth:`from_dict`.

        Raises
        ------
        GeoJSONError
            For an environment without latitude/longitude (grids, DIMACS).
        """
        from tlplan.report.geojson import feature_collection

        return feature_collection(self._planning_for(problem, cache_dir), self.to_dict())

    def plot(
        self,
        ax: Axes | None = None,
        problem: Problem | str | Path | None = None,
        *,
        extent: str = "route",
        cache_dir: Path | None = None,
    ) -> Figure:
        """Draw the plan on its grid or map, as ``tlplan plot`` does, into ``ax`` (or a
        new :class:`~matplotlib.figure.Figure`, made without pyplot) and return the figure.

        ``extent`` is ``"route"`` (zoom to the route) or ``"map"``; ``problem`` is
        needed only for a plan read with :meth:`from_dict`.  Save it with
        ``fig.savefig("plan.png")``; in a notebook the returned figure shows.
        """
        from tlplan.report.plot import plot_solution

        return plot_solution(self._planning_for(problem, cache_dir), self.to_dict(), ax=ax, extent=extent)

    def _planning_for(self, problem, cache_dir) -> Planning:
        if problem is not None:
            from tlplan.api import as_problem
            from tlplan.planner import build

            return build(as_problem(problem), cache_dir)
        if self._planning is None:
            raise SolutionError("this plan was read from a document: pass the problem it was solved for")
        return self._planning

    # -- from a search -----------------------------------------------------

    @classmethod
    def from_search(
        cls, planning: Planning, result: SearchResult, engine: str, peak_rss_mb: float | None = None
    ) -> Plan:
        """The plan of one search of a built problem (what ``tlplan solve`` prints); ``engine``
        is the engine asked for (``stats["engine"]`` says which ran, e.g. ``auto``'s choice)."""
        plan = cls(
            problem=planning.problem.name,
            status=_status(result),
            heuristic=result.extra["heuristic"],
            engine=engine,
            gamma=result.extra.get("gamma"),
            lam=planning.task.lam,
            cost=None,
            stats=_stats(planning, result, peak_rss_mb),
            limit=result.limit if result.status == "limit" else None,
            snapping=planning.ts.snapping or None,
        )
        if result.status == "found":
            _describe_path(plan, planning, result)
        plan._planning = planning
        return plan


def json_key(key: Any) -> Any:
    """A node id as JSON: tuples become lists, numpy integers plain ints."""
    if isinstance(key, tuple):
        return [json_key(k) for k in key]
    if isinstance(key, numbers.Integral) and not isinstance(key, bool):
        return int(key)
    return key


def node_id(value: Any) -> Any:
    """A node id read from JSON: lists become tuples (grid cells, tuple ids)."""
    return tuple(node_id(v) for v in value) if isinstance(value, list) else value


def json_pos(ts: TransitionSystem, i: int) -> tuple:
    """Node ``i``'s coordinates: ints on grids, floats elsewhere."""
    convert = int if ts.kind == "grid" else float
    return tuple(convert(v) for v in ts.pos[i])


def _describe_path(plan: Plan, planning: Planning, result: SearchResult) -> None:
    """Trajectory, relaxations used, words and the cost split of a found path."""
    ts, pa = planning.ts, planning.pa
    trajectory: list[int] = []
    travel = penalty = 0.0
    for step in result.path:
        edge = pa.edges[step.edge]
        if not step.epsilon:
            if trajectory:
                travel += ts.arc_length(trajectory[-1], step.node)
            trajectory.append(step.node)
            robot_letter = ts.label_of(step.node)
            plan.robot_word.append(tuple(sorted(robot_letter)))
        else:
            robot_letter = frozenset()
        plan.spec_word.append(tuple(sorted(pa.spec_letter(step.edge, robot_letter))))
        penalty += edge.weight
        here = len(trajectory) - 1
        if pa.states[edge.src][1] != pa.states[edge.dst][1] and (not plan.visits or plan.visits[-1].step != here):
            # the task's automaton moved on here
            plan.visits.append(Visit(here, ts.keys[step.node], plan.robot_word[here]))
        if edge.rule_name is not None:
            node = ts.keys[step.node]
            plan.relaxations.append(Relaxation(len(trajectory) - 1, node, edge.rule_name, float(edge.weight)))
    plan.cost = Cost(travel + plan.lam * penalty, travel, penalty)
    plan.route = _route_summary(ts, trajectory)
    plan.nodes = [ts.keys[i] for i in trajectory]
    plan.positions = [json_pos(ts, i) for i in trajectory]


def _route_summary(ts: TransitionSystem, trajectory: list[int]) -> dict | None:
    """What the arc weights are and the route's length (m) and travel time (s), on maps that know them."""
    if ts.arc_length_m is None:
        return None
    arcs = [ts.arc_index(i, j) for i, j in zip(trajectory[:-1], trajectory[1:]) if i != j]
    time_s = None if ts.arc_time_s is None else round(float(ts.arc_time_s[arcs].sum()), 3)
    return {
        "weight": ts.meta.get("weight", "length"),
        "length_m": round(float(ts.arc_length_m[arcs].sum()), 3),
        "travel_time_s": time_s,
    }


def _status(result: SearchResult) -> str:
    if result.status == "found":
        return "optimal" if result.extra.get("optimal") else "feasible"
    return result.status


def _stats(planning: Planning, result: SearchResult, peak_rss_mb: float | None) -> dict:
    ts, pa = planning.ts, planning.pa
    stats = {
        "expanded": int(result.expanded),
        "pushed": int(result.pushed),
        "runtime_s": round(result.runtime_s, 6),
        "precompute_s": round(result.precompute_s, 6),
        "load_s": round(planning.load_s, 6),
        "automaton_s": round(planning.automaton_s, 6),
        "jit_s": round(result.extra.get("jit_s", 0.0), 6),
        "engine": result.extra.get("engine"),
        "automaton": {
            "dfa_states": planning.dfa.n_states,
            "pa_states": pa.n_states,
            "pa_edges": len(pa.edges),
        },
        "solution_space": {
            "nodes": ts.n_nodes * pa.n_states,
            "edges": (ts.n_arcs + ts.n_nodes) * len(pa.edges),
        },
    }
    if "bound_rounds" in result.extra:  # the heuristic's distances were bounded (docs/heuristics.md)
        stats["bound"] = {k: result.extra[k] for k in ("bound_rounds", "bound", "radii")}
    if peak_rss_mb is not None:
        stats["peak_rss_mb"] = round(peak_rss_mb, 1)
    return stats


@dataclass(frozen=True)
class Verdict:
    """What :func:`tlplan.verify` says of a plan; true when the plan is valid."""

    valid: bool
    reason: str | None = None

    def __bool__(self) -> bool:
        return self.valid

    def __str__(self) -> str:
        return "valid" if self.valid else f"invalid: {self.reason}"
