"""The search task: the implicit product TS x PA, known only by successors and goals."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np

from tlplan.env.ts import TransitionSystem
from tlplan.relax.tables import LetterTables


@dataclass
class ProductTask:
    """The product of a transition system and a relaxed specification automaton.

    A product state is ``(x, q)``: the robot at TS node ``x`` after the
    specification automaton has read the (edited) letters of the trajectory up
    to and including ``x``.  The search never builds the product.

    Initial states are the PA successors of ``tables.initial`` on the start
    node's letter (the start label is read first, and relaxations may apply to
    it), at cost ``lam * weight``.  Successors of ``(x, q)``:

    * every arc ``x -> x'`` of the TS and the zero-cost self-loop ``x -> x``
      (waiting re-reads the label), combined with each PA move of ``q`` on the
      letter of ``x'``: cost ``w_TS + lam * w_PA``;
    * each deletion move of ``q``: ``(x, q')`` at cost ``lam * w_PA``.

    Goals are the product states whose PA state is accepting.
    """

    ts: TransitionSystem
    tables: LetterTables
    node_letter: np.ndarray  # int32, (n_nodes,): letter id of each TS node
    lam: float = 1.0
    meta: dict = field(default_factory=dict)

    @property
    def start(self) -> int:
        return self.ts.start

    @property
    def n_states(self) -> int:
        return self.tables.n_states

    def is_goal(self, q: int) -> bool:
        """Whether PA state ``q`` is accepting."""
        return bool(self.tables.accepting[q])

    def initial_states(self) -> Iterator[tuple[int, int, float, int]]:
        """``(x, q, g, edge)`` for each initial product state, in PA-row order."""
        dst, weight, edge = self.tables.step(self.tables.initial, int(self.node_letter[self.start]))
        for q, w, e in zip(dst.tolist(), weight.tolist(), edge.tolist()):
            yield self.start, q, self.lam * w, e

    def successors(self, x: int, q: int) -> Iterator[tuple[int, int, float, int, bool]]:
        """``(x', q', cost, edge, epsilon)`` for each move out of ``(x, q)``.

        The order is the one every engine uses, so that ties resolve alike:
        waiting at ``x`` first, then the TS arcs of ``x`` in CSR order (each
        with its PA moves in row order), then the deletion moves.
        """
        heads, lengths = self.ts.neighbours(x)
        for x2, w_ts in zip([x, *heads.tolist()], [0.0, *lengths.tolist()]):
            dst, weight, edge = self.tables.step(q, int(self.node_letter[x2]))
            for q2, w, e in zip(dst.tolist(), weight.tolist(), edge.tolist()):
                yield x2, q2, w_ts + self.lam * w, e, False
        dst, weight, edge = self.tables.eps(q)
        for q2, w, e in zip(dst.tolist(), weight.tolist(), edge.tolist()):
            yield x, q2, self.lam * w, e, True


@dataclass
class Step:
    """One step of a product path.

    ``node`` and ``state`` are where the step ends; ``edge`` is the PA edge id
    taken; ``epsilon`` is True for a deletion move (the robot did not move and
    no robot letter was read).  The first step reads the start node's letter.
    """

    node: int
    state: int
    edge: int
    epsilon: bool = False


@dataclass
class SearchResult:
    """What an engine returns.

    ``status`` is ``"found"``, ``"infeasible"`` or ``"limit"`` (then ``limit``
    names which one: ``"time"``, ``"expanded"`` or ``"memory"``).  ``cost`` is
    the g-value of the goal popped (travel + lam * penalty).
    """

    status: str
    path: list[Step] = field(default_factory=list)
    cost: float = float("inf")
    expanded: int = 0
    pushed: int = 0
    runtime_s: float = 0.0
    precompute_s: float = 0.0
    limit: str | None = None
    extra: dict = field(default_factory=dict)
