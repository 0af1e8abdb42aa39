"""No recursion limit on user input: deep formulas, long conjunctions and deep HOA
guards parse or are refused with a caret (or a clear limit), never a RecursionError.

The formula and HOA guard parsers are iterative (issue 14); behind them, the CLI turns
any RecursionError into exit 2 without a traceback.
"""

from __future__ import annotations

import pytest
from hostile_support import write

GENERIC = "the input is nested too deeply"


def caret_or_success(run) -> bool:
    """Parsed (exit 0), or refused at a column (exit 2 with a caret), or a clear limit (exit 4)."""
    if run.code in (0, 4):
        return True
    return run.code == 2 and "^" in run.stderr and GENERIC not in run.stderr


FORMULAS = [
    pytest.param("(" * 5000 + "a" + ")" * 5000, id="5000 nested parentheses"),
    pytest.param("(" * 120 + "a" + ")" * 120, id="120 nested parentheses"),
    pytest.param("!" * 500 + "a", id="500 negations"),
    pytest.param("X " * 1000 + "a", id="1000 next operators"),
    pytest.param("F " * 1000 + "a", id="1000 eventually operators"),
    pytest.param(" & ".join(["F a"] * 20_000), id="20000-term conjunction"),
    pytest.param(" | ".join(["a", "b"] * 10_000), id="20000-term disjunction"),  # one argv string < 128 kB
    pytest.param("(" * 5000 + "a", id="5000 unclosed parentheses"),
]


@pytest.mark.parametrize("formula", FORMULAS)
def test_deep_formula(formula, tlplan):
    run = tlplan("automaton", formula, timeout=120)
    assert "Traceback" not in run.stderr and "RecursionError" not in run.stderr
    assert caret_or_success(run), run.stderr[-500:]


def test_deep_formula_in_a_problem_file(tlplan, tmp_path):
    problem = write(
        tmp_path / "p.yaml",
        "environment:\n  grid: {size: [3, 3]}\n  labels: {a: [[2, 2]]}\n  start: [0, 0]\n"
        f'formula: "{"(" * 3000}F a{")" * 3000}"\n',
    )
    run = tlplan("solve", problem, "-q")
    assert "Traceback" not in run.stderr
    assert run.code in (0, 2)


def hoa_with_guard(guard: str) -> str:
    return (
        'HOA: v1\nStates: 2\nStart: 0\nAP: 1 "a"\nacc-name: Buchi\nAcceptance: 1 Inf(0)\n'
        f"--BODY--\nState: 0\n[{guard}] 1\n[!0] 0\nState: 1 {{0}}\n[t] 1\n--END--\n"
    )


@pytest.mark.parametrize(
    "guard",
    [
        pytest.param("(" * 5000 + "0" + ")" * 5000, id="5000 nested parentheses"),
        pytest.param("!" * 5001 + "0", id="5001 negations"),
        pytest.param("&".join(["0"] * 20_000), id="20000-term conjunction"),
    ],
)
def test_deep_hoa_guard(guard, tlplan, tmp_path):
    write(tmp_path / "t.hoa", hoa_with_guard(guard))
    problem = write(
        tmp_path / "p.yaml",
        "environment:\n  grid: {size: [3, 3]}\n  labels: {a: [[2, 2]]}\n  start: [0, 0]\nformula: {hoa: t.hoa}\n",
    )
    run = tlplan("solve", problem, "-q", timeout=120)
    assert "Traceback" not in run.stderr
    assert run.code == 0 or (run.code == 2 and "HOA line" in run.stderr), run.stderr[-500:]
