"""The figures: a plan on a grid and on a road map, a sweep, a study; formats, extents, titles."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from matplotlib.figure import Figure
from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar
from report_problems import LIECHTENSTEIN_PROBLEM, planning_of, solved

from tlplan.errors import TlplanError
from tlplan.report.plot import (
    RELAXATION_COLOUR,
    PlotError,
    figure_format,
    label_colours,
    plan_title,
    plot_solution,
    plot_study,
    plot_sweep,
    visits,
)
from tlplan.studies import sweep_gamma

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def assert_png(path):
    data = path.read_bytes()
    assert data[:8] == PNG_MAGIC and len(data) > 1000


def legend_texts(fig: Figure) -> list[str]:
    (ax,) = fig.axes
    return [t.get_text() for t in ax.get_legend().get_texts()]


def test_plan_on_a_grid(grid_planning, tmp_path):
    doc = solved(grid_planning)
    assert doc["relaxations"]
    fig = plot_solution(grid_planning, doc, tmp_path / "grid.png")
    assert_png(tmp_path / "grid.png")
    (ax,) = fig.axes
    assert len(ax.images) == 1  # the obstacles, filled cells
    texts = legend_texts(fig)
    assert {"a", "b", "k", "obstacle", "route", "start", "end", "relaxation"} <= set(texts)
    assert any("c->k (+2)" in t for t in texts)
    numbers = sorted(t.get_text() for t in ax.texts if t.get_text())
    assert numbers == [str(i) for i in range(1, len(visits(doc)) + 1)]  # each visit numbered once
    assert "J = " in ax.get_title() and " m" not in ax.get_title()  # grid moves have no unit


def test_a_route_that_doubles_back_keeps_both_passes_visible(tmp_path):
    text = """\
name: back
environment:
  grid: {size: [3, 6]}
  labels: {a: [[0, 5]], b: [[0, 2]]}
  start: [0, 0]
formula: "F (a & F b)"
"""
    planning = planning_of(tmp_path, text)
    doc = solved(planning)
    (ax,) = plot_solution(planning, doc).axes
    route = max(ax.lines, key=lambda line: len(line.get_xydata())).get_xydata()
    passes = {round(float(y), 2) for x, y in route if 2.5 < x < 4.5}
    assert len(passes) == 2  # out along row 0, back beside it
    assert [t.get_text() for t in ax.texts if t.get_text()] == ["1", "2"]


def test_plan_on_an_osm_map(osm_planning, tmp_path):
    doc = solved(osm_planning)
    fig = plot_solution(osm_planning, doc, tmp_path / "osm.png", dpi=60)
    assert_png(tmp_path / "osm.png")
    (ax,) = fig.axes
    assert any(isinstance(a, AnchoredSizeBar) for a in ax.artists)
    assert "© OpenStreetMap contributors (ODbL)" in [t.get_text() for t in ax.texts]
    assert " m + " in ax.get_title()  # J's travel in metres


def test_city_figure_zooms_to_the_route(tmp_path):
    planning = planning_of(tmp_path, LIECHTENSTEIN_PROBLEM)
    doc = solved(planning)
    (route_ax,) = plot_solution(planning, doc, extent="route").axes
    (map_ax,) = plot_solution(planning, doc, extent="map").axes
    width = np.diff(route_ax.get_xlim())[0]
    assert width < 0.25 * np.diff(map_ax.get_xlim())[0]
    lat = np.array([p["pos"][0] for p in doc["trajectory"]])
    lon = np.array([p["pos"][1] for p in doc["trajectory"]])
    x0, x1 = route_ax.get_xlim()
    y0, y1 = route_ax.get_ylim()
    assert x0 < lon.min() and lon.max() < x1 and y0 < lat.min() and lat.max() < y1
    streets = route_ax.collections[0].get_segments()
    assert 100 < len(streets) < len(map_ax.collections[0].get_segments())  # only the streets in view
    assert any("fuel->rest (+5)" in t for t in legend_texts(route_ax.figure))
    with pytest.raises(PlotError, match="extent must be one of route, map"):
        plot_solution(planning, doc, extent="city")


def test_titles_say_units_and_infeasible(osm_planning):
    doc = solved(osm_planning)
    travel_time = {**doc, "route": {**doc["route"], "weight": "travel_time", "travel_time_s": 95.0}}
    assert "s + " in plan_title(osm_planning.ts, travel_time) and "m)" in plan_title(osm_planning.ts, travel_time)
    for status, words in (("infeasible", "infeasible"), ("limit", "time limit")):
        nothing = {"problem": "p", "status": status, "limit": "time", "cost": None, "trajectory": []}
        title = plan_title(osm_planning.ts, nothing)
        assert words in title and "nan" not in title


def test_drawing_into_a_given_axes_without_pyplot(grid_planning):
    fig = Figure()
    ax = fig.add_subplot(1, 2, 2)
    assert plot_solution(grid_planning, solved(grid_planning), ax=ax) is fig
    assert ax.lines and ax.get_legend() is not None
    imported = subprocess.run(
        [sys.executable, "-c", "import sys, tlplan.report.plot; print('matplotlib.pyplot' in sys.modules)"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert imported.stdout.strip() == "False"


def test_format_follows_the_extension(grid_planning, tmp_path):
    doc = solved(grid_planning)
    plot_solution(grid_planning, doc, tmp_path / "plan.pdf")
    plot_solution(grid_planning, doc, tmp_path / "plan.SVG")
    assert (tmp_path / "plan.pdf").read_bytes()[:5] == b"%PDF-"
    assert b"<svg" in (tmp_path / "plan.SVG").read_bytes()[:400]
    for name in ("plan.jpg", "plan"):
        with pytest.raises(PlotError, match="name it .png, .pdf or .svg"):
            plot_solution(grid_planning, doc, tmp_path / name)
        assert not (tmp_path / name).exists()
    assert figure_format("a/b.Png") == "png"


def test_relaxations_have_a_colour_no_label_has():
    for n in (1, 8, 9, 16):
        colours = label_colours(n)
        assert len(colours) == n
        magenta = np.array([0xE6, 0x00, 0x7E]) / 255
        assert all(np.abs(np.array(c[:3]) - magenta).sum() > 0.3 for c in colours)
    assert RELAXATION_COLOUR.lower() == "#e6007e"


def test_a_plan_of_another_problem_is_refused(grid_planning, osm_planning, tmp_path):
    with pytest.raises(TlplanError, match="not in the environment"):
        plot_solution(grid_planning, solved(osm_planning), tmp_path / "x.png")
    assert not (tmp_path / "x.png").exists()


def test_sweep_and_study_figures(grid_planning, tmp_path):
    rows = sweep_gamma(grid_planning, [0, 1, 2, 4])
    plot_sweep(rows, tmp_path / "sweep.png", "sweep")
    assert_png(tmp_path / "sweep.png")
    study_rows = [{"variant": i, "states": 10**i, **row} for i, row in enumerate(rows[:2], 1)]
    plot_study(study_rows, tmp_path / "study.svg", "study", "states", logx=True)
    assert b"<svg" in (tmp_path / "study.svg").read_bytes()[:400]
    with pytest.raises(PlotError):
        plot_sweep(rows, tmp_path / "sweep.gif", "sweep")
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []  # no temporary files left
