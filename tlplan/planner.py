"""The pipeline: a validated problem -> environment and automata -> search task.

This is the one place where the layers meet; the library API (``tlplan.api``)
and the studies call it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from tlplan import guard
from tlplan.env import load_environment
from tlplan.env.ts import TransitionSystem
from tlplan.errors import AutomatonError, ProblemError
from tlplan.logic.dfa import DFA
from tlplan.problem import Problem
from tlplan.relax.product import RelaxedAutomaton, relaxed_product
from tlplan.relax.wfse import WFSE
from tlplan.search import Limits, solve
from tlplan.search.task import ProductTask, SearchResult
from tlplan.settings import DEFAULT_ENGINE, resolve_search


@dataclass
class Planning:
    """Everything built for one problem, kept for reporting and verification."""

    problem: Problem
    ts: TransitionSystem
    dfa: DFA
    wfse: WFSE
    pa: RelaxedAutomaton
    task: ProductTask
    load_s: float
    automaton_s: float


def build_specification(problem: Problem, max_states: int | None = None) -> tuple[DFA, WFSE]:
    """Translate the problem's formula (or read its HOA file) and build its WFSE."""
    from tlplan.inputs import MAX_AUTOMATON_BYTES, read_bytes
    from tlplan.logic.hoa import dfa_from_hoa
    from tlplan.logic.translate import translate

    with problem.located(("formula",)):
        if problem.hoa_path is not None:
            text = read_bytes(problem.hoa_path, "automaton file", MAX_AUTOMATON_BYTES, AutomatonError)
            dfa = dfa_from_hoa(text.decode("utf-8", errors="replace"))
        else:
            assert problem.formula is not None  # a problem has a formula or a HOA file
            dfa = translate(problem.formula, max_states=max_states)
    with problem.located(("relaxations",)):
        wfse = wfse_of(problem.relaxations)
    return dfa, wfse


def build_automata(problem: Problem, max_states: int | None = None) -> tuple[DFA, WFSE, RelaxedAutomaton]:
    """The DFA, the WFSE and their relaxed product (each at most ``max_states`` states)."""
    dfa, wfse = build_specification(problem, max_states)
    with problem.located(("relaxations",)):
        return dfa, wfse, relaxed_product(dfa, wfse, max_states)


def wfse_of(relaxations) -> WFSE:
    """The WFSE of a problem's ``relaxations:`` value (rule list or explicit WFSE)."""
    from tlplan.relax.wfse import Rule

    if isinstance(relaxations, dict):
        return WFSE.from_spec(relaxations["wfse"])
    rules = [Rule.from_dict(r) for r in relaxations or []]
    return WFSE.from_rules(rules)


def load_env(problem: Problem, cache_dir: Path | None = None, use_cache: bool = True) -> TransitionSystem:
    """The problem's environment; load errors point at its ``environment.<kind>`` line."""
    if problem.environment is None:
        raise ProblemError(
            "this problem has no environment (its graph was given in Python: pass the plan's own)",
            path=("environment",),
        )
    with problem.located(("environment", problem.env_kind)):
        return load_environment(problem.environment, cache_dir, use_cache=use_cache)


def build(
    problem: Problem,
    cache_dir: Path | None = None,
    *,
    ts: TransitionSystem | None = None,
    max_states: int | None = None,
) -> Planning:
    """Load the environment (unless ``ts`` is given), build the automata (at most ``max_states``
    states each) and the product task."""
    t0 = time.perf_counter()
    if ts is None:
        ts = load_env(problem, cache_dir)
    t1 = time.perf_counter()
    dfa, wfse, pa = build_automata(problem, max_states)
    node_letter, letters = ts.node_letters(pa.props)
    tables = pa.letter_tables(letters)
    t2 = time.perf_counter()
    task = ProductTask(ts=ts, tables=tables, node_letter=node_letter, lam=problem.lam)
    return Planning(problem, ts, dfa, wfse, pa, task, load_s=t1 - t0, automaton_s=t2 - t1)


def run_search(
    planning: Planning,
    heuristic: str | None = None,
    engine: str | None = None,
    gamma: float | None = None,
    limits: Limits | None = None,
) -> SearchResult:
    """Search the product of a built problem with one engine and heuristic
    (None: the problem's choice, else the default; see :func:`tlplan.settings.resolve_search`)."""
    chosen = resolve_search(planning.problem, heuristic=heuristic, gamma=gamma)
    # d_min is counted over the PA moves the environment's letters enable (the search's
    # default): over all of 2^AP, one letter holding every proposition jumps straight to
    # acceptance in conjunctive tasks and gamma * d_min degenerates to a constant.
    engine = engine or DEFAULT_ENGINE
    result = solve(planning.task, heuristic=chosen.heuristic, engine=engine, gamma=chosen.gamma, limits=limits)
    if result.limit == "interrupt":
        # The kernel finishes its chunk on SIGINT/SIGTERM; the run still ends as an interrupt (130/143).
        guard.raise_interrupt()
    return result
