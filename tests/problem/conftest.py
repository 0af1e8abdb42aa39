import textwrap

import pytest

from tlplan.errors import ProblemError
from tlplan.problem import load_problem

BASE = """\
name: supermarket
environment:
  grid: {size: [20, 20], connectivity: 4, obstacles: [[3, 4]]}
  labels: {bread_s: [[5, 7]], ice_cream_s: [[12, 3]], bread_bakery: [[2, 2]]}
  start: [0, 0]
formula: "F bread_s & F ice_cream_s"
relaxations:
  - {from: bread_s, to: bread_bakery, cost: 5}
  - {from: ice_cream_s, to: null, cost: 12}
lambda: 1.0
gamma: 15
"""


class Files:
    """Writes problem files into a temporary working directory."""

    def __init__(self, tmp_path):
        self.dir = tmp_path

    def write(self, text, name="problem.yaml"):
        path = self.dir / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text))
        return path

    def load(self, text, name="problem.yaml"):
        self.write(text, name)
        return load_problem(name)

    def error(self, text, name="problem.yaml"):
        """The message of the ProblemError that loading ``text`` raises."""
        self.write(text, name)
        with pytest.raises(ProblemError) as info:
            load_problem(name)
        return str(info.value)


@pytest.fixture
def files(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return Files(tmp_path)


@pytest.fixture
def base():
    return BASE
