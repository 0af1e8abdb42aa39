"""Relaxation rules and WFSEs: parsing and validation."""

from __future__ import annotations

import pytest

from tlplan.errors import RelaxationError
from tlplan.relax.wfse import WFSE, Rule, parse_rule


@pytest.mark.parametrize(
    "text, rule, kind",
    [
        ("bread_s->bread_bakery:5", Rule("bread_s", "bread_bakery", 5), "substitution"),
        ("ice_cream_s->~:12", Rule("ice_cream_s", None, 12), "deletion"),
        ("~->b:3", Rule(None, "b", 3), "insertion"),
        ("  a -> b : 0.5 ", Rule("a", "b", 0.5), "substitution"),
    ],
)
def test_parse_rule(text, rule, kind):
    parsed = parse_rule(text)
    assert parsed == rule and parsed.kind == kind and isinstance(parsed.cost, float)


def test_rule_names():
    assert parse_rule("bread_s->bread_bakery:5").name == "bread_s->bread_bakery"
    assert parse_rule("ice_cream_s->~:12").name == "ice_cream_s->~"
    assert parse_rule("~->b:3").name == "~->b"


@pytest.mark.parametrize(
    "text, words",
    [
        ("a->b", "expected 'from->to:cost'"),
        ("a->b:five", "not a number"),
        ("a->b:-1", ">= 0"),
        ("a->b:inf", "finite"),
        ("~->~:1", "both are '~'"),
        ("a->a:1", "by itself"),
        ("A->b:1", "not a proposition name"),
        ("a->true:1", "not a proposition name"),
        ("", "expected"),
    ],
)
def test_bad_rules(text, words):
    with pytest.raises(RelaxationError, match=words):
        parse_rule(text)


def test_rule_from_dict():
    assert Rule.from_dict({"from": "ice_cream_s", "to": None, "cost": 12}) == Rule("ice_cream_s", None, 12)
    with pytest.raises(RelaxationError, match="unknown key"):
        Rule.from_dict({"from": "a", "to": "b", "cost": 1, "weight": 2})
    with pytest.raises(RelaxationError, match="must be a number"):
        Rule.from_dict({"from": "a", "to": "b", "cost": "5"})


def test_from_rules_is_one_state():
    rules = [parse_rule("a->b:5"), parse_rule("a->~:12")]
    wfse = WFSE.from_rules(rules)
    assert wfse.states == ("z0",) and wfse.initial == "z0" and wfse.final == {"z0"}
    assert [(t.src, t.dst, t.rule) for t in wfse.transitions] == [("z0", "z0", r) for r in rules]
    assert wfse.props == ("a", "b")


AT_MOST_ONCE = {
    "states": ["z0", "z1"],
    "initial": "z0",
    "final": ["z0", "z1"],
    "transitions": [
        {"src": "z0", "dst": "z1", "from": "a", "to": "b", "cost": 5},
        {"src": "z1", "dst": "z1", "from": "c", "to": None, "cost": 1},
    ],
}


def test_from_spec():
    wfse = WFSE.from_spec(AT_MOST_ONCE)
    assert wfse.states == ("z0", "z1") and wfse.final == {"z0", "z1"}
    assert [t.rule.name for t in wfse.transitions] == ["a->b", "c->~"]
    assert WFSE.from_spec({"states": ["z"], "initial": "z"}).final == {"z"}


@pytest.mark.parametrize(
    "change, words",
    [
        ({"initial": "z9"}, "unknown state 'z9'"),
        ({"final": ["z0", "zz"]}, "unknown state 'zz'"),
        ({"states": ["z0", "z0"]}, "duplicate"),
        ({"states": []}, "at least one state"),
        ({"transitions": [{"src": "z0", "dst": "q", "from": "a", "to": "b", "cost": 1}]}, "unknown state 'q'"),
        ({"transitions": [{"src": "z0", "dst": "z1", "from": "a", "to": "b", "cost": -1}]}, r"transitions\[0\].*>= 0"),
        ({"transitions": [{"src": "z0", "dst": "z1", "from": "a", "to": "a", "cost": 1}]}, "by itself"),
        ({"transitions": [{"src": "z0", "dst": "z1", "from": None, "to": None, "cost": 1}]}, "both are"),
        ({"transitions": [{"src": "z0", "dst": "z1", "cost": 1, "via": 2}]}, "unknown key"),
        ({"transitions": "a->b"}, "must be a list"),
        ({"colour": "red"}, "unknown key"),
    ],
)
def test_bad_specs(change, words):
    with pytest.raises(RelaxationError, match=words):
        WFSE.from_spec({**AT_MOST_ONCE, **change})
    with pytest.raises(RelaxationError, match="mapping"):
        WFSE.from_spec(["z0"])
