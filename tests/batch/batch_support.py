"""Helpers of the batch tests: small problems and campaigns written to a folder."""

from __future__ import annotations

from pathlib import Path

#: Result columns that measure time or name a process, different run after run.
VARYING = ("runtime_s", "precompute_s", "load_s", "worker")

TINY = """\
name: tiny
environment:
  grid: {size: [8, 8]}
  random_labels: {seed: 2, counts: {a: 1, b: 2, c: 1}}
  start: [0, 0]
formula: "F a & F (b & F c)"
relaxations:
  - {from: c, to: null, cost: 9}
lambda: 2
gamma: 3
"""

PLAIN = """\
environment:
  grid: {size: [6, 6]}
  labels: {a: [[5, 5]], b: [[0, 5]]}
  start: [0, 0]
formula: "F a & F b"
heuristic: zero
"""

BROKEN = """\
environment:
  grid: {size: [6, 6]}
  start: [0, 0]
formula: "F a"
lambdaa: 3
"""


def write_problems(folder: Path) -> Path:
    """tiny.yaml (random labels), plain.yaml (fixed labels, heuristic zero) and broken.yaml."""
    for name, text in (("tiny", TINY), ("plain", PLAIN), ("broken", BROKEN)):
        (folder / f"{name}.yaml").write_text(text)
    return folder


def write_campaign(folder: Path, text: str, name: str = "campaign.yaml") -> Path:
    path = folder / name
    path.write_text(text)
    return path


def stable(row: dict) -> dict:
    """A row without the columns that vary between runs."""
    return {k: v for k, v in row.items() if k not in VARYING}
