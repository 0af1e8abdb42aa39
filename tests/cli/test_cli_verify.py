"""``tlplan verify`` end to end: a valid plan passes, a tampered one fails with its first violation."""

from __future__ import annotations

import json

from cli_support import PROBLEMS


def solved(tlplan, tmp_path, problem="supermarket.yaml"):
    out = tmp_path / "plan.json"
    assert tlplan("solve", PROBLEMS / problem, "-q", "-o", out).code == 0
    return out, json.loads(out.read_text())


def tamper(path, doc):
    path.write_text(json.dumps(doc))
    return path


def test_valid_plan_exits_0(tlplan, tmp_path):
    out, _ = solved(tlplan, tmp_path, "grid20-relax.yaml")
    run = tlplan("verify", PROBLEMS / "grid20-relax.yaml", out)
    assert run.code == 0, run.stderr
    assert "valid" in run.stderr


def test_teleporting_trajectory_is_caught(tlplan, tmp_path):
    out, doc = solved(tlplan, tmp_path)
    del doc["trajectory"][2]
    run = tlplan("verify", PROBLEMS / "supermarket.yaml", tamper(out, doc))
    assert run.code == 1
    assert "no arc from" in run.stderr or "robot_word" in run.stderr


def test_wrong_cost_is_caught(tlplan, tmp_path):
    out, doc = solved(tlplan, tmp_path)
    doc["cost"]["total"] -= 1
    run = tlplan("verify", PROBLEMS / "supermarket.yaml", tamper(out, doc))
    assert run.code == 1 and "cost.total" in run.stderr


def test_unknown_rule_is_caught(tlplan, tmp_path):
    out, doc = solved(tlplan, tmp_path)
    assert doc["relaxations"], "the supermarket plan needs a relaxation"
    doc["relaxations"][0]["rule"] = "bread_s->cake"
    run = tlplan("verify", PROBLEMS / "supermarket.yaml", tamper(out, doc))
    assert run.code == 1 and "not one of the problem's rules" in run.stderr


def test_dropping_a_relaxation_breaks_acceptance_or_words(tlplan, tmp_path):
    out, doc = solved(tlplan, tmp_path)
    doc["relaxations"] = []
    run = tlplan("verify", PROBLEMS / "supermarket.yaml", tamper(out, doc))
    assert run.code == 1


def test_unreadable_solution_is_exit_2(tlplan, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    run = tlplan("verify", PROBLEMS / "supermarket.yaml", bad)
    assert run.code == 2 and "Traceback" not in run.stderr
