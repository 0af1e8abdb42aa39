"""Hostile inputs: each case a small file (or a generator for large ones), the exit
status and a fragment of the message expected — never a traceback, never unbounded memory."""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from hostile_support import GRID, PROBLEMS, write

FORTY_FS = " & ".join(f"F p{i}" for i in range(40))


@dataclass
class Case:
    """``files`` are written into a temporary folder; ``args`` may name them as ``{tmp}/...``."""

    name: str
    args: list
    code: int
    fragment: str
    files: dict[str, str | Callable[[Path], None]] = field(default_factory=dict)
    stdin: str | None = None


def grid_problem(extra: str = "", **replace) -> str:
    text = GRID
    for old, new in replace.items():
        text = text.replace(old.replace("_", " "), new)
    return text + extra


def dimacs(header: str, arcs: str, coordinates: str | None = None) -> str:
    co = "    coordinates: g.co\n" if coordinates is not None else ""
    return f"environment:\n  dimacs:\n    graph: g.gr\n{co}  labels: {{a: [2]}}\n  start: 1\nformula: F a\n"


def dimacs_files(header: str, arcs: str, coordinates: str | None = None) -> dict:
    files = {"p.yaml": dimacs(header, arcs, coordinates), "g.gr": f"c hostile\n{header}\n{arcs}"}
    if coordinates is not None:
        files["g.co"] = coordinates
    return files


def sparse(size: int) -> Callable[[Path], None]:
    def make(path: Path) -> None:
        with open(path, "wb") as out:
            out.truncate(size)  # a sparse file: no disk space used

    return make


def fifo(path: Path) -> None:
    os.mkfifo(path)


def nested_yaml_flow(depth: int) -> str:
    return grid_problem() + "name: " + "[" * depth + "]" * depth + "\n"


def nested_yaml_block(depth: int) -> str:
    return grid_problem() + "".join("  " * i + f"k{i}:\n" for i in range(depth)) + "  " * depth + "x: 1\n"


HOA_BILLION = """\
HOA: v1
States: 1000000000
Start: 0
AP: 1 "a"
acc-name: Buchi
Acceptance: 1 Inf(0)
properties: trans-labels explicit-labels state-acc deterministic
--BODY--
State: 0
[!0] 0
[0] 1
State: 1 {0}
[t] 1
--END--
"""

GRAPHML_NAN = """\
<?xml version="1.0" encoding="utf-8"?>
<graphml xmlns="http://graphml.graphdrawing.org/xmlns">
  <key id="x" for="node" attr.name="x" attr.type="double"/>
  <key id="y" for="node" attr.name="y" attr.type="double"/>
  <key id="len" for="edge" attr.name="length" attr.type="double"/>
  <graph edgedefault="directed">
    <node id="1"><data key="x">0.0</data><data key="y">0.0</data></node>
    <node id="2"><data key="x">NaN</data><data key="y">1.0</data></node>
    <edge source="1" target="2"><data key="len">1.0</data></edge>
  </graph>
</graphml>
"""
GRAPHML_PROBLEM = "environment:\n  graphml: {file: g.graphml}\n  labels: {a: [2]}\n  start: 1\nformula: F a\n"

CASES = [
    # -- problem files that are not regular files, or too large
    Case("problem is a FIFO without a writer", ["solve", "{tmp}/p.yaml"], 2, "is a FIFO", {"p.yaml": fifo}),
    Case(
        "problem larger than the cap", ["solve", "{tmp}/p.yaml"], 2, "larger than 64 MiB", {"p.yaml": sparse(65 << 20)}
    ),
    Case("problem missing", ["solve", "{tmp}/nope.yaml"], 2, "no such problem file"),
    Case("problem from stdin", ["solve", "-", "-q"], 0, "", stdin=GRID),
    Case("empty stdin", ["solve", "-"], 2, "empty problem file", stdin=""),
    Case("binary problem", ["solve", "{tmp}/p.yaml"], 2, "not UTF-8", {"p.yaml": "\udcff"}),
    # -- nesting
    Case("YAML nested 500 deep (flow)", ["solve", "{tmp}/p.yaml"], 2, "nested", {"p.yaml": nested_yaml_flow(500)}),
    Case("YAML nested 330 deep (block)", ["solve", "{tmp}/p.yaml"], 2, "nested", {"p.yaml": nested_yaml_block(330)}),
    Case("YAML nested 5000 deep", ["solve", "{tmp}/p.yaml"], 2, "nested", {"p.yaml": nested_yaml_flow(5000)}),
    # -- sizes declared against what the file holds
    Case(
        "DIMACS header of 400M nodes, 6 arcs",
        ["solve", "{tmp}/p.yaml"],
        2,
        "declares 400000000 nodes",
        dimacs_files("p sp 400000000 6", "".join(f"a {i} {i + 1} 1\n" for i in range(1, 7))),
    ),
    Case(
        "DIMACS header of 40M nodes, 1 arc",
        ["solve", "{tmp}/p.yaml"],
        2,
        "declares 40000000 nodes",
        dimacs_files("p sp 40000000 1", "a 1 2 1\n"),
    ),
    Case(
        "DIMACS header of 1e9 arcs",
        ["solve", "{tmp}/p.yaml"],
        2,
        "truncated",
        dimacs_files("p sp 3 1000000000", "a 1 2 1\n"),
    ),
    Case(
        "DIMACS NaN length",
        ["solve", "{tmp}/p.yaml"],
        2,
        "g.gr:4: arc lengths must be finite",
        dimacs_files("p sp 3 2", "a 1 2 1\na 2 3 nan\n"),
    ),
    Case(
        "DIMACS negative length",
        ["solve", "{tmp}/p.yaml"],
        2,
        "g.gr:3: arc lengths must be finite and >= 0",
        dimacs_files("p sp 3 2", "a 1 2 -1\na 2 3 1\n"),
    ),
    Case(
        "DIMACS NaN coordinate",
        ["solve", "{tmp}/p.yaml"],
        2,
        "g.co:3: node 2 has a coordinate that is not finite",
        dimacs_files("p sp 3 2", "a 1 2 1\na 2 3 1\n", "p aux sp co 3\nv 1 0 0\nv 2 nan 0\nv 3 1 1\n"),
    ),
    Case(
        "DIMACS infinite coordinate",
        ["solve", "{tmp}/p.yaml"],
        2,
        "not finite",
        dimacs_files("p sp 3 2", "a 1 2 1\na 2 3 1\n", "p aux sp co 3\nv 1 0 0\nv 2 inf 0\nv 3 1 1\n"),
    ),
    Case(
        "DIMACS coordinates for fewer nodes",
        ["solve", "{tmp}/p.yaml"],
        2,
        "has 2 nodes, the graph has 3",
        dimacs_files("p sp 3 2", "a 1 2 1\na 2 3 1\n", "p aux sp co 2\nv 1 0 0\nv 2 0 0\n"),
    ),
    Case(
        "DIMACS graph is a FIFO",
        ["solve", "{tmp}/p.yaml"],
        2,
        "not a regular file",
        {"p.yaml": dimacs("", ""), "g.gr": fifo},
    ),
    Case(
        "GraphML NaN x",
        ["solve", "{tmp}/p.yaml"],
        2,
        "not a finite number",
        {"p.yaml": GRAPHML_PROBLEM, "g.graphml": GRAPHML_NAN},
    ),
    Case(
        "HOA declaring a billion states",
        ["solve", "{tmp}/p.yaml", "-q"],
        0,
        "",
        {"p.yaml": grid_problem().replace('formula: "F (a & F b)"', "formula: {hoa: t.hoa}"), "t.hoa": HOA_BILLION},
    ),
    Case(
        "HOA file is a FIFO",
        ["solve", "{tmp}/p.yaml"],
        2,
        "not a regular file",
        {"p.yaml": grid_problem().replace('formula: "F (a & F b)"', "formula: {hoa: t.hoa}"), "t.hoa": fifo},
    ),
    Case(
        "grid of 10^10 cells",
        ["solve", "{tmp}/p.yaml"],
        2,
        "at most 10,000,000 are allowed",
        {"p.yaml": grid_problem().replace("[6, 6]", "[100000, 100000]")},
    ),
    # -- options
    Case(
        "--gammas of 10^12 values",
        ["sweep-gamma", "{tmp}/p.yaml", "--gammas", "0:1e12:1"],
        2,
        "at most 10,000",
        {"p.yaml": GRID},
    ),
    Case(
        "--gammas of many items",
        ["sweep-gamma", "{tmp}/p.yaml", "--gammas", ",".join(["1"] * 10_001)],
        2,
        "more than 10,000 values",
        {"p.yaml": GRID},
    ),
    Case("--gammas nan", ["sweep-gamma", "{tmp}/p.yaml", "--gammas", "nan"], 2, "--gammas", {"p.yaml": GRID}),
    Case(
        "--sizes of a huge grid",
        ["study", "env-size", "{tmp}/p.yaml", "--sizes", "6,100000"],
        2,
        "more than 10,000,000 cells",
        {"p.yaml": GRID},
    ),
    Case(
        "--seeds of 10^9 values",
        ["study", "random-labels", "{tmp}/p.yaml", "--seeds", "0:1000000000:1"],
        2,
        "at most 10,000",
        {"p.yaml": GRID},
    ),
    Case("--gamma nan", ["solve", "{tmp}/p.yaml", "--gamma", "nan"], 2, "not a finite number", {"p.yaml": GRID}),
    Case("--gamma inf", ["solve", "{tmp}/p.yaml", "--gamma", "inf"], 2, "not a finite number", {"p.yaml": GRID}),
    Case("--lambda nan", ["solve", "{tmp}/p.yaml", "--lambda", "nan"], 2, "not a finite number", {"p.yaml": GRID}),
    Case("--lambda -1", ["solve", "{tmp}/p.yaml", "--lambda", "-1"], 2, "is not >= 0", {"p.yaml": GRID}),
    Case("--time-limit nan", ["solve", "{tmp}/p.yaml", "--time-limit", "nan"], 2, "not a finite", {"p.yaml": GRID}),
    Case("--memory-limit inf", ["solve", "{tmp}/p.yaml", "--memory-limit", "inf"], 2, "not a finite", {"p.yaml": GRID}),
    Case("--max-states 0", ["solve", "{tmp}/p.yaml", "--max-states", "0"], 2, "--max-states", {"p.yaml": GRID}),
    Case(
        "study --gamma nan",
        ["study", "env-size", "{tmp}/p.yaml", "--sizes", "5", "--gamma", "nan"],
        2,
        "not a finite",
        {"p.yaml": GRID},
    ),
    Case(
        "lambda: .nan in the file",
        ["solve", "{tmp}/p.yaml"],
        2,
        "lambda: expected a number >= 0",
        {"p.yaml": GRID + "lambda: .nan\n"},
    ),
    Case("gamma: .inf in the file", ["solve", "{tmp}/p.yaml"], 2, "gamma", {"p.yaml": GRID + "gamma: .inf\n"}),
    # -- automata that outgrow the state limit
    Case("automaton of 40 eventualities", ["automaton", FORTY_FS], 4, "more than 50,000 states"),
    Case(
        "automaton over a small --max-states",
        ["automaton", "F a & F b & F c", "--max-states", "4"],
        4,
        "more than 4 states",
    ),
    Case(
        "solve of 40 eventualities",
        ["solve", "{tmp}/p.yaml"],
        4,
        "more than 50,000 states",
        {"p.yaml": grid_problem().replace('"F (a & F b)"', json.dumps(FORTY_FS))},
    ),
]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_hostile_input(case: Case, tlplan, tmp_path):
    for name, content in case.files.items():
        if callable(content):
            content(tmp_path / name)
        elif "\udcff" in content:
            (tmp_path / name).write_bytes(b"formula: \xff\xfe\n")
        else:
            write(tmp_path / name, content)
    args = [str(a).replace("{tmp}", str(tmp_path)) for a in case.args]
    run = tlplan(*args, input=case.stdin, timeout=120)
    assert "Traceback" not in run.stderr, run.stderr
    assert run.code == case.code, run.stderr
    assert case.fragment in run.stderr


def test_limit_in_the_automaton_still_writes_a_document(tlplan, tmp_path):
    problem = write(tmp_path / "p.yaml", grid_problem().replace('"F (a & F b)"', json.dumps(FORTY_FS)))
    run = tlplan("solve", problem, "-q")
    assert run.code == 4
    doc = json.loads(run.stdout)
    assert doc["status"] == "limit" and doc["limit"] == "states" and doc["trajectory"] == []


def test_time_limit_covers_the_translation(tlplan, tmp_path):
    """Fifteen eventualities take minutes to translate; --time-limit 1 ends the run there."""
    formula = json.dumps(" & ".join(f"F p{i}" for i in range(15)))
    problem = write(tmp_path / "p.yaml", grid_problem().replace('"F (a & F b)"', formula))
    run = tlplan("solve", problem, "-q", "--time-limit", "1", "--max-states", "10000000", timeout=60)
    assert run.code == 4, run.stderr
    assert json.loads(run.stdout)["limit"] == "time"


def test_memory_limit_covers_the_translation(tlplan, tmp_path):
    formula = json.dumps(" & ".join(f"F p{i}" for i in range(15)))
    problem = write(tmp_path / "p.yaml", grid_problem().replace('"F (a & F b)"', formula))
    run = tlplan("solve", problem, "--memory-limit", "20", "--max-states", "10000000", timeout=120)
    assert run.code == 4, run.stderr
    assert "--memory-limit 20 MB reached" in run.stderr


def test_shipped_problem_from_stdin_resolves_files_against_the_current_directory(tlplan):
    text = (PROBLEMS / "town-dimacs.yaml").read_text()
    run = tlplan("solve", "-", "-q", input=text.replace("data/", "problems/data/"))
    assert run.code == 0, run.stderr
    assert json.loads(run.stdout)["status"] == "optimal"
