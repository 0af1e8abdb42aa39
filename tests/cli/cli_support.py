"""Helpers of the end-to-end tests."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PROBLEMS = ROOT / "problems"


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
