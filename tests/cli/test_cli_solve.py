"""``tlplan solve`` end to end."""

from __future__ import annotations

import json

from cli_support import PROBLEMS, write

from tlplan.report.solution import TIMING_FIELDS

GRID_PROBLEM = """\
name: tiny
environment:
  grid: {size: [6, 6], connectivity: 4, obstacles: [[1, 1]]}
  labels: {a: [[0, 5]], b: [[5, 0]], k: [[3, 3]]}
  start: [0, 0]
formula: "F a & F (b & F c)"
relaxations:
  - {from: c, to: k, cost: 2}
lambda: 1.0
"""


def without_timing(doc: dict) -> dict:
    doc = json.loads(json.dumps(doc))
    for key in TIMING_FIELDS:
        doc["stats"].pop(key, None)
    return doc


def test_supermarket_solves_optimally_and_verifies(tlplan, tmp_path):
    out = tmp_path / "plan.json"
    run = tlplan("solve", PROBLEMS / "supermarket.yaml", "-o", out)
    assert run.code == 0, run.stderr
    assert run.stdout == ""
    doc = json.loads(out.read_text())
    assert doc["status"] == "optimal"
    assert doc["trajectory"][0] == {"node": [0, 0], "pos": [0, 0]}
    assert {r["rule"] for r in doc["relaxations"]} <= {
        "bread_s->bread_bakery",
        "ice_cream_s->ice_cream_shop",
        "ice_cream_s->~",
    }
    assert "bread_s" in {p for letter in doc["spec_word"] for p in letter}
    assert doc["cost"]["total"] == doc["cost"]["travel"] + doc["lambda"] * doc["cost"]["penalty"]
    assert tlplan("verify", PROBLEMS / "supermarket.yaml", out).code == 0


def test_every_engine_and_heuristic_agree_on_a_small_problem(tlplan, tmp_path):
    problem = write(tmp_path / "tiny.yaml", GRID_PROBLEM)
    costs = {}
    for engine, heuristic in [
        ("auto", "admissible"),
        ("python", "paper"),
        ("kernel", "admissible"),
        ("kernel", "zero"),
        ("reference", "zero"),
        ("explicit", "zero"),
        ("kernel", "paper"),
        ("reference", "paper"),
    ]:
        run = tlplan("solve", problem, "--engine", engine, "--heuristic", heuristic, "-q")
        assert run.code == 0, run.stderr
        doc = run.json()
        costs[engine, heuristic] = doc["cost"]["total"]
        assert doc["status"] == ("feasible" if heuristic == "paper" else "optimal")
        assert doc["engine"] == engine and doc["stats"]["engine"] == ("python" if engine == "auto" else engine)
    optimal = costs["kernel", "zero"]
    # b (5,0), then k (3,3) standing in for c, then a (0,5): 5 + 5 + 5 travel, + 2 penalty
    assert optimal == 17
    for (_, heuristic), cost in costs.items():
        if heuristic == "paper":
            assert cost >= optimal - 1e-9
        else:
            assert abs(cost - optimal) < 1e-9


def test_output_is_deterministic_apart_from_timing(tlplan):
    runs = [tlplan("solve", PROBLEMS / "grid20-relax.yaml", "-q") for _ in range(2)]
    assert all(r.code == 0 for r in runs)
    assert without_timing(runs[0].json()) == without_timing(runs[1].json())


def test_infeasible_problem_prints_json_and_exits_3(tlplan, tmp_path):
    problem = write(tmp_path / "inf.yaml", GRID_PROBLEM.replace('"F a & F (b & F c)"', '"F a & F z"'))
    run = tlplan("solve", problem, "-q")
    assert run.code == 3, run.stderr
    assert run.json()["status"] == "infeasible"


def test_limit_stops_cleanly_with_exit_4(tlplan):
    run = tlplan("solve", PROBLEMS / "grid100.yaml", "--heuristic", "zero", "--max-expanded", "50", "-q")
    assert run.code == 4, run.stderr
    doc = run.json()
    assert doc["status"] == "limit" and doc["limit"] == "expanded"
    assert doc["stats"]["expanded"] >= 50


def test_bad_input_is_a_message_and_exit_2(tlplan, tmp_path):
    problem = write(tmp_path / "bad.yaml", GRID_PROBLEM.replace("cost: 2", "cost: five"))
    run = tlplan("solve", problem)
    assert run.code == 2
    assert "Traceback" not in run.stderr
    assert "bad.yaml:8: relaxations[0].cost: expected a number >= 0, got 'five'" in run.stderr
    assert run.stdout == ""


def test_missing_problem_file_is_exit_2(tlplan, tmp_path):
    run = tlplan("solve", tmp_path / "nope.yaml")
    assert run.code == 2 and "Traceback" not in run.stderr
