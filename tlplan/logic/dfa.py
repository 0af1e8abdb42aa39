"""Deterministic finite automata with symbolic (BDD) guards.

A letter is the set of propositions that hold.  A missing transition means
rejection: the rejecting sink is not a state.  Accepting states of the DFAs
translated from co-safe formulas are absorbing (a ``true`` self-loop), so a
word is accepted as soon as one of its prefixes is.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from tlplan.logic.bdd import BDD, FALSE
from tlplan.logic.graphs import coreachable


@dataclass
class DFA:
    """A DFA over letters ``2^ap``; guards are nodes of ``bdd``.

    Parameters
    ----------
    ap : tuple of str
        The propositions the automaton reads, in BDD variable order.
    bdd : BDD
        The manager the guards live in.
    n_states : int
        States are ``0 .. n_states-1``.
    initial : int
    accepting : frozenset of int
    transitions : list of (src, guard, dst)
        Guards leaving a state are pairwise disjoint (deterministic).
    names : list of str, optional
        A description of each state (the residual formula, for display).
    """

    ap: tuple[str, ...]
    bdd: BDD
    n_states: int
    initial: int
    accepting: frozenset
    transitions: list
    names: list | None = None
    _out: list = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.accepting = frozenset(self.accepting)
        self._out = [[] for _ in range(self.n_states)]
        for src, guard, dst in self.transitions:
            self._out[src].append((guard, dst))

    def out(self, s: int) -> list[tuple[int, int]]:
        """``(guard, dst)`` pairs leaving ``s``."""
        return self._out[s]

    def step(self, s: int, letter: Iterable[str]) -> int | None:
        """The successor of ``s`` on ``letter``, or None (rejected)."""
        held = letter if isinstance(letter, (set, frozenset)) else set(letter)
        for guard, dst in self._out[s]:
            if self.bdd.evaluate(guard, held):
                return dst
        return None

    def accepts(self, word: Sequence[Iterable[str]]) -> bool:
        """Whether the run on ``word`` ends in an accepting state.

        The empty word is accepted only when the initial state is accepting,
        which never happens for a translated formula (LTLf words are non-empty).
        """
        s: int | None = self.initial
        for letter in word:
            s = self.step(s, letter) if s is not None else None
            if s is None:
                return False
        return s in self.accepting

    def is_deterministic(self) -> bool:
        """True when no two guards leaving a state overlap."""
        for edges in self._out:
            seen = FALSE
            for guard, _ in edges:
                if self.bdd.apply_and(seen, guard) != FALSE:
                    return False
                seen = self.bdd.apply_or(seen, guard)
        return True

    # -- canonical forms ---------------------------------------------------

    def minimise(self) -> DFA:
        """The minimal trimmed DFA of the same language, numbered in BFS order.

        Partition refinement: a state's signature is the map from each
        successor class to the OR of the guards into it; two states stay
        together while their signatures are equal, and since guards are
        canonical BDDs that is an equality of ints.
        """
        alive = self._coreachable() | {self.initial}
        return self._renumbered(self._equivalence_classes(alive))

    def _coreachable(self) -> set[int]:
        return coreachable(self.n_states, ((src, dst) for src, _, dst in self.transitions), self.accepting)

    def _equivalence_classes(self, alive: set[int]) -> dict[int, int]:
        """Language-equivalence classes of the ``alive`` states (edges to other
        states count as rejection)."""
        # Start from (accepting?, letters accepted in one step), which only
        # equivalent states share: finer than accepting/rejecting, and cheap,
        # since few edges enter accepting states, whereas refining
        # accepting/rejecting would OR every guard into one big block.
        first: dict[tuple, int] = {}
        block = {s: first.setdefault(self._accepting_signature(s), len(first)) for s in sorted(alive)}
        n_blocks = len(first)
        while True:
            signatures: dict[tuple, int] = {}
            refined = {s: signatures.setdefault(self._signature(s, block), len(signatures)) for s in block}
            if len(signatures) == n_blocks:
                return refined
            block, n_blocks = refined, len(signatures)

    def _accepting_signature(self, s: int) -> tuple[bool, int]:
        guards = (g for g, dst in self._out[s] if dst in self.accepting)
        return s in self.accepting, self.bdd.disjoin(guards)

    def _signature(self, s: int, block: dict[int, int]) -> tuple:
        into: dict[int, int] = {}
        for guard, dst in self._out[s]:
            b = block.get(dst)
            if b is not None:
                into[b] = self.bdd.apply_or(into[b], guard) if b in into else guard
        return block[s], frozenset(into.items())

    def _renumbered(self, cls: dict[int, int]) -> DFA:
        """The quotient by ``cls`` (state -> class; states absent are dropped),
        renumbered by BFS from the initial class, out-edges visited in order;
        parallel edges are merged into one guard."""
        members: dict[int, int] = {}
        for s in sorted(cls):
            members.setdefault(cls[s], s)  # the smallest state represents its class
        number = {cls[self.initial]: 0}
        order = [cls[self.initial]]
        edges: list[tuple[int, int, int]] = []
        queue = deque(order)
        while queue:
            c = queue.popleft()
            into: dict[int, int] = {}
            for guard, dst in self._out[members[c]]:
                if dst in cls:
                    d = cls[dst]
                    into[d] = self.bdd.apply_or(into[d], guard) if d in into else guard
                    if d not in number:
                        number[d] = len(order)
                        order.append(d)
                        queue.append(d)
            edges += ((number[c], g, number[d]) for d, g in into.items())
        accepting = {number[cls[s]] for s in self.accepting if cls.get(s) in number}
        names = [self.names[members[c]] for c in order] if self.names else None
        return DFA(self.ap, self.bdd, len(order), 0, frozenset(accepting), sorted(edges, key=_src_dst), names)


def _src_dst(edge: tuple[int, int, int]) -> tuple[int, int]:
    return edge[0], edge[2]
