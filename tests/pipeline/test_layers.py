"""The layers import one way (docs/architecture.md): problem -> env + automata -> search -> plan -> report.

Read from the source (every import, also those inside functions), so the test needs no import
of the modules themselves.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "tlplan"

#: Modules that run things (build, search, solve, sweep, benchmark) rather than describe or render them.
RUNNERS = (
    "tlplan.api",
    "tlplan.batch",
    "tlplan.bench",
    "tlplan.bench_batch",
    "tlplan.bench_scale",
    "tlplan.bench_startup",
    "tlplan.cli",
    "tlplan.commands",
    "tlplan.graph",
    "tlplan.planner",
    "tlplan.studies",
    "tlplan.verification",
)
#: Layers after the problem layer, in the order data flows.
DOWNSTREAM = ("tlplan.env", "tlplan.logic", "tlplan.relax", "tlplan.search", "tlplan.plan", "tlplan.report")
#: What each layer may not import: the runners and the layers its data flows into.
FORBIDDEN = {
    "tlplan/specs.py": ("tlplan",),  # the standard library and tlplan.settings only (ALLOWED)
    "tlplan/schema.py": RUNNERS + DOWNSTREAM + ("tlplan.problem",),
    "tlplan/problem.py": RUNNERS + tuple(m for m in DOWNSTREAM if m != "tlplan.logic"),  # formulas are parsed early
    "tlplan/env/": RUNNERS
    + ("tlplan.problem", "tlplan.schema", "tlplan.logic", "tlplan.relax", "tlplan.search", "tlplan.plan")
    + ("tlplan.report",),
    "tlplan/logic/": RUNNERS
    + ("tlplan.problem", "tlplan.env", "tlplan.relax", "tlplan.search", "tlplan.plan", "tlplan.report"),
    "tlplan/relax/": RUNNERS + ("tlplan.problem", "tlplan.env", "tlplan.search", "tlplan.plan", "tlplan.report"),
    "tlplan/search/": RUNNERS + ("tlplan.problem", "tlplan.plan", "tlplan.report"),
    "tlplan/report/": RUNNERS + ("tlplan.problem", "tlplan.search", "tlplan.logic.translate"),
}
ALLOWED = {"tlplan/specs.py": ("tlplan.settings",)}


def imported(file: Path) -> set[str]:
    """The tlplan modules ``file`` imports (``from tlplan import guard`` counts as ``tlplan.guard``)."""
    names = set()
    for node in ast.walk(ast.parse(file.read_text(), str(file))):
        if isinstance(node, ast.Import):
            names |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names |= {node.module} | {f"{node.module}.{alias.name}" for alias in node.names}
    return {name for name in names if name == "tlplan" or name.startswith("tlplan.")}


def _matches(name: str, modules: tuple[str, ...]) -> bool:
    """Is ``name`` one of ``modules`` or inside one of them?"""
    return any(name == m or name.startswith(m + ".") for m in modules)


@pytest.mark.parametrize("layer", sorted(FORBIDDEN))
def test_layers_import_one_way(layer):
    files = sorted(PACKAGE.parent.glob(layer + "**/*.py")) if layer.endswith("/") else [PACKAGE.parent / layer]
    assert files
    wrong = {
        f"{file.relative_to(PACKAGE.parent)} imports {name}"
        for file in files
        for name in imported(file)
        if _matches(name, FORBIDDEN[layer]) and not _matches(name, ALLOWED.get(layer, ()))
    }
    assert not wrong, sorted(wrong)


def test_the_check_sees_imports_inside_functions(tmp_path):
    file = tmp_path / "m.py"
    file.write_text("def f():\n    from tlplan.studies import study\n    import tlplan.planner\n")
    assert imported(file) == {"tlplan.studies", "tlplan.studies.study", "tlplan.planner"}
