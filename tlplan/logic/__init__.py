"""Temporal logic: formulas (Spot syntax), BDD guards, scLTL -> DFA, HOA."""

from tlplan.logic.bdd import BDD
from tlplan.logic.dfa import DFA
from tlplan.logic.formula import Formula, atoms, check_cosafe, parse, to_nnf, to_text
from tlplan.logic.hoa import dfa_from_hoa, dfa_to_hoa
from tlplan.logic.translate import translate

__all__ = [
    "BDD",
    "DFA",
    "Formula",
    "atoms",
    "check_cosafe",
    "dfa_from_hoa",
    "dfa_to_hoa",
    "parse",
    "to_nnf",
    "to_text",
    "translate",
]
