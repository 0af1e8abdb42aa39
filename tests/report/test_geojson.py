"""GeoJSON of a plan on a road map; refusal without geographic coordinates."""

from __future__ import annotations

import json

import pytest
from report_problems import solved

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
    assert len(coordinates) == len(doc["trajectory"])
    for position, entry in zip(coordinates, doc["trajectory"]):
        assert position == [entry["pos"][1], entry["pos"][0]]  # [lon, lat]
        assert -123 < position[0] < -122 and 37 < position[1] < 38
    assert {tuple(f["properties"]["propositions"]) for f in by_kind["label"]} == {("a",), ("k",)}
    (relaxation,) = by_kind["relaxation"]
    assert relaxation["properties"]["rule"] == "c->k"
    assert relaxation["geometry"]["coordinates"] == coordinates[relaxation["properties"]["step"]]
    assert by_kind["start"][0]["geometry"]["coordinates"] == coordinates[0]


def test_grids_have_no_geographic_coordinates(grid_planning, tmp_path):
    with pytest.raises(TlplanError, match="no geographic coordinates"):
        write_geojson(grid_planning, solved(grid_planning), tmp_path / "plan.geojson")
    assert not (tmp_path / "plan.geojson").exists()
