"""The report tests' fixtures: built grid and OSM problems (see report_problems.py)."""

from report_problems import grid_planning, osm_planning  # noqa: F401 (fixtures)
