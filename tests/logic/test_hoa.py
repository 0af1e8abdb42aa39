"""HOA v1: writing tlplan's DFAs, reading them and Spot-style automata back."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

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
        (("Start: 1", "Start: 1&0"), 4, "alternating"),
        (("acc-name: Buchi", "acc-name: co-Buchi"), 6, "acc-name: co-Buchi does not match Acceptance: 1 Inf"),
        (
            ("acc-name: Buchi\nAcceptance: 1 Inf(0)", "acc-name: generalized-Buchi 2\nAcceptance: 2 Inf(0)&Inf(1)"),
            7,
            "unsupported acceptance 2",
        ),
        (("Acceptance: 1 Inf(0)", "Acceptance: 4 Inf(0)&Fin(1)|Inf(2)&Fin(3)"), 7, "unsupported acceptance"),
        (("acc-name: Buchi\nAcceptance: 1 Inf(0)\n", ""), 8, "missing Acceptance"),
        (("[@stay] 1", "[(0 & !1] 1"), 15, "expected \\)"),
        (("[@stay] 1", "[0 & & 1] 1"), 15, "bad label"),
        (("[1] 0 {0}", "[1] 0&1 {0}"), 14, "universal"),
        (("[1] 0 {0}", "[1] 0 {0}\n$"), 15, "unexpected character"),
    ],
)
def test_malformed_hoa_names_the_line(change, line, words):
    with pytest.raises(AutomatonError, match=words) as info:
        dfa_from_hoa(SPOT_TRANSITION_BASED.replace(*change))
    assert str(info.value).startswith(f"HOA line {line}:")


# -- nondeterministic and multi-initial automata: subset construction -----------

# F (a & F b), nondeterministically: guess when the a that counts comes.
GUESS = """HOA: v1
States: 3
Start: 0
AP: 2 "a" "b"
acc-name: Buchi
Acceptance: 1 Inf(0)
properties: trans-labels explicit-labels state-acc
--BODY--
State: 0
[t] 0
[0] 1
[0&1] 2
State: 1
[t] 1
[1] 2
State: 2 {0}
[t] 2
--END--
"""

# F a | F b: two automata side by side, one Start: each.
TWO_STARTS = """HOA: v1
States: 4
Start: 0
Start: 2
AP: 2 "a" "b"
Acceptance: 1 Inf(0)
--BODY--
State: 0 [!0] 0 [0] 1
State: 1 {0} [t] 1
State: 2 [!1] 2 [1] 3
State: 3 {0} [t] 3
--END--
"""


def _same_language(dfa, other, length=4):
    letters = [frozenset(c) for k in range(len(dfa.ap) + 1) for c in itertools.combinations(dfa.ap, k)]
    for n in range(length + 1):
        for word in itertools.product(letters, repeat=n):
            assert dfa.accepts(list(word)) == other.accepts(list(word)), word


def test_a_nondeterministic_automaton_is_determinised_and_minimal():
    dfa = dfa_from_hoa(GUESS)
    assert dfa.is_deterministic()
    _same_language(dfa, translate("F (a & F b)"))
    assert dfa.n_states == translate("F (a & F b)").n_states


def test_several_start_states_are_a_union():
    dfa = dfa_from_hoa(TWO_STARTS)
    _same_language(dfa, translate("F a | F b"))
    assert dfa.n_states == translate("F a | F b").n_states


def test_nothing_accepted():
    text = TWO_STARTS.replace("Acceptance: 1 Inf(0)", "acc-name: none\nAcceptance: 0 f").replace(" {0}", "")
    dfa = dfa_from_hoa(text)
    assert dfa.accepting == frozenset() and not dfa.accepts([{"a"}])


def test_deeply_nested_labels_need_no_recursion():
    label = "!" * 5001 + "(" * 5000 + "0" + ")" * 5000 + " | " + " & ".join(["1"] * 5000)
    dfa = dfa_from_hoa(SPOT_TRANSITION_BASED.replace("[1] 0 {0}", f"[{label}] 0 {{0}}").replace("[@stay] 1", "[f] 1"))
    assert dfa.accepts([{"b"}]) and not dfa.accepts([{"a"}])


def _nfa_accepts(n_ap, starts, edges, marked, word):
    """Direct simulation: some prefix ends at a marked state or on a marked edge."""
    current = set(starts)
    done = bool(current & marked)
    for letter in word:
        moves = [(d, m) for s, g, d, m in edges if s in current and g(letter)]
        done = done or any(m or d in marked for d, m in moves)
        current = {d for d, _ in moves}
    return done


def _random_nfa(draw):
    n = draw(st.integers(1, 4))
    labels = st.sampled_from(["t", "0", "!0", "1", "!1", "0&1", "0|!1", "!0&!1"])
    edges = draw(st.lists(st.tuples(st.integers(0, n - 1), labels, st.integers(0, n - 1), st.booleans()), max_size=10))
    starts = draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=2, unique=True))
    marked = draw(st.sets(st.integers(0, n - 1), max_size=2))
    return n, starts, edges, marked


@settings(max_examples=200, deadline=None)
@given(
    st.composite(_random_nfa)(),
    st.lists(st.lists(st.sampled_from([(), (0,), (1,), (0, 1)]), max_size=5), min_size=8, max_size=8),
)
def test_determinised_nfa_accepts_what_the_nfa_accepts(nfa, words):
    n, starts, edges, marked = nfa
    lines = [
        "HOA: v1",
        f"States: {n}",
        *(f"Start: {s}" for s in starts),
        'AP: 2 "a" "b"',
        "Acceptance: 1 Inf(0)",
        "--BODY--",
    ]
    for s in range(n):
        lines.append(f"State: {s}" + (" {0}" if s in marked else ""))
        lines += [f"[{g}] {d}" + (" {0}" if m else "") for src, g, d, m in edges if src == s]
    lines.append("--END--")
    dfa = dfa_from_hoa("\n".join(lines))
    assert dfa.is_deterministic()
    guards = {g: _label_function(g) for _, g, _, _ in edges}
    simulated = [(s, guards[g], d, m) for s, g, d, m in edges]
    for word in words:
        letters = [{("a", "b")[i] for i in letter} for letter in word]
        assert dfa.accepts(letters) == _nfa_accepts(n, starts, simulated, marked, [set(w) for w in word]), word


def _label_function(label):
    """The label as a test on a letter given as a set of proposition numbers."""

    def holds(letter):
        env = {"t": True, "!0": 0 not in letter, "!1": 1 not in letter, "0": 0 in letter, "1": 1 in letter}
        return all(any(env[lit] for lit in clause.split("|")) for clause in label.split("&"))

    return holds


def test_implicit_labels_are_refused():
    with pytest.raises(AutomatonError, match="implicit labels"):
        dfa_from_hoa(SPOT_TRANSITION_BASED.replace("[@stay] 1", "1"))
