r"""LTL formulas in Spot's infix syntax: parsing, negation normal form, co-safety.

Precedence, from loosest to tightest (as in Spot's grammar, ``tl/parse.yy``):

=================  ==================  =============
operators          meaning             associativity
=================  ==================  =============
``->  <->``        implies, iff        right
``|``              or                  left
``xor``            exclusive or        left
``&``              and                 left
``U R W M``        until & co.         right
``F G``            eventually, always  prefix
``X``              next                prefix
``!``              not                 prefix
=================  ==================  =============

Every spelling Spot's lexer accepts for these operators is accepted (see
``_SYMBOLS``); ``&``, ``|`` and ``xor`` chains are associative, so they are
kept as balanced trees, and a 20,000-term conjunction is only 15 levels deep.

Examples
--------
>>> f = parse("F bread_s & F ice_cream_s")
>>> to_text(f)
'F bread_s & F ice_cream_s'
>>> to_text(parse("!a U b -> c"))
'!a U b -> c'
>>> to_text(parse("a /\\ b <=> c ^ d"))
'a & b <-> c xor d'
>>> atoms(parse("a U (b | X c)"))
('a', 'b', 'c')
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from typing import NamedTuple

from tlplan.errors import FormulaSyntaxError, NotCoSafeError

UNARY_OPS = ("!", "X", "F", "G")
BINARY_OPS = ("&", "|", "xor", "->", "<->", "U", "R", "W", "M")
ASSOCIATIVE_OPS = ("&", "|", "xor")

ATOM_RE = re.compile(r"[a-z_][a-z0-9_]*")
KEYWORDS = {"true": True, "false": False}

# How deeply operators may nest (the tree's height: a balanced chain of n
# terms counts log2(n)).  The passes over formulas recurse once or twice per
# level; this keeps them far from Python's recursion limit.
MAX_DEPTH = 200


@dataclass(frozen=True)
class Formula:
    """Base of the AST.  ``span`` is the ``(start, end)`` columns in the user's
    text; it takes no part in equality, so equal formulas compare equal
    whatever their spelling."""

    span: tuple[int, int] = field(default=(0, 0), compare=False, kw_only=True)


@dataclass(frozen=True)
class Const(Formula):
    value: bool


@dataclass(frozen=True)
class Atom(Formula):
    name: str


@dataclass(frozen=True)
class Unary(Formula):
    op: str  # one of UNARY_OPS
    arg: Formula


@dataclass(frozen=True)
class Binary(Formula):
    op: str  # one of BINARY_OPS
    left: Formula
    right: Formula


def children(f: Formula) -> tuple[Formula, ...]:
    if isinstance(f, Unary):
        return (f.arg,)
    if isinstance(f, Binary):
        return (f.left, f.right)
    return ()


def postorder(f: Formula) -> list[Formula]:
    """Every node of ``f`` once, children before parents, without recursion."""
    order: list[Formula] = []
    seen: set[int] = set()
    stack: list[tuple[Formula, bool]] = [(f, False)]
    while stack:
        g, expanded = stack.pop()
        if expanded:
            order.append(g)
        elif id(g) not in seen:  # a DAG (negation normal form) is walked once per node
            seen.add(id(g))
            stack.append((g, True))
            stack += ((c, False) for c in reversed(children(g)))
    return order


def depth(f: Formula) -> int:
    """The height of ``f``'s tree (an atom has depth 0)."""
    heights: dict[int, int] = {}
    for g in postorder(f):
        heights[id(g)] = 1 + max((heights[id(c)] for c in children(g)), default=-1)
    return heights[id(f)]


# -- lexer -------------------------------------------------------------------

# Spot's spellings (``parsetl/scantl.ll``), longest first where one is a
# prefix of another ("<-->" before "<->" before "<>").
_SYMBOLS = [
    ("<-->", "<->"),
    ("<->", "<->"),
    ("<=>", "<->"),
    ("-->", "->"),
    ("->", "->"),
    ("=>", "->"),
    ("&&", "&"),
    ("/\\", "&"),
    ("||", "|"),
    ("\\/", "|"),
    ("<>", "F"),
    ("[]", "G"),
    ("()", "X"),
    ("!", "!"),
    ("~", "!"),
    ("&", "&"),
    ("|", "|"),
    ("+", "|"),
    ("^", "xor"),
    ("(", "("),
    (")", ")"),
]
_UNICODE = {
    "¬": "!", "∧": "&", "∩": "&", "∨": "|", "∪": "|", "⊕": "xor",
    "→": "->", "⟶": "->", "⇒": "->", "⟹": "->", "↔": "<->", "⇔": "<->",
    "◇": "F", "⋄": "F", "♢": "F", "□": "G", "⬜": "G", "◻": "G", "○": "X", "◯": "X",
}  # fmt: skip
_LETTER_OPS = {"X": "X", "F": "F", "G": "G", "U": "U", "R": "R", "V": "R", "W": "W", "M": "M"}
_CONSTANT_RE = re.compile(r"(true|false)(?![A-Za-z0-9_])", re.IGNORECASE)


@dataclass(frozen=True)
class _Token:
    kind: str  # an operator, "(", ")", "atom", "const" or "end"
    text: str
    start: int
    end: int


def _tokens(text: str) -> list[_Token]:
    out: list[_Token] = []
    i = 0
    while i < len(text):
        ch = text[i]
        if ch.isspace():
            i += 1
            continue
        token = _symbol_at(text, i) or _word_at(text, i)
        if token is None:
            raise FormulaSyntaxError(f"unexpected character {ch!r}", text, i)
        out.append(token)
        i = token.end
    out.append(_Token("end", "", len(text), len(text)))
    return out


def _symbol_at(text: str, i: int) -> _Token | None:
    for spelling, kind in _SYMBOLS:
        if text.startswith(spelling, i):
            return _Token(kind, spelling, i, i + len(spelling))
    if text[i] in _UNICODE:
        return _Token(_UNICODE[text[i]], text[i], i, i + 1)
    constant = _CONSTANT_RE.match(text, i)  # before the letters: the F of FALSE is no operator
    if constant:
        return _Token("const", constant.group().lower(), i, constant.end())
    if text[i] in _LETTER_OPS:
        return _Token(_LETTER_OPS[text[i]], text[i], i, i + 1)
    if text[i] in "01" and not (i + 1 < len(text) and text[i + 1].isalnum()):
        return _Token("const", text[i], i, i + 1)
    return None


def _word_at(text: str, i: int) -> _Token | None:
    m = ATOM_RE.match(text, i)
    if m is None:
        return None
    word = m.group()
    kind = "const" if word in KEYWORDS else "xor" if word == "xor" else "atom"
    return _Token(kind, word, i, m.end())


# -- parser ------------------------------------------------------------------

# Binary operators: binding strength (higher binds tighter) and right-associativity.
_BINARY = {
    "->": (1, True),
    "<->": (1, True),
    "|": (2, False),
    "xor": (3, False),
    "&": (4, False),
    "U": (5, True),
    "R": (5, True),
    "W": (5, True),
    "M": (5, True),
}


def parse(text: str) -> Formula:
    """Parse a formula written in Spot's infix LTL syntax.

    Iterative (operator precedence with explicit stacks), so nesting is
    limited only by :data:`MAX_DEPTH`, not by Python's recursion limit.

    Raises
    ------
    FormulaSyntaxError
        With the column of the offending token (the caret points at it).
    """
    return _Parser(text).parse()


class _Chain:
    """An ``&``, ``|`` or ``xor`` chain being read: its terms, built into a
    balanced tree once something else takes it as an operand."""

    def __init__(self, op: str, parts: list[tuple[Formula, int]], span: tuple[int, int]):
        self.op, self.parts, self.span = op, parts, span


class _Parser:
    def __init__(self, text: str):
        self.tokens = _tokens(text)
        self.text = text
        # operands: (formula, depth) or a _Chain; operators: (kind, token) with
        # kind "prefix", "binary" or "("
        self.operands: list = []
        self.operators: list[tuple[str, _Token]] = []

    def error(self, message: str, column: int) -> FormulaSyntaxError:
        return FormulaSyntaxError(message, self.text, column)

    def parse(self) -> Formula:
        if self.tokens[0].kind == "end":
            raise self.error("empty formula", 0)
        want_operand = True
        for token in self.tokens:
            if want_operand:
                want_operand = self.operand_position(token)
            else:
                want_operand = self.operator_position(token)
        f, _ = self.finished(self.operands.pop())
        return f

    def operand_position(self, token: _Token) -> bool:
        """Read ``token`` where an operand must start; True if one still must."""
        if token.kind in UNARY_OPS:
            self.operators.append(("prefix", token))
            return True
        if token.kind == "(":
            self.operators.append(("(", token))
            return True
        if token.kind == "atom":
            self.operands.append((Atom(token.text, span=(token.start, token.end)), 0))
            return False
        if token.kind == "const":
            self.operands.append((Const(token.text in ("true", "1"), span=(token.start, token.end)), 0))
            return False
        if token.kind == "end":
            raise self.error("missing operand at the end of the formula", token.start)
        raise self.error(f"missing operand before {token.text!r}", token.start)

    def operator_position(self, token: _Token) -> bool:
        """Read ``token`` after a complete operand; True if an operand must follow."""
        if token.kind in _BINARY:
            level, right_assoc = _BINARY[token.kind]
            while self.operators and self.operators[-1][0] != "(":
                kind, top = self.operators[-1]
                if kind == "binary":
                    top_level = _BINARY[top.kind][0]
                    if top_level < level or top_level == level and right_assoc:
                        break
                self.reduce()
            self.operators.append(("binary", token))
            return True
        if token.kind == ")":
            while self.operators and self.operators[-1][0] != "(":
                self.reduce()
            if not self.operators:
                raise self.error("unbalanced ')'", token.start)
            opening = self.operators.pop()[1]
            self.operands[-1] = self.parenthesised(self.operands[-1], opening.start, token.end)
            return False
        if token.kind == "end":
            while self.operators:
                if self.operators[-1][0] == "(":
                    raise self.error("unbalanced '(': no matching ')'", self.operators[-1][1].start)
                self.reduce()
            return False
        raise self.error(f"expected an operator before {token.text!r}", token.start)

    @staticmethod
    def parenthesised(operand, start: int, end: int):
        if isinstance(operand, _Chain):
            operand.span = (start, end)
            return operand
        f, d = operand
        return replace(f, span=(start, end)), d

    def reduce(self) -> None:
        """Apply the operator on top of the stack to its operands."""
        kind, token = self.operators.pop()
        if kind == "prefix":
            arg, d = self.finished(self.operands.pop())
            self.operands.append(self.checked(Unary(token.kind, arg, span=(token.start, arg.span[1])), d + 1, token))
            return
        right, left = self.operands.pop(), self.operands.pop()
        if token.kind in ASSOCIATIVE_OPS:
            self.operands.append(self.chained(token.kind, left, right))
            return
        (lf, ld), (rf, rd) = self.finished(left), self.finished(right)
        node = Binary(token.kind, lf, rf, span=(lf.span[0], rf.span[1]))
        self.operands.append(self.checked(node, 1 + max(ld, rd), token))

    def chained(self, op: str, left, right) -> _Chain:
        """``left op right`` as one chain (extending ``left``'s, so a long chain is read in linear time)."""
        chain = left if isinstance(left, _Chain) and left.op == op else _Chain(op, [self.finished(left)], _span(left))
        if isinstance(right, _Chain) and right.op == op:
            chain.parts += right.parts
        else:
            chain.parts.append(self.finished(right))
        chain.span = (chain.span[0], _span(right)[1])
        return chain

    def finished(self, operand) -> tuple[Formula, int]:
        """A formula and its depth: chains become balanced trees of their terms."""
        if not isinstance(operand, _Chain):
            return operand
        parts = operand.parts
        while len(parts) > 1:
            paired = []
            for i in range(0, len(parts) - 1, 2):
                (lf, ld), (rf, rd) = parts[i], parts[i + 1]
                paired.append((Binary(operand.op, lf, rf, span=(lf.span[0], rf.span[1])), 1 + max(ld, rd)))
            parts = paired + parts[len(parts) - len(parts) % 2 :]
        f, d = parts[0]
        return self.checked(replace(f, span=operand.span), d, None)

    def checked(self, f: Formula, d: int, token: _Token | None) -> tuple[Formula, int]:
        if d > MAX_DEPTH:
            column = token.start if token is not None else f.span[0]
            raise self.error(
                f"formula nested too deeply: more than {MAX_DEPTH} levels of operators (tlplan's limit)", column
            )
        return f, d


def _span(operand) -> tuple[int, int]:
    return operand.span if isinstance(operand, _Chain) else operand[0].span


# -- printing ----------------------------------------------------------------

_BINDING = {op: level for op, (level, _) in _BINARY.items()}


def to_text(f: Formula) -> str:
    """Spot syntax, with parentheses wherever precedence alone would not do.

    >>> to_text(parse("a & (b | c)"))
    'a & (b | c)'
    """
    texts: dict[int, str] = {}
    for g in postorder(f):
        if isinstance(g, Const):
            text = "true" if g.value else "false"
        elif isinstance(g, Atom):
            text = g.name
        elif isinstance(g, Unary):
            arg = texts[id(g.arg)]
            arg = f"({arg})" if isinstance(g.arg, Binary) else arg
            text = f"{g.op}{'' if g.op == '!' else ' '}{arg}"
        else:
            assert isinstance(g, Binary)  # the last of the four node kinds
            left, right = texts[id(g.left)], texts[id(g.right)]
            if _needs_parens(g.left, g.op):
                left = f"({left})"
            if _needs_parens(g.right, g.op):
                right = f"({right})"
            text = f"{left} {g.op} {right}"
        texts[id(g)] = text
    return texts[id(f)]


def _needs_parens(child: Formula, op: str) -> bool:
    if not isinstance(child, Binary):
        return False
    if child.op == op and op in ASSOCIATIVE_OPS:
        return False
    return _BINDING[child.op] <= _BINDING[op]


def atoms(f: Formula) -> tuple[str, ...]:
    """The atomic propositions of ``f``, sorted."""
    return tuple(sorted({g.name for g in postorder(f) if isinstance(g, Atom)}))


# -- syntactic classes ---------------------------------------------------------


class Classes(NamedTuple):
    """Spot's syntactic classes of a formula (``tl/formula.cc``).

    ``guarantee`` formulas are the co-safe ones the planner takes: each has
    finite good prefixes.  ``safety`` and ``obligation`` are needed to decide
    ``guarantee`` for ``<->`` and ``xor``, which only the formulas that are
    both safety and guarantee (Boolean and ``X``-only ones) are closed under.
    """

    safety: bool
    guarantee: bool
    obligation: bool


_ALL = Classes(True, True, True)


def syntactic_classes(f: Formula) -> dict[int, Classes]:
    """The classes of every node of ``f``, keyed by ``id(node)``; bottom-up
    as Spot computes them, without recursion.

    >>> f = parse("(Xa <-> XXXc) U (b & Fe)")
    >>> syntactic_classes(f)[id(f)]
    Classes(safety=False, guarantee=True, obligation=True)
    """
    classes: dict[int, Classes] = {}
    for g in postorder(f):
        if isinstance(g, (Const, Atom)):
            c = _ALL
        elif isinstance(g, Unary):
            a = classes[id(g.arg)]
            c = {
                "!": Classes(a.guarantee, a.safety, a.obligation),
                "X": a,
                "F": Classes(False, a.guarantee, a.guarantee),
                "G": Classes(a.safety, False, a.safety),
            }[g.op]
        else:
            assert isinstance(g, Binary)  # the last of the four node kinds
            c = _binary_classes(g.op, classes[id(g.left)], classes[id(g.right)])
        classes[id(g)] = c
    return classes


def _binary_classes(op: str, a: Classes, b: Classes) -> Classes:
    both = Classes(a.safety and b.safety, a.guarantee and b.guarantee, a.obligation and b.obligation)
    if op in ("&", "|"):
        return both
    if op == "->":
        return Classes(a.guarantee and b.safety, a.safety and b.guarantee, both.obligation)
    if op in ("<->", "xor"):
        sg = both.obligation and both.safety and both.guarantee
        return Classes(sg, sg, both.obligation)
    if op == "U":
        return Classes(False, both.guarantee, a.obligation and b.guarantee)
    if op == "M":
        return Classes(False, both.guarantee, a.guarantee and b.obligation)
    if op == "W":
        return Classes(both.safety, False, a.safety and b.obligation)
    return Classes(both.safety, False, a.obligation and b.safety)  # R


# -- negation normal form ----------------------------------------------------

# Dual of each operator under negation.  X is its own dual: on the infinite
# words the planner's tasks describe (the robot goes on), !X f = X !f; that is
# also how Spot classes !X f as a guarantee formula.
_DUAL = {"&": "|", "|": "&", "U": "R", "R": "U", "W": "M", "M": "W", "F": "G", "G": "F", "X": "X"}


def to_nnf(f: Formula, negate: bool = False) -> Formula:
    """Push negations down to the atoms; rewrite ``->``, ``<->`` and ``xor``.

    Each new node keeps the span of the user's subformula it comes from, so
    an error on it can quote what the user wrote.  ``!X f`` becomes ``X !f``.
    Both polarities of a subformula are built once (``<->`` needs both), so
    the result is a DAG of the formula's size; no recursion.

    >>> to_text(to_nnf(parse("!(a U F b)")))
    '!a R G !b'
    >>> to_text(to_nnf(parse("!X a xor b")))
    'X !a & !b | X a & b'
    """
    done: dict[tuple[int, bool], Formula] = {}
    stack: list[tuple[Formula, bool, bool]] = [(f, negate, False)]
    while stack:
        g, neg, ready = stack.pop()
        if (id(g), neg) in done:
            continue
        needs = _nnf_needs(g, neg)
        if ready:
            done[id(g), neg] = _nnf_node(g, neg, [done[id(c), p] for c, p in needs])
        else:
            stack.append((g, neg, True))
            stack += ((c, p, False) for c, p in needs if (id(c), p) not in done)
    return done[id(f), negate]


def _nnf_needs(g: Formula, neg: bool) -> list[tuple[Formula, bool]]:
    """The (subformula, negated?) pairs the NNF of ``g`` (negated if ``neg``) is built from."""
    if isinstance(g, Unary):
        return [(g.arg, neg != (g.op == "!"))]
    if not isinstance(g, Binary):
        return []
    if g.op == "->":
        return [(g.left, not neg), (g.right, neg)]
    if g.op in ("<->", "xor"):
        return [(g.left, False), (g.right, False), (g.left, True), (g.right, True)]
    return [(g.left, neg), (g.right, neg)]


def _nnf_node(g: Formula, neg: bool, parts: list[Formula]) -> Formula:
    span = g.span
    if isinstance(g, Const):
        return Const(g.value != neg, span=span)
    if isinstance(g, Atom):
        return Unary("!", g, span=span) if neg else g
    if isinstance(g, Unary):
        if g.op == "!":
            return replace(parts[0], span=span)
        return Unary(_DUAL[g.op] if neg else g.op, parts[0], span=span)
    assert isinstance(g, Binary)  # the last of the four node kinds
    if g.op == "->":  # !l | r, negated l & !r
        return Binary("&" if neg else "|", *parts, span=span)
    if g.op in ("<->", "xor"):
        left, right, not_left, not_right = parts
        if (g.op == "<->") != neg:  # both or neither
            pairs = ((left, right), (not_left, not_right))
        else:  # exactly one
            pairs = ((left, not_right), (not_left, right))
        return Binary("|", *(Binary("&", a, b, span=span) for a, b in pairs), span=span)
    return Binary(_DUAL[g.op] if neg else g.op, *parts, span=span)


# -- co-safety ---------------------------------------------------------------

_WHY = {"G": "G is not allowed", "R": "R is not allowed", "W": "W is not allowed"}
_ALLOWED = (
    "only F, X, U, M, &, |, true, false and (negated) propositions may remain after pushing negations inwards, "
    "and <-> or xor between Boolean or X-only subformulas"
)


def check_cosafe(f: Formula, text: str) -> Formula:
    """Return the negation normal form of ``f`` if it is a syntactic guarantee formula.

    That is Spot's syntactic guarantee class (``is_syntactic_guarantee``):
    after pushing negations inwards only ``F``, ``X``, ``U``, ``M``, ``&``,
    ``|`` remain, and ``<->`` / ``xor`` only join subformulas that are both
    safety and guarantee (Boolean and ``X``-only ones, as in ``Xa <-> Xb``).

    Raises
    ------
    NotCoSafeError
        Naming the first offending subformula (leftmost outermost) as the
        user wrote it, with the caret under its column.

    >>> to_text(check_cosafe(parse("!(!a | !F b)"), "!(!a | !F b)"))
    'a & F b'
    """
    classes = syntactic_classes(f)
    if not classes[id(f)].guarantee:
        node, negated, span = _first_offender(f, classes)
        start, end = _unwrapped(text, *span)
        quoted = text[start:end]
        if isinstance(node, Binary) and node.op in ("<->", "xor"):
            why = f"'{node.op}' is only allowed between subformulas that are both safety and guarantee (Boolean or X-only)"
        else:
            bad = to_nnf(node, negated)
            assert isinstance(bad, (Unary, Binary))  # an offender is a G, R or W node
            op = bad.op
            note = "" if _is_spelling_of(quoted, bad) else f"in negation normal form: {to_text(bad)}; "
            why = f"{note}{_WHY[op]}; {_ALLOWED}"
        raise NotCoSafeError(f"not syntactically co-safe: {quoted!r} ({why})", text, start)
    return to_nnf(f)


def _first_offender(f: Formula, classes: dict[int, Classes]) -> tuple[Formula, bool, tuple[int, int]]:
    """The leftmost outermost subformula that makes ``f`` no guarantee formula:
    a ``G``, ``R`` or ``W`` once negations are pushed inwards, or a ``<->`` /
    ``xor`` of subformulas that are not both safety and guarantee; with its
    polarity and the span to quote (a negation's, when it is what the user
    negated)."""
    stack: list[tuple[Formula, bool, tuple[int, int]]] = [(f, False, f.span)]
    while stack:
        g, neg, span = stack.pop()
        if isinstance(g, Unary):
            if g.op == "!":
                stack.append((g.arg, not neg, span))
            elif (_DUAL[g.op] if neg else g.op) == "G":
                return g, neg, span
            else:
                stack.append((g.arg, neg, g.arg.span))
        elif isinstance(g, Binary):
            if g.op in ("<->", "xor"):
                if not all(classes[id(c)].safety and classes[id(c)].guarantee for c in (g.left, g.right)):
                    return g, neg, span
            elif (_DUAL.get(g.op, g.op) if neg else g.op) in ("R", "W"):
                return g, neg, span
            else:
                left_neg = neg != (g.op == "->")
                stack += ((g.right, neg, g.right.span), (g.left, left_neg, g.left.span))
    raise AssertionError("a formula that is no guarantee formula has an offending subformula")


def _is_spelling_of(quoted: str, nnf: Formula) -> bool:
    """Whether the user's text already is the negation normal form (then the
    message need not show it).  Big subformulas are not reparsed."""
    if len(quoted) > 200:
        return True
    return parse(quoted) == nnf


def _unwrapped(text: str, start: int, end: int) -> tuple[int, int]:
    """The span without parentheses enclosing all of it."""
    while text[start] == "(" and text[end - 1] == ")" and _closing_paren(text, start) == end - 1:
        start, end = start + 1, end - 1
        while text[start].isspace():
            start += 1
        while text[end - 1].isspace():
            end -= 1
    return start, end


def _closing_paren(text: str, open_at: int) -> int:
    depth = 0
    for i in range(open_at, len(text)):
        depth += {"(": 1, ")": -1}.get(text[i], 0)
        if depth == 0:
            return i
    return -1
