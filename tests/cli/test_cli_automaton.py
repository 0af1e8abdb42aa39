"""``tlplan automaton`` end to end."""

from __future__ import annotations

import json


def test_json_dfa_of_example_1(tlplan):
    run = tlplan("automaton", "F bread_s & F ice_cream_s", "--format", "json")
    assert run.code == 0, run.stderr
    doc = json.loads(run.stdout)
    assert set(doc) >= {"initial", "accepting", "states", "transitions"}
    assert len(doc["states"]) == 4 and len(doc["accepting"]) == 1
    assert all(set(t) >= {"src", "dst", "guard"} for t in doc["transitions"])


def test_relaxed_automaton_lists_rules(tlplan):
    run = tlplan(
        "automaton",
        "F bread_s & F ice_cream_s",
        "--relax",
        "bread_s->bread_bakery:5",
        "--relax",
        "ice_cream_s->~:12",
        "--format",
        "json",
    )
    assert run.code == 0, run.stderr
    rules = {t.get("rule") for t in json.loads(run.stdout)["transitions"]}
    assert {"bread_s->bread_bakery", "ice_cream_s->~"} <= rules


def test_hoa_and_dot_formats(tlplan):
    hoa = tlplan("automaton", "F (a & F b)", "--format", "hoa")
    assert hoa.code == 0 and hoa.stdout.startswith("HOA: v1") and "--END--" in hoa.stdout
    dot = tlplan("automaton", "F (a & F b)", "--format", "dot")
    assert dot.code == 0 and "digraph" in dot.stdout


def test_non_cosafe_formula_shows_a_caret(tlplan):
    run = tlplan("automaton", "F a & G b")
    assert run.code == 2
    assert "Traceback" not in run.stderr
    lines = run.stderr.splitlines()
    caret = next(line for line in lines if line.strip() == "^")
    formula = lines[lines.index(caret) - 1]
    assert formula[caret.index("^")] == "G"


def test_bad_rule_is_exit_2(tlplan):
    run = tlplan("automaton", "F a", "--relax", "a->b:lots")
    assert run.code == 2 and "Traceback" not in run.stderr


def test_spot_syntax_and_guarantee_class(tlplan):
    run = tlplan("automaton", "d => (Xa <-> XXXc) U (b && Fe) | F (g ^ h)", "--format", "hoa")
    assert run.code == 0, run.stderr
    assert run.stdout.startswith("HOA: v1")


def test_too_deep_and_too_long_formulas_are_not_tracebacks(tlplan):
    deep = tlplan("automaton", "X " * 500 + "a")
    assert deep.code == 2 and "Traceback" not in deep.stderr
    assert "nested too deeply" in deep.stderr and deep.stderr.splitlines()[-1].strip() == "^"
    long = tlplan("automaton", " & ".join(f"p{i}" for i in range(10_000)), "--format", "json")  # < 128 kB argv
    assert long.code == 0, long.stderr[-500:]
    assert len(json.loads(long.stdout)["states"]) == 2
