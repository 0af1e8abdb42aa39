"""Rendering automata for ``tlplan automaton FORMULA [--relax RULE ...] [--format ...]``
(the command translates the formula, :func:`tlplan.commands.automaton_command`).

Formats: ``text`` (a readable listing), ``json``, ``dot`` (graphviz) and
``hoa`` (DFAs only: HOA has no standard way to carry the PA's weights, so a
relaxed automaton is refused with a clear error).

JSON is ``{"initial", "accepting", "states", "transitions"}`` with each
transition ``{"src", "dst", "guard"}``; for a relaxed automaton each
transition also has ``"weight"``, ``"rule"`` (null for the pass-through) and
``"epsilon"``.
"""

from __future__ import annotations

import json

from tlplan.errors import AutomatonError, TlplanError
from tlplan.logic.dfa import DFA
from tlplan.logic.hoa import dfa_to_hoa
from tlplan.relax.product import RelaxedAutomaton

Automaton = DFA | RelaxedAutomaton
FORMATS = ("text", "json", "dot", "hoa")


def render(automaton: Automaton, fmt: str) -> str:
    """``automaton`` (a DFA or a relaxed product) as ``text``, ``json``, ``dot`` or ``hoa``."""
    check_format(fmt)
    if fmt == "hoa":
        if isinstance(automaton, RelaxedAutomaton):
            raise AutomatonError(
                "HOA cannot carry the relaxed automaton's weights; use --format text, json or dot, "
                "or drop --relax to get the task DFA in HOA"
            )
        return dfa_to_hoa(automaton)
    view = _View.of(automaton)
    return {"text": _text, "json": _json, "dot": _dot}[fmt](view)


def check_format(fmt: str) -> None:
    """Raise :class:`TlplanError` unless ``fmt`` is one of :data:`FORMATS`."""
    if fmt not in FORMATS:
        raise TlplanError(f"unknown automaton format {fmt!r} (expected one of {', '.join(FORMATS)})")


class _View:
    """What the renderers need, the same for a DFA and a relaxed product.

    ``edges`` are tuples ``(src, dst, guard)``, for a relaxed automaton
    ``(src, dst, guard, weight, rule, epsilon)``: hundreds of thousands of
    them for big automata, so plain tuples and one line of text each.
    """

    def __init__(self, kind, n_states, initial, accepting, state_labels, edges):
        self.kind = kind  # "DFA" or "relaxed automaton"
        self.weighted = kind != "DFA"
        self.n_states = n_states
        self.initial = initial
        self.accepting = sorted(accepting)
        self.state_labels = state_labels  # list of str
        self.edges = edges

    @classmethod
    def of(cls, automaton: Automaton) -> _View:
        guard = automaton.bdd.printer()  # each BDD node printed once
        if isinstance(automaton, DFA):
            labels = automaton.names or [""] * automaton.n_states
            edges: list[tuple] = [(s, d, guard(g)) for s, g, d in automaton.transitions]
            return cls("DFA", automaton.n_states, automaton.initial, automaton.accepting, labels, edges)
        names = automaton.dfa.names
        labels = [f"({z}, {s})" + (f" {names[s]}" if names else "") for z, s in automaton.states]
        edges = [(e.src, e.dst, guard(e.guard), e.weight, e.rule_name, e.epsilon) for e in automaton.edges]
        return cls("relaxed automaton", automaton.n_states, automaton.initial, automaton.accepting, labels, edges)

    def marks(self, s: int, accepting: set[int]) -> str:
        marks = [m for m, holds in (("initial", s == self.initial), ("accepting", s in accepting)) if holds]
        return f"  [{' '.join(marks)}]" if marks else ""


def _json(view: _View) -> str:
    """Pretty at the top, one transition per line (readable, and fast to write)."""
    quote = json.dumps
    if view.weighted:
        lines = [
            f'    {{"src": {s}, "dst": {d}, "guard": {quote(g)}, "weight": {quote(w)}, '
            f'"rule": {quote(r)}, "epsilon": {quote(eps)}}}'
            for s, d, g, w, r, eps in view.edges
        ]
    else:
        lines = [f'    {{"src": {s}, "dst": {d}, "guard": {quote(g)}}}' for s, d, g in view.edges]
    transitions = "[\n" + ",\n".join(lines) + "\n  ]" if lines else "[]"
    return (
        "{\n"
        f'  "initial": {view.initial},\n'
        f'  "accepting": {quote(view.accepting)},\n'
        f'  "states": {quote(list(range(view.n_states)))},\n'
        f'  "transitions": {transitions}\n'
        "}\n"
    )


def _edge_text(edge: tuple) -> str:
    if len(edge) == 3:
        return f"  [{edge[2]}] -> {edge[1]}"
    _, dst, guard, weight, rule, epsilon = edge
    read = "ε" if epsilon else f"[{guard}]"
    if rule is None:
        return f"  {read} -> {dst}  (pass-through)"
    return f"  {read} -> {dst}  ({rule}, weight {weight:g})"


def _text(view: _View) -> str:
    lines = [
        f"{view.kind}: {view.n_states} states, initial {view.initial}, "
        f"accepting {{{', '.join(map(str, view.accepting))}}}, {len(view.edges)} transitions"
    ]
    by_src: list[list[tuple]] = [[] for _ in range(view.n_states)]
    for e in view.edges:
        by_src[e[0]].append(e)
    accepting = set(view.accepting)
    for s in range(view.n_states):
        lines.append(f"state {s}: {view.state_labels[s]}{view.marks(s, accepting)}")
        lines += map(_edge_text, by_src[s])
    return "\n".join(lines) + "\n"


def _dot_label(edge: tuple) -> str:
    if len(edge) == 3:
        return json.dumps(edge[2])
    _, _, guard, weight, rule, epsilon = edge
    label = "ε" if epsilon else guard
    if rule is not None:
        label += f" / {rule} ({weight:g})"
    return json.dumps(label) + (", style=dashed" if epsilon else "")


def _dot(view: _View) -> str:
    lines = ["digraph automaton {", "  rankdir=LR;", '  init [shape=point, label=""];']
    accepting = set(view.accepting)
    for s in range(view.n_states):
        shape = "doublecircle" if s in accepting else "circle"
        lines.append(f"  {s} [shape={shape}, tooltip={json.dumps(view.state_labels[s])}];")
    lines.append(f"  init -> {view.initial};")
    lines += [f"  {e[0]} -> {e[1]} [label={_dot_label(e)}];" for e in view.edges]
    lines.append("}")
    return "\n".join(lines) + "\n"
