"""scLTL -> DFA: the language against a direct LTLf oracle, canonical forms, scale."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from ltlf_support import PAPER_FORMULAS, cosafe_formulas, guarantee_formulas, some_prefix_holds, words

from tlplan.errors import NotCoSafeError, TlplanError
from tlplan.logic.bdd import FALSE
from tlplan.logic.formula import MAX_DEPTH, parse, to_nnf, to_text
from tlplan.logic.translate import translate


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cosafe_formulas | guarantee_formulas, st.lists(words, min_size=10, max_size=10))
def test_dfa_verdict_is_the_ltlf_verdict(f, sample):
    text = to_text(f)
    dfa = translate(text)
    formula = to_nnf(parse(text))
    for word in sample:
        assert dfa.accepts(word) == some_prefix_holds(formula, word), (text, word)


@pytest.mark.parametrize(
    "text, same_as",
    [
        ("Xa <-> Xb", "X (a & b | !a & !b)"),
        ("X a xor X X b", "X (a & X !b | !a & X b)"),
        ("!X a", "X !a"),
        ("F (a ^ b) & (c => F d)", "F (a & !b | !a & b) & (!c | F d)"),
    ],
)
def test_guarantee_formulas_mean_their_co_safe_forms(text, same_as):
    dfa, other = translate(text), translate(same_as)
    letters = [frozenset(c) for k in range(len(dfa.ap) + 1) for c in itertools.combinations(dfa.ap, k)]
    for n in (1, 2, 3):
        for word in itertools.product(letters, repeat=n):
            assert dfa.accepts(list(word)) == other.accepts(list(word)), (text, word)


@settings(max_examples=100, deadline=None)
@given(cosafe_formulas)
def test_dfa_is_deterministic_trimmed_and_absorbing(f):
    dfa = translate(to_text(f))
    assert dfa.is_deterministic()
    for s in dfa.accepting:
        assert [d for _, d in dfa.out(s)] == [s] and dfa.bdd.to_str(dfa.out(s)[0][0]) == "true"
    assert all(g != FALSE for _, g, _ in dfa.transitions)
    coreachable = dfa.minimise()
    assert coreachable.n_states == dfa.n_states  # already minimal and trimmed


@pytest.mark.parametrize("text", PAPER_FORMULAS)
def test_paper_formulas_exhaustively_on_short_words(text):
    dfa = translate(text)
    formula = parse(text)
    letters = [frozenset(c) for k in range(3) for c in itertools.combinations(dfa.ap, k)]
    for n in (1, 2, 3):
        for word in itertools.product(letters[: 1 + 2 * len(dfa.ap)], repeat=n):
            assert dfa.accepts(list(word)) == some_prefix_holds(formula, list(word))


def test_example_1():
    dfa = translate("F bread_s & F ice_cream_s")
    assert dfa.n_states == 4 and len(dfa.accepting) == 1
    assert dfa.ap == ("bread_s", "ice_cream_s")
    assert dfa.accepts([{"bread_s"}, set(), {"ice_cream_s"}])
    assert dfa.accepts([{"bread_s", "ice_cream_s"}])
    assert not dfa.accepts([{"bread_s"}, {"bread_s"}])
    assert dfa.step(dfa.initial, set()) == dfa.initial
    assert dfa.names[dfa.initial] == "F bread_s & F ice_cream_s"


@pytest.mark.parametrize(
    "text, n_states",
    [
        ("true", 2),
        ("false", 1),
        ("a & !a", 1),
        ("X a", 3),
        ("X true", 3),
        ("a U b", 2),
        ("a M b", 2),
        ("F (a & X b)", 3),
        ("X X X a", 5),
    ],
)
def test_small_automata(text, n_states):
    assert translate(text).n_states == n_states


def test_unsatisfiable_formula_keeps_a_lonely_initial_state():
    dfa = translate("F (a & !a)")
    assert (dfa.n_states, dfa.accepting, dfa.transitions) == (1, frozenset(), [])
    assert not dfa.accepts([{"a"}])


def test_true_accepts_every_non_empty_word():
    dfa = translate("true")
    assert dfa.accepts([set()]) and dfa.accepts([{"a"}, set()])
    assert not dfa.accepts([])


def test_strong_next_needs_a_next_letter():
    dfa = translate("X true")
    assert not dfa.accepts([{"a"}]) and dfa.accepts([set(), set()])


def test_numbering_is_deterministic():
    text = PAPER_FORMULAS[4]
    first, second = translate(text), translate(text)
    describe = lambda d: [(s, d.bdd.to_str(g), t) for s, g, t in d.transitions]  # noqa: E731
    assert describe(first) == describe(second)
    assert first.initial == 0


def test_accepts_an_ast():
    assert translate(parse("F a & F b")).n_states == 4


def test_errors():
    with pytest.raises(NotCoSafeError):
        translate("G a")
    with pytest.raises(TlplanError, match="unknown translation backend"):
        translate("F a", backend="lola")
    try:
        import spot  # noqa: F401
    except ImportError:
        with pytest.raises(TlplanError, match="Spot's Python bindings"):
            translate("F a", backend="spot")


def _nested(n: int) -> str:
    text = f"p{n}"
    for i in range(n - 1, 0, -1):
        text = f"p{i} & F ({text})"
    return f"F ({text})"


def test_scale_nested_eventually():
    dfa = translate(_nested(30))
    assert dfa.n_states == 31
    assert len(dfa.transitions) == 31 * 32 // 2  # state i: a self-loop and a jump to each later state


def test_scale_conjunction_of_eventually():
    dfa = translate(" & ".join(f"F p{i}" for i in range(1, 9)))
    assert dfa.n_states == 2**8
    assert len(dfa.transitions) == 3**8  # each state: one edge per subset of what is left


# -- long and deep formulas translate without RecursionError -------------------


def test_a_20000_proposition_conjunction_is_one_guard():
    names = [f"p{i}" for i in range(20_000)]
    dfa = translate(" & ".join(names))
    assert dfa.n_states == 2 and dfa.ap == tuple(names)
    assert dfa.accepts([set(names)]) and not dfa.accepts([set(names[1:])])


@pytest.mark.parametrize(
    "text, n_states",
    [
        (" | ".join(f"F p{i}" for i in range(1000)), 2),  # F f | F g = F (f | g)
        (" & ".join(f"X p{i}" for i in range(1000)), 3),  # X f & X g = X (f & g)
        ("(" * 300 + "a" + ")" * 300 + " & F b", 3),
        ("X " * (MAX_DEPTH - 1) + "a", MAX_DEPTH + 1),
        ("F (" * (MAX_DEPTH - 1) + "a" + ")" * (MAX_DEPTH - 1), 2),
        (" U ".join(f"a{i}" for i in range(MAX_DEPTH)), MAX_DEPTH),  # nested untils: linear, not exponential
        ("".join(f"a{i} {'|&'[i % 2]} (" for i in range(MAX_DEPTH - 1)) + "z" + ")" * (MAX_DEPTH - 1), 2),
        (" -> ".join(f"a{i}" for i in range(MAX_DEPTH - 1)) + " -> F z", 3),
    ],
)
def test_deep_and_long_formulas(text, n_states):
    assert translate(text).n_states == n_states
