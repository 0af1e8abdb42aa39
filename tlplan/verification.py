"""Independent re-checking of a plan (``tlplan verify``).

Nothing here uses the search or the relaxed product automaton: a plan is
checked against the transition system, the relaxation rules (through the
WFSE) and the DFA of the formula, and its costs are recomputed from the rule
and arc weights.  :func:`check_document` first checks the type of every field
it reads (a malformed plan is a :class:`~tlplan.errors.SolutionError` with the
key path, exit 2); :func:`verify_plan` then reports the first lie (exit 1).
"""

from __future__ import annotations

import math

from tlplan.env.ts import TransitionSystem
from tlplan.errors import ProblemError, SolutionError
from tlplan.logic.dfa import DFA
from tlplan.relax.wfse import WFSE
from tlplan.schema import Int, ListOf, LocatedYAML, Map, Nullable, Number, OneOf, Str, Tuple, format_path

REL_TOL = 1e-9

_NODE = OneOf(Int(), Str(), ListOf(Int(), what="a [row, col] cell"), what="a node id or a [row, col] cell")
_LETTER = ListOf(Str(what="a proposition"), what="a list of propositions")
#: The fields of a ``tlplan solve`` document that ``verify`` reads (others are not checked).
PLAN = Map(
    required={"status": Str(what="a status string")},
    optional={
        "lambda": Nullable(Number(min=0)),
        "cost": Nullable(
            Map(
                required={"total": Number(), "travel": Number(), "penalty": Number()},
                what="{total, travel, penalty}",
                extra_ok=True,
            )
        ),
        "trajectory": ListOf(
            Map(
                required={"node": _NODE},
                optional={"pos": Tuple(Number(), Number(), what="a [y, x] pair of numbers")},
                what="a step {node, pos}",
                extra_ok=True,
            ),
            what="a list of steps",
        ),
        "relaxations": ListOf(
            Map(
                required={"step": Int(min=0), "rule": Str(what="a rule name"), "cost": Number(min=0)},
                optional={"node": _NODE},
                what="a relaxation {step, node, rule, cost}",
                extra_ok=True,
            ),
            what="a list of relaxations",
        ),
        "spec_word": ListOf(_LETTER, what="a list of letters"),
        "robot_word": ListOf(_LETTER, what="a list of letters"),
    },
    what="a plan document as written by `tlplan solve`",
    extra_ok=True,
)


def check_document(doc, file: str = "solution") -> None:
    """Check the type of every field of a plan that :func:`verify_plan` reads.

    Raises
    ------
    SolutionError
        ``file: key.path: expected ..., got ...`` for the first malformed field.
    """
    try:
        PLAN(doc, (), LocatedYAML(None, file))
    except ProblemError as err:
        where = format_path(err.path)
        raise SolutionError(f"{file}: {where + ': ' if where else ''}{err.reason}") from None


class Violation(Exception):
    """The first thing found wrong with a plan."""


def verify_plan(ts: TransitionSystem, dfa: DFA, wfse: WFSE, lam: float, doc: dict) -> None:
    """Check a ``solve`` document; raise :class:`Violation` with the first problem found.

    Checks, in order: the plan exists; the trajectory starts at the start node
    and follows TS arcs (or waits); the robot word is the trajectory's labels;
    every relaxation is an allowed rule applied where it can apply; the spec
    word is the robot word edited by those relaxations and the WFSE accepts the
    edit sequence; the DFA accepts the spec word; the costs add up.
    """
    if doc.get("status") not in ("optimal", "feasible"):
        raise Violation(f"the solution has no plan (status {doc.get('status')!r})")
    trajectory = doc.get("trajectory") or []
    nodes = [_node_index(ts, entry, k) for k, entry in enumerate(trajectory)]
    if not nodes:
        raise Violation("the trajectory is empty")
    _check_positions(ts, trajectory, nodes)
    if nodes[0] != ts.start:
        raise Violation(f"the trajectory starts at {ts.keys[nodes[0]]}, not at the start node {ts.keys[ts.start]}")
    travel = _travel(ts, nodes)
    robot_word = [ts.label_of(x) for x in nodes]
    _check_word("robot_word", doc.get("robot_word"), robot_word)
    relaxations = doc.get("relaxations") or []
    _check_relaxation_nodes(ts, relaxations, nodes)
    spec_word, penalty = _edited_word(wfse, robot_word, relaxations)
    _check_word("spec_word", doc.get("spec_word"), spec_word)
    if not dfa.accepts(spec_word):
        raise Violation("the DFA of the formula does not accept the spec word")
    _check_costs(doc.get("cost") or {}, travel, penalty, lam)


def _node_index(ts: TransitionSystem, entry, k: int) -> int:
    key = entry.get("node") if isinstance(entry, dict) else None
    key = tuple(key) if isinstance(key, list) else key
    try:
        return ts.index_of(key)
    except (KeyError, TypeError):
        raise Violation(f"trajectory[{k}]: {key!r} is not a node of the environment") from None


def _check_positions(ts: TransitionSystem, trajectory: list, nodes: list[int]) -> None:
    from tlplan.plan import json_pos

    for k, (entry, x) in enumerate(zip(trajectory, nodes)):
        claimed = entry.get("pos")
        actual = json_pos(ts, x)
        if claimed is not None and not all(_close(c, a) for c, a in zip(claimed, actual)):
            raise Violation(f"trajectory[{k}].pos is {claimed}, but node {ts.keys[x]} is at {actual}")


def _check_relaxation_nodes(ts: TransitionSystem, relaxations: list, nodes: list[int]) -> None:
    for i, r in enumerate(relaxations):
        if "node" in r and 0 <= r["step"] < len(nodes):
            key = tuple(r["node"]) if isinstance(r["node"], list) else r["node"]
            if key != ts.keys[nodes[r["step"]]]:
                raise Violation(
                    f"relaxations[{i}].node is {r['node']!r}, but step {r['step']} is at {ts.keys[nodes[r['step']]]}"
                )


def _close(claimed: float, actual: float) -> bool:
    return math.isclose(claimed, actual, rel_tol=REL_TOL, abs_tol=1e-9)


def _travel(ts: TransitionSystem, nodes: list[int]) -> float:
    travel = 0.0
    for k in range(1, len(nodes)):
        length = ts.arc_length(nodes[k - 1], nodes[k])
        if math.isinf(length):
            raise Violation(f"trajectory[{k}]: no arc from {ts.keys[nodes[k - 1]]} to {ts.keys[nodes[k]]}")
        travel += length
    return travel


def _check_word(name: str, claimed, actual: list[frozenset]) -> None:
    claimed = claimed or []
    if len(claimed) != len(actual):
        raise Violation(f"{name} has {len(claimed)} letters, expected {len(actual)}")
    for k, (c, a) in enumerate(zip(claimed, actual)):
        if frozenset(c) != a:
            raise Violation(f"{name}[{k}] is {sorted(c)}, expected {sorted(a)}")


def _edited_word(wfse: WFSE, robot_word: list[frozenset], relaxations: list) -> tuple[list[frozenset], float]:
    """The spec word the claimed relaxations make of the robot word, and their penalty.

    At each step, the (at most one) substitution or insertion edits the robot's
    letter; deletions read their extra letters after it, in the order listed.
    The edit sequence must be a run of the WFSE ending in a final state.
    """
    by_step: dict[int, list] = {}
    for r in relaxations:
        step = r.get("step") if isinstance(r, dict) else None
        if not isinstance(step, int) or not 0 <= step < len(robot_word):
            raise Violation(f"relaxation {r!r}: step is not a step of the trajectory")
        by_step.setdefault(step, []).append(r)
    run = WFSERun(wfse)
    spec_word: list[frozenset] = []
    for step, letter in enumerate(robot_word):
        claims = [(run.rule(r.get("rule")), r.get("cost")) for r in by_step.get(step, [])]
        letter_edits = [(e, c) for e, c in claims if e.kind != "deletion"]
        if len(letter_edits) > 1:
            raise Violation(f"step {step}: more than one rule edits the same letter")
        if letter_edits:
            edit, cost = letter_edits[0]
            spec_word.append(_apply(edit, letter, step))
            run.take(edit, step, cost)
        else:
            spec_word.append(letter)
        for edit, cost in claims:
            if edit.kind == "deletion":
                spec_word.append(frozenset([edit.from_prop]))
                run.take(edit, step, cost)
    run.finish()
    return spec_word, run.penalty


def _apply(rule, letter: frozenset, step: int) -> frozenset:
    if rule.to_prop not in letter:
        raise Violation(f"step {step}: rule {rule.name} needs {rule.to_prop!r} in the robot's letter {sorted(letter)}")
    edited = letter - {rule.to_prop}
    return edited | {rule.from_prop} if rule.from_prop is not None else edited


class WFSERun:
    """The set of WFSE states an edit sequence can be in (pass-through keeps the state)."""

    def __init__(self, wfse: WFSE):
        self.wfse = wfse
        self.states = {wfse.initial}
        self.penalty = 0.0
        self.rules = {t.rule.name: t.rule for t in wfse.transitions}

    def rule(self, name):
        if name not in self.rules:
            raise Violation(f"relaxation {name!r} is not one of the problem's rules")
        return self.rules[name]

    def take(self, rule, step: int, claimed_cost: float | None = None) -> None:
        moves = [t for t in self.wfse.transitions if t.rule.name == rule.name and t.src in self.states]
        if not moves:
            raise Violation(f"step {step}: rule {rule.name} is not allowed here by the WFSE")
        self.states = {t.dst for t in moves}
        # Distinct transitions of one rule may differ in cost; a plan pays the cheapest that fits.
        cost = min(t.rule.cost for t in moves)
        if claimed_cost is not None and not _close(claimed_cost, cost):
            raise Violation(f"step {step}: rule {rule.name} costs {cost:.10g}, the plan says {claimed_cost!r}")
        self.penalty += cost

    def finish(self) -> None:
        if not self.states & set(self.wfse.final):
            raise Violation("the edits do not end in a final state of the WFSE")


def _check_costs(cost: dict, travel: float, penalty: float, lam: float) -> None:
    expected = {"travel": travel, "penalty": penalty, "total": travel + lam * penalty}
    for key, value in expected.items():
        claimed = cost.get(key)
        if not isinstance(claimed, (int, float)) or not math.isclose(claimed, value, rel_tol=REL_TOL, abs_tol=1e-9):
            raise Violation(f"cost.{key} is {claimed!r}, but the plan's {key} is {value:.10g}")
