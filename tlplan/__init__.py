"""tlplan: A*-based temporal-logic path planning with relaxation preferences.

>>> import tlplan
>>> plan = tlplan.solve("problems/supermarket.yaml")      # doctest: +SKIP
>>> plan.status, plan.cost.total                          # doctest: +SKIP
('optimal', 28.0)

The library API (see ``docs/api.md``): :func:`load_problem`,
:func:`parse_problem`, :func:`solve`, :func:`plan_on_graph`, :func:`verify`,
the :class:`Plan` they return, :class:`Limits` and the error classes.
Importing ``tlplan`` has no side effects and imports no heavy module: each
name is imported on first use (PEP 562).

Layers (data flows one way): ``problem`` (YAML -> validated problem) ->
``env`` (transition systems) and ``logic``/``relax`` (DFA, WFSE, relaxed
specification automaton) -> ``search`` (engines and heuristics) -> ``plan``
-> ``report`` (JSON, tables, plots).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

#: Public name -> the module that defines it.
_EXPORTS = {
    "load_problem": "tlplan.problem",
    "parse_problem": "tlplan.problem",
    "Problem": "tlplan.problem",
    "solve": "tlplan.api",
    "verify": "tlplan.api",
    "plan_on_graph": "tlplan.graph",
    "TaskWarning": "tlplan.graph",
    "Plan": "tlplan.plan",
    "Cost": "tlplan.plan",
    "Relaxation": "tlplan.plan",
    "Verdict": "tlplan.plan",
    "Limits": "tlplan.search.limits",
    "TlplanError": "tlplan.errors",
    "ProblemError": "tlplan.errors",
    "FormulaError": "tlplan.errors",
    "RelaxationError": "tlplan.errors",
    "EnvironmentLoadError": "tlplan.errors",
    "SolutionError": "tlplan.errors",
    "settings": "tlplan.settings",
}

__all__ = [
    "Cost",
    "EnvironmentLoadError",
    "FormulaError",
    "Limits",
    "Plan",
    "Problem",
    "ProblemError",
    "Relaxation",
    "RelaxationError",
    "SolutionError",
    "TaskWarning",
    "TlplanError",
    "Verdict",
    "load_problem",
    "parse_problem",
    "plan_on_graph",
    "settings",
    "solve",
    "verify",
]

if TYPE_CHECKING:
    from tlplan import settings
    from tlplan.api import solve, verify
    from tlplan.errors import (
        EnvironmentLoadError,
        FormulaError,
        ProblemError,
        RelaxationError,
        SolutionError,
        TlplanError,
    )
    from tlplan.graph import TaskWarning, plan_on_graph
    from tlplan.plan import Cost, Plan, Relaxation, Verdict
    from tlplan.problem import Problem, load_problem, parse_problem
    from tlplan.search.limits import Limits


def __getattr__(name: str) -> Any:
    value: Any
    if name == "__version__":
        value = _version()
    elif name in _EXPORTS:
        imported = importlib.import_module(_EXPORTS[name])
        value = imported if name == "settings" else getattr(imported, name)
    else:
        raise AttributeError(f"module 'tlplan' has no attribute {name!r}")
    globals()[name] = value
    return value


def _version() -> str:
    """pyproject.toml's version, as installed (read on first use: looking it up takes a while)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("tlplan")
    except PackageNotFoundError:  # a source tree that was never installed
        return "0+unknown"


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
