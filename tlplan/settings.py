"""Names and defaults, defined once (as ``osmnx.settings`` does).

The CLI's choices, the problem schema, the planner and the search registries
all read these; adding an engine or a heuristic starts here.  Nothing here
imports numpy or numba: ``import tlplan.settings`` is instant.

>>> resolve_search(heuristic="paper").gamma
10.0
>>> resolve_search(heuristic="zero", gamma=3.0).gamma is None
True
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

#: Heuristic names; the first is the default.  ``admissible`` and ``zero`` are optimal.
HEURISTICS = ("admissible", "zero", "paper")
DEFAULT_HEURISTIC = HEURISTICS[0]

#: Search engine names; the first is the default (Python search that hands large
#: searches to the compiled kernel, so a first run does not wait for numba).
ENGINES = ("auto", "kernel", "python", "reference", "explicit")
DEFAULT_ENGINE = ENGINES[0]

#: Environment kinds of a problem file's ``environment:`` mapping.
ENV_KINDS = ("grid", "osm", "graphml", "dimacs")

#: osmnx network types an ``osm:`` environment may ask for; the first is the default.
NETWORK_TYPES = ("drive", "drive_service", "walk", "bike", "all", "all_public")
DEFAULT_NETWORK_TYPE = NETWORK_TYPES[0]
#: What a map's arc weights can be (``osm: {weight: ...}``): metres, or seconds at free-flow speed.
ARC_WEIGHTS = ("length", "travel_time")

#: Weight of the relaxation penalty in J = travel + lambda * penalty.
DEFAULT_LAMBDA = 1.0
#: Scale of the paper heuristic gamma * d_min.  The paper tuned gamma per instance
#: (15 on 20x20 grids, 4 on 50x50); 10 sits between.
DEFAULT_GAMMA = 10.0

# Exit statuses of the ``tlplan`` command.
EXIT_OK = 0  # solved, or verified
EXIT_INVALID = 1  # a plan that fails verify
EXIT_INPUT = 2  # a user's mistake (bad input)
EXIT_INFEASIBLE = 3  # no plan satisfies the task, even relaxed
EXIT_LIMIT = 4  # a time, expansion, memory or state limit was reached
EXIT_OUTPUT = 5  # an output could not be written (tlplan.errors.OutputError)
EXIT_INTERRUPT = 130  # Ctrl-C (SIGINT); SIGTERM is 128 + 15 = 143 (tlplan.guard.Interrupted)

#: Exit status of each plan status (``tlplan solve``).
STATUS_EXIT = {"optimal": EXIT_OK, "feasible": EXIT_OK, "infeasible": EXIT_INFEASIBLE, "limit": EXIT_LIMIT}

#: The keys of a sweep row, in order (``tlplan.studies`` computes rows, ``tlplan.report.sweep``
#: renders them; a study adds ``variant`` and ``states`` in front).
ROW_KEYS = ("heuristic", "gamma", "status", "cost", "rel_error", "expanded", "pushed", "runtime_s")


class _Preferences(Protocol):
    """What :func:`resolve_search` reads from a problem (a :class:`tlplan.problem.Problem`)."""

    heuristic: str | None
    gamma: float | None
    lam: float


@dataclass(frozen=True)
class SearchSettings:
    """The heuristic, gamma and lambda a search runs with, every default applied."""

    heuristic: str
    gamma: float | None  # None unless the heuristic is "paper"
    lam: float


def resolve_search(
    problem: _Preferences | None = None,
    *,
    heuristic: str | None = None,
    gamma: float | None = None,
    lam: float | None = None,
) -> SearchSettings:
    """The one place the heuristic, gamma and lambda are chosen.

    A value given here wins over the problem file's (``heuristic:``,
    ``gamma:``, ``lambda:``), which wins over the defaults above.  gamma is
    kept only for the paper heuristic (the others have no scale).
    """
    heuristic = heuristic or (problem.heuristic if problem else None) or DEFAULT_HEURISTIC
    if heuristic not in HEURISTICS:
        raise ValueError(f"unknown heuristic {heuristic!r}; choose one of {', '.join(HEURISTICS)}")
    if heuristic == "paper":
        gamma = _first(gamma, problem.gamma if problem else None, default=DEFAULT_GAMMA)
    else:
        gamma = None
    lam = _first(lam, problem.lam if problem else None, default=DEFAULT_LAMBDA)
    return SearchSettings(heuristic, gamma, lam)


def _first(*values: float | None, default: float) -> float:
    """The first value given (not None), as a float; else ``default``."""
    return float(next((v for v in values if v is not None), default))


#: Synthetic road networks of ``tlplan bench`` (:func:`tlplan.env.synthetic.road_network`), nodes and arcs:
#: the paper's city graph (Table I, the DIMACS NYC release) and the DIMACS USA road network
#: (9th challenge, ``USA-road-d.USA``; ``bench --scale``).
CITY_NODES, CITY_ARCS = 378_040, 1_131_664
USA_NODES, USA_ARCS = 23_947_347, 58_333_344
