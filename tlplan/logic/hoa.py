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
        if kind not in ("space", "newline", "comment"):
            tokens.append(_Tok(kind, m.group(), line))
        line += m.group().count("\n")
        pos = m.end()
    tokens.append(_Tok("eof", "", line))
    return tokens


def dfa_from_hoa(text: str) -> DFA:
    """Read the first automaton of a HOA file as a minimal trimmed DFA.

    Accepts Spot's output: state- or transition-based Büchi marks, labels
    with ``t``, ``f``, ``!``, ``&``, ``|``, parentheses and ``@aliases``.

    Raises
    ------
    AutomatonError
        For malformed HOA (with its line number) or an automaton that is not
        a deterministic, explicitly labelled Büchi automaton.
    """
    return _HoaReader(_tokenize(text)).read()


class _HoaReader(TokenCursor[_Tok]):
    def __init__(self, tokens: list[_Tok]):
        super().__init__(tokens)
        self.bdd = BDD()
        self.ap: list[str] = []
        self.aliases: dict[str, int] = {}
        self.n_states: int | None = None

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
        start = self.header()
        self.expect("marker", "--BODY--")
        return self.body(start)

    def header(self) -> int:
        starts = []
        while self.peek.kind == "header":
            tok = self.advance()
            if tok.text == "States:":
                self.n_states = self.integer()
            elif tok.text == "Start:":
                if starts:
                    raise self.error("more than one Start: state (deterministic automata only)", tok)
                starts.append(self.state_number())
                if self.peek.text == "&":
                    raise self.error("alternating automata (conjunctive Start:) are not supported")
            elif tok.text == "AP:":
                self.read_ap()
            elif tok.text == "Alias:":
                name = self.expect("alias").text
                self.aliases[name] = self.label()
            elif tok.text == "Acceptance:":
                self.read_acceptance(tok)
            else:
                self.skip_values()
        if not starts:
            raise self.error("missing Start: state")
        return starts[0]

    def skip_values(self) -> None:
        while self.peek.kind not in ("header", "marker", "eof"):
            self.advance()

    def read_ap(self) -> None:
        count = self.integer()
        for _ in range(count):
            name = self.expect("string").text[1:-1]
            self.ap.append(re.sub(r"\\(.)", r"\1", name))
            self.bdd.declare(self.ap[-1])

    def read_acceptance(self, tok: _Tok) -> None:
        count = self.advance()
        cond = []
        while self.peek.kind not in ("header", "marker", "eof"):
            cond.append(self.advance().text)
        if count.text != "1" or "".join(cond) != "Inf(0)":
            raise self.error(
                f"unsupported acceptance {count.text} {''.join(cond)!r}: expected Büchi, 'Acceptance: 1 Inf(0)'",
                tok,
            )

    # -- labels ------------------------------------------------------------

    def label(self) -> int:
        return self._fold("|", self.conjunction, self.bdd.apply_or)

    def conjunction(self) -> int:
        return self._fold("&", self.negation, self.bdd.apply_and)

    def _fold(self, op: str, operand, combine) -> int:
        u = operand()
        while self.peek.text == op:
            self.advance()
            u = combine(u, operand())
        return u

    def negation(self) -> int:
        if self.peek.text == "!":
            self.advance()
            return self.bdd.apply_not(self.negation())
        tok = self.advance()
        if tok.kind == "int":
            i = int(tok.text)
            if i >= len(self.ap):
                raise self.error(f"proposition {i} is not declared by AP:", tok)
            return self.bdd.var(self.ap[i])
        if tok.kind == "ident" and tok.text in ("t", "f"):
            return TRUE if tok.text == "t" else FALSE
        if tok.kind == "alias" and tok.text in self.aliases:
            return self.aliases[tok.text]
        if tok.text == "(":
            u = self.label()
            self.expect("punct", ")")
            return u
        raise self.error(f"bad label: unexpected {tok.text or 'end of file'!r}", tok)

    # -- body --------------------------------------------------------------

    def body(self, start: int) -> DFA:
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
        return _as_dfa(self, start, edges, marked_states, names)

    def marks(self) -> bool:
        """Read an optional ``{...}`` acceptance-set list; True if it holds set 0."""
        if self.peek.text != "{":
            return False
        opening = self.advance()
        sets = []
        while self.peek.kind == "int":
            sets.append(self.integer())
        self.expect("punct", "}")
        if any(m != 0 for m in sets):
            raise self.error(f"acceptance set {max(sets)} is not declared (Büchi has set 0 only)", opening)
        return bool(sets)

    def edge(self, src: int) -> tuple[int, int, int, bool]:
        self.expect("punct", "[")
        guard = self.label()
        self.expect("punct", "]")
        dst = self.state_number()
        if self.peek.text == "&":
            raise self.error("universal (alternating) edges are not supported")
        return src, guard, dst, self.marks()


def _as_dfa(reader: _HoaReader, start, edges, marked_states, names) -> DFA:
    """The DFA of "some prefix ends at a mark" (see the module's convention)."""
    states = {start} | {e[0] for e in edges} | {e[2] for e in edges}
    n = reader.n_states if reader.n_states is not None else max(states) + 1
    sink = n  # the absorbing accepting state every accepted prefix leads to
    transitions = [(s, g, sink if marked or d in marked_states else d) for s, g, d, marked in edges]
    transitions.append((sink, TRUE, sink))
    state_names = [names.get(s, str(s)) for s in range(n)] + ["accepted"]
    dfa = DFA(
        tuple(reader.ap),
        reader.bdd,
        n + 1,
        sink if start in marked_states else start,
        frozenset({sink}),
        transitions,
        state_names,
    )
    if not dfa.is_deterministic():
        raise AutomatonError("HOA: the automaton is not deterministic (overlapping guards out of a state)")
    return dfa.minimise()
