"""The library API: what ``tlplan solve`` and ``tlplan verify`` do, as functions.

The CLI is a thin layer over these (``tlplan/commands.py``); see
``docs/api.md`` for examples.
"""

from __future__ import annotations

import resource
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tlplan.plan import Plan, Verdict
from tlplan.problem import Problem, load_problem, parse_problem, with_overrides

if TYPE_CHECKING:
    from tlplan.planner import Planning
    from tlplan.search.limits import Limits

__all__ = ["load_problem", "parse_problem", "solve", "verify"]


def as_problem(problem: Problem | str | Path) -> Problem:
    """A :class:`Problem` as it is, or the problem file at a path loaded."""
    if isinstance(problem, Problem):
        return problem
    if isinstance(problem, (str, Path)):
        return load_problem(problem)
    raise TypeError(f"expected a Problem or the path of a problem file, got {type(problem).__name__}")


def solve(
    problem: Problem | str | Path,
    *,
    heuristic: str | None = None,
    engine: str | None = None,
    gamma: float | None = None,
    lam: float | None = None,
    limits: Limits | None = None,
    cache_dir: str | Path | None = None,
) -> Plan:
    """Solve a problem: exactly what ``tlplan solve`` computes.

    Parameters
    ----------
    problem : Problem, str or Path
        A problem from :func:`load_problem` / :func:`parse_problem`, or a problem file.
    heuristic : {"admissible", "zero", "paper"}, optional
        Default: the problem's ``heuristic:``, else ``"admissible"``.
    engine : {"kernel", "reference", "explicit"}, optional
        Default ``"kernel"`` (:data:`tlplan.settings.DEFAULT_ENGINE`).
    gamma : float, optional
        Scale of the paper heuristic (default: the problem's ``gamma:``, else 10).
    lam : float, optional
        Weight of the relaxation penalty (default: the problem's ``lambda:``, else 1).
    limits : tlplan.Limits, optional
        Time, expansions, memory; a plan that hits one has status ``"limit"``.
    cache_dir : str or Path, optional
        Where converted maps are cached (default ``$XDG_CACHE_HOME/tlplan``).

    Returns
    -------
    Plan
        Whatever the status: check :attr:`Plan.found` or :attr:`Plan.status`.

    Raises
    ------
    TlplanError
        For a mistake in the problem (:class:`ProblemError` with ``file:line: key``) or its map.
    """
    from tlplan.planner import build

    planning = build(with_overrides(as_problem(problem), lam=lam), _path(cache_dir))
    return search(planning, heuristic=heuristic, engine=engine, gamma=gamma, limits=limits)


def search(
    planning: Planning,
    *,
    heuristic: str | None = None,
    engine: str | None = None,
    gamma: float | None = None,
    limits: Limits | None = None,
) -> Plan:
    """Search a built problem (:func:`tlplan.planner.build`) and describe the plan found."""
    from tlplan.planner import run_search
    from tlplan.settings import DEFAULT_ENGINE

    engine = engine or DEFAULT_ENGINE
    result = run_search(planning, heuristic, engine, gamma, limits)
    return Plan.from_search(planning, result, engine, peak_rss_mb())


def verify(
    problem: Problem | str | Path | None,
    plan: Plan | Mapping[str, Any],
    *,
    cache_dir=None,
    use_cache: bool = False,
    file: str = "plan",
) -> Verdict:
    """Re-check a plan against its problem, independently of the search (``tlplan verify``).

    The trajectory must follow the environment from the start, every relaxation
    be an allowed rule applied where it can apply, the DFA accept the spec word
    and the costs add up.

    Parameters
    ----------
    problem : Problem, str, Path or None
        None for a plan from :func:`tlplan.solve` or :func:`tlplan.plan_on_graph`
        (it knows its environment).
    plan : Plan or dict
        A :class:`Plan` or a ``tlplan solve`` document.
    cache_dir, use_cache
        The environment is built from its source files unless ``use_cache``
        (then read from the graph cache in ``cache_dir``, as ``solve`` does).
    file : str
        The plan's name in messages about malformed fields.

    Returns
    -------
    Verdict
        True when valid; else ``reason`` names the first violation.

    Raises
    ------
    SolutionError
        A malformed plan: ``file: key.path: expected ..., got ...``.
    """
    from tlplan.planner import build_specification, load_env
    from tlplan.verification import Violation, check_document, verify_plan

    doc = plan.to_dict() if isinstance(plan, Plan) else dict(plan)
    check_document(doc, file)
    if problem is None:
        planning = plan._planning if isinstance(plan, Plan) else None
        if planning is None:
            raise TypeError("verify(None, plan) needs a plan from tlplan.solve or tlplan.plan_on_graph")
        ts, dfa, wfse, lam = planning.ts, planning.dfa, planning.wfse, planning.task.lam
    else:
        problem = as_problem(problem)
        ts = load_env(problem, _path(cache_dir), use_cache=use_cache)
        dfa, wfse = build_specification(problem)  # verify needs no product automaton
        lam = problem.lam if doc.get("lambda") is None else doc["lambda"]
    try:
        verify_plan(ts, dfa, wfse, float(lam), doc)
    except Violation as violation:
        return Verdict(False, str(violation))
    return Verdict(True)


def peak_rss_mb() -> float:
    """Peak resident memory of this process so far (Linux reports KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _path(value: str | Path | None) -> Path | None:
    return None if value is None else Path(value)
