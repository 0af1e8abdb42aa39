"""What ``tlplan automaton`` prints (tlplan.commands.automaton_command, tlplan.report.automaton.render)."""

from __future__ import annotations

import json

import pytest

from tlplan.commands import automaton_command
from tlplan.errors import AutomatonError, FormulaSyntaxError, NotCoSafeError, RelaxationError, TlplanError
from tlplan.logic.hoa import dfa_from_hoa
from tlplan.logic.translate import translate
from tlplan.report.automaton import render

EXAMPLE_1 = "F bread_s & F ice_cream_s"


def test_dfa_json_has_exactly_the_documented_keys():
    doc = json.loads(automaton_command(EXAMPLE_1, [], "json"))
    assert list(doc) == ["initial", "accepting", "states", "transitions"]
    assert doc["states"] == [0, 1, 2, 3] and len(doc["accepting"]) == 1
    assert all(list(t) == ["src", "dst", "guard"] for t in doc["transitions"])
    assert {"src": 0, "dst": 0, "guard": "!bread_s & !ice_cream_s"} in doc["transitions"]


def test_relaxed_json_adds_weight_rule_epsilon():
    doc = json.loads(automaton_command(EXAMPLE_1, ["bread_s->bread_bakery:5", "ice_cream_s->~:12"], "json"))
    assert all(list(t) == ["src", "dst", "guard", "weight", "rule", "epsilon"] for t in doc["transitions"])
    deletion = [t for t in doc["transitions"] if t["epsilon"]]
    assert deletion and all(
        t["rule"] == "ice_cream_s->~" and t["weight"] == 12 and t["guard"] == "true" for t in deletion
    )
    assert any(t["rule"] is None and t["weight"] == 0 for t in doc["transitions"])


def test_text_listing():
    text = automaton_command(EXAMPLE_1, [], "text")
    assert text.splitlines()[0] == "DFA: 4 states, initial 0, accepting {1}, 9 transitions"
    assert "state 0: F bread_s & F ice_cream_s  [initial]" in text
    assert "  [bread_s & ice_cream_s] -> 1" in text
    relaxed = automaton_command(EXAMPLE_1, ["ice_cream_s->~:12"], "text")
    assert "ε -> " in relaxed and "(ice_cream_s->~, weight 12)" in relaxed and "(pass-through)" in relaxed


def test_dot():
    dot = automaton_command("F (a & F b)", ["a->c:2"], "dot")
    assert dot.startswith("digraph automaton {") and dot.rstrip().endswith("}")
    assert "doublecircle" in dot and "init -> 0;" in dot and "a->c (2)" in dot


def test_hoa_is_the_dfa_and_refuses_a_relaxed_automaton():
    hoa = automaton_command("F (a & F b)", [], "hoa")
    assert dfa_from_hoa(hoa).n_states == translate("F (a & F b)").n_states
    with pytest.raises(AutomatonError, match="HOA cannot carry"):
        automaton_command("F a", ["a->b:1"], "hoa")


@pytest.mark.parametrize(
    "args, error",
    [
        (("G a", [], "text"), NotCoSafeError),
        (("F (a", [], "text"), FormulaSyntaxError),
        (("F a", ["a->b:lots"], "text"), RelaxationError),
        (("F a", [], "svg"), TlplanError),
        (("F a", [], "text", "nope"), TlplanError),
    ],
)
def test_bad_input_raises_tlplan_errors(args, error):
    with pytest.raises(error):
        automaton_command(*args)


def test_render_rejects_unknown_formats():
    with pytest.raises(TlplanError, match="unknown automaton format"):
        render(translate("F a"), "png")
