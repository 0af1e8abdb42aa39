"""A search result as the JSON document ``tlplan solve`` prints.

The layout (keys in this order) is documented in ``docs/output.md``; everything
but the fields listed in :data:`TIMING_FIELDS` is byte-identical run after run.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from tlplan.env.ts import TransitionSystem
from tlplan.search.task import SearchResult

#: ``stats`` fields that measure time (and memory) and so differ between runs.
TIMING_FIELDS = ("runtime_s", "precompute_s", "load_s", "automaton_s", "jit_s", "peak_rss_mb")


def json_key(key: Any) -> Any:
    """An environment node key as JSON: tuples become lists, numpy ints plain ints."""
    if isinstance(key, tuple):
        return [json_key(k) for k in key]
    if isinstance(key, np.integer):
        return int(key)
    return key


def json_pos(ts: TransitionSystem, i: int) -> list:
    row = ts.pos[i]
    return [int(v) if ts.kind == "grid" else float(v) for v in row]


def arc_length(ts: TransitionSystem, x: int, y: int) -> float:
    """Length of the arc ``x -> y`` (0 for waiting); ``inf`` if there is none."""
    if x == y:
        return 0.0
    heads, lengths = ts.neighbours(x)
    hit = np.flatnonzero(heads == y)
    return float(lengths[hit].min()) if len(hit) else math.inf


def sorted_letter(props) -> list[str]:
    return sorted(props)


def route_summary(ts: TransitionSystem, trajectory: list[int]) -> dict:
    """What the arc weights are and the route's length (m) and travel time (s), on maps that know them."""
    if ts.arc_length_m is None:
        return {}
    arcs = [ts.arc_index(i, j) for i, j in zip(trajectory[:-1], trajectory[1:]) if i != j]
    time_s = None if ts.arc_time_s is None else round(float(ts.arc_time_s[arcs].sum()), 3)
    return {
        "weight": ts.meta.get("weight", "length"),
        "length_m": round(float(ts.arc_length_m[arcs].sum()), 3),
        "travel_time_s": time_s,
    }


def describe_path(planning, result: SearchResult) -> dict:
    """Trajectory, relaxations used, words and the cost split of a found path."""
    ts, pa = planning.ts, planning.pa
    trajectory: list[int] = []
    relaxations, visits, spec_word, robot_word = [], [], [], []
    travel = penalty = 0.0
    for step in result.path:
        edge = pa.edges[step.edge]
        if not step.epsilon:
            if trajectory:
                travel += arc_length(ts, trajectory[-1], step.node)
            trajectory.append(step.node)
            robot_letter = ts.label_of(step.node)
            robot_word.append(sorted_letter(robot_letter))
        else:
            robot_letter = frozenset()
        spec_word.append(sorted_letter(pa.spec_letter(step.edge, robot_letter)))
        penalty += edge.weight
        if pa.states[edge.src][1] != pa.states[edge.dst][1] and (not visits or visits[-1] != len(trajectory) - 1):
            visits.append(len(trajectory) - 1)  # the task's automaton moved on here
        if edge.rule_name is not None:
            relaxations.append(
                {
                    "step": len(trajectory) - 1,
                    "node": json_key(ts.keys[step.node]),
                    "rule": edge.rule_name,
                    "cost": float(edge.weight),
                }
            )
    lam = planning.task.lam
    route = route_summary(ts, trajectory)
    return {
        "cost": {"total": travel + lam * penalty, "travel": travel, "penalty": penalty},
        **({"route": route} if route else {}),
        "trajectory": [{"node": json_key(ts.keys[i]), "pos": json_pos(ts, i)} for i in trajectory],
        "relaxations": relaxations,
        "visits": [
            {"step": i, "node": json_key(ts.keys[trajectory[i]]), "propositions": robot_word[i]} for i in visits
        ],
        "spec_word": spec_word,
        "robot_word": robot_word,
    }


def solution_document(
    planning, result: SearchResult, heuristic: str, engine: str, gamma: float | None, peak_rss_mb: float | None = None
) -> dict:
    """The whole JSON document of one ``tlplan solve`` run."""
    status = _status(result)
    doc: dict[str, Any] = {
        "problem": planning.problem.name,
        "status": status,
        "heuristic": heuristic,
        "engine": engine,
        "gamma": gamma,
        "lambda": planning.task.lam,
    }
    if result.status == "limit":
        doc["limit"] = result.limit
    if result.status == "found":
        doc.update(describe_path(planning, result))
    else:
        doc.update({"cost": None, "trajectory": [], "relaxations": [], "visits": [], "spec_word": [], "robot_word": []})
    if planning.ts.snapping:
        doc["snapping"] = planning.ts.snapping
    doc["stats"] = _stats(planning, result, peak_rss_mb)
    return doc


def _status(result: SearchResult) -> str:
    if result.status == "found":
        return "optimal" if result.extra.get("optimal") else "feasible"
    return result.status


def _stats(planning, result: SearchResult, peak_rss_mb: float | None) -> dict:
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
    if peak_rss_mb is not None:
        stats["peak_rss_mb"] = round(peak_rss_mb, 1)
    return stats


#: A list or object whose one-line form fits in this many characters stays on one line.
INLINE_WIDTH = 100


def dumps(doc: Any) -> str:
    """Serialise a document deterministically: fixed key order, no NaN, indented by 2,
    with every list or object that fits on one line kept on one line (so a
    trajectory is one entry per line).

    >>> print(dumps({"cost": {"total": 3.0}, "trajectory": [[0, 0], [0, 1]]}), end="")
    {"cost": {"total": 3.0}, "trajectory": [[0, 0], [0, 1]]}
    """
    return _dumps(doc, 0) + "\n"


def _dumps(value: Any, depth: int) -> str:
    flat = json.dumps(value, allow_nan=False)
    if len(flat) + 2 * depth <= INLINE_WIDTH or not isinstance(value, (dict, list)) or not value:
        return flat
    pad, inner = "  " * depth, "  " * (depth + 1)
    if isinstance(value, dict):
        items = [f"{inner}{json.dumps(k)}: {_dumps(v, depth + 1)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + f"\n{pad}}}"
    items = [f"{inner}{_dumps(v, depth + 1)}" for v in value]
    return "[\n" + ",\n".join(items) + f"\n{pad}]"
