"""Reading and writing DFAs in the HOA v1 format (as Spot produces and accepts it).

Convention for finite words.  HOA describes omega-automata, so a DFA is
written as a state-based Büchi automaton whose accepting states each carry a
``[t]`` self-loop.  Acceptance of a co-safe formula's DFA is absorbing, so the
infinite extension of a word visits an accepting state infinitely often
exactly when the finite word reached one: Büchi acceptance of the extension
equals DFA acceptance, and Spot reads the file with its usual meaning.

When reading, Büchi marks are taken with the finite-word meaning of Spot's
LTLf tools (``ltl2tgba --ltlf``, ``to_finite``): a marked state, or a marked
transition, means "the word may end here".  Since tlplan's DFAs accept a
word when some prefix is accepted, marked states become absorbing (edges into
them, and marked edges, lead to one accepting sink with a ``true``
self-loop); the result is then trimmed and minimised.

Examples
--------
>>> from tlplan.logic.translate import translate
>>> text = dfa_to_hoa(translate("a U b"))
>>> print(text)  # doctest: +NORMALIZE_WHITESPACE
HOA: v1
States: 2
Start: 0
AP: 2 "a" "b"
acc-name: Buchi
Acceptance: 1 Inf(0)
properties: trans-labels explicit-labels state-acc deterministic
--BODY--
State: 0
[0&!1] 0
[1] 1
State: 1 {0}
[t] 1
--END--
>>> dfa_from_hoa(text).n_states
2
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from tlplan.errors import AutomatonError
from tlplan.logic.bdd import BDD, FALSE, TRUE
from tlplan.logic.dfa import DFA
from tlplan.logic.tokens import TokenCursor


def dfa_to_hoa(dfa: DFA, name: str | None = None) -> str:
    """HOA v1 text of ``dfa`` (see the module's convention).

    Raises
    ------
    AutomatonError
        If an accepting state is not absorbing: its Büchi reading would differ.
    """
    for s in dfa.accepting:
        if dfa.out(s) != [(TRUE, s)]:
            raise AutomatonError(f"cannot write state {s} as HOA: accepting states must be absorbing")
    label = _hoa_labels(dfa.bdd, {p: str(i) for i, p in enumerate(dfa.ap)})
    lines = ["HOA: v1"]
    if name is not None:
        lines.append(f"name: {_quote(name)}")
    lines += [
        f"States: {dfa.n_states}",
        f"Start: {dfa.initial}",
        " ".join(["AP:", str(len(dfa.ap))] + [_quote(p) for p in dfa.ap]),
        "acc-name: Buchi",
        "Acceptance: 1 Inf(0)",
        "properties: trans-labels explicit-labels state-acc deterministic",
        "--BODY--",
    ]
    for s in range(dfa.n_states):
        lines.append(f"State: {s}" + (" {0}" if s in dfa.accepting else ""))
        lines += [f"[{label(g)}] {d}" for g, d in dfa.out(s)]
    lines.append("--END--")
    return "\n".join(lines) + "\n"


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _hoa_labels(bdd: BDD, index: dict[str, str]):
    """Guards as HOA labels (``t``, ``f``, ``0&!1 | 2``), each BDD node printed once."""
    show = bdd.printer(index, conjunction="&")
    return lambda guard: "t" if guard == TRUE else "f" if guard == FALSE else show(guard)


# -- reader ------------------------------------------------------------------

_TOKEN_RE = re.compile(
    r"""(?P<space>[ \t\r]+)|(?P<newline>\n)|(?P<comment>/\*.*?\*/)
    |(?P<header>[A-Za-z_][A-Za-z0-9_-]*:)|(?P<marker>--[A-Z]+--)
    |(?P<string>"(?:[^"\\]|\\.)*")|(?P<int>\d+)|(?P<alias>@[A-Za-z0-9_-]+)
    |(?P<ident>[A-Za-z_][A-Za-z0-9_-]*)|(?P<punct>[\[\]{}()&|!])""",
    re.VERBOSE | re.DOTALL,
)


@dataclass(frozen=True)
class _Tok:
    kind: str
    text: str
    line: int


def _tokenize(text: str) -> list[_Tok]:
    tokens, line, pos = [], 1, 0
    while pos < len(text):
        m = _TOKEN_RE.match(text, pos)
        if m is None:
            raise AutomatonError(f"HOA line {line}: unexpected character {text[pos]!r}")
        kind = m.lastgroup
        if kind is not None and kind not in ("space", "newline", "comment"):
            tokens.append(_Tok(kind, m.group(), line))
        line += m.group().count("\n")
        pos = m.end()
    tokens.append(_Tok("eof", "", line))
    return tokens


def dfa_from_hoa(text: str) -> DFA:
    """Read the first automaton of a HOA file as a minimal trimmed DFA.

    Accepts Spot's and Owl's output: state- or transition-based Büchi
    marks, labels with ``t``, ``f``, ``!``, ``&``, ``|``, parentheses and
    ``@aliases``; nondeterministic automata and several ``Start:`` states,
    determinised by subset construction (then trimmed and minimised).

    Raises
    ------
    AutomatonError
        For malformed HOA (with its line number), or what tlplan cannot
        read as a finite-word automaton: acceptance other than Büchi (or
        ``0 f``), an ``acc-name`` that contradicts ``Acceptance``,
        alternation, state labels, implicit labels.
    """
    return _HoaReader(_tokenize(text)).read()


# acc-name values and the Acceptance: each stands for, as far as tlplan reads them.
_ACCEPTANCE = {"Buchi": ("1", "Inf(0)"), "none": ("0", "f")}
MAX_SUBSETS = 1_000_000  # states the subset construction may build


class _HoaReader(TokenCursor[_Tok]):
    def __init__(self, tokens: list[_Tok]):
        super().__init__(tokens)
        self.bdd = BDD()
        self.ap: list[str] = []
        self.aliases: dict[str, int] = {}
        self.n_states: int | None = None
        self.acc_name: tuple[_Tok, str] | None = None
        self.acceptance: tuple[_Tok, str, str] | None = None

    # -- token helpers -----------------------------------------------------

    def error(self, message: str, tok: _Tok | None = None) -> AutomatonError:
        return AutomatonError(f"HOA line {(tok or self.peek).line}: {message}")

    def expect(self, kind: str, text: str | None = None) -> _Tok:
        tok = self.advance()
        if tok.kind != kind or (text is not None and tok.text != text):
            want = text or kind
            raise self.error(f"expected {want}, found {tok.text or 'end of file'!r}", tok)
        return tok

    def integer(self) -> int:
        return int(self.expect("int").text)

    def state_number(self) -> int:
        tok = self.peek
        s = self.integer()
        if self.n_states is not None and s >= self.n_states:
            raise self.error(f"state {s} is out of range (States: {self.n_states})", tok)
        return s

    # -- header ------------------------------------------------------------

    def read(self) -> DFA:
        first = self.expect("header", "HOA:")
        version = self.expect("ident")
        if version.text != "v1":
            raise self.error(f"unsupported HOA version {version.text!r}", first)
        starts = self.header()
        self.expect("marker", "--BODY--")
        return self.body(starts)

    def header(self) -> list[int]:
        starts: list[int] = []
        while self.peek.kind == "header":
            tok = self.advance()
            if tok.text == "States:":
                self.n_states = self.integer()
            elif tok.text == "Start:":
                starts.append(self.state_number())
                if self.peek.text == "&":
                    raise self.error("alternating automata (conjunctive Start:) are not supported")
            elif tok.text == "AP:":
                self.read_ap()
            elif tok.text == "Alias:":
                name = self.expect("alias").text
                self.aliases[name] = self.label()
            elif tok.text == "Acceptance:":
                self.acceptance = (tok, self.advance().text, "".join(t.text for t in self.values()))
            elif tok.text == "acc-name:":
                self.acc_name = (tok, " ".join(t.text for t in self.values()))
            else:
                self.values()
        if not starts:
            raise self.error("missing Start: state")
        self.check_acceptance()
        return starts

    def values(self) -> list[_Tok]:
        """The tokens up to the next header or marker."""
        out = []
        while self.peek.kind not in ("header", "marker", "eof"):
            out.append(self.advance())
        return out

    def read_ap(self) -> None:
        count = self.integer()
        for _ in range(count):
            name = self.expect("string").text[1:-1]
            self.ap.append(re.sub(r"\\(.)", r"\1", name))
            self.bdd.declare(self.ap[-1])

    def check_acceptance(self) -> None:
        """Büchi (``1 Inf(0)``: a mark means "the word may end here") or
        nothing accepted (``0 f``); ``acc-name``, when given, must agree."""
        if self.acceptance is None:
            raise self.error("missing Acceptance: (tlplan reads Büchi, 'Acceptance: 1 Inf(0)')")
        tok, count, cond = self.acceptance
        if (count, cond) not in _ACCEPTANCE.values():
            raise self.error(
                f"unsupported acceptance {count} {cond!r}: tlplan reads finite-word automata as Büchi, "
                "'Acceptance: 1 Inf(0)' (a mark means the word may end there), or '0 f' (nothing accepted)",
                tok,
            )
        if self.acc_name is not None:
            name_tok, name = self.acc_name
            if _ACCEPTANCE.get(name) != (count, cond):
                raise self.error(f"acc-name: {name} does not match Acceptance: {count} {cond}", name_tok)
        self.buchi = cond == "Inf(0)"

    # -- labels ------------------------------------------------------------

    def label(self) -> int:
        """A label expression as a BDD: ``!`` over ``&`` over ``|``, operator
        precedence on explicit stacks (no recursion however deep the nesting)."""
        operands: list[int] = []
        operators: list[_Tok] = []
        binding = {"|": 1, "&": 2, "!": 3}
        want_operand = True
        while True:
            tok = self.peek
            if want_operand:
                self.advance()
                if tok.text in ("!", "("):
                    operators.append(tok)
                    continue
                operands.append(self.atom(tok))
                want_operand = False
            elif tok.text in ("&", "|"):
                self.advance()
                while operators and operators[-1].text != "(" and binding[operators[-1].text] >= binding[tok.text]:
                    self.apply(operators.pop(), operands)
                operators.append(tok)
                want_operand = True
            elif tok.text == ")" and any(o.text == "(" for o in operators):
                self.advance()
                while operators[-1].text != "(":
                    self.apply(operators.pop(), operands)
                operators.pop()
            else:
                break
        while operators:
            if operators[-1].text == "(":
                raise self.error(f"expected ), found {self.peek.text or 'end of file'!r}")
            self.apply(operators.pop(), operands)
        return operands[0]

    def apply(self, op: _Tok, operands: list[int]) -> None:
        if op.text == "!":
            operands.append(self.bdd.apply_not(operands.pop()))
        else:
            right, left = operands.pop(), operands.pop()
            operands.append((self.bdd.apply_and if op.text == "&" else self.bdd.apply_or)(left, right))

    def atom(self, tok: _Tok) -> int:
        if tok.kind == "int":
            i = int(tok.text)
            if i >= len(self.ap):
                raise self.error(f"proposition {i} is not declared by AP:", tok)
            return self.bdd.var(self.ap[i])
        if tok.kind == "ident" and tok.text in ("t", "f"):
            return TRUE if tok.text == "t" else FALSE
        if tok.kind == "alias" and tok.text in self.aliases:
            return self.aliases[tok.text]
        raise self.error(f"bad label: unexpected {tok.text or 'end of file'!r}", tok)

    # -- body --------------------------------------------------------------

    def body(self, starts: list[int]) -> DFA:
        edges: list[tuple[int, int, int, bool]] = []  # (src, guard, dst, marked)
        marked_states: set[int] = set()
        names: dict[int, str] = {}
        seen: set[int] = set()
        while self.peek.kind == "header" and self.peek.text == "State:":
            head = self.advance()
            if self.peek.text == "[":
                raise self.error("state labels are not supported (use transition labels)")
            s = self.state_number()
            if s in seen:
                raise self.error(f"state {s} is defined twice", head)
            seen.add(s)
            if self.peek.kind == "string":
                names[s] = self.advance().text[1:-1]
            if self.marks():
                marked_states.add(s)
            while self.peek.text == "[":
                edges.append(self.edge(s))
            if self.peek.kind == "int":
                raise self.error("implicit labels are not supported (write [label] before each successor)")
        self.expect("marker", "--END--")
        if not self.buchi:  # '0 f': no word is accepted, whatever the marks say
            edges = [(src, g, d, False) for src, g, d, _ in edges]
            marked_states = set()
        return _determinised(self, starts, edges, marked_states, names)

    def marks(self) -> bool:
        """Read an optional ``{...}`` acceptance-set list; True if it holds set 0."""
        if self.peek.text != "{":
            return False
        opening = self.advance()
        sets = []
        while self.peek.kind == "int":
            sets.append(self.integer())
        self.expect("punct", "}")
        if any(m != 0 for m in sets) or sets and not self.buchi:
            declared = "Büchi has set 0 only" if self.buchi else "'0 f' has none"
            raise self.error(f"acceptance set {max(sets)} is not declared ({declared})", opening)
        return bool(sets)

    def edge(self, src: int) -> tuple[int, int, int, bool]:
        self.expect("punct", "[")
        guard = self.label()
        self.expect("punct", "]")
        dst = self.state_number()
        if self.peek.text == "&":
            raise self.error("universal (alternating) edges are not supported")
        return src, guard, dst, self.marks()


def _determinised(reader: _HoaReader, starts, edges, marked_states, names) -> DFA:
    """The minimal DFA of "some prefix ends at a mark" (the module's convention).

    Edges into marked states and marked edges lead to one accepting sink
    with a ``true`` self-loop; the subset construction then runs on sets of
    states, a set holding the sink being the accepting sink itself.  Each
    set's successors are found symbolically: its edges split the letters
    into cells, each cell the set of states its letters lead to.
    """
    bdd = reader.bdd
    sink = -1
    out: dict[int, list[tuple[int, int]]] = {}
    for s, g, d, marked in edges:
        if g != FALSE:
            out.setdefault(s, []).append((g, sink if marked or d in marked_states else d))
    accept = frozenset({sink})
    initial = accept if marked_states.intersection(starts) else frozenset(starts)
    number = {initial: 0}
    order = [initial]
    transitions = []
    for subset in order:  # grows while iterating: breadth-first
        if subset == accept:
            transitions.append((number[subset], TRUE, number[subset]))
            continue
        for dsts, guard in _successor_cells(bdd, [e for s in sorted(subset) for e in out.get(s, ())]).items():
            target = accept if sink in dsts else dsts
            if target not in number:
                if len(order) >= MAX_SUBSETS:
                    raise AutomatonError(f"HOA: determinising needs more than {MAX_SUBSETS} states")
                number[target] = len(order)
                order.append(target)
            transitions.append((number[subset], guard, number[target]))
    state_names = [_subset_name(subset, names) for subset in order]
    accepting = frozenset({number[accept]} if accept in number else ())
    return DFA(tuple(reader.ap), bdd, len(order), 0, accepting, transitions, state_names).minimise()


def _successor_cells(bdd: BDD, edges: list[tuple[int, int]]) -> dict[frozenset, int]:
    """``{set of destinations: letters leading there}`` for edges leaving one set
    of states; the letters leading nowhere are left out."""
    cells: dict[frozenset, int] = {frozenset(): TRUE}
    for guard, dst in edges:
        split: dict[frozenset, int] = {}
        for dsts, letters in cells.items():
            for target, part in (
                (dsts | {dst}, bdd.apply_and(letters, guard)),
                (dsts, bdd.apply_and(letters, bdd.apply_not(guard))),
            ):
                if part != FALSE:
                    split[target] = bdd.apply_or(split[target], part) if target in split else part
        cells = split
    cells.pop(frozenset(), None)
    return cells


def _subset_name(subset: frozenset, names: dict[int, str]) -> str:
    if -1 in subset:
        return "accepted"
    shown = [names.get(s, str(s)) for s in sorted(subset)]
    return shown[0] if len(shown) == 1 else "{" + ", ".join(shown) + "}"
