"""GeoJSON of a plan on a road map; refusal without geographic coordinates."""

from __future__ import annotations

import json

import pytest
from report_problems import LIECHTENSTEIN_PROBLEM, planning_of, solved

from tlplan.errors import TlplanError
from tlplan.report.geojson import feature_collection, write_geojson


def test_feature_collection_of_an_osm_plan(osm_planning, tmp_path):
    doc = solved(osm_planning)
    write_geojson(osm_planning, doc, tmp_path / "plan.geojson")
    collection = json.loads((tmp_path / "plan.geojson").read_text())
    assert collection == feature_collection(osm_planning, doc)
    assert collection["type"] == "FeatureCollection"
    by_kind = {}
    for feature in collection["features"]:
        assert feature["type"] == "Feature" and set(feature) == {"type", "geometry", "properties"}
        by_kind.setdefault(feature["properties"]["kind"], []).append(feature)
    (line,) = by_kind["trajectory"]
    assert line["geometry"]["type"] == "LineString"
    coordinates = line["geometry"]["coordinates"]
    assert len(coordinates) > len(doc["trajectory"])  # the streets bend between the nodes
    for position in coordinates:
        assert -123 < position[0] < -122 and 37 < position[1] < 38
    # Every trajectory node is on the line, in order ([lon, lat]).
    nodes = [[entry["pos"][1], entry["pos"][0]] for entry in doc["trajectory"]]
    on_line = iter(coordinates)
    assert all(any(node == position for position in on_line) for node in nodes)
    assert line["properties"]["route"] == doc["route"]
    assert {tuple(f["properties"]["propositions"]) for f in by_kind["label"]} == {("a",), ("k",)}
    (relaxation,) = by_kind["relaxation"]
    assert relaxation["properties"]["rule"] == "c->k"
    assert relaxation["geometry"]["coordinates"] == nodes[relaxation["properties"]["step"]]
    assert by_kind["start"][0]["geometry"]["coordinates"] == coordinates[0] == nodes[0]
    assert all(f["properties"]["attribution"] == "© OpenStreetMap contributors (ODbL)" for f in collection["features"])


def test_route_follows_the_streets_with_its_geodesic_length(tmp_path):
    """On Liechtenstein the line's WGS84 geodesic length is cost.travel within 0.5 %."""
    from pyproj import Geod

    planning = planning_of(tmp_path, LIECHTENSTEIN_PROBLEM)
    doc = solved(planning)
    (line,) = [f for f in feature_collection(planning, doc)["features"] if f["properties"]["kind"] == "trajectory"]
    lon, lat = zip(*line["geometry"]["coordinates"])
    geodesic = Geod(ellps="WGS84").line_length(lon, lat)
    assert geodesic == pytest.approx(doc["cost"]["travel"], rel=0.005)
    assert doc["route"]["length_m"] == pytest.approx(doc["cost"]["travel"], abs=1e-3)
    # The chord between the nodes is measurably shorter: the line does not cut corners.
    nodes = [entry["pos"] for entry in doc["trajectory"]]
    chord = Geod(ellps="WGS84").line_length([p[1] for p in nodes], [p[0] for p in nodes])
    assert geodesic - chord > 10


def test_grids_have_no_geographic_coordinates(grid_planning, tmp_path):
    with pytest.raises(TlplanError, match="no geographic coordinates"):
        write_geojson(grid_planning, solved(grid_planning), tmp_path / "plan.geojson")
    assert not (tmp_path / "plan.geojson").exists()
