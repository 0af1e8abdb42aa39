"""The relaxed specification automaton: the product of a DFA and a WFSE (Definition 4).

A PA state is ``(z, s)``: WFSE state ``z``, DFA state ``s``.  A PA edge reads
a *robot* letter (the label of the node entered); its guard is a BDD over
robot letters, in the DFA's manager (rule propositions are added to it as
variables).  For a DFA transition ``s --g--> s'``:

* pass-through: guard ``g``, weight 0;
* substitution ``a -> b``: guard ``b & g[b:=0, a:=1]`` (the spec reads
  ``(L - {b}) | {a}``);
* insertion ``~ -> b``: guard ``b & g[b:=0]`` (the spec reads ``L - {b}``);
* deletion ``a -> ~``: an epsilon edge to ``(z', δ(s, {a}))``, guard true,
  taken without the robot moving (the search takes it only after the first
  letter has been read).  Epsilon self-loops are left out: they change nothing.
  Edits out of accepting states are left out too: a plan ends there.

Accepting states are ``final x accepting``; states that cannot reach
acceptance are trimmed (the initial state always stays).

Examples
--------
>>> from tlplan.logic.translate import translate
>>> from tlplan.relax.wfse import WFSE, parse_rule
>>> rules = [parse_rule(r) for r in ("bread_s->bread_bakery:5", "ice_cream_s->ice_cream_shop:7",
...                                  "ice_cream_s->~:12")]
>>> pa = relaxed_product(translate("F bread_s & F ice_cream_s"), WFSE.from_rules(rules))
>>> pa.n_states, pa.d_min().tolist()
(4, [1.0, 0.0, 1.0, 1.0])
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from tlplan.guard import DEFAULT_MAX_STATES, states_limit
from tlplan.logic.bdd import FALSE, TRUE
from tlplan.logic.dfa import DFA
from tlplan.logic.graphs import backward_distances, coreachable
from tlplan.relax.tables import LetterTables
from tlplan.relax.wfse import WFSE, Rule


@dataclass(frozen=True)
class PAEdge:
    """One PA transition; ``rule`` is None for the pass-through."""

    src: int
    dst: int
    guard: int
    weight: float
    epsilon: bool
    rule: Rule | None

    @property
    def rule_name(self) -> str | None:
        return None if self.rule is None else self.rule.name


@dataclass
class RelaxedAutomaton:
    """The trimmed relaxed product; states ``0 .. n_states-1`` in BFS order.

    ``states[q]`` is the ``(z, s)`` pair of PA state ``q``; ``edges`` are
    listed by source state, each source's edges in generation order
    (pass-through first, then the WFSE's edits in their order).
    """

    dfa: DFA
    wfse: WFSE
    states: list[tuple[str, int]]
    initial: int
    accepting: frozenset
    edges: list[PAEdge]

    def __post_init__(self) -> None:
        self._out: list[list[int]] = [[] for _ in self.states]
        for i, e in enumerate(self.edges):
            self._out[e.src].append(i)

    @property
    def n_states(self) -> int:
        return len(self.states)

    @property
    def bdd(self):
        return self.dfa.bdd

    @property
    def props(self) -> tuple[str, ...]:
        """Every proposition the PA looks at: the formula's, then the rules' new ones."""
        return tuple(dict.fromkeys(self.dfa.ap + self.wfse.props))

    def out(self, q: int) -> list[int]:
        """Ids of the edges leaving ``q``."""
        return self._out[q]

    def moves(self, q: int, robot_letter: Iterable[str]) -> list[int]:
        """Ids of the letter-reading edges of ``q`` enabled by ``robot_letter``,
        sorted by (dst, weight, edge id) as in :meth:`letter_tables`."""
        held = frozenset(robot_letter)
        enabled = [
            i for i in self._out[q] if not self.edges[i].epsilon and self.bdd.evaluate(self.edges[i].guard, held)
        ]
        return sorted(enabled, key=self._order)

    def epsilon_moves(self, q: int) -> list[int]:
        """Ids of the deletion edges of ``q``, sorted by (dst, weight, edge id)."""
        return sorted((i for i in self._out[q] if self.edges[i].epsilon), key=self._order)

    def _order(self, i: int) -> tuple[int, float, int]:
        e = self.edges[i]
        return e.dst, e.weight, i

    def spec_letter(self, edge_id: int, robot_letter: Iterable[str]) -> frozenset[str]:
        """The letter the specification read on edge ``edge_id`` when the robot
        read ``robot_letter`` (ignored by deletions, which read ``{a}``)."""
        rule = self.edges[edge_id].rule
        letter = frozenset(robot_letter)
        if rule is None:
            return letter
        if rule.kind == "deletion":
            return frozenset(rule.props)  # {a}
        *wanted, offered = rule.props  # substitution a -> b: (a, b); insertion ~ -> b: (b,)
        return (letter - {offered}) | set(wanted)

    def d_min(self) -> np.ndarray:
        """Fewest PA edges (epsilon edges count) from each state to acceptance.

        The paper's eq. (3) heuristic is ``gamma * d_min``.  Float64: 0 for
        accepting states, ``inf`` for a state that cannot reach acceptance
        (only the initial state of an unsatisfiable specification).
        """
        return backward_distances(self.n_states, ((e.src, e.dst) for e in self.edges), self.accepting)

    def letter_tables(self, letters: Sequence[frozenset[str]]) -> LetterTables:
        """The PA restricted to the robot letters that occur in the environment.

        Propositions of a letter that the PA does not look at are ignored.
        """
        held = [frozenset(c) for c in letters]
        step_rows = [self.moves(q, c) for q in range(self.n_states) for c in held]
        eps_rows = [self.epsilon_moves(q) for q in range(self.n_states)]
        accepting = np.zeros(self.n_states, dtype=bool)
        accepting[list(self.accepting)] = True
        step_indptr, step_dst, step_weight, step_edge = self._csr(step_rows)
        eps_indptr, eps_dst, eps_weight, eps_edge = self._csr(eps_rows)
        return LetterTables(
            n_states=self.n_states,
            initial=self.initial,
            accepting=accepting,
            letters=held,
            step_indptr=step_indptr,
            step_dst=step_dst,
            step_weight=step_weight,
            step_edge=step_edge,
            eps_indptr=eps_indptr,
            eps_dst=eps_dst,
            eps_weight=eps_weight,
            eps_edge=eps_edge,
        )

    def _csr(self, rows: list[list[int]]):
        indptr = np.zeros(len(rows) + 1, dtype=np.int64)
        indptr[1:] = np.cumsum([len(r) for r in rows])
        ids = np.array([i for r in rows for i in r], dtype=np.int32)
        dst = np.array([self.edges[i].dst for i in ids], dtype=np.int32)
        weight = np.array([self.edges[i].weight for i in ids], dtype=np.float64)
        return indptr, dst, weight, ids


def relaxed_product(dfa: DFA, wfse: WFSE, max_states: int | None = None) -> RelaxedAutomaton:
    """Build the trimmed relaxed specification automaton of ``dfa`` and ``wfse``.

    Raises :class:`~tlplan.errors.LimitError` once it would have more than
    ``max_states`` states (default :data:`tlplan.guard.DEFAULT_MAX_STATES`).
    """
    dfa.bdd.declare(*wfse.props)
    raw_states, raw_edges = _explore(dfa, wfse, DEFAULT_MAX_STATES if max_states is None else max_states)
    arcs = ((e[0], e[1]) for e in raw_edges)
    keep = coreachable(len(raw_states), arcs, _accepting(raw_states, dfa, wfse)) | {0}
    return _renumbered(dfa, wfse, raw_states, raw_edges, keep)


def _explore(dfa: DFA, wfse: WFSE, max_states: int) -> tuple[list[tuple[str, int]], list[tuple]]:
    """Every reachable ``(z, s)`` (BFS order) and edges ``(src, dst, guard, weight, eps, rule)``."""
    edits_from: dict[str, list] = {z: [] for z in wfse.states}
    for t in wfse.transitions:
        edits_from[t.src].append(t)
    guards = _EditedGuards(dfa)
    number = {(wfse.initial, dfa.initial): 0}
    states = [(wfse.initial, dfa.initial)]
    edges: list[tuple] = []

    def add(src: int, z: str, s: int, guard: int, weight: float, eps: bool, rule: Rule | None) -> None:
        dst = number.setdefault((z, s), len(states))
        if dst == len(states):
            states.append((z, s))
            if len(states) > max_states:
                raise states_limit("relaxed automaton", max_states)
        edges.append((src, dst, guard, weight, eps, rule))

    for src, (z, s) in enumerate(states):  # grows while iterating: breadth-first
        for g, s2 in dfa.out(s):
            add(src, z, s2, g, 0.0, False, None)
        if z in wfse.final and s in dfa.accepting:
            continue  # a plan ends at its first accepting state: edits there are never used
        for t in edits_from[z]:
            if t.rule.kind == "deletion":
                after = dfa.step(s, set(t.rule.props))  # a deletion reads its {a}
                if after is not None and (t.dst, after) != (z, s):
                    add(src, t.dst, after, TRUE, t.rule.cost, True, t.rule)
                continue
            for g, s2 in dfa.out(s):
                edited = guards.edited(g, t.rule)
                if edited != FALSE:
                    add(src, t.dst, s2, edited, t.rule.cost, False, t.rule)
    return states, edges


class _EditedGuards:
    """The robot-letter guard of a DFA guard under a rule, memoised."""

    def __init__(self, dfa: DFA):
        self.bdd = dfa.bdd
        self._memo: dict[tuple[int, Rule], int] = {}

    def edited(self, guard: int, rule: Rule) -> int:
        key = (guard, rule)
        r = self._memo.get(key)
        if r is None:
            *wanted, b = rule.props  # the robot's b; a substitution's a
            fixed = {b: False, **{a: True for a in wanted}}
            r = self._memo[key] = self.bdd.apply_and(self.bdd.var(b), self.bdd.restrict(guard, fixed))
        return r


def _accepting(states: list[tuple[str, int]], dfa: DFA, wfse: WFSE) -> list[int]:
    return [q for q, (z, s) in enumerate(states) if z in wfse.final and s in dfa.accepting]


def _renumbered(dfa: DFA, wfse: WFSE, states, edges, keep: set[int]) -> RelaxedAutomaton:
    """The PA on ``keep`` only, renumbered by BFS (edge order preserved)."""
    out: list[list[tuple]] = [[] for _ in states]
    for e in edges:
        if e[0] in keep and e[1] in keep:
            out[e[0]].append(e)
    number = {0: 0}
    order = [0]
    for q in order:  # grows while iterating: breadth-first
        for e in out[q]:
            if e[1] not in number:
                number[e[1]] = len(order)
                order.append(e[1])
    pa_edges = [PAEdge(number[q], number[e[1]], *e[2:]) for q in order for e in out[q]]
    accepting = frozenset(number[q] for q in _accepting(states, dfa, wfse) if q in number)
    return RelaxedAutomaton(dfa, wfse, [states[q] for q in order], 0, accepting, pa_edges)
