"""The PNG figures: a plan on a grid and on a road map, a sweep, a study."""

from __future__ import annotations

import pytest
from report_problems import solved

from tlplan.errors import TlplanError
from tlplan.report.plot import plot_solution, plot_study, plot_sweep
from tlplan.report.sweep import sweep_gamma

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def assert_png(path):
    data = path.read_bytes()
    assert data[:8] == PNG_MAGIC and len(data) > 1000


def test_plan_on_a_grid(grid_planning, tmp_path):
    doc = solved(grid_planning)
    assert doc["relaxations"]
    plot_solution(grid_planning, doc, tmp_path / "grid.png")
    assert_png(tmp_path / "grid.png")


def test_plan_on_an_osm_map(osm_planning, tmp_path):
    doc = solved(osm_planning)
    plot_solution(osm_planning, doc, tmp_path / "osm.png")
    assert_png(tmp_path / "osm.png")


def test_a_plan_of_another_problem_is_refused(grid_planning, osm_planning, tmp_path):
    with pytest.raises(TlplanError, match="not in the environment"):
        plot_solution(grid_planning, solved(osm_planning), tmp_path / "x.png")
    assert not (tmp_path / "x.png").exists()


def test_sweep_and_study_figures(grid_planning, tmp_path):
    rows = sweep_gamma(grid_planning, [0, 1, 2, 4])
    plot_sweep(rows, tmp_path / "sweep.png", "sweep")
    assert_png(tmp_path / "sweep.png")
    study_rows = [{"variant": i, "states": 10**i, **row} for i, row in enumerate(rows[:2], 1)]
    plot_study(study_rows, tmp_path / "study.png", "study", "states", logx=True)
    assert_png(tmp_path / "study.png")
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []  # no temporary files left
