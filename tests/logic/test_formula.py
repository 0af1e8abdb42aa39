"""Parsing Spot syntax, spans and carets, negation normal form, co-safety."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tlplan.errors import FormulaSyntaxError, NotCoSafeError
from tlplan.logic.formula import (
    MAX_DEPTH,
    Atom,
    Binary,
    Classes,
    Const,
    Unary,
    atoms,
    check_cosafe,
    depth,
    parse,
    syntactic_classes,
    to_nnf,
    to_text,
)


@pytest.mark.parametrize(
    "text, expected",
    [
        # unary operators bind tightest
        ("F a & b", "(F a) & b"),
        ("!a U b", "(!a) U b"),
        ("X a U b", "(X a) U b"),
        # U R W M bind tighter than &, and are right-associative
        ("a U b & c", "(a U b) & c"),
        ("a U b U c", "a U (b U c)"),
        ("a R b M c W d", "a R (b M (c W d))"),
        # & tighter than |, | tighter than -> and <->, which are right-associative
        ("a | b & c", "a | (b & c)"),
        ("a -> b | c", "a -> (b | c)"),
        ("a -> b -> c", "a -> (b -> c)"),
        ("a <-> b -> c", "a <-> (b -> c)"),
        ("a & b & c", "(a & b) & c"),
        # alternative spellings
        ("<> a && [] b || c", "((F a) & (G b)) | c"),
        ("GFa", "G (F a)"),
        ("1 & 0 | true & false", "(true & false) | (true & false)"),
        ("TRUE & False", "true & false"),
        # xor sits between | and &, as in Spot
        ("a | b xor c & d", "a | (b xor (c & d))"),
        ("a xor b -> c", "(a xor b) -> c"),
        # Spot's other spellings
        ("a => b <=> c", "a -> (b <-> c)"),
        ("a --> b <--> c", "a -> (b <-> c)"),
        ("a ^ b", "a xor b"),
        ("a /\\ b \\/ ~c", "(a & b) | !c"),
        ("a + b", "a | b"),
        ("a V b", "a R b"),
        ("()a", "X a"),
        ("◇ a ∧ □ b → ○ c ↔ ¬d ⊕ e", "(F a & G b) -> (X c <-> (!d xor e))"),
        # associative chains are one balanced tree, however they are parenthesised
        ("a & (b & c) & d", "((a & b) & c) & d"),
    ],
)
def test_precedence(text, expected):
    assert parse(text) == parse(expected)


def test_printing_round_trips():
    for text in ["F bread_s & F ice_cream_s", "!a U b -> c", "(a | b) & c", "X (a U b)", "!(a & b)"]:
        assert parse(to_text(parse(text))) == parse(text)
    assert to_text(parse("a & (b | c)")) == "a & (b | c)"


def test_spans_cover_the_users_text():
    text = "F (a & X b) | c"
    f = parse(text)
    assert f.span == (0, len(text))
    assert text[slice(*f.left.span)] == "F (a & X b)"
    assert text[slice(*f.left.arg.span)] == "(a & X b)"
    assert f.right == Atom("c") and f.right.span == (14, 15)


def test_atoms():
    assert atoms(parse("F (lunch & F groceries) | X lunch")) == ("groceries", "lunch")


@pytest.mark.parametrize(
    "text, column, words",
    [
        ("a &", 3, "missing operand"),
        ("& a", 0, "missing operand"),
        ("(a | b", 0, "unbalanced '('"),
        ("a | b)", 5, "unbalanced ')'"),
        ("a $ b", 2, "unexpected character"),
        ("a b", 2, "expected an operator"),
        ("", 0, "empty formula"),
        ("F", 1, "missing operand"),
        ("Ab", 0, "unexpected character"),
        ("F (a U)", 6, "missing operand"),
        ("(a b)", 3, "expected an operator"),
        ("a xor", 5, "missing operand"),
        ("xor a", 0, "missing operand"),
    ],
)
def test_syntax_errors_point_at_the_column(text, column, words):
    with pytest.raises(FormulaSyntaxError) as info:
        parse(text)
    err = info.value
    assert err.column == column and words in err.reason
    lines = str(err).splitlines()
    assert lines[1].strip() == text.strip() and lines[2].index("^") - 2 == column


def test_nnf_pushes_negations_to_atoms():
    cases = {
        "!F a": "G !a",
        "!G a": "F !a",
        "!(a U b)": "!a R !b",
        "!(a R b)": "!a U !b",
        "!(a W b)": "!a M !b",
        "!(a M b)": "!a W !b",
        "!(a & b)": "!a | !b",
        "!!a": "a",
        "a -> b": "!a | b",
        "!(a -> b)": "a & !b",
        "!true": "false",
    }
    for text, expected in cases.items():
        assert to_nnf(parse(text)) == parse(expected), text
    # X is its own dual (infinite words: the robot goes on), as in Spot's classes
    assert to_nnf(parse("!X a")) == Unary("X", Unary("!", Atom("a")))
    assert to_nnf(parse("a <-> b")) == parse("a & b | !a & !b")
    assert to_nnf(parse("!(a <-> b)")) == parse("a & !b | !a & b")
    assert to_nnf(parse("a xor b")) == parse("a & !b | !a & b")
    assert to_nnf(parse("!(a xor b)")) == parse("a & b | !a & !b")


@pytest.mark.parametrize(
    "text",
    [
        "F bread_s & F ice_cream_s",
        "F a & F (b & F c) & F (d & F e) & F h & (!i U h)",
        "a M b",
        "X X a",
        "!(G a)",
        "!(a R b)",
        "(a <-> b) U c",
        "a -> F b",
        "!(a | !F b)",
        "true",
        "false",
        # Spot's guarantee class: a negated X is an X, <-> and xor join X-only subformulas
        "F a & !X b",
        "Xa <-> Xb",
        "F (X a xor !X X b) U c",
        "!(X a <-> b)",
    ],
)
def test_cosafe_formulas_pass(text):
    nnf = check_cosafe(parse(text), text)
    assert nnf == to_nnf(parse(text))


@pytest.mark.parametrize(
    "text, quoted, column",
    [
        ("F a & G b", "G b", 6),
        ("F a & !F b", "!F b", 6),
        ("a W b", "a W b", 0),
        ("F (a R b)", "a R b", 3),
        ("F a & !X F b", "F b", 9),
        ("!(a -> F b)", "F b", 7),
        ("F a <-> b", "F a <-> b", 0),
        ("a & (X b xor F c)", "X b xor F c", 5),
        ("!(a U b) xor X c", "!(a U b) xor X c", 0),
        ("!(!G a)", "!(!G a)", 0),
    ],
)
def test_not_cosafe_names_the_subformula_as_written(text, quoted, column):
    with pytest.raises(NotCoSafeError) as info:
        check_cosafe(parse(text), text)
    err = info.value
    assert err.reason.startswith(f"not syntactically co-safe: {quoted!r}")
    assert err.column == column
    assert str(err).splitlines()[2].index("^") - 2 == column


def test_not_cosafe_message_explains():
    with pytest.raises(NotCoSafeError, match=r"'G a' \(G is not allowed"):
        check_cosafe(parse("G a"), "G a")
    with pytest.raises(NotCoSafeError, match="in negation normal form: G !a"):
        check_cosafe(parse("!F a"), "!F a")


def test_equality_ignores_spans():
    assert parse("a&b") == parse("  a  &  b ") == Binary("&", Atom("a"), Atom("b"))
    assert parse("(true)") == Const(True)


TOKENS = [
    "a",
    "b",
    "foo_1",
    "true",
    "0",
    "1",
    "!",
    "&",
    "&&",
    "|",
    "||",
    "->",
    "<->",
    "xor",
    "^",
    "=>",
    "<=>",
    "X",
    "F",
    "G",
    "U",
    "R",
    "W",
    "M",
    "<>",
    "[]",
    "(",
    ")",
    " ",
    "$",
    "A",
    "-",
    "<",
    "2",
    "_x",
]


@settings(max_examples=400, deadline=None)
@given(st.lists(st.sampled_from(TOKENS), max_size=14).map("".join) | st.text(max_size=12))
def test_parser_fuzz_raises_only_formula_errors(text):
    try:
        f = parse(text)
        check_cosafe(f, text)
    except (FormulaSyntaxError, NotCoSafeError) as err:
        assert 0 <= err.column <= len(text)
    else:
        assert parse(to_text(f)) == f


def _spot_kind_cases():
    path = Path(__file__).parent / "data" / "spot_kind.txt"
    for line in path.read_text(encoding="utf-8").splitlines():
        if line and not line.startswith("#"):
            formula, letters = line.rsplit(",", 1)
            yield pytest.param(formula, letters, id=formula)


@pytest.mark.parametrize("text, letters", list(_spot_kind_cases()))
def test_classes_are_spots(text, letters):
    """Spot's own verdicts (tests/core/kind.test): safety, guarantee, obligation,
    and the co-safety check accepts exactly the guarantee formulas."""
    f = parse(text)
    classes = syntactic_classes(f)[id(f)]
    assert classes == Classes(safety="s" in letters, guarantee="g" in letters, obligation="o" in letters)
    if classes.guarantee:
        check_cosafe(f, text)
    else:
        with pytest.raises(NotCoSafeError):
            check_cosafe(f, text)


# -- deep and long formulas: no RecursionError, a limit with a caret instead ----


def test_long_flat_chains_are_balanced():
    for n in (1_000, 20_000):
        text = " & ".join(f"p{i}" for i in range(n))
        f = parse(text)
        assert depth(f) == (n - 1).bit_length()
        assert atoms(f) == tuple(sorted(f"p{i}" for i in range(n)))
        assert parse(to_text(f)) == f
        assert check_cosafe(f, text) == f


def test_hundreds_of_parentheses_parse():
    assert parse("(" * 500 + "a" + ")" * 500) == Atom("a")
    chain = "(" * 500 + "a" + "".join(f" & b{i})" for i in range(500))
    assert depth(parse(chain)) == 9  # one balanced conjunction of 501 terms


@pytest.mark.parametrize(
    "text, column",
    [
        ("X " * 500 + "a", 2 * 299),  # the 201st operator from the inside
        ("! " * 500 + "a", 2 * 299),
        ("F (" * 300 + "a" + ")" * 300, 3 * 99),
        (" U ".join(f"a{i}" for i in range(300)), None),
        (" -> ".join(f"a{i}" for i in range(300)), None),
    ],
)
def test_too_deep_formulas_are_refused_with_a_caret(text, column):
    with pytest.raises(FormulaSyntaxError, match="nested too deeply: more than 200 levels") as info:
        parse(text)
    if column is not None:
        assert info.value.column == column
    assert str(info.value).splitlines()[2].index("^") - 2 == info.value.column


def test_the_deepest_formula_allowed_goes_through_every_pass():
    text = "X " * MAX_DEPTH + "a"
    f = parse(text)
    assert depth(f) == MAX_DEPTH
    assert to_text(to_nnf(f)) == text
    assert syntactic_classes(f)[id(f)].guarantee
