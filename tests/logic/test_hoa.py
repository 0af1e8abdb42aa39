"""HOA v1: writing tlplan's DFAs, reading them and Spot-style automata back."""

from __future__ import annotations

import pytest

from tlplan.errors import AutomatonError
from tlplan.logic.hoa import dfa_from_hoa, dfa_to_hoa
from tlplan.logic.translate import translate

SPOT_TRANSITION_BASED = """HOA: v1
name: "a U b"
States: 2
Start: 1
AP: 2 "a" "b"
acc-name: Buchi
Acceptance: 1 Inf(0)
properties: trans-labels explicit-labels trans-acc deterministic
Alias: @stay 0&!1
--BODY--
State: 0 "done"
[t] 0 {0}
State: 1 /* waiting */
[1] 0 {0}
[@stay] 1
--END--
"""


def _shape(dfa):
    return dfa.n_states, sorted(dfa.accepting), [(s, dfa.bdd.to_str(g), d) for s, g, d in dfa.transitions]


@pytest.mark.parametrize(
    "text",
    ["F bread_s & F ice_cream_s", "F a & F (b & F c) & F (d & F e) & F h & (!i U h)", "X (a M b)", "false", "true"],
)
def test_round_trip(text):
    dfa = translate(text)
    hoa = dfa_to_hoa(dfa, name=text)
    assert hoa.startswith("HOA: v1\n") and hoa.rstrip().endswith("--END--")
    assert _shape(dfa_from_hoa(hoa)) == _shape(dfa)


def test_accepting_states_carry_a_true_self_loop():
    hoa = dfa_to_hoa(translate("F a"))
    assert "State: 1 {0}\n[t] 1\n" in hoa
    assert 'AP: 1 "a"' in hoa and "Acceptance: 1 Inf(0)" in hoa and "state-acc" in hoa


def test_reads_transition_marks_aliases_and_comments():
    dfa = dfa_from_hoa(SPOT_TRANSITION_BASED)
    assert _shape(dfa) == _shape(translate("a U b"))


def test_label_syntax():
    text = SPOT_TRANSITION_BASED.replace("[@stay] 1", "[!(!0 | 1)] 1").replace("[1] 0 {0}", "[(1) | f] 0 {0}")
    assert _shape(dfa_from_hoa(text)) == _shape(translate("a U b"))


def test_marked_start_state_accepts_every_word():
    text = "HOA: v1\nStates: 1\nStart: 0\nAP: 0\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0 {0}\n[t] 0\n--END--\n"
    dfa = dfa_from_hoa(text)
    assert dfa.accepts([set()]) and dfa.accepts([])


@pytest.mark.parametrize(
    "change, line, words",
    [
        (("HOA: v1", "HOA: v2"), 1, "unsupported HOA version"),
        (("[1] 0 {0}", "[1] 7 {0}"), 14, "out of range"),
        (("Inf(0)", "Fin(0)"), 7, "unsupported acceptance"),
        (("--END--", ""), 17, "expected --END--"),
        (("[1] 0 {0}", "[3] 0 {0}"), 14, "not declared by AP"),
        (("[1] 0 {0}", "[1 0 {0}"), 14, "expected ]"),
        (("[1] 0 {0}", "[1] 0 {2}"), 14, "acceptance set 2"),
        (("Start: 1", "Start: 1\nStart: 0"), 5, "more than one Start"),
        (("[1] 0 {0}", "[1] 0&1 {0}"), 14, "universal"),
        (("[1] 0 {0}", "[1] 0 {0}\n$"), 15, "unexpected character"),
    ],
)
def test_malformed_hoa_names_the_line(change, line, words):
    with pytest.raises(AutomatonError, match=words) as info:
        dfa_from_hoa(SPOT_TRANSITION_BASED.replace(*change))
    assert str(info.value).startswith(f"HOA line {line}:")


def test_nondeterministic_hoa_is_refused():
    with pytest.raises(AutomatonError, match="not deterministic"):
        dfa_from_hoa(SPOT_TRANSITION_BASED.replace("[@stay] 1", "[0] 1"))


def test_implicit_labels_are_refused():
    with pytest.raises(AutomatonError, match="implicit labels"):
        dfa_from_hoa(SPOT_TRANSITION_BASED.replace("[@stay] 1", "1"))
