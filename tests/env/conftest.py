"""Shared fixtures of the env tests.  Helpers live in env_support.py: test modules import
helpers by module name, so each folder's helper module has a name of its own."""

from __future__ import annotations

import pytest
from env_support import osm_file

from tlplan.env.osm import read_osm
from tlplan.env.ts import TransitionSystem


@pytest.fixture(scope="session")
def liechtenstein() -> TransitionSystem:
    """The Liechtenstein drive network, read once per session."""
    return read_osm(osm_file("liechtenstein.osm.pbf"), "drive")
