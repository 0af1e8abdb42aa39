"""Helpers of the end-to-end tests."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PROBLEMS = ROOT / "problems"

#: A search long enough to be interrupted (h0 on a 400 x 400 grid, three places in order).
LONG_SEARCH = """\
environment:
  grid: {size: [400, 400], connectivity: 8}
  labels: {a: [[399, 399]], b: [[0, 399]], c: [[399, 0]]}
  start: [0, 0]
formula: "F (a & F (b & F c))"
"""


@dataclass
class Completed:
    code: int
    stdout: str
    stderr: str

    def json(self):
        return json.loads(self.stdout)


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path
