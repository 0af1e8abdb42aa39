"""Cross-check of the native translator against MONA, through ltlf2dfa.

MONA computes the minimal DFA of the LTLf language (complete, rejecting sink
included).  For the co-safe fragment the LTLf
language is closed under extension, so it equals tlplan's "some prefix
satisfies" language on non-empty words.  The empty word (which MONA's
position-0 encoding may treat specially) is factored out by giving both
automata a fresh non-accepting initial state before minimising.
"""

from __future__ import annotations

import random
import re
import shutil
import subprocess

import pytest
from hypothesis import HealthCheck, given, settings
from ltlf_support import PAPER_FORMULAS, cosafe_formulas

from tlplan.logic.bdd import BDD
from tlplan.logic.dfa import DFA
from tlplan.logic.formula import Atom, Const, Formula, Unary, parse, to_text
from tlplan.logic.translate import translate

pytestmark = [
    pytest.mark.mona,
    pytest.mark.skipif(shutil.which("mona") is None, reason="the mona binary is not installed"),
]

CORPUS = PAPER_FORMULAS + [
    # X
    "X a",
    "X X a",
    "X (a & X b)",
    "X a | X X b",
    "F (a & X !b)",
    "a & X (b | X c)",
    "X (a U b)",
    # U and M
    "a U b",
    "(a U b) U c",
    "a U (b U c)",
    "!a U (b & X c)",
    "a M b",
    "(a | b) M c",
    "a M (b U c)",
    "(a U b) & (c U d)",
    "F a U b",
    # nested F
    "F (a & F (b & F (c & F d)))",
    "F (a & X F b)",
    "F (a & F b) & F (b & F a)",
    # disjunctions of conjunctions
    "(F a & F b) | (F c & F d)",
    "(a & X b) | (c & X d)",
    "(F a & F b & F c) | (F d & X e)",
    "(F a | F b) & (F c | F d) & (F e | F h)",
    # Boolean corners
    "a & !a | F b",
    "(a <-> b) U c",
    "!(a | !F b)",
    "a -> F b",
]


def _mona_syntax(f: Formula) -> str:
    """ltlf2dfa's syntax, fully parenthesised (its U/R precedences differ from Spot's)."""
    if isinstance(f, Const):
        return "true" if f.value else "false"
    if isinstance(f, Atom):
        return f.name
    if isinstance(f, Unary):
        return f"{f.op}({_mona_syntax(f.arg)})"
    left, right = _mona_syntax(f.left), _mona_syntax(f.right)
    if f.op == "M":  # a M b == b U (a & b)
        return f"(({right}) U (({left}) & ({right})))"
    return f"(({left}) {f.op} ({right}))"


def _mona_dfa(text: str, tmp_path) -> DFA:
    """MONA's DFA of the LTLf formula, from MONA's own listing.

    ltlf2dfa builds the MONA program; MONA is run here on a private file
    (ltlf2dfa writes a fixed file inside its package, and its DOT output
    simplifies guards with sympy, which takes seconds).  MONA's state 0 only
    reads the dummy position before the trace: the real initial state is its
    successor.  Free variables are the atoms, upper-cased.
    """
    from ltlf2dfa.base import MonaProgram
    from ltlf2dfa.parser.ltlf import LTLfParser

    program = tmp_path / "formula.mona"
    program.write_text(MonaProgram(LTLfParser()(_mona_syntax(parse(text)))).mona_program())
    listing = subprocess.run(
        ["mona", "-q", "-u", "-w", str(program)], capture_output=True, text=True, check=True, timeout=60
    ).stdout
    names = [v.lower() for v in re.search(r"free variables:([^\n]*)", listing).group(1).split()]
    accepting = {int(s) for s in re.search(r"Accepting states:([^\n]*)", listing).group(1).split()}
    bdd = BDD()
    bdd.declare(*names)
    transitions = []
    for src, bits, dst in re.findall(r"State (\d+): ([01X]*) -> state (\d+)", listing):
        cube = {n: b == "1" for n, b in zip(names, bits) if b != "X"}
        transitions.append((int(src), bdd.cube(cube), int(dst)))
    n = 1 + max(max(s, d) for s, _, d in transitions)
    dummy = DFA(tuple(names), bdd, n, 0, frozenset(accepting), transitions)
    initial = dummy.step(0, set())
    real = [t for t in transitions if t[0] != 0]
    return DFA(tuple(names), bdd, n, initial, frozenset(accepting), real)


def _without_empty_word(dfa: DFA) -> DFA:
    """The same language on non-empty words, the empty word rejected."""
    fresh = dfa.n_states
    extra = [(fresh, g, d) for g, d in dfa.out(dfa.initial)]
    return DFA(dfa.ap, dfa.bdd, fresh + 1, fresh, dfa.accepting, dfa.transitions + extra).minimise()


@pytest.mark.parametrize("text", CORPUS)
def test_same_minimal_automaton_as_mona(text, tmp_path):
    ours = translate(text)
    mona = _without_empty_word(_mona_dfa(text, tmp_path))
    assert _without_empty_word(ours).n_states == mona.n_states == ours.n_states
    rng = random.Random(text)
    props = sorted(set(ours.ap) | set(mona.ap))
    for _ in range(1500):
        word = [frozenset(p for p in props if rng.random() < 0.3) for _ in range(rng.randint(1, 8))]
        assert ours.accepts(word) == mona.accepts(word), word


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(cosafe_formulas)
def test_random_formulas_have_mona_state_counts(tmp_path, f):
    text = to_text(f)
    assert translate(text).n_states == _without_empty_word(_mona_dfa(text, tmp_path)).n_states, text
