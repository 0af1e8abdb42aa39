"""Rendering automata for ``tlplan automaton FORMULA [--relax RULE ...] [--format ...]``.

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
from collections.abc import Sequence

from tlplan.errors import AutomatonError, TlplanError
from tlplan.logic.dfa import DFA
from tlplan.logic.hoa import dfa_to_hoa
from tlplan.logic.translate import translate
from tlplan.relax.product import RelaxedAutomaton, relaxed_product
from tlplan.relax.wfse import WFSE, parse_rule

Automaton = DFA | RelaxedAutomaton
FORMATS = ("text", "json", "dot", "hoa")


def automaton_command_output(formula_text: str, rules: Sequence[str], fmt: str, backend: str = "native") -> str:
    """What ``tlplan automaton`` prints: the DFA of ``formula_text``, or with
    ``rules`` (``"a->b:5"``, ``"a->~:12"``, ``"~->b:3"``) the relaxed product.

    Raises
    ------
    FormulaSyntaxError, NotCoSafeError, RelaxationError, AutomatonError, TlplanError
        For a bad formula, rule, format or backend.
    """
    _check_format(fmt)
    dfa = translate(formula_text, backend=backend)
    if not rules:
        return render(dfa, fmt)
    wfse = WFSE.from_rules([parse_rule(r) for r in rules])
    return render(relaxed_product(dfa, wfse), fmt)


def render(automaton: Automaton, fmt: str) -> str:
    """``automaton`` (a DFA or a relaxed product) as ``text``, ``json``, ``dot`` or ``hoa``."""
    _check_format(fmt)
    if fmt == "hoa":
        if isinstance(automaton, RelaxedAutomaton):
            raise AutomatonError(
                "HOA cannot carry the relaxed automaton's weights; use --format text, json or dot, "
                "or drop --relax to get the task DFA in HOA"
            )
        return dfa_to_hoa(automaton)
    view = _View.of(automaton)
    return {"text": _text, "json": _json, "dot": _dot}[fmt](view)


def _check_format(fmt: str) -> None:
    if fmt not in FORMATS:
        raise TlplanError(f"unknown automaton format {fmt!r} (expected one of {', '.join(FORMATS)})")


class _View:
    """What the renderers need, the same for a DFA and a relaxed product."""

    def __init__(self, kind, n_states, initial, accepting, state_labels, edges):
        self.kind = kind  # "DFA" or "relaxed automaton"
        self.n_states = n_states
        self.initial = initial
        self.accepting = sorted(accepting)
        self.state_labels = state_labels  # list of str
        self.edges = edges  # list of dicts: src, dst, guard (+ weight, rule, epsilon)

    @classmethod
    def of(cls, automaton: Automaton) -> _View:
        bdd = automaton.bdd
        if isinstance(automaton, DFA):
            labels = automaton.names or [""] * automaton.n_states
            edges = [{"src": s, "dst": d, "guard": bdd.to_str(g)} for s, g, d in automaton.transitions]
            return cls("DFA", automaton.n_states, automaton.initial, automaton.accepting, labels, edges)
        names = automaton.dfa.names
        labels = [f"({z}, {s})" + (f" {names[s]}" if names else "") for z, s in automaton.states]
        edges = [
            {
                "src": e.src,
                "dst": e.dst,
                "guard": bdd.to_str(e.guard),
                "weight": e.weight,
                "rule": e.rule_name,
                "epsilon": e.epsilon,
            }
            for e in automaton.edges
        ]
        return cls("relaxed automaton", automaton.n_states, automaton.initial, automaton.accepting, labels, edges)


def _json(view: _View) -> str:
    return (
        json.dumps(
            {
                "initial": view.initial,
                "accepting": view.accepting,
                "states": list(range(view.n_states)),
                "transitions": view.edges,
            },
            indent=2,
        )
        + "\n"
    )


def _edge_text(edge: dict) -> str:
    read = "ε" if edge.get("epsilon") else f"[{edge['guard']}]"
    if edge.get("rule") is None and "weight" in edge:
        return f"{read} -> {edge['dst']}  (pass-through)"
    extra = f"  ({edge['rule']}, weight {edge['weight']:g})" if "rule" in edge else ""
    return f"{read} -> {edge['dst']}{extra}"


def _text(view: _View) -> str:
    lines = [
        f"{view.kind}: {view.n_states} states, initial {view.initial}, "
        f"accepting {{{', '.join(map(str, view.accepting))}}}, {len(view.edges)} transitions"
    ]
    by_src: list[list[dict]] = [[] for _ in range(view.n_states)]
    for e in view.edges:
        by_src[e["src"]].append(e)
    for s in range(view.n_states):
        marks = ("initial " if s == view.initial else "") + ("accepting" if s in view.accepting else "")
        lines.append(f"state {s}: {view.state_labels[s]}" + (f"  [{marks.strip()}]" if marks else ""))
        lines += [f"  {_edge_text(e)}" for e in by_src[s]]
    return "\n".join(lines) + "\n"


def _dot(view: _View) -> str:
    lines = ["digraph automaton {", "  rankdir=LR;", '  init [shape=point, label=""];']
    for s in range(view.n_states):
        shape = "doublecircle" if s in view.accepting else "circle"
        lines.append(f"  {s} [shape={shape}, tooltip={json.dumps(view.state_labels[s])}];")
    lines.append(f"  init -> {view.initial};")
    for e in view.edges:
        label = "ε" if e.get("epsilon") else e["guard"]
        if e.get("rule") is not None:
            label += f" / {e['rule']} ({e['weight']:g})"
        style = ", style=dashed" if e.get("epsilon") else ""
        lines.append(f"  {e['src']} -> {e['dst']} [label={json.dumps(label)}{style}];")
    lines.append("}")
    return "\n".join(lines) + "\n"
