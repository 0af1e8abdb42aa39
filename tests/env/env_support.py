"""Helpers of the env tests: the OSM extracts of ``../shared/data/osm`` (read in place, never copied),
and environments written as a problem file's ``environment:`` mapping."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from tlplan.env import load_environment
from tlplan.env.ts import TransitionSystem
from tlplan.problem import parse_problem
from tlplan.specs import EnvironmentSpec

OSM_DIR = Path(os.environ.get("TLPLAN_OSM_DIR", Path(__file__).resolve().parents[3] / "shared" / "data" / "osm"))


def osm_file(name: str) -> Path:
    """The extract ``name``, or skip the test when the shared data is absent."""
    file = OSM_DIR / name
    if not file.is_file():
        pytest.skip(f"{file} not available")
    return file


def arc_set(ts: TransitionSystem) -> set[tuple]:
    """``(tail key, head key, rounded length)`` of every arc, for comparing graphs."""
    return {(ts.keys[i], ts.keys[j], round(float(w), 6)) for i in range(ts.n_nodes) for j, w in zip(*ts.neighbours(i))}


def count_calls(monkeypatch: pytest.MonkeyPatch, module: object, name: str) -> list:
    """Wrap ``module.name`` so that each call appends its arguments to the returned list."""
    calls: list = []
    real = getattr(module, name)
    monkeypatch.setattr(module, name, lambda *args: calls.append(args) or real(*args))
    return calls


def environment_of(mapping: dict, base_dir: Path) -> EnvironmentSpec:
    """The typed spec of an ``environment:`` mapping, validated as in a problem file
    (relative file names against ``base_dir``)."""
    environment = parse_problem({"environment": mapping, "formula": "F a"}, base_dir).environment
    assert environment is not None
    return environment


def load_mapping(mapping: dict, base_dir: Path, cache_dir: Path | None = None) -> TransitionSystem:
    """:func:`tlplan.env.load_environment` of an ``environment:`` mapping."""
    return load_environment(environment_of(mapping, base_dir), cache_dir)
