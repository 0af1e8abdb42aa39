"""The relaxed specification automaton compiled for one environment's letters.

This is the contract between ``relax/`` (which builds it) and ``search/`` (which
reads it): plain integer/float arrays, so a compiled kernel can use them as is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class LetterTables:
    """PA transitions restricted to the letters that occur in the environment.

    PA states are ``0 .. n_states-1``.  Robot letters are ``0 .. n_letters-1``
    (``letters[c]`` is the set of propositions of letter ``c``, as returned by
    :meth:`tlplan.env.ts.TransitionSystem.node_letters`).

    Moves that read a robot letter: row ``r = q * n_letters + c`` holds the
    PA successors of state ``q`` when the robot enters (or waits at) a node of
    letter ``c``: ``step_dst[step_indptr[r]:step_indptr[r+1]]`` with penalties
    ``step_weight`` and PA-edge ids ``step_edge`` (indices into the PA's edge
    list, for reporting which rule was used).

    Deletion (epsilon) moves, taken without the robot moving: row ``q`` of
    ``eps_indptr`` / ``eps_dst`` / ``eps_weight`` / ``eps_edge``.

    Within a row, successors are sorted by (dst, weight, edge id), so search
    order — and tie-breaking — is deterministic.  Only states that can reach
    acceptance appear; a move to a trimmed state is simply absent.
    """

    n_states: int
    initial: int
    accepting: np.ndarray  # bool, (n_states,)
    letters: list
    step_indptr: np.ndarray  # int64, (n_states * n_letters + 1,)
    step_dst: np.ndarray  # int32
    step_weight: np.ndarray  # float64, >= 0
    step_edge: np.ndarray  # int32
    eps_indptr: np.ndarray  # int64, (n_states + 1,)
    eps_dst: np.ndarray  # int32
    eps_weight: np.ndarray  # float64
    eps_edge: np.ndarray  # int32

    @property
    def n_letters(self) -> int:
        return len(self.letters)

    def step(self, q: int, c: int):
        """``(dst, weight, edge)`` arrays of the moves from ``q`` on letter ``c``."""
        r = q * self.n_letters + c
        lo, hi = self.step_indptr[r], self.step_indptr[r + 1]
        return self.step_dst[lo:hi], self.step_weight[lo:hi], self.step_edge[lo:hi]

    def eps(self, q: int):
        """``(dst, weight, edge)`` arrays of the deletion moves from ``q``."""
        lo, hi = self.eps_indptr[q], self.eps_indptr[q + 1]
        return self.eps_dst[lo:hi], self.eps_weight[lo:hi], self.eps_edge[lo:hi]
