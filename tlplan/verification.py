"""Independent re-checking of a plan (``tlplan verify``).

Nothing here uses the search or the relaxed product automaton: a plan is
checked against the transition system, the relaxation rules (through the
WFSE) and the DFA of the formula, and its costs are recomputed from the rule
and arc weights.
"""

from __future__ import annotations

import math

from tlplan.env.ts import TransitionSystem
from tlplan.logic.dfa import DFA
from tlplan.relax.wfse import WFSE

REL_TOL = 1e-9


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
    nodes = [_node_index(ts, entry, k) for k, entry in enumerate(doc.get("trajectory") or [])]
    if not nodes:
        raise Violation("the trajectory is empty")
    if nodes[0] != ts.start:
        raise Violation(f"the trajectory starts at {ts.keys[nodes[0]]}, not at the start node {ts.keys[ts.start]}")
    travel = _travel(ts, nodes)
    robot_word = [ts.label_of(x) for x in nodes]
    _check_word("robot_word", doc.get("robot_word"), robot_word)
    spec_word, penalty = _edited_word(wfse, robot_word, doc.get("relaxations") or [])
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
        edits = [run.rule(r.get("rule")) for r in by_step.get(step, [])]
        letter_edits = [e for e in edits if e.kind != "deletion"]
        if len(letter_edits) > 1:
            raise Violation(f"step {step}: more than one rule edits the same letter")
        if letter_edits:
            spec_word.append(_apply(letter_edits[0], letter, step))
            run.take(letter_edits[0], step)
        else:
            spec_word.append(letter)
        for e in (e for e in edits if e.kind == "deletion"):
            spec_word.append(frozenset([e.from_prop]))
            run.take(e, step)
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

    def take(self, rule, step: int) -> None:
        moves = [t for t in self.wfse.transitions if t.rule.name == rule.name and t.src in self.states]
        if not moves:
            raise Violation(f"step {step}: rule {rule.name} is not allowed here by the WFSE")
        self.states = {t.dst for t in moves}
        # Distinct transitions of one rule may differ in cost; a plan pays the cheapest that fits.
        self.penalty += min(t.rule.cost for t in moves)

    def finish(self) -> None:
        if not self.states & set(self.wfse.final):
            raise Violation("the edits do not end in a final state of the WFSE")


def _check_costs(cost: dict, travel: float, penalty: float, lam: float) -> None:
    expected = {"travel": travel, "penalty": penalty, "total": travel + lam * penalty}
    for key, value in expected.items():
        claimed = cost.get(key)
        if not isinstance(claimed, (int, float)) or not math.isclose(claimed, value, rel_tol=REL_TOL, abs_tol=1e-9):
            raise Violation(f"cost.{key} is {claimed!r}, but the plan's {key} is {value:.10g}")
