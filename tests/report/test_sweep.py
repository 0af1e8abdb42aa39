"""Value lists, sweep and study rows (tlplan.studies), CSV (tlplan.report.sweep)."""

from __future__ import annotations

import pytest
from report_problems import GRID_PROBLEM, planning_of

from tlplan.errors import TlplanError
from tlplan.report.sweep import rows_csv
from tlplan.settings import ROW_KEYS
from tlplan.studies import parse_gammas, parse_values, relative_error, study, sweep_gamma, vary_problem


@pytest.mark.parametrize(
    "text, expected",
    [
        ("0,1,2,4,8,16", [0, 1, 2, 4, 8, 16]),
        ("0:100:25", [0, 25, 50, 75, 100]),
        ("0:90:25", [0, 25, 50, 75]),
        ("0,1,10:30:10", [0, 1, 10, 20, 30]),
        (" 2.5 , 0:1:0.5", [2.5, 0, 0.5, 1]),
        ("0:0.3:0.1", [0, 0.1, 0.2, pytest.approx(0.3)]),
        ("7", [7]),
    ],
)
def test_gamma_lists_and_ranges(text, expected):
    assert parse_gammas(text) == expected


def test_integer_lists():
    assert parse_values("1:5:2,9", "--seeds", integer=True) == [1, 3, 5, 9]


@pytest.mark.parametrize(
    "text, message",
    [
        ("", "expected a number"),
        ("1,,2", "expected a number"),
        ("abc", "'abc'"),
        ("-1", ">= 0"),
        ("0:10:0", "step"),
        ("10:0:1", "ends before it starts"),
        ("1:2", "'1:2'"),
        ("nan", ">= 0"),
        ("0:1:2:3", "'0:1:2:3'"),
    ],
)
def test_bad_gamma_lists_are_user_errors(text, message):
    with pytest.raises(TlplanError, match=message) as err:
        parse_gammas(text)
    assert err.value.exit_code == 2 and "--gammas" in str(err.value)


def test_integer_lists_refuse_fractions():
    with pytest.raises(TlplanError, match="an integer"):
        parse_values("1.5", "--seeds", integer=True)


def test_relative_error():
    assert relative_error(15.0, 10.0) == 0.5
    assert relative_error(10.0, 10.0) == 0.0
    assert relative_error(0.0, 0.0) == 0.0
    assert relative_error(1.0, 0.0) is None
    assert relative_error(None, 10.0) is None


def test_sweep_rows_start_with_h0_and_measure_the_error_against_it(grid_planning):
    rows = sweep_gamma(grid_planning, [0, 1, 1000])
    assert [r["heuristic"] for r in rows] == ["zero", "paper", "paper", "paper"]
    assert [r["gamma"] for r in rows] == [None, 0.0, 1.0, 1000.0]
    assert all(tuple(r) == ROW_KEYS for r in rows)
    h0 = rows[0]
    assert h0["cost"] == 17 and h0["rel_error"] == 0.0
    for row in rows[1:]:
        assert row["cost"] >= h0["cost"]
        assert row["rel_error"] == pytest.approx((row["cost"] - h0["cost"]) / h0["cost"])
    assert rows[1]["cost"] == h0["cost"] and rows[1]["expanded"] == h0["expanded"]  # gamma 0 is h0


def test_infeasible_sweep_stops_after_h0(tmp_path):
    planning = planning_of(tmp_path, GRID_PROBLEM.replace('"F a & F (b & F c)"', '"F a & F z"'))
    rows = sweep_gamma(planning, [1, 2])
    assert len(rows) == 1 and rows[0]["status"] == "infeasible" and rows[0]["cost"] is None


def test_study_varies_seeds_and_sizes(tmp_path):
    problem = planning_of(tmp_path, RANDOM_PROBLEM).problem
    rows = study(problem, {"side": [4, 6]}, gamma=10, cache_dir=tmp_path)
    assert [(r["variant"], r["states"], r["heuristic"]) for r in rows] == [
        (4, 16, "zero"),
        (4, 16, "paper"),
        (6, 36, "zero"),
        (6, 36, "paper"),
    ]
    rows = study(problem, {"seed": [1, 2]}, gamma=10, cache_dir=tmp_path)
    assert [r["variant"] for r in rows] == [1, 1, 2, 2]
    assert problem.environment.random_labels.seed == 3  # the original is untouched


def test_variants_need_the_right_problem(grid_planning):
    with pytest.raises(TlplanError, match="random_labels"):
        vary_problem(grid_planning.problem, seed=1)


def test_csv_has_a_header_and_empty_cells_for_none(grid_planning):
    text = rows_csv(sweep_gamma(grid_planning, [2]))
    lines = text.splitlines()
    assert lines[0] == ",".join(ROW_KEYS)
    assert lines[1].startswith("zero,,found,17.0,0.0,")
    assert len(lines) == 3


RANDOM_PROBLEM = """\
environment:
  grid: {size: [5, 5]}
  random_labels: {seed: 3, counts: {a: [1, 2], b: 1}}
  start: [0, 0]
formula: "F a & F b"
"""
