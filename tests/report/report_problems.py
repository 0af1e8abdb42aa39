"""Problems shared by the report tests: a small grid and a tiny OSM map (read from ../shared).

The tests import the fixtures from here; each test folder's helper module has a name of
its own, since test modules import helpers by module name."""

from __future__ import annotations

from pathlib import Path

import pytest

from tlplan.planner import build
from tlplan.problem import load_problem

ROOT = Path(__file__).resolve().parents[2]
OSM_DIR = ROOT.parent / "shared" / "data" / "osm"
OSM_FILE = OSM_DIR / "west-oakland.osm.bz2"

GRID_PROBLEM = """\
name: tiny-grid
environment:
  grid: {size: [6, 6], connectivity: 4, obstacles: [[1, 1]]}
  labels: {a: [[0, 5]], b: [[5, 0]], k: [[3, 3]]}
  start: [0, 0]
formula: "F a & F (b & F c)"
relaxations:
  - {from: c, to: k, cost: 2}
"""

OSM_PROBLEM = f"""\
name: west-oakland
environment:
  osm: {{file: {OSM_FILE}, network_type: drive}}
  labels:
    a: {{point: [37.8100, -122.3000]}}
    k: {{point: [37.8150, -122.2920]}}
  start: {{point: [37.8060, -122.2910]}}
formula: "F a & F c"
relaxations:
  - {{from: c, to: k, cost: 1}}
"""


#: city-phi1-relax's task on Liechtenstein (needs ../shared).
LIECHTENSTEIN_PROBLEM = f"""\
name: vaduz
environment:
  osm: {{file: {OSM_DIR / "liechtenstein.osm.pbf"}, network_type: drive}}
  labels:
    groceries: {{tags: {{shop: supermarket}}}}
    rest: {{tags: {{tourism: hotel}}}}
    bakery: {{tags: {{shop: bakery}}}}
  start: {{point: [47.1410, 9.5209]}}
  max_snap_m: 1000
formula: "F (groceries & F (fuel & F bakery))"
relaxations:
  - {{from: fuel, to: rest, cost: 5}}
"""


def planning_of(tmp_path: Path, text: str):
    if str(OSM_DIR) in text and not OSM_DIR.is_dir():
        pytest.skip(f"{OSM_DIR} is not available")
    path = tmp_path / "problem.yaml"
    path.write_text(text)
    return build(load_problem(path), tmp_path / "cache")


@pytest.fixture
def grid_planning(tmp_path):
    return planning_of(tmp_path, GRID_PROBLEM)


@pytest.fixture
def osm_planning(tmp_path):
    if not OSM_FILE.exists():
        pytest.skip(f"{OSM_FILE} is not available")
    return planning_of(tmp_path, OSM_PROBLEM)


def solved(planning, heuristic: str = "zero") -> dict:
    """The ``tlplan solve`` document of a built problem."""
    from tlplan.api import search

    return search(planning, heuristic=heuristic, engine="kernel").to_dict()
