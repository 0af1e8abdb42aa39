"""LTL formulas in Spot's infix syntax: parsing, negation normal form, co-safety.

Precedence, from loosest to tightest (as in Spot's grammar):

=============  ===============  =============
operators      meaning          associativity
=============  ===============  =============
``->  <->``    implies, iff     right
``|  ||``      or               left
``&  &&``      and              left
``U R W M``    until & co.      right
``F <> G []``  eventually, always  prefix
``X``          next             prefix
``!``          not              prefix
=============  ===============  =============

Examples
--------
>>> f = parse("F bread_s & F ice_cream_s")
>>> to_text(f)
'F bread_s & F ice_cream_s'
>>> to_text(parse("!a U b -> c"))
'!a U b -> c'
>>> atoms(parse("a U (b | X c)"))
('a', 'b', 'c')
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace

from tlplan.errors import FormulaSyntaxError, NotCoSafeError
from tlplan.logic.tokens import TokenCursor

UNARY_OPS = ("!", "X", "F", "G")
# "WX" (weak next) only appears in negation normal form, as the dual of X.
NNF_ONLY_OPS = ("WX",)
BINARY_OPS = ("&", "|", "->", "<->", "U", "R", "W", "M")
COSAFE_OPS = frozenset({"&", "|", "X", "F", "U", "M"})

ATOM_RE = re.compile(r"[a-z_][a-z0-9_]*")
KEYWORDS = {"true": True, "false": False}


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
    op: str  # one of UNARY_OPS (or "WX" in NNF)
    arg: Formula


@dataclass(frozen=True)
class Binary(Formula):
    op: str  # one of BINARY_OPS
    left: Formula
    right: Formula


# -- lexer -------------------------------------------------------------------

_SYMBOLS = [  # longest first, so "<->" wins over "<>" and "->"
    ("<->", "<->"),
    ("->", "->"),
    ("&&", "&"),
    ("||", "|"),
    ("<>", "F"),
    ("[]", "G"),
    ("!", "!"),
    ("&", "&"),
    ("|", "|"),
    ("(", "("),
    (")", ")"),
]
_LETTER_OPS = set("XFGURWM")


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
    if text[i] in _LETTER_OPS:
        return _Token(text[i], text[i], i, i + 1)
    if text[i] in "01" and not (i + 1 < len(text) and text[i + 1].isalnum()):
        return _Token("const", text[i], i, i + 1)
    return None


def _word_at(text: str, i: int) -> _Token | None:
    m = ATOM_RE.match(text, i)
    if m is None:
        return None
    kind = "const" if m.group() in KEYWORDS else "atom"
    return _Token(kind, m.group(), i, m.end())


# -- parser ------------------------------------------------------------------


def parse(text: str) -> Formula:
    """Parse a formula written in Spot's infix LTL syntax.

    Raises
    ------
    FormulaSyntaxError
        With the column of the offending token (the caret points at it).
    """
    return _Parser(text).parse()


class _Parser(TokenCursor[_Token]):
    """Recursive descent, one method per precedence level."""

    def __init__(self, text: str):
        super().__init__(_tokens(text))
        self.text = text

    def error(self, message: str, column: int) -> FormulaSyntaxError:
        return FormulaSyntaxError(message, self.text, column)

    def parse(self) -> Formula:
        if self.peek.kind == "end":
            raise self.error("empty formula", 0)
        f = self.implication()
        token = self.peek
        if token.kind == ")":
            raise self.error("unbalanced ')'", token.start)
        if token.kind != "end":
            raise self.error(f"expected an operator before {token.text!r}", token.start)
        return f

    def implication(self) -> Formula:
        left = self.disjunction()
        if self.peek.kind in ("->", "<->"):
            op = self.advance().kind
            right = self.implication()
            return Binary(op, left, right, span=(left.span[0], right.span[1]))
        return left

    def disjunction(self) -> Formula:
        return self._left_assoc("|", self.conjunction)

    def conjunction(self) -> Formula:
        return self._left_assoc("&", self.temporal)

    def _left_assoc(self, op: str, operand) -> Formula:
        left = operand()
        while self.peek.kind == op:
            self.advance()
            right = operand()
            left = Binary(op, left, right, span=(left.span[0], right.span[1]))
        return left

    def temporal(self) -> Formula:
        left = self.unary()
        if self.peek.kind in ("U", "R", "W", "M"):
            op = self.advance().kind
            right = self.temporal()
            return Binary(op, left, right, span=(left.span[0], right.span[1]))
        return left

    def unary(self) -> Formula:
        token = self.peek
        if token.kind in UNARY_OPS:
            self.advance()
            arg = self.unary()
            return Unary(token.kind, arg, span=(token.start, arg.span[1]))
        return self.primary()

    def primary(self) -> Formula:
        token = self.advance()
        if token.kind == "atom":
            return Atom(token.text, span=(token.start, token.end))
        if token.kind == "const":
            return Const(token.text in ("true", "1"), span=(token.start, token.end))
        if token.kind == "(":
            inner = self.implication()
            if self.peek.kind != ")":
                raise self.error("unbalanced '(': no matching ')'", token.start)
            close = self.advance()
            return replace(inner, span=(token.start, close.end))
        if token.kind == "end":
            raise self.error("missing operand at the end of the formula", token.start)
        raise self.error(f"missing operand before {token.text!r}", token.start)


# -- printing ----------------------------------------------------------------

_BINDING = {"->": 1, "<->": 1, "|": 2, "&": 3, "U": 4, "R": 4, "W": 4, "M": 4}


def to_text(f: Formula) -> str:
    """Spot syntax, with parentheses wherever precedence alone would not do.

    >>> to_text(parse("a & (b | c)"))
    'a & (b | c)'
    """
    if isinstance(f, Const):
        return "true" if f.value else "false"
    if isinstance(f, Atom):
        return f.name
    if isinstance(f, Unary):
        arg = to_text(f.arg)
        if isinstance(f.arg, Binary):
            arg = f"({arg})"
        if f.op == "WX":
            return f"!X {to_text(f.arg.arg)}" if _is_negation(f.arg) else f"!X !{arg}"
        return f"{f.op}{'' if f.op == '!' else ' '}{arg}"
    left, right = to_text(f.left), to_text(f.right)
    if _needs_parens(f.left, f.op, is_left=True):
        left = f"({left})"
    if _needs_parens(f.right, f.op, is_left=False):
        right = f"({right})"
    return f"{left} {f.op} {right}"


def _is_negation(f: Formula) -> bool:
    return isinstance(f, Unary) and f.op == "!"


def _needs_parens(child: Formula, op: str, is_left: bool) -> bool:
    if not isinstance(child, Binary):
        return False
    if child.op == op and op in ("&", "|"):
        return False
    return _BINDING[child.op] <= _BINDING[op]


def atoms(f: Formula) -> tuple[str, ...]:
    """The atomic propositions of ``f``, sorted."""
    found: set[str] = set()
    stack = [f]
    while stack:
        g = stack.pop()
        if isinstance(g, Atom):
            found.add(g.name)
        elif isinstance(g, Unary):
            stack.append(g.arg)
        elif isinstance(g, Binary):
            stack += (g.left, g.right)
    return tuple(sorted(found))


def is_boolean(f: Formula) -> bool:
    """True when ``f`` has no temporal operator."""
    if isinstance(f, (Const, Atom)):
        return True
    if isinstance(f, Unary):
        return f.op == "!" and is_boolean(f.arg)
    return f.op in ("&", "|", "->", "<->") and is_boolean(f.left) and is_boolean(f.right)


# -- negation normal form ----------------------------------------------------

# Dual of each operator under negation (finite traces: strong X <-> weak X).
_DUAL = {"&": "|", "|": "&", "U": "R", "R": "U", "W": "M", "M": "W", "F": "G", "G": "F", "X": "WX", "WX": "X"}


def to_nnf(f: Formula, negate: bool = False) -> Formula:
    """Push negations down to the atoms; rewrite ``->`` and ``<->``.

    Each new node keeps the span of the user's subformula it comes from, so
    an error on it can quote what the user wrote.  The negation of ``X f`` is
    the weak next ``WX !f`` (true at the last position of a finite trace).

    >>> to_text(to_nnf(parse("!(a U F b)")))
    '!a R G !b'
    """
    if isinstance(f, Const):
        return Const(f.value != negate, span=f.span)
    if isinstance(f, Atom):
        return Unary("!", f, span=f.span) if negate else f
    if isinstance(f, Unary):
        if f.op == "!":
            return replace(to_nnf(f.arg, not negate), span=f.span)
        op = _DUAL[f.op] if negate else f.op
        return Unary(op, to_nnf(f.arg, negate), span=f.span)
    if f.op == "->":
        return to_nnf(Binary("|", Unary("!", f.left, span=f.left.span), f.right, span=f.span), negate)
    if f.op == "<->":
        return to_nnf(_expand_iff(f), negate)
    op = _DUAL[f.op] if negate else f.op
    return Binary(op, to_nnf(f.left, negate), to_nnf(f.right, negate), span=f.span)


def _expand_iff(f: Binary) -> Formula:
    both = Binary("&", f.left, f.right, span=f.span)
    neither = Binary("&", Unary("!", f.left, span=f.left.span), Unary("!", f.right, span=f.right.span), span=f.span)
    return Binary("|", both, neither, span=f.span)


# -- co-safety ---------------------------------------------------------------

_WHY = {
    "G": "G is not allowed",
    "R": "R is not allowed",
    "W": "W is not allowed",
    "WX": "a negated X is a weak next, true at the end of a trace, so it is not allowed",
}
_ALLOWED = "only F, X, U, M, &, |, true, false and (negated) propositions may remain after pushing negations inwards"


def check_cosafe(f: Formula, text: str) -> Formula:
    """Return the negation normal form of ``f`` if it is syntactically co-safe.

    Raises
    ------
    NotCoSafeError
        Naming the first offending subformula as the user wrote it, with the
        caret under its column.

    >>> to_text(check_cosafe(parse("!(!a | !F b)"), "!(!a | !F b)"))
    'a & F b'
    """
    _check_iff(f, text)
    nnf = to_nnf(f)
    bad = _first_not_cosafe(nnf)
    if bad is not None:
        start, end = _unwrapped(text, *bad.span)
        quoted = text[start:end]
        note = "" if parse(quoted) == bad else f"in negation normal form: {to_text(bad)}; "
        raise NotCoSafeError(f"not syntactically co-safe: {quoted!r} ({note}{_WHY[bad.op]}; {_ALLOWED})", text, start)
    return nnf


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


def _check_iff(f: Formula, text: str) -> None:
    for g in _subformulas(f):
        if isinstance(g, Binary) and g.op == "<->" and not (is_boolean(g.left) and is_boolean(g.right)):
            start, end = g.span
            raise NotCoSafeError(
                f"not syntactically co-safe: {text[start:end]!r} ('<->' is only allowed between Boolean subformulas)",
                text,
                start,
            )


def _first_not_cosafe(nnf: Formula) -> Formula | None:
    for g in _subformulas(nnf):
        if isinstance(g, Unary) and g.op in ("G", "WX") or isinstance(g, Binary) and g.op in ("R", "W"):
            return g
    return None


def _subformulas(f: Formula):
    """Pre-order, left to right: the first offender found is the leftmost outermost."""
    stack = [f]
    while stack:
        g = stack.pop()
        yield g
        if isinstance(g, Unary):
            stack.append(g.arg)
        elif isinstance(g, Binary):
            stack += (g.right, g.left)
