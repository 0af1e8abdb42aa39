"""Helpers of the env tests: the OSM extracts of ``../shared/data/osm`` (read in place, never copied)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from tlplan.env.ts import TransitionSystem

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
