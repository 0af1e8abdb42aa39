"""User relaxation preferences: edit rules and weighted finite state edit systems.

The robot's letter ``L`` is the label of the node it enters; the
specification reads an *edited* letter.  A rule has a ``from`` proposition
(what the specification wanted), a ``to`` proposition (what the robot
offers) and a cost:

* substitution ``a -> b`` (w): entering a node whose label holds ``b``, the
  specification may read ``(L - {b}) | {a}`` (bread from the bakery instead
  of the supermarket);
* deletion ``a -> ~`` (w): without the robot moving, the specification reads
  the extra letter ``{a}`` (ice cream struck off the list);
* insertion ``~ -> b`` (w): entering a node with ``b``, the specification may
  read ``L - {b}`` (the robot's ``b`` is ignored).

At most one rule edits a letter, rules are reusable, each use is paid, and
a zero-cost pass-through (the letter unchanged) is always available.

Examples
--------
>>> parse_rule("bread_s->bread_bakery:5")
Rule(from_prop='bread_s', to_prop='bread_bakery', cost=5.0)
>>> parse_rule("ice_cream_s -> ~ : 12").name
'ice_cream_s->~'
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from tlplan.errors import RelaxationError
from tlplan.logic.formula import ATOM_RE, KEYWORDS

DELETED = "~"  # spelling of the missing side of a rule


@dataclass(frozen=True)
class Rule:
    """One edit; ``None`` on a side means "nothing" (``~`` in rule syntax)."""

    from_prop: str | None
    to_prop: str | None
    cost: float

    def __post_init__(self) -> None:
        for side in (self.from_prop, self.to_prop):
            if side is not None:
                _check_prop(side)
        if self.from_prop is None and self.to_prop is None:
            raise RelaxationError("a rule needs a 'from' or a 'to' proposition (both are '~')")
        if self.from_prop == self.to_prop:
            raise RelaxationError(f"rule {self.from_prop}->{self.to_prop} substitutes a proposition by itself")
        if not isinstance(self.cost, (int, float)) or isinstance(self.cost, bool):
            raise RelaxationError(f"rule {self.name}: cost must be a number, not {self.cost!r}")
        if not math.isfinite(self.cost) or self.cost < 0:
            raise RelaxationError(f"rule {self.name}: cost must be a finite number >= 0, not {self.cost}")
        object.__setattr__(self, "cost", float(self.cost))

    @classmethod
    def from_dict(cls, spec: Mapping[str, Any]) -> Rule:
        """A rule from ``{"from": a | None, "to": b | None, "cost": w}`` (a problem file's entry)."""
        if not isinstance(spec, Mapping):
            raise RelaxationError(f"a rule must be a mapping {{from, to, cost}}, not {spec!r}")
        _check_keys(spec, {"from", "to", "cost"}, {"cost"}, "rule")
        return cls(spec.get("from"), spec.get("to"), spec["cost"])

    @property
    def kind(self) -> str:
        """``"substitution"``, ``"deletion"`` or ``"insertion"``."""
        if self.to_prop is None:
            return "deletion"
        return "insertion" if self.from_prop is None else "substitution"

    @property
    def name(self) -> str:
        """``a->b``, ``a->~`` or ``~->b``."""
        return f"{self.from_prop or DELETED}->{self.to_prop or DELETED}"

    @property
    def props(self) -> tuple[str, ...]:
        return tuple(p for p in (self.from_prop, self.to_prop) if p is not None)


def _check_prop(prop: Any) -> None:
    if not isinstance(prop, str) or not ATOM_RE.fullmatch(prop) or prop in KEYWORDS:
        raise RelaxationError(
            f"{prop!r} is not a proposition name (lower-case letters, digits and '_', starting with a letter or '_')"
        )


_RULE_RE = re.compile(r"^\s*(?P<src>[^\s:>-]+)\s*->\s*(?P<dst>[^\s:]+)\s*:\s*(?P<cost>\S+)\s*$")


def parse_rule(text: str) -> Rule:
    """Parse ``"a->b:5"``, ``"a->~:12"`` (deletion) or ``"~->b:3"`` (insertion).

    Raises
    ------
    RelaxationError
        For anything else, quoting the text.
    """
    m = _RULE_RE.match(text)
    if m is None:
        raise RelaxationError(f"bad relaxation rule {text!r}: expected 'from->to:cost', e.g. 'a->b:5', 'a->~:12'")
    try:
        cost = float(m["cost"])
    except ValueError:
        raise RelaxationError(f"bad relaxation rule {text!r}: cost {m['cost']!r} is not a number") from None
    side = {DELETED: None}
    return Rule(side.get(m["src"], m["src"]), side.get(m["dst"], m["dst"]), cost)


@dataclass(frozen=True)
class EditTransition:
    """An edit of the WFSE: in state ``src`` apply ``rule`` and go to ``dst``."""

    src: str
    dst: str
    rule: Rule


@dataclass(frozen=True)
class WFSE:
    """A weighted finite state edit system (the paper's Definition 3).

    Only the edits are stored in ``transitions``: every state also has a
    zero-cost pass-through self-loop, added by the product, never listed here.
    """

    states: tuple[str, ...]
    initial: str
    final: frozenset
    transitions: tuple[EditTransition, ...]

    @classmethod
    def from_rules(cls, rules: Sequence[Rule]) -> WFSE:
        """One state ``z0``, initial and final, with a self-loop per rule."""
        return cls(("z0",), "z0", frozenset({"z0"}), tuple(EditTransition("z0", "z0", r) for r in rules))

    @classmethod
    def from_spec(cls, spec: Mapping[str, Any]) -> WFSE:
        """An explicit WFSE, e.g. to allow a substitution at most once::

            {"states": ["z0", "z1"], "initial": "z0", "final": ["z0", "z1"],
             "transitions": [{"src": "z0", "dst": "z1", "from": "a", "to": "b", "cost": 5}]}

        ``from`` / ``to`` may be null (``None``) for insertions / deletions.
        Pass-through self-loops are added to every state automatically.

        Raises
        ------
        RelaxationError
            For unknown states or keys, negative costs, ``from == to``, both null.
        """
        if not isinstance(spec, Mapping):
            raise RelaxationError(f"a WFSE must be a mapping, not {type(spec).__name__}")
        _check_keys(spec, {"states", "initial", "final", "transitions"}, {"states", "initial"}, "WFSE")
        states = _state_names(spec["states"])
        initial = _known_state(spec["initial"], states, "initial")
        final = frozenset(_known_state(z, states, "final") for z in _as_list(spec.get("final", states), "final"))
        listed = _as_list(spec.get("transitions", []), "transitions")
        return cls(states, initial, final, tuple(_edit(t, states, i) for i, t in enumerate(listed)))

    @property
    def rules(self) -> tuple[Rule, ...]:
        """The distinct rules of the edits, in order of first use."""
        return tuple(dict.fromkeys(t.rule for t in self.transitions))

    @property
    def props(self) -> tuple[str, ...]:
        """The propositions the rules mention, in order of first appearance."""
        return tuple(dict.fromkeys(p for r in self.rules for p in r.props))


def _check_keys(spec: Mapping, allowed: set[str], required: set[str], what: str) -> None:
    unknown = sorted(set(map(str, spec)) - allowed)
    if unknown:
        raise RelaxationError(f"{what}: unknown key(s) {', '.join(unknown)} (allowed: {', '.join(sorted(allowed))})")
    missing = sorted(required - set(spec))
    if missing:
        raise RelaxationError(f"{what}: missing key(s) {', '.join(missing)}")


def _as_list(value: Any, what: str) -> list:
    if not isinstance(value, (list, tuple)):
        raise RelaxationError(f"WFSE {what} must be a list, not {value!r}")
    return list(value)


def _state_names(value: Any) -> tuple[str, ...]:
    names = [_state_name(z) for z in _as_list(value, "states")]
    if not names:
        raise RelaxationError("WFSE states: at least one state is needed")
    if len(set(names)) != len(names):
        raise RelaxationError(f"WFSE states: duplicate names in {names}")
    return tuple(names)


def _state_name(z: Any) -> str:
    if isinstance(z, bool) or not isinstance(z, (str, int)):
        raise RelaxationError(f"WFSE state names must be strings, not {z!r}")
    return str(z)


def _known_state(z: Any, states: tuple[str, ...], what: str) -> str:
    name = _state_name(z)
    if name not in states:
        raise RelaxationError(f"WFSE {what}: unknown state {name!r} (states: {', '.join(states)})")
    return name


def _edit(t: Any, states: tuple[str, ...], i: int) -> EditTransition:
    what = f"WFSE transitions[{i}]"
    if not isinstance(t, Mapping):
        raise RelaxationError(f"{what} must be a mapping, not {t!r}")
    _check_keys(t, {"src", "dst", "from", "to", "cost"}, {"src", "dst", "cost"}, what)
    try:
        rule = Rule.from_dict({k: v for k, v in t.items() if k in ("from", "to", "cost")})
    except RelaxationError as exc:
        raise RelaxationError(f"{what}: {exc}") from None
    return EditTransition(
        _known_state(t["src"], states, f"transitions[{i}].src"),
        _known_state(t["dst"], states, f"transitions[{i}].dst"),
        rule,
    )
