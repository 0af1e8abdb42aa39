"""What each CLI command does, between parsing its options (``cli.py``) and the library.

Each function returns the process exit status; user mistakes raise
:class:`tlplan.errors.TlplanError`, which ``cli.py`` turns into a message.
"""

from __future__ import annotations

import resource
import sys
from pathlib import Path

EXIT_OK, EXIT_INFEASIBLE, EXIT_LIMIT = 0, 3, 4
DEFAULT_HEURISTIC = "admissible"


def peak_rss_mb() -> float:
    """Peak resident memory of this process so far (Linux reports KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def exit_status(doc: dict) -> int:
    return {"optimal": EXIT_OK, "feasible": EXIT_OK, "infeasible": EXIT_INFEASIBLE}.get(doc["status"], EXIT_LIMIT)


def load(problem_file: Path, lam: float | None, quiet: bool):
    """Load and validate a problem, printing its warnings to stderr."""
    from tlplan.problem import load_problem

    problem = load_problem(problem_file)
    if lam is not None:
        problem.lam = lam
    if not quiet:
        for warning in problem.warnings:
            print(f"warning: {warning}", file=sys.stderr)
    return problem


def solve_command(problem_file: Path, *, heuristic, engine, gamma, lam, time_limit, max_expanded,
                  memory_limit, cache_dir, output, geojson, quiet) -> int:
    """``tlplan solve``: one problem, one search, the JSON document out."""
    from tlplan.planner import build, run_search
    from tlplan.report.output import emit
    from tlplan.report.solution import dumps, solution_document
    from tlplan.search import Limits

    problem = load(problem_file, lam, quiet)
    heuristic = heuristic or problem.heuristic or DEFAULT_HEURISTIC
    planning = build(problem, cache_dir)
    limits = Limits(time_s=time_limit, max_expanded=max_expanded, memory_mb=memory_limit)
    result = run_search(planning, heuristic, engine, gamma, limits)
    gamma_used = result.extra.get("gamma")
    doc = solution_document(planning, result, heuristic, engine, gamma_used, peak_rss_mb())
    emit(dumps(doc), output)
    if geojson is not None:
        from tlplan.report.geojson import write_geojson

        write_geojson(planning, doc, geojson)
    if not quiet and sys.stderr.isatty():
        from tlplan.report.table import print_summary

        print_summary(doc)
    return exit_status(doc)



def verify_command(problem_file: Path, solution_file: Path, cache_dir, quiet: bool) -> int:
    """``tlplan verify``: re-check a plan independently of the search; 0 valid, 1 not."""
    import json

    from tlplan.errors import SolutionError
    from tlplan.planner import build_automata, load_env
    from tlplan.verify import Violation, verify_plan

    problem = load(problem_file, None, quiet=True)
    try:
        doc = json.loads(Path(solution_file).read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise SolutionError(f"{solution_file}: cannot read the solution: {err}") from err
    if not isinstance(doc, dict):
        raise SolutionError(f"{solution_file}: expected a JSON object as written by `tlplan solve`")
    lam = doc.get("lambda", problem.lam)
    ts = load_env(problem, cache_dir)
    dfa, wfse, _ = build_automata(problem)
    try:
        verify_plan(ts, dfa, wfse, float(lam), doc)
    except Violation as violation:
        print(f"invalid: {violation}", file=sys.stderr)
        return 1
    if not quiet:
        print(f"valid: {len(doc['trajectory'])} steps, cost {doc['cost']['total']:.10g}", file=sys.stderr)
    return EXIT_OK
