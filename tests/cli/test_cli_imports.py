"""A small grid solve imports only what it uses: no numba, scipy, matplotlib, osmnx or pyosmium."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from cli_support import PROBLEMS, ROOT

HEAVY = ("numba", "llvmlite", "scipy", "matplotlib", "osmnx", "osmium", "networkx", "shapely", "pandas")

PROGRAM = """
import json, sys
from tlplan.cli import main
try:
    main(sys.argv[1:])
except SystemExit as done:
    code = done.code
print(json.dumps({"code": code, "heavy": sorted({m.split(".")[0] for m in sys.modules} & set(HEAVY))}), file=sys.stderr)
"""


def test_a_grid_solve_imports_no_heavy_library(tmp_path):
    for args in (["--heuristic", "admissible"], ["--heuristic", "paper"], ["--heuristic", "zero"]):
        proc = subprocess.run(
            [sys.executable, "-c", f"HEAVY = {HEAVY!r}" + PROGRAM, "solve", str(PROBLEMS / "supermarket.yaml"), *args],
            capture_output=True,
            text=True,
            cwd=ROOT,
            env=dict(os.environ, XDG_CACHE_HOME=str(tmp_path)),
            timeout=120,
        )
        facts = json.loads(proc.stderr.strip().splitlines()[-1])
        assert facts["code"] == 0, proc.stderr
        assert facts["heavy"] == [], args
        assert json.loads(proc.stdout)["stats"]["engine"] == "python"
