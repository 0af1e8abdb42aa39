"""``verify`` against malformed plans (exit 2 with the key path) and lying plans (exit 1
with the first lie); the environment is rebuilt from its source unless --use-cache."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hostile_support import PROBLEMS, write

SUPERMARKET = PROBLEMS / "supermarket.yaml"


@pytest.fixture(scope="module")
def plan(tmp_path_factory, cache):
    from hostile_support import run_tlplan

    out = tmp_path_factory.mktemp("verify") / "plan.json"
    run = run_tlplan("solve", SUPERMARKET, "-q", "-o", out, cache=cache)
    assert run.code == 0, run.stderr
    doc = json.loads(out.read_text())
    assert len(doc["relaxations"]) >= 2, "the supermarket plan uses two relaxations"
    return doc


def tampered(tmp_path, doc, change) -> str:
    doc = json.loads(json.dumps(doc))
    change(doc)
    return str(write(tmp_path / "plan.json", json.dumps(doc)))


def setter(*path_and_value):
    *path, value = path_and_value

    def change(doc):
        target = doc
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value

    return change


MALFORMED = [
    ("relaxations: 5", setter("relaxations", 5), "relaxations: expected a list of relaxations"),
    ("trajectory: 5", setter("trajectory", 5), "trajectory: expected a list of steps"),
    ('cost: "28"', setter("cost", "28"), "cost: expected"),
    ('cost.total: "28"', setter("cost", "total", "28"), "cost.total: expected a number"),
    ("trajectory[1]: 7", setter("trajectory", 1, 7), "trajectory[1]: expected a step"),
    ("trajectory[0].pos: 'x'", setter("trajectory", 0, "pos", "x"), "trajectory[0].pos: expected"),
    ("relaxations[0].cost: -1", setter("relaxations", 0, "cost", -1), "relaxations[0].cost: expected a number >= 0"),
    ("relaxations[0].step: 1.5", setter("relaxations", 0, "step", 1.5), "relaxations[0].step: expected an integer"),
    ("relaxations[0].rule: null", setter("relaxations", 0, "rule", None), "relaxations[0].rule: expected"),
    ("spec_word[0]: 3", setter("spec_word", 0, 3), "spec_word[0]: expected a list of propositions"),
    ("status missing", lambda d: d.pop("status"), "missing required key 'status'"),
    ("lambda: true", setter("lambda", True), "lambda: expected"),
]


@pytest.mark.parametrize("change, fragment", [m[1:] for m in MALFORMED], ids=[m[0] for m in MALFORMED])
def test_malformed_plan_is_exit_2_with_the_key_path(change, fragment, plan, tmp_path, tlplan):
    run = tlplan("verify", SUPERMARKET, tampered(tmp_path, plan, change))
    assert "Traceback" not in run.stderr
    assert run.code == 2, run.stderr
    assert fragment in run.stderr


def understate_costs(doc):
    for r in doc["relaxations"]:
        r["cost"] = 1.0


LIES = [
    ("relaxation costs understated, totals right", understate_costs, "the plan says 1.0"),
    ("a position moved", lambda d: d["trajectory"][2]["pos"].__setitem__(0, 99.0), "trajectory[2].pos"),
    ("a relaxation's node moved", setter("relaxations", 0, "node", [999, 999]), "relaxations[0].node"),
    ("total understated", lambda d: d["cost"].__setitem__("total", d["cost"]["total"] - 1), "cost.total"),
    ("a step dropped", lambda d: d["trajectory"].pop(2), ""),
    ("relaxations dropped", setter("relaxations", []), ""),
]


@pytest.mark.parametrize("change, fragment", [lie[1:] for lie in LIES], ids=[lie[0] for lie in LIES])
def test_lying_plan_is_exit_1_with_the_first_lie(change, fragment, plan, tmp_path, tlplan):
    run = tlplan("verify", SUPERMARKET, tampered(tmp_path, plan, change))
    assert "Traceback" not in run.stderr
    assert run.code == 1, run.stderr
    assert "invalid:" in run.stderr and fragment in run.stderr


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("[" * 100_000 + "]" * 100_000, "nested too deeply"),
        ('{"status": NaN}', "NaN is not a JSON number"),
        ('{"status": Infinity}', "not a JSON number"),
        ("[1, 2]", "expected a JSON object"),
        ("", "cannot read the solution"),
        ("\xff", "cannot read the solution"),
    ],
)
def test_unreadable_plans_are_exit_2(text, fragment, tmp_path, tlplan):
    bad = tmp_path / "plan.json"
    bad.write_bytes(text.encode("latin-1"))
    run = tlplan("verify", SUPERMARKET, bad)
    assert run.code == 2, run.stderr
    assert fragment in run.stderr and "Traceback" not in run.stderr


def test_plan_from_stdin_and_fifo_refused(plan, tmp_path, tlplan):
    import os

    run = tlplan("verify", SUPERMARKET, "-", input=json.dumps(plan))
    assert run.code == 0, run.stderr
    fifo = tmp_path / "plan.fifo"
    os.mkfifo(fifo)
    run = tlplan("verify", SUPERMARKET, fifo)
    assert run.code == 2 and "is a FIFO" in run.stderr
    run = tlplan("verify", "-", "-", input="")
    assert run.code == 2 and "only one of" in run.stderr


def test_verify_rebuilds_the_environment_instead_of_trusting_the_cache(tmp_path):
    """A cache entry that is a well-formed graph but not the file's (shorter arcs) fools
    ``solve``; ``verify`` rebuilds from the source and catches the plan, unless --use-cache."""
    from hostile_support import run_tlplan

    cache = tmp_path / "cache"
    problem = PROBLEMS / "town-dimacs.yaml"
    out = tmp_path / "plan.json"
    assert run_tlplan("solve", problem, "-q", "-o", out, cache=cache).code == 0
    [entry] = [p for p in (cache / "tlplan").glob("dimacs-*") if p.is_dir()]
    for name in ("weights", "reverse_weights"):  # a well-formed graph, but not the file's
        np.save(entry / f"{name}.npy", np.load(entry / f"{name}.npy") / 2)
    cheated = tmp_path / "cheated.json"
    assert run_tlplan("solve", problem, "-q", "-o", cheated, cache=cache).code == 0
    assert json.loads(cheated.read_text())["cost"]["travel"] < json.loads(out.read_text())["cost"]["travel"]
    run = run_tlplan("verify", problem, cheated, cache=cache)
    assert run.code == 1 and "cost.travel" in run.stderr, run.stderr
    assert run_tlplan("verify", problem, cheated, "--use-cache", cache=cache).code == 0
