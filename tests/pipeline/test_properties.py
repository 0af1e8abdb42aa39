"""Property tests over whole random problems: YAML problem -> plan -> independent verify.

Every exact engine/heuristic pair finds the same J as the explicit product;
every plan any heuristic reports passes ``verify``.
"""

from __future__ import annotations

import math
from unittest import mock

import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from tlplan.plan import Plan
from tlplan.planner import build, run_search
from tlplan.problem import load_problem
from tlplan.search import auto
from tlplan.verification import verify_plan

FORMULAS = [
    "F a & F b",
    "F (a & F (b & F c))",
    "F a & (!c U b)",
    "(F a & F b) | F (c & X c)",
    "F (a & X (b M c))",
    "F a & F (b & F c) & (!k U a)",
]
NEED_C = [f for f in FORMULAS if "F c" in f or "M c" in f]
PROPS = ["a", "b", "c", "k", "j"]
EXACT = [
    ("kernel", "zero"),
    ("kernel", "admissible"),
    ("reference", "zero"),
    ("reference", "admissible"),
    ("auto", "zero"),
    ("auto", "admissible"),
]


@st.composite
def problems(draw, without_c: bool = False):
    """Random grid problems; ``without_c``: c occurs nowhere and a rule stands in for it."""
    rows, cols = draw(st.integers(2, 6)), draw(st.integers(2, 6))
    cell = st.tuples(st.integers(0, rows - 1), st.integers(0, cols - 1)).map(list)
    # a and b always occur; c, k and j may not, which is what the relaxations are for
    labels = {p: draw(st.lists(cell, min_size=int(p in "ab"), max_size=2)) for p in PROPS}
    labels = {p: cells for p, cells in labels.items() if cells and not (without_c and p == "c")}
    rule = st.fixed_dictionaries(
        {
            "from": st.sampled_from(["a", "b", "c", None]),
            "to": st.sampled_from(["k", "j", None]),
            "cost": st.integers(0, 9),
        }
    ).filter(lambda r: r["from"] or r["to"])
    return {
        "environment": {
            "grid": {"size": [rows, cols], "connectivity": draw(st.sampled_from([4, 8]))},
            "labels": labels,
            "start": draw(cell),
        },
        "formula": draw(st.sampled_from(NEED_C if without_c else FORMULAS)),
        "relaxations": draw(
            st.lists(rule, min_size=int(without_c), max_size=3, unique_by=lambda r: (r["from"], r["to"])).map(
                lambda rules: rules + [{"from": "c", "to": None, "cost": 4}] * without_c
            )
        ),
        "lambda": draw(st.sampled_from([0.5, 1.0, 3.0])),
        "gamma": draw(st.sampled_from([0, 1, 5, 50])),
    }


def planned(tmp_path, spec):
    path = tmp_path / "p.yaml"
    path.write_text(yaml.safe_dump(spec))
    return build(load_problem(path), tmp_path / "cache")


def solved(planning, engine, heuristic):
    result = run_search(planning, heuristic, engine, None)
    return result, Plan.from_search(planning, result, engine).to_dict()


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(spec=st.booleans().flatmap(problems))
def test_exact_engines_agree_with_the_explicit_product_and_plans_verify(tmp_path, spec):
    planning = planned(tmp_path, spec)
    baseline, base_doc = solved(planning, "explicit", "zero")
    event(f"status: {baseline.status}; relaxed: {bool(base_doc['relaxations'])}")
    for engine, heuristic in EXACT + [("kernel", "paper"), ("reference", "paper"), ("auto", "paper")]:
        result, doc = solved(planning, engine, heuristic)
        assert result.status == baseline.status
        if baseline.status != "found":
            continue
        if heuristic == "paper":
            assert result.cost >= baseline.cost - 1e-9
        else:
            assert math.isclose(result.cost, baseline.cost, rel_tol=1e-9, abs_tol=1e-9)
            assert doc["status"] == "optimal"
        assert math.isclose(doc["cost"]["total"], result.cost, rel_tol=1e-9, abs_tol=1e-9)
        verify_plan(planning.ts, planning.dfa, planning.wfse, planning.task.lam, doc)
    # Handed to the kernel after two expansions, auto is still the kernel's search, with every heuristic.
    with mock.patch.object(auto, "HANDOFF_CACHED", 2), mock.patch.object(auto, "HANDOFF_COMPILE", 2):
        for heuristic in ("zero", "admissible", "paper"):
            handed, kernel = solved(planning, "auto", heuristic)[0], solved(planning, "kernel", heuristic)[0]
            assert (handed.cost, handed.path, handed.expanded) == (kernel.cost, kernel.path, kernel.expanded)
