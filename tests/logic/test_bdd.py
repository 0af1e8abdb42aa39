"""The ROBDD manager: canonicity, restriction, evaluation, cubes, printing."""

from __future__ import annotations

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

from tlplan.logic.bdd import BDD, FALSE, TRUE

NAMES = ("a", "b", "c", "d")


def letters(names=NAMES):
    for bits in itertools.product((False, True), repeat=len(names)):
        yield {n for n, bit in zip(names, bits) if bit}


def truth_table(bdd: BDD, u: int) -> tuple[bool, ...]:
    return tuple(bdd.evaluate(u, letter) for letter in letters())


# A random Boolean expression as a nested tuple, built in a BDD by `build`.
expressions = st.recursive(
    st.sampled_from(NAMES) | st.booleans(),
    lambda sub: st.tuples(st.just("!"), sub) | st.tuples(st.sampled_from(["&", "|", "->"]), sub, sub),
    max_leaves=10,
)


def build(bdd: BDD, e) -> int:
    if isinstance(e, bool):
        return TRUE if e else FALSE
    if isinstance(e, str):
        return bdd.var(e)
    if e[0] == "!":
        return bdd.apply_not(build(bdd, e[1]))
    op = {"&": bdd.apply_and, "|": bdd.apply_or, "->": bdd.implies}[e[0]]
    return op(build(bdd, e[1]), build(bdd, e[2]))


def built(e) -> tuple[BDD, int]:
    """A manager over NAMES and the node of expression ``e`` in it."""
    bdd = BDD()
    bdd.declare(*NAMES)
    return bdd, build(bdd, e)


def value(e, letter) -> bool:
    if isinstance(e, bool):
        return e
    if isinstance(e, str):
        return e in letter
    if e[0] == "!":
        return not value(e[1], letter)
    a, b = value(e[1], letter), value(e[2], letter)
    return {"&": a and b, "|": a or b, "->": (not a) or b}[e[0]]


@settings(max_examples=200, deadline=None)
@given(expressions, expressions)
def test_equal_functions_are_equal_nodes(e1, e2):
    bdd = BDD()
    bdd.declare(*NAMES)
    u, v = build(bdd, e1), build(bdd, e2)
    assert truth_table(bdd, u) == tuple(value(e1, letter) for letter in letters())
    assert (u == v) == (truth_table(bdd, u) == truth_table(bdd, v))


@settings(max_examples=100, deadline=None)
@given(expressions)
def test_cubes_are_a_disjoint_cover(e):
    bdd, u = built(e)
    cubes = [bdd.cube(c) for c in bdd.cubes(u)]
    assert bdd.disjoin(cubes) == u
    for c1, c2 in itertools.combinations(cubes, 2):
        assert bdd.apply_and(c1, c2) == FALSE


@settings(max_examples=100, deadline=None)
@given(expressions, st.dictionaries(st.sampled_from(NAMES), st.booleans()))
def test_restrict_fixes_variables(e, fixed):
    bdd, built_u = built(e)
    u = bdd.restrict(built_u, fixed)
    assert not (bdd.support(u) & set(fixed))
    for letter in letters():
        edited = {n for n in NAMES if fixed.get(n, n in letter)}
        assert bdd.evaluate(u, letter) == value(e, edited)


@settings(max_examples=100, deadline=None)
@given(expressions)
def test_to_str_reparses_to_the_same_function(e):
    from tlplan.logic.formula import parse

    bdd, u = built(e)
    back = parse(bdd.to_str(u))
    assert all(bdd.evaluate(u, letter) == _eval_boolean(back, letter) for letter in letters())


def _eval_boolean(f, letter) -> bool:
    from tlplan.logic.formula import Atom, Const, Unary

    if isinstance(f, Const):
        return f.value
    if isinstance(f, Atom):
        return f.name in letter
    if isinstance(f, Unary):
        return not _eval_boolean(f.arg, letter)
    a, b = _eval_boolean(f.left, letter), _eval_boolean(f.right, letter)
    return a and b if f.op == "&" else a or b


def test_printing():
    bdd = BDD()
    a, b, c = bdd.var("a"), bdd.var("b"), bdd.var("c")
    assert bdd.to_str(TRUE) == "true" and bdd.to_str(FALSE) == "false"
    # Each cube is shrunk to a prime implicant: no literal can be dropped.
    assert bdd.to_str(bdd.apply_or(bdd.apply_and(a, bdd.apply_not(b)), c)) == "c | a & !b"
    assert bdd.to_str(bdd.apply_or(a, b)) == "a | b"
    assert bdd.to_str(bdd.apply_and(a, bdd.apply_not(c)), rename={"a": "0", "c": "2"}) == "0 & !2"


def test_new_variables_keep_old_nodes_canonical():
    bdd = BDD()
    u = bdd.apply_and(bdd.var("a"), bdd.var("b"))
    bdd.declare("z")
    w = bdd.apply_and(bdd.var("b"), bdd.var("a"))
    assert u == w
    assert bdd.support(bdd.apply_or(u, bdd.var("z"))) == {"a", "b", "z"}
    assert bdd.evaluate(u, {"a", "b", "not_a_variable"})


def test_restrict_ignores_unknown_names():
    bdd = BDD()
    a = bdd.var("a")
    assert bdd.restrict(a, {"x": True}) == a
    assert bdd.restrict(a, {"a": False}) == FALSE


@settings(max_examples=150, deadline=None)
@given(expressions)
def test_cover_is_an_irredundant_sum_of_products(e):
    bdd, u = built(e)
    cubes = [bdd.cube({bdd.names[lit // 2]: lit % 2 == 0 for lit in c}) for c in bdd.cover(u)]
    assert bdd.disjoin(cubes) == u
    for i, literals in enumerate(bdd.cover(u)):
        assert bdd.disjoin(cubes[:i] + cubes[i + 1 :]) != u  # no cube can go
        for lit in literals:  # and no literal: the cube would leave u
            kept = {bdd.names[m // 2]: m % 2 == 0 for m in literals if m != lit}
            assert bdd.apply_and(bdd.cube(kept), bdd.apply_not(u)) != FALSE
    assert bdd.printer()(u) == bdd.to_str(u)


def test_thousands_of_variables_need_no_deep_recursion():
    bdd = BDD()
    names = [f"p{i}" for i in range(3000)]
    conj = bdd.conjoin(bdd.var(n) for n in names)
    disj = bdd.disjoin(bdd.literal(n, False) for n in names)
    assert bdd.apply_not(conj) == disj
    assert bdd.apply_or(conj, disj) == TRUE
    assert bdd.restrict(conj, {"p0": True, "p2999": True}) == bdd.conjoin(bdd.var(n) for n in names[1:-1])
    assert bdd.to_str(conj) == " & ".join(names)
    assert bdd.to_str(disj) == " | ".join("!" + n for n in names)
    assert len(bdd.cubes(disj)) == 3000
