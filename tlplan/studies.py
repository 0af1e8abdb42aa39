"""Sweeps and studies: the paper heuristic against h0 (the paper's Figs. 3, 6 and 7).

Every function here returns *rows*: flat dicts, one per search, with the keys of
:data:`tlplan.settings.ROW_KEYS` (a study adds ``variant`` and ``states`` in front).  The h0 row
(``heuristic`` ``"zero"``, ``gamma`` None) is the reference of the rows after it:
``rel_error`` is ``(J - J_h0) / J_h0``.  ``tlplan.report.sweep`` renders rows.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Callable, Iterable
from pathlib import Path

from tlplan.errors import TlplanError
from tlplan.planner import Planning, build, run_search
from tlplan.problem import MAX_GRID_CELLS, Problem
from tlplan.search.limits import Limits
from tlplan.settings import DEFAULT_ENGINE, EXIT_INFEASIBLE, EXIT_OK
from tlplan.specs import GridSpec

#: Called once after each search with a short description of it.
Progress = Callable[[str], None]

_RANGE = re.compile(r"^\s*([^:]+):([^:]+):([^:]+)\s*$")


class ValueListError(TlplanError):
    """A malformed ``--gammas``, ``--seeds`` or ``--sizes`` list."""


#: The most values a list option (``--gammas``, ``--seeds``, ``--sizes``) may expand to.
MAX_VALUES = 10_000


def parse_values(text: str, option: str, integer: bool = False) -> list:
    """Parse a comma-separated list of numbers and ``start:stop:step`` ranges.

    A range runs from ``start`` by ``step`` and includes ``stop`` when a step
    lands on it.  Values must be ``>= 0``; duplicates are kept in order.

    >>> parse_values("0,1,10:30:10", "--gammas")
    [0.0, 1.0, 10.0, 20.0, 30.0]

    Raises
    ------
    ValueListError
        For an empty item, a non-number, a negative value, a step ``<= 0`` or
        a range with ``stop < start``.
    """
    values: list = []
    for item in text.split(","):
        match = _RANGE.match(item)
        if match:
            start, stop, step = (_number(p, option, integer) for p in match.groups())
            values += _expand_range(start, stop, step, item, option)
        else:
            values.append(_number(item, option, integer))
        if len(values) > MAX_VALUES:
            raise ValueListError(f"{option}: more than {MAX_VALUES:,} values (each is a search)")
    return values


def parse_gammas(text: str) -> list[float]:
    """The values of ``--gammas`` (see :func:`parse_values`)."""
    return parse_values(text, "--gammas")


def _number(text: str, option: str, integer: bool) -> float | int:
    text = text.strip()
    kind = "an integer" if integer else "a number"
    try:
        value = int(text) if integer else float(text)
    except ValueError:
        raise ValueListError(f"{option}: expected {kind} or a range start:stop:step, got {text!r}") from None
    if not math.isfinite(value) or value < 0:
        raise ValueListError(f"{option}: expected {kind} >= 0, got {text!r}")
    return value


def _expand_range(start: float, stop: float, step: float, item: str, option: str) -> list:
    if step <= 0:
        raise ValueListError(f"{option}: the step of {item.strip()!r} must be > 0")
    if stop < start:
        raise ValueListError(f"{option}: the range {item.strip()!r} ends before it starts")
    count = math.floor((stop - start) / step + 1e-9) + 1
    if count > MAX_VALUES:
        raise ValueListError(f"{option}: the range {item.strip()!r} has {count:,} values; at most {MAX_VALUES:,}")
    return [start + i * step for i in range(count)]


def search_row(planning: Planning, heuristic: str, engine: str, gamma: float | None) -> dict:
    """One search of a built problem as a row (``rel_error`` still None)."""
    result = run_search(planning, heuristic, engine, gamma)
    found = result.status == "found"
    return {
        "heuristic": heuristic,
        "gamma": gamma,
        "status": result.status,
        "cost": float(result.cost) if found else None,
        "rel_error": None,
        "expanded": int(result.expanded),
        "pushed": int(result.pushed),
        "runtime_s": round(result.runtime_s, 6),
    }


def warm_up(planning: Planning, engine: str) -> None:
    """One expansion with each heuristic, so that loading the compiled kernel is
    not counted in the first row's runtime."""
    for heuristic, gamma in (("zero", None), ("paper", 1.0)):
        run_search(planning, heuristic, engine, gamma, Limits(max_expanded=1))


def relative_error(cost: float | None, reference: float | None) -> float | None:
    """``(cost - reference) / reference``; 0 when both are 0, None when undefined."""
    if cost is None or reference is None:
        return None
    if reference == 0:
        return 0.0 if cost == 0 else None
    return (cost - reference) / reference


def sweep_gamma(
    planning: Planning, gammas: Iterable[float], engine: str = DEFAULT_ENGINE, progress: Progress | None = None
) -> list[dict]:
    """The h0 row, then one paper-heuristic row per gamma, all on one built problem.

    An infeasible problem gives the h0 row alone (every heuristic would agree).
    """
    progress = progress or (lambda _msg: None)
    warm_up(planning, engine)
    reference = search_row(planning, "zero", engine, None)
    reference["rel_error"] = 0.0 if reference["cost"] is not None else None
    progress("h0")
    rows = [reference]
    if reference["cost"] is None:
        return rows
    for gamma in gammas:
        row = search_row(planning, "paper", engine, float(gamma))
        row["rel_error"] = relative_error(row["cost"], reference["cost"])
        rows.append(row)
        progress(f"gamma={gamma:g}")
    return rows


def vary_problem(problem: Problem, seed: int | None = None, side: int | None = None) -> Problem:
    """A copy of a grid problem with another ``random_labels`` seed or an ``N x N`` grid.

    Raises
    ------
    ValueListError
        For a seed on a problem without ``random_labels`` or a size on a non-grid problem.
    """
    env = problem.environment
    if seed is not None:
        if env is None or env.random_labels is None:
            raise ValueListError(f"{problem.path}: --seeds needs environment.random_labels in the problem")
        env = dataclasses.replace(env, random_labels=dataclasses.replace(env.random_labels, seed=seed))
    if side is not None:
        if env is None or not isinstance(env.map, GridSpec):
            raise ValueListError(f"{problem.path}: --sizes needs a grid environment, not {problem.env_kind}")
        if side * side > MAX_GRID_CELLS:
            raise ValueListError(f"--sizes: a {side}x{side} grid has more than {MAX_GRID_CELLS:,} cells")
        env = dataclasses.replace(env, map=dataclasses.replace(env.map, size=(side, side)))
    return dataclasses.replace(problem, environment=env)


def study(
    problem: Problem,
    variants: dict[str, list],
    gamma: float,
    engine: str = DEFAULT_ENGINE,
    cache_dir: Path | None = None,
    progress: Progress | None = None,
) -> list[dict]:
    """h0 and the paper heuristic (at ``gamma``) on variants of one problem (Fig. 6).

    Parameters
    ----------
    variants : dict
        ``{"seed": [...]}`` or ``{"side": [...]}``: the keyword of :func:`vary_problem`
        and its values.

    Returns
    -------
    list of dict
        Two rows per variant (h0, then paper), each starting with ``variant``
        (the seed or side) and ``states`` (the environment's node count).
    """
    progress = progress or (lambda _msg: None)
    ((key, values),) = variants.items()
    rows = []
    for value in values:
        planning = build(vary_problem(problem, **{key: value}), cache_dir)
        pair = sweep_gamma(planning, [gamma], engine)
        for row in pair:
            rows.append({"variant": value, "states": planning.ts.n_nodes, **row})
        progress(f"{key}={value}")
    return rows


def exit_status(rows: list[dict]) -> int:
    """0 when every search found a plan, 3 when one was infeasible."""
    return EXIT_INFEASIBLE if any(row["status"] == "infeasible" for row in rows) else EXIT_OK
