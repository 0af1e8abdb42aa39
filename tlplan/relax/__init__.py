"""Relaxation preferences (rules, WFSE) and the relaxed product with the task DFA."""

from tlplan.relax.product import PAEdge, RelaxedAutomaton, relaxed_product
from tlplan.relax.tables import LetterTables
from tlplan.relax.wfse import WFSE, EditTransition, Rule, parse_rule

__all__ = [
    "EditTransition",
    "LetterTables",
    "PAEdge",
    "RelaxedAutomaton",
    "Rule",
    "WFSE",
    "parse_rule",
    "relaxed_product",
]
