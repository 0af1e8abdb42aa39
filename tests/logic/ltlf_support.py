"""Test support: a direct, slow LTLf evaluator (finite traces, strong X) used
as the oracle, and hypothesis strategies for random co-safe formulas."""

from __future__ import annotations

from hypothesis import strategies as st

from tlplan.logic.formula import Atom, Binary, Const, Formula, Unary

AP = ("a", "b", "c")
PAPER_FORMULAS = [
    "F bread_s & F ice_cream_s",  # Example 1
    "F a & F (b & F c) & F (d & F e) & F h & (!i U h)",  # Section IV-A
    "F (groceries & F (fuel & F bakery))",  # phi1
    "(F lunch & F (groceries | coffee) & F bakery) | (F fuel & F (breakfast & F bookstore))",  # phi2
    "F lunch & F (groceries & F coffee) & F bakery & F (fuel & F (breakfast & F bookstore)) & (!rest U bakery)",
    "F a & F b & F c & F d & F e",
]

_atom = st.sampled_from(AP).map(Atom)
_literal = _atom | _atom.map(lambda a: Unary("!", a)) | st.booleans().map(Const)
boolean_formulas = st.recursive(
    _literal,
    lambda sub: (
        st.builds(Binary, st.sampled_from(["&", "|", "->", "<->"]), sub, sub) | sub.map(lambda f: Unary("!", f))
    ),
    max_leaves=3,
)
cosafe_formulas = st.recursive(
    boolean_formulas,
    lambda sub: (
        st.builds(Binary, st.sampled_from(["&", "|", "U", "M"]), sub, sub)
        | st.builds(Unary, st.sampled_from(["X", "F"]), sub)
        | st.builds(lambda b, f: Binary("->", b, f), boolean_formulas, sub)
    ),
    max_leaves=7,
)
# Spot's safety-and-guarantee fragment: Boolean and X only, closed under <-> and xor.
x_only_formulas = st.recursive(
    boolean_formulas,
    lambda sub: (
        st.builds(Binary, st.sampled_from(["&", "|", "<->", "xor"]), sub, sub)
        | st.builds(Unary, st.sampled_from(["X", "!"]), sub)
    ),
    max_leaves=4,
)
guarantee_formulas = st.recursive(
    cosafe_formulas | st.builds(Binary, st.sampled_from(["<->", "xor"]), x_only_formulas, x_only_formulas),
    lambda sub: st.builds(Binary, st.sampled_from(["&", "|", "U"]), sub, sub) | st.builds(Unary, st.just("F"), sub),
    max_leaves=4,
)
words = st.lists(st.frozensets(st.sampled_from(AP)), min_size=1, max_size=6)


def holds(f: Formula, word: list, i: int = 0) -> bool:
    """Whether the non-empty finite ``word`` satisfies ``f`` from position ``i``
    (LTLf, strong X; a negated X is LTLf's weak next, so the DFA's language is
    checked on the negation normal form, where ``!X f`` is ``X !f``)."""
    n = len(word)
    if isinstance(f, Const):
        return f.value
    if isinstance(f, Atom):
        return f.name in word[i]
    if isinstance(f, Unary):
        if f.op == "!":
            return not holds(f.arg, word, i)
        if f.op == "X":
            return i + 1 < n and holds(f.arg, word, i + 1)
        if f.op == "F":
            return any(holds(f.arg, word, j) for j in range(i, n))
        return all(holds(f.arg, word, j) for j in range(i, n))  # G
    left = lambda j: holds(f.left, word, j)  # noqa: E731
    right = lambda j: holds(f.right, word, j)  # noqa: E731
    if f.op == "&":
        return left(i) and right(i)
    if f.op == "|":
        return left(i) or right(i)
    if f.op == "->":
        return not left(i) or right(i)
    if f.op == "<->":
        return left(i) == right(i)
    if f.op == "xor":
        return left(i) != right(i)
    if f.op == "U":
        return any(right(j) and all(left(k) for k in range(i, j)) for j in range(i, n))
    if f.op == "M":
        return any(left(j) and right(j) and all(right(k) for k in range(i, j)) for j in range(i, n))
    if f.op == "R":
        return not any(not right(j) and all(not left(k) for k in range(i, j)) for j in range(i, n))
    # W: a U b, or a holds to the end
    return any(right(j) and all(left(k) for k in range(i, j)) for j in range(i, n)) or all(left(j) for j in range(i, n))


def some_prefix_holds(f: Formula, word: list) -> bool:
    """The DFA language: some non-empty prefix of ``word`` satisfies ``f``."""
    return any(holds(f, word[:k]) for k in range(1, len(word) + 1))
