"""The relaxed product: rule semantics, trimming, d_min and letter tables."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from tlplan.logic.translate import translate
from tlplan.relax.product import relaxed_product
from tlplan.relax.wfse import WFSE, parse_rule

EXAMPLE_1 = "F bread_s & F ice_cream_s"
EXAMPLE_1_RULES = ["bread_s->bread_bakery:5", "ice_cream_s->ice_cream_shop:7", "ice_cream_s->~:12"]


def product(formula, rules):
    return relaxed_product(translate(formula), WFSE.from_rules([parse_rule(r) for r in rules]))


def all_letters(props):
    return [frozenset(c) for k in range(len(props) + 1) for c in itertools.combinations(props, k)]


def expected_moves(pa, q, letter):
    """The moves of PA state ``q`` on ``letter`` straight from the rule semantics."""
    z, s = pa.states[q]
    dfa, wfse = pa.dfa, pa.wfse
    known = {pair: i for i, pair in enumerate(pa.states)}
    out = set()

    def add(z2, spec_letter, weight, rule, eps=False):
        s2 = dfa.step(s, spec_letter)
        if s2 is not None and (z2, s2) in known and not (eps and (z2, s2) == (z, s)):
            out.add((known[(z2, s2)], weight, rule, eps))

    add(z, letter, 0.0, None)
    if q in pa.accepting:
        return out
    for t in wfse.transitions:
        r = t.rule
        if t.src != z:
            continue
        if r.kind == "deletion":
            add(t.dst, {r.from_prop}, r.cost, r, eps=True)
        elif r.to_prop in letter:
            edited = letter - {r.to_prop}
            add(t.dst, edited | {r.from_prop} if r.kind == "substitution" else edited, r.cost, r)
    return out


@pytest.mark.parametrize(
    "formula, rules",
    [
        (EXAMPLE_1, EXAMPLE_1_RULES),
        ("F a & F (b & F c) & (!i U c)", ["a->b:2", "~->i:1", "c->~:4", "b->i:3"]),
        ("X a U (b M c)", ["a->c:1", "~->b:2", "c->~:1"]),
    ],
)
def test_edges_follow_the_rule_semantics(formula, rules):
    pa = product(formula, rules)
    for q in range(pa.n_states):
        eps = {(pa.edges[i].dst, pa.edges[i].weight, pa.edges[i].rule, True) for i in pa.epsilon_moves(q)}
        for letter in all_letters(pa.props):
            got = {(pa.edges[i].dst, pa.edges[i].weight, pa.edges[i].rule, False) for i in pa.moves(q, letter)}
            assert got | eps == expected_moves(pa, q, letter), (q, sorted(letter))
            for i in pa.moves(q, letter):  # the spec letter really drives the DFA there
                spec = pa.spec_letter(i, letter)
                assert pa.dfa.step(pa.states[q][1], spec) == pa.states[pa.edges[i].dst][1]


def test_example_1_product():
    pa = product(EXAMPLE_1, EXAMPLE_1_RULES)
    assert pa.n_states == 4 and pa.initial == 0 and len(pa.accepting) == 1
    assert pa.props == ("bread_s", "ice_cream_s", "bread_bakery", "ice_cream_shop")
    d = pa.d_min()
    assert d.dtype == np.float64
    assert [d[q] for q in range(4)] == [0.0 if q in pa.accepting else 1.0 for q in range(4)]
    deletions = [e for e in pa.edges if e.epsilon]
    assert {e.rule_name for e in deletions} == {"ice_cream_s->~"} and all(e.weight == 12 for e in deletions)
    # bread from the bakery: entering a node labelled bread_bakery reads bread_s
    bakery = pa.moves(pa.initial, {"bread_bakery"})
    assert [pa.edges[i].rule_name for i in bakery if pa.edges[i].rule] == ["bread_s->bread_bakery"]
    i = next(i for i in bakery if pa.edges[i].rule)
    assert pa.spec_letter(i, {"bread_bakery", "x"}) == {"bread_s", "x"}


def test_spec_letters_of_each_kind():
    pa = product("F a & F b", ["a->c:1", "~->b:1", "a->~:1"])
    by_rule = {e.rule_name: i for i, e in enumerate(pa.edges)}
    assert pa.spec_letter(by_rule["a->c"], {"c", "b"}) == {"a", "b"}
    assert pa.spec_letter(by_rule["~->b"], {"c", "b"}) == {"c"}
    assert pa.spec_letter(by_rule["a->~"], {"c", "b"}) == {"a"}
    passthrough = next(i for i, e in enumerate(pa.edges) if e.rule is None)
    assert pa.spec_letter(passthrough, {"c"}) == {"c"}


def test_trimming_keeps_only_states_reaching_acceptance():
    pa = product("F a & (!b U a)", ["c->b:1"])
    d = pa.d_min()
    assert np.isfinite(d).all()
    unsat = product("F (a & !a)", ["a->b:1"])
    assert unsat.n_states == 1 and unsat.edges == [] and unsat.d_min().tolist() == [np.inf]


def _reaches_acceptance(pa, letters):
    seen, todo = {pa.initial}, [pa.initial]
    while todo:
        q = todo.pop()
        for letter in letters:
            for i in pa.moves(q, letter) + pa.epsilon_moves(q):
                if pa.edges[i].dst not in seen:
                    seen.add(pa.edges[i].dst)
                    todo.append(pa.edges[i].dst)
    return bool(seen & pa.accepting)


def test_explicit_wfse_allows_a_substitution_at_most_once():
    dfa_text = "F (a & X F a)"  # two visits to a; the robot only ever sees b
    once = WFSE.from_spec(
        {
            "states": ["z0", "z1"],
            "initial": "z0",
            "final": ["z0", "z1"],
            "transitions": [{"src": "z0", "dst": "z1", "from": "a", "to": "b", "cost": 5}],
        }
    )
    assert _reaches_acceptance(
        relaxed_product(translate(dfa_text), WFSE.from_rules([parse_rule("a->b:5")])), [frozenset({"b"})]
    )
    limited = relaxed_product(translate(dfa_text), once)
    assert not _reaches_acceptance(limited, [frozenset({"b"})])
    assert _reaches_acceptance(limited, [frozenset({"b"}), frozenset({"a"})])
    assert {z for z, _ in limited.states} == {"z0", "z1"}


def test_final_states_of_the_wfse_matter():
    must_edit = WFSE.from_spec(
        {
            "states": ["z0", "z1"],
            "initial": "z0",
            "final": ["z1"],
            "transitions": [{"src": "z0", "dst": "z1", "from": "a", "to": "b", "cost": 5}],
        }
    )
    pa = relaxed_product(translate("F a"), must_edit)
    assert all(pa.states[q][0] == "z1" for q in pa.accepting)


def test_letter_tables():
    pa = product(EXAMPLE_1, EXAMPLE_1_RULES)
    letters = [
        frozenset(),
        frozenset({"bread_bakery"}),
        frozenset({"ice_cream_s", "unrelated"}),
        frozenset({"bread_bakery", "ice_cream_s"}),
    ]
    t = pa.letter_tables(letters)
    assert t.n_states == pa.n_states and t.n_letters == 4 and t.initial == pa.initial
    assert t.step_indptr.shape == (pa.n_states * 4 + 1,) and t.eps_indptr.shape == (pa.n_states + 1,)
    assert t.step_indptr.dtype == np.int64 and t.step_dst.dtype == np.int32 and t.step_edge.dtype == np.int32
    assert t.accepting.tolist() == [q in pa.accepting for q in range(pa.n_states)]
    for q in range(pa.n_states):
        for c, letter in enumerate(letters):
            dst, weight, edge = t.step(q, c)
            assert list(edge) == pa.moves(q, letter)
            rows = list(zip(dst.tolist(), weight.tolist(), edge.tolist()))
            assert rows == sorted(rows)
            assert all(pa.edges[e].dst == d and pa.edges[e].weight == w for d, w, e in rows)
        dst, weight, edge = t.eps(q)
        assert list(edge) == pa.epsilon_moves(q) and all(pa.edges[e].epsilon for e in edge)
    # the initial state on {bread_bakery, ice_cream_s}: ice cream as is, or also bread from the bakery
    dst, _, edge = t.step(pa.initial, 3)
    assert {(pa.edges[e].rule_name, int(d) in pa.accepting) for d, e in zip(dst, edge)} == {
        (None, False),
        ("bread_s->bread_bakery", True),
    }
