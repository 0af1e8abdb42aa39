"""tlplan bench writes the problems it needs (it runs from any install), the same as problems/ ships."""

from __future__ import annotations

import dataclasses

import pytest
from cli_support import PROBLEMS

from tlplan.bench import WORKLOADS, city_problem, supermarket_problem
from tlplan.problem import load_problem

SHARED_OSM = PROBLEMS.parent.parent / "shared" / "data" / "osm" / "liechtenstein.osm.pbf"


def same_task(a, b) -> None:
    for key in ("name", "environment", "formula", "relaxations", "lam", "gamma", "heuristic"):
        assert getattr(a, key) == getattr(b, key), key


def test_the_supermarket_problem_is_the_shipped_one(tmp_path):
    same_task(load_problem(supermarket_problem(tmp_path)), load_problem(PROBLEMS / "supermarket.yaml"))


@pytest.mark.parametrize("workload", WORKLOADS, ids=lambda w: w.name)
def test_the_city_problems_are_the_shipped_ones(tmp_path, workload):
    if not SHARED_OSM.exists():
        pytest.skip(f"{SHARED_OSM} is not available")
    generated = load_problem(city_problem(workload, SHARED_OSM.resolve(), tmp_path))
    shipped = load_problem(PROBLEMS / workload.city_problem)
    assert generated.files == shipped.files  # the same extract
    osm = dataclasses.replace(generated.environment.map, file=shipped.environment.map.file)
    same_task(dataclasses.replace(generated, environment=dataclasses.replace(generated.environment, map=osm)), shipped)
