"""``tlplan plot`` and ``tlplan solve --geojson`` end to end."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from cli_support import PROBLEMS, ROOT, write

OSM_FILE = ROOT.parent / "shared" / "data" / "osm" / "west-oakland.osm.bz2"
OSM_PROBLEM = f"""\
environment:
  osm: {{file: {OSM_FILE}}}
  labels: {{a: {{point: [37.81, -122.30]}}, b: {{point: [37.815, -122.292]}}}}
  start: {{point: [37.806, -122.291]}}
formula: "F a & F b"
"""


def test_plot_draws_a_grid_plan(tlplan, tmp_path):
    plan, png, pdf = tmp_path / "plan.json", tmp_path / "plan.png", tmp_path / "plan.pdf"
    assert tlplan("solve", PROBLEMS / "supermarket.yaml", "-o", plan, "-q").code == 0
    run = tlplan("plot", PROBLEMS / "supermarket.yaml", plan, "-o", png, "--dpi", "60")
    assert run.code == 0, run.stderr
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert tlplan("plot", PROBLEMS / "supermarket.yaml", plan, "-o", pdf).code == 0
    assert pdf.read_bytes()[:5] == b"%PDF-"
    bad = tlplan("plot", PROBLEMS / "supermarket.yaml", write(tmp_path / "bad.json", "[1]"), "-o", png)
    assert bad.code == 2 and "expected a JSON object" in bad.stderr
    jpeg = tlplan("plot", PROBLEMS / "supermarket.yaml", plan, "-o", tmp_path / "plan.jpeg")
    assert jpeg.code == 2 and "cannot write a figure with '.jpeg'; name it .png, .pdf or .svg" in jpeg.stderr
    assert not (tmp_path / "plan.jpeg").exists()
    extent = tlplan("plot", PROBLEMS / "supermarket.yaml", plan, "-o", png, "--extent", "city")
    assert extent.code == 2 and "--extent" in extent.stderr


@pytest.mark.skipif(not OSM_FILE.exists(), reason="no OSM extract in ../shared")
def test_solve_geojson_on_a_road_map(tlplan, tmp_path):
    problem, out = write(tmp_path / "osm.yaml", OSM_PROBLEM), tmp_path / "plan.geojson"
    run = tlplan("solve", problem, "--geojson", out)
    assert run.code == 0, run.stderr
    doc = run.json()
    assert doc["route"]["weight"] == "length" and doc["route"]["length_m"] == pytest.approx(doc["cost"]["travel"])
    assert doc["route"]["travel_time_s"] is None  # no street of this tiny extract has a maxspeed
    assert doc["snapping"]["start"]["snap_distance_m"] < 250
    assert "warning: environment.labels.a" not in run.stderr
    collection = json.loads(out.read_text())
    line = next(f for f in collection["features"] if f["properties"]["kind"] == "trajectory")
    coordinates = [[lat, lon] for lon, lat in line["geometry"]["coordinates"]]
    assert coordinates[0] == doc["trajectory"][0]["pos"] and coordinates[-1] == doc["trajectory"][-1]["pos"]
    assert line["properties"]["attribution"] == "© OpenStreetMap contributors (ODbL)"
    far = tlplan("solve", write(tmp_path / "far.yaml", OSM_PROBLEM.replace("[37.806, -122.291]", "[37.9, -122.291]")))
    assert (
        far.code == 0 and "warning: environment.start: [37.9, -122.291] is 9.2 km from the nearest node" in far.stderr
    )


@pytest.mark.skipif(not OSM_FILE.exists(), reason="no OSM extract in ../shared")
def test_plot_a_road_map_plan_zoomed_and_whole(tlplan, tmp_path):
    problem, plan = write(tmp_path / "osm.yaml", OSM_PROBLEM), tmp_path / "plan.json"
    assert tlplan("solve", problem, "-q", "-o", plan).code == 0
    for extent in ("route", "map"):
        svg = tmp_path / f"{extent}.svg"
        run = tlplan("plot", problem, plan, "-o", svg, "--extent", extent)
        assert run.code == 0, run.stderr
        assert b"OpenStreetMap contributors" in svg.read_bytes()


def test_solve_geojson_refuses_a_grid_before_searching(tlplan, tmp_path: Path):
    run = tlplan("solve", PROBLEMS / "grid20.yaml", "--geojson", tmp_path / "x.geojson")
    assert run.code == 2 and run.stdout == ""
    assert "no geographic coordinates" in run.stderr


@pytest.mark.skipif(not OSM_FILE.exists(), reason="no OSM extract in ../shared")
def test_solve_fastest_route_reports_length_and_time_and_verifies(tlplan, tmp_path):
    fastest = OSM_PROBLEM.replace(f"{OSM_FILE}}}", f"{OSM_FILE}, weight: travel_time, fallback_speed: 40}}")
    problem, plan = write(tmp_path / "fast.yaml", fastest), tmp_path / "plan.json"
    run = tlplan("solve", problem, "-q", "-o", plan)
    assert run.code == 0, run.stderr
    doc = json.loads(plan.read_text())
    assert doc["route"]["weight"] == "travel_time"
    assert doc["route"]["travel_time_s"] == pytest.approx(doc["cost"]["travel"], abs=1e-3)
    assert doc["route"]["length_m"] / doc["route"]["travel_time_s"] == pytest.approx(40 / 3.6, rel=1e-4)  # no maxspeed
    assert tlplan("verify", problem, plan, "-q").code == 0
    no_speeds = write(tmp_path / "nospeed.yaml", fastest.replace(", fallback_speed: 40", ""))
    refused = tlplan("solve", no_speeds, "-q")
    assert refused.code == 2 and "give speeds:" in refused.stderr
