"""Every problem file shipped in problems/ solves optimally and its plan verifies."""

from __future__ import annotations

import json

import pytest
from cli_support import PROBLEMS

SHARED_OSM = PROBLEMS.parent.parent / "shared" / "data" / "osm" / "liechtenstein.osm.pbf"


CAMPAIGNS = ("campaign",)  # problems/campaign.yaml is a tlplan batch campaign, tested in tests/batch


@pytest.mark.parametrize("name", sorted(p.stem for p in PROBLEMS.glob("*.yaml") if p.stem not in CAMPAIGNS))
def test_problem_solves_and_verifies(tlplan, tmp_path, name):
    problem = PROBLEMS / f"{name}.yaml"
    if name.startswith("city-") and not SHARED_OSM.is_file():
        pytest.skip(f"{SHARED_OSM} not available")
    plan = tmp_path / "plan.json"
    run = tlplan("solve", problem, "-q", "-o", plan)
    assert run.code == 0, run.stderr
    assert json.loads(plan.read_text())["status"] == "optimal"
    check = tlplan("verify", problem, plan)
    assert check.code == 0, check.stderr


def test_explicit_wfse_allows_one_substitution(tlplan):
    doc = tlplan("solve", PROBLEMS / "supermarket-once.yaml", "-q").json()
    substitutions = [r for r in doc["relaxations"] if not r["rule"].endswith("->~")]
    assert len(substitutions) <= 1
    assert doc["cost"]["total"] == 28.0  # with both substitutions allowed it would be 25


def test_hoa_task_plans_like_its_formula(tlplan):
    from_hoa = tlplan("solve", PROBLEMS / "supermarket-hoa.yaml", "-q").json()
    from_formula = tlplan("solve", PROBLEMS / "supermarket.yaml", "-q").json()
    assert from_hoa["cost"] == from_formula["cost"]
    assert from_hoa["trajectory"] == from_formula["trajectory"]
