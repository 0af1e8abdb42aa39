"""The library API: tlplan.load_problem / parse_problem / solve / verify and the Plan type."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import tlplan
from tlplan.report.solution import TIMING_FIELDS

ROOT = Path(__file__).resolve().parents[2]
SUPERMARKET = ROOT / "problems" / "supermarket.yaml"
OSM_FILE = ROOT.parent / "shared" / "data" / "osm" / "west-oakland.osm.bz2"

TINY = {
    "name": "tiny",
    "environment": {
        "grid": {"size": [4, 4], "obstacles": [(1, 1)]},
        "labels": {"a": [(0, 3)], "b": [(3, 0)]},
        "start": (0, 0),
    },
    "formula": "F a & F (b & F c)",
    "relaxations": [{"from": "c", "to": "a", "cost": 2}],
}


def without_timing(doc: dict) -> dict:
    doc = json.loads(json.dumps(doc))
    for key in TIMING_FIELDS:
        doc["stats"].pop(key, None)
    return doc


def python(code: str) -> str:
    """Run ``code`` in a fresh interpreter (what a new user's process sees); its stdout."""
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT, timeout=120
    ).stdout


def test_import_tlplan_is_light_and_changes_no_global_state():
    out = python(
        "import sys, tlplan\n"
        "heavy = [m for m in ('numpy', 'numba', 'scipy', 'networkx', 'matplotlib') if m in sys.modules]\n"
        "import matplotlib, tlplan.report.plot\n"
        "print(heavy, matplotlib.rcParams._get_backend_or_none(), 'matplotlib.pyplot' in sys.modules)"
    )
    assert out.split() == ["[]", "None", "False"]


def test_the_namespace_lists_the_api():
    assert {"load_problem", "parse_problem", "solve", "verify", "plan_on_graph", "Plan", "Limits"} <= set(dir(tlplan))
    assert tlplan.__all__ == sorted(tlplan.__all__)
    for name in tlplan.__all__:
        assert getattr(tlplan, name) is not None
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        _ = tlplan.nothing


def test_version_is_the_installed_distributions():
    from importlib.metadata import version

    assert tlplan.__version__ == version("tlplan")


def test_solve_gives_the_document_the_cli_prints(tmp_path):
    cli = subprocess.run(
        [sys.executable, "-m", "tlplan.cli", "solve", str(SUPERMARKET), "-q"],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
        timeout=300,
    )
    plan = tlplan.solve(SUPERMARKET, cache_dir=tmp_path)
    assert without_timing(plan.to_dict()) == without_timing(json.loads(cli.stdout))
    assert plan.status == "optimal" and plan.found
    assert plan.cost == tlplan.Cost(total=28.0, travel=11.0, penalty=17.0)
    assert plan.nodes[0] == (0, 0) and plan.positions[0] == (0, 0)
    assert {r.rule for r in plan.relaxations} == {"ice_cream_s->~", "bread_s->bread_bakery"}


def test_solve_options_override_the_problem_file(tmp_path):
    problem = tlplan.load_problem(SUPERMARKET)
    paper = tlplan.solve(problem, heuristic="paper", lam=2.0, cache_dir=tmp_path)
    assert (paper.heuristic, paper.gamma, paper.lam) == ("paper", 15.0, 2.0)  # the file's gamma: 15
    assert paper.cost.total == pytest.approx(paper.cost.travel + 2.0 * paper.cost.penalty)
    assert tlplan.solve(problem, heuristic="paper", gamma=3, cache_dir=tmp_path).gamma == 3.0
    assert tlplan.solve(problem, heuristic="zero", gamma=3, cache_dir=tmp_path).gamma is None
    with pytest.raises(tlplan.ProblemError, match="lambda"):
        tlplan.solve(problem, lam=-1)


def test_a_limit_is_a_status_not_an_error():
    plan = tlplan.solve(tlplan.parse_problem(TINY), limits=tlplan.Limits(max_expanded=1))
    assert (plan.status, plan.limit, plan.found, plan.cost, plan.nodes) == ("limit", "expanded", False, None, [])
    assert plan.to_dict()["limit"] == "expanded"


def test_parse_problem_takes_yaml_text_and_mappings_with_the_same_errors(tmp_path):
    text = SUPERMARKET.read_text()
    assert tlplan.parse_problem(text).environment == tlplan.load_problem(SUPERMARKET).environment
    plan = tlplan.solve(tlplan.parse_problem(TINY))
    assert plan.problem == "tiny" and plan.relaxations[0].rule == "c->a"
    with pytest.raises(tlplan.ProblemError, match=r"^<string>:2: environment\.grid\.size: expected"):
        tlplan.parse_problem("environment:\n  grid: {size: [0, 3]}\n  start: [0, 0]\nformula: F a\n")
    bad = {**TINY, "lambda": "five"}
    with pytest.raises(tlplan.ProblemError, match=r"^lambda: expected a number >= 0, got 'five'$"):
        tlplan.parse_problem(bad)
    with pytest.raises(TypeError):
        tlplan.parse_problem(42)


def test_parse_problem_resolves_files_against_base_dir(tmp_path):
    graph = tmp_path / "g.gr"
    graph.write_text("p sp 2 2\na 1 2 5\na 2 1 5\n")
    spec = {"environment": {"dimacs": {"graph": "g.gr"}, "labels": {"a": [2]}, "start": 1}, "formula": "F a"}
    with pytest.raises(tlplan.ProblemError, match="no such file 'g.gr'"):
        tlplan.parse_problem(spec)
    plan = tlplan.solve(tlplan.parse_problem(spec, base_dir=tmp_path), cache_dir=tmp_path / "cache")
    assert (plan.nodes, plan.cost.total) == ([1, 2], 5.0)


def test_plans_round_trip_through_their_document():
    plan = tlplan.solve(tlplan.parse_problem(TINY))
    doc = json.loads(json.dumps(plan.to_dict()))
    again = tlplan.Plan.from_dict(doc)
    assert again == plan and again.to_dict() == plan.to_dict()
    assert isinstance(again.nodes[0], tuple)
    with pytest.raises(tlplan.SolutionError, match="not a `tlplan solve` document"):
        tlplan.Plan.from_dict({"status": "optimal"})


def test_verify_gives_the_cli_verdicts():
    problem = tlplan.parse_problem(TINY)
    plan = tlplan.solve(problem)
    assert tlplan.verify(problem, plan) and tlplan.verify(None, plan)
    assert str(tlplan.verify(problem, plan.to_dict())) == "valid"
    doc = plan.to_dict()
    doc["cost"]["total"] += 1
    verdict = tlplan.verify(problem, doc)
    assert not verdict and verdict.reason.startswith("cost.total is")
    with pytest.raises(TypeError):
        tlplan.verify(None, doc)


def test_plot_draws_into_a_given_axes_and_needs_the_problem_for_a_read_plan():
    from matplotlib.figure import Figure

    problem = tlplan.parse_problem(TINY)
    plan = tlplan.solve(problem)
    ax = Figure().subplots()
    assert plan.plot(ax) is ax.figure
    assert ax.lines and ax.get_title()
    assert isinstance(plan.plot(), Figure)  # a new figure, without pyplot
    read = tlplan.Plan.from_dict(plan.to_dict())
    with pytest.raises(tlplan.SolutionError, match="pass the problem"):
        read.plot()
    read.plot(problem=problem, extent="map")


def test_geojson_of_a_map_plan_and_a_clear_error_on_a_grid(tmp_path):
    from tlplan.report.geojson import GeoJSONError

    with pytest.raises(GeoJSONError, match="no geographic coordinates"):
        tlplan.solve(tlplan.parse_problem(TINY)).to_geojson()
    if not OSM_FILE.exists():
        pytest.skip(f"{OSM_FILE} is not available")
    problem = tlplan.parse_problem(
        {
            "environment": {
                "osm": {"file": str(OSM_FILE)},
                "labels": {"a": {"point": [37.81, -122.30]}},
                "start": {"point": [37.806, -122.291]},
            },
            "formula": "F a",
        }
    )
    plan = tlplan.solve(problem, cache_dir=tmp_path)
    collection = plan.to_geojson()
    line = next(f for f in collection["features"] if f["properties"]["kind"] == "trajectory")
    route = line["geometry"]["coordinates"]  # along the streets: through every node of the plan
    assert [[lon, lat] for lat, lon in plan.positions] == [
        p for p in route if [p[1], p[0]] in map(list, plan.positions)
    ]
    assert tlplan.Plan.from_dict(plan.to_dict()).to_geojson(problem, cache_dir=tmp_path) == collection
