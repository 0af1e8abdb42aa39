"""An admissible, consistent heuristic from distances to the nodes that move the PA.

See ``docs/heuristics.md`` for the construction and its proof.  In short: a
path from ``(x, q)`` to acceptance either reaches an accepting state through
deletion moves only, or first changes the PA state on a letter ``c`` after an
ε-chain, which needs the robot at a node of letter ``c`` (travel at least
``D_c(x)``), after which the cost of the rest is bounded below by ``H(q', c)``,
the cost-to-go in a small abstract graph over ``(PA state, letter of the
current node)``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from scipy.sparse.csgraph import dijkstra

from tlplan.relax.tables import LetterTables
from tlplan.search.distances import arcs_graph, compile_dijkstra, distances_to_letters, nearest
from tlplan.search.heuristics.table import HeuristicTable
from tlplan.search.task import ProductTask

#: A letter held by at least this fraction of the nodes gets ``D = 0``
#: (still a lower bound; saves a Dijkstra for, typically, the empty letter).
DENSE_FRACTION = 0.5


@dataclass
class _Moves:
    """Parallel arrays of PA moves: source, letter (-1 for deletion), destination, penalty."""

    src: np.ndarray
    letter: np.ndarray
    dst: np.ndarray
    weight: np.ndarray

    def select(self, keep: np.ndarray) -> _Moves:
        return _Moves(self.src[keep], self.letter[keep], self.dst[keep], self.weight[keep])


def build(task: ProductTask) -> HeuristicTable:
    """The admissible heuristic of ``task`` (see the module docstring)."""
    jit_s = compile_dijkstra()
    t0 = time.perf_counter()
    tables, lam = task.tables, task.lam
    L, n = tables.n_letters, task.ts.n_nodes
    counts = np.bincount(task.node_letter, minlength=L)
    letter_moves, eps_moves = _useful_moves(tables, counts)
    needed = np.unique(letter_moves.letter)
    dense = needed[counts[needed] >= DENSE_FRACTION * n]
    sparse = needed[counts[needed] < DENSE_FRACTION * n]
    D = distances_to_letters(task.ts, task.node_letter, sparse)
    target = np.full(L, -1, dtype=np.int64)
    target[sparse] = np.arange(len(sparse))
    M = _letter_minima(D, task.node_letter, sparse, dense, L)
    H = _abstract_cost_to_go(tables, letter_moves, eps_moves, M, lam)
    E = _epsilon_closure(tables, eps_moves, lam)
    c0, row_indptr, row_target, row_const = _rows(tables, letter_moves, H, E, target, lam)
    return HeuristicTable(
        name="admissible", c0=c0, row_indptr=row_indptr, row_target=row_target, row_const=row_const, D=D,
        admissible=True, consistent=True, precompute_s=time.perf_counter() - t0,
        extra={"distance_letters": len(sparse), "dense_letters": len(dense), "rows": len(row_target),
               "jit_s": jit_s},
    )


def _useful_moves(tables: LetterTables, counts: np.ndarray) -> tuple[_Moves, _Moves]:
    """State-changing moves out of non-accepting states, on letters the environment has."""
    L = tables.n_letters
    row = np.repeat(np.arange(tables.n_states * L, dtype=np.int64), np.diff(tables.step_indptr))
    letter = _Moves(row // max(L, 1), row % max(L, 1), tables.step_dst.astype(np.int64), tables.step_weight)
    letter = letter.select(~tables.accepting[letter.src] & (letter.dst != letter.src) & (counts[letter.letter] > 0))
    src = np.repeat(np.arange(tables.n_states, dtype=np.int64), np.diff(tables.eps_indptr))
    eps = _Moves(src, np.full(len(src), -1), tables.eps_dst.astype(np.int64), tables.eps_weight)
    return letter, eps.select(~tables.accepting[eps.src] & (eps.dst != eps.src))


def _letter_minima(D: np.ndarray, node_letter: np.ndarray, sparse: np.ndarray, dense: np.ndarray, L: int) -> np.ndarray:
    """``M[p, c]``: least ``D_c(y)`` over the nodes ``y`` of letter ``p`` (0 for dense ``c``)."""
    M = np.full((L, L), np.inf)
    M[:, dense] = 0.0
    order = np.argsort(node_letter, kind="stable")
    present, starts = np.unique(node_letter[order], return_index=True)
    for i, c in enumerate(sparse):
        M[present, c] = np.minimum.reduceat(D[i][order], starts)
    return M


def _abstract_cost_to_go(tables: LetterTables, letter: _Moves, eps: _Moves, M: np.ndarray, lam: float) -> np.ndarray:
    """``H[q, p]``: cheapest cost to acceptance in the graph over (PA state, letter of the robot's node).

    A letter move ``q -c-> q'`` links ``(q, p)`` to ``(q', c)`` at cost
    ``M[p, c] + lam * w``; a deletion links ``(q, p)`` to ``(q', p)`` at
    ``lam * w``.  Solved by one Dijkstra on the reversed graph.
    """
    L = tables.n_letters
    p = np.arange(L, dtype=np.int64)
    tails = np.concatenate([(letter.src[:, None] * L + p).ravel(), (eps.src[:, None] * L + p).ravel()])
    heads = np.concatenate([np.repeat(letter.dst * L + letter.letter, L), (eps.dst[:, None] * L + p).ravel()])
    cost = np.concatenate([(M[:, letter.letter].T + lam * letter.weight[:, None]).ravel(),
                           np.repeat(lam * eps.weight, L)])
    finite = np.isfinite(cost)
    reverse = arcs_graph(tables.n_states * L, heads[finite], tails[finite], cost[finite])
    goals = (np.flatnonzero(tables.accepting)[:, None] * L + p).ravel()
    return nearest(reverse, goals).reshape(tables.n_states, L)


def _epsilon_closure(tables: LetterTables, eps: _Moves, lam: float) -> np.ndarray:
    """``E[q, q1]``: cheapest chain of deletion moves from ``q`` to ``q1`` (0 on the diagonal)."""
    return dijkstra(arcs_graph(tables.n_states, eps.src, eps.dst, lam * eps.weight), directed=True)


def _rows(tables: LetterTables, letter: _Moves, H: np.ndarray, E: np.ndarray, target: np.ndarray, lam: float):
    """Per state: ``c0`` (acceptance by deletions, dense letters) and one row per distance target."""
    n_targets = int(target.max(initial=-1)) + 1
    own = lam * letter.weight + H[letter.dst, letter.letter]  # a move's cost after reaching its letter
    c0 = np.where(tables.accepting, 0.0, np.inf)
    consts = np.full((tables.n_states, n_targets), np.inf)
    for q in np.flatnonzero(~tables.accepting):
        c0[q] = min(c0[q], E[q, tables.accepting].min(initial=np.inf))
        via = E[q, letter.src] + own  # first the deletion chain q -> src, then the move
        to = target[letter.letter]
        c0[q] = min(c0[q], via[to < 0].min(initial=np.inf))
        np.minimum.at(consts[q], to[to >= 0], via[to >= 0])
    has = np.isfinite(consts)
    row_indptr = np.zeros(tables.n_states + 1, dtype=np.int64)
    np.cumsum(has.sum(axis=1), out=row_indptr[1:])
    row_state, row_target = np.nonzero(has)
    return c0, row_indptr, row_target.astype(np.int64), consts[row_state, row_target]
