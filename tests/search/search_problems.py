"""Hand-made and random search problems for the search tests."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from tlplan.env.grid import grid_ts
from tlplan.env.ts import TransitionSystem, csr_from_arcs
from tlplan.relax.tables import LetterTables
from tlplan.search.task import ProductTask, SearchResult

Guard = Callable[[frozenset], bool]


def make_tables(
    n_states: int,
    initial: int,
    accepting: set[int],
    letters: list[frozenset],
    moves: list[tuple[int, Guard, int, float]],
    eps: list[tuple[int, int, float]] = (),
) -> LetterTables:
    """LetterTables from PA edges ``(src, guard, dst, weight)`` (edge id = list index) and
    deletion edges ``(src, dst, weight)`` (ids continue after the moves)."""
    rows: list[list[tuple]] = [[] for _ in range(n_states * len(letters))]
    for e, (src, guard, dst, w) in enumerate(moves):
        for c, letter in enumerate(letters):
            if guard(letter):
                rows[src * len(letters) + c].append((dst, float(w), e))
    eps_rows: list[list[tuple]] = [[] for _ in range(n_states)]
    for k, (src, dst, w) in enumerate(eps):
        eps_rows[src].append((dst, float(w), len(moves) + k))
    step_indptr, step = _flatten(rows)
    eps_indptr, eps_flat = _flatten(eps_rows)
    return LetterTables(
        n_states=n_states,
        initial=initial,
        accepting=np.array([q in accepting for q in range(n_states)], dtype=bool),
        letters=list(letters),
        step_indptr=step_indptr,
        step_dst=step[0].astype(np.int32),
        step_weight=step[1],
        step_edge=step[2].astype(np.int32),
        eps_indptr=eps_indptr,
        eps_dst=eps_flat[0].astype(np.int32),
        eps_weight=eps_flat[1],
        eps_edge=eps_flat[2].astype(np.int32),
    )


def _flatten(rows: list[list[tuple]]) -> tuple[np.ndarray, list[np.ndarray]]:
    indptr = np.zeros(len(rows) + 1, dtype=np.int64)
    np.cumsum([len(r) for r in rows], out=indptr[1:])
    flat = [m for r in rows for m in sorted(r)]
    cols = [np.array([m[i] for m in flat], dtype=float) for i in range(3)]
    return indptr, cols


def labelled(ts: TransitionSystem, labels: dict[str, list[int]], props: list[str]) -> tuple[np.ndarray, list]:
    ts.labels = {p: np.array(sorted(set(v)), dtype=np.int32) for p, v in labels.items()}
    return ts.node_letters(props)


def fa_and_fb(letters: list[frozenset]) -> LetterTables:
    """DFA of ``F a & F b``: 0 start, 1 saw a, 2 saw b, 3 accepting."""
    a, b = (lambda L: "a" in L), (lambda L: "b" in L)
    moves = [
        (0, lambda L: a(L) and b(L), 3, 0),
        (0, lambda L: a(L) and not b(L), 1, 0),
        (0, lambda L: b(L) and not a(L), 2, 0),
        (0, lambda L: not a(L) and not b(L), 0, 0),
        (1, b, 3, 0),
        (1, lambda L: not b(L), 1, 0),
        (2, a, 3, 0),
        (2, lambda L: not a(L), 2, 0),
        (3, lambda L: True, 3, 0),
    ]
    return make_tables(4, 0, {3}, letters, moves)


def f_a_then_b_relaxed(letters: list[frozenset], sub: float = 5.0, delete: float = 7.0) -> LetterTables:
    """``F(a & F b)`` where ``c`` may stand in for ``b`` (penalty ``sub``) and the ``b``
    visit may be deleted (an ε move, penalty ``delete``)."""
    a, b, c = (lambda L: "a" in L), (lambda L: "b" in L), (lambda L: "c" in L)
    moves = [
        (0, lambda L: a(L) and b(L), 2, 0),
        (0, lambda L: a(L) and not b(L), 1, 0),
        (0, lambda L: not a(L), 0, 0),
        (1, b, 2, 0),
        (1, lambda L: not b(L), 1, 0),
        (1, lambda L: c(L) and not b(L), 2, sub),
        (2, lambda L: True, 2, 0),
    ]
    return make_tables(3, 0, {2}, letters, moves, eps=[(1, 2, delete)])


def random_tables(rng: np.random.Generator, letters: list[frozenset]) -> LetterTables:
    """A random small PA over ``letters``: random moves and penalties, some deletions."""
    n = int(rng.integers(2, 6))
    accepting = {n - 1} | {int(q) for q in rng.choice(np.arange(1, n), size=int(rng.integers(0, 2)))}
    weights = [0.0, 0.0, 1.0, 2.5, 5.0]
    moves = []
    for src in range(n):
        for c in range(len(letters)):
            on_c = lambda L, c=c: L == letters[c]  # noqa: E731
            if rng.random() < 0.6:  # DFAs mostly stay put
                moves.append((src, on_c, src, 0.0))
            if rng.random() < 0.4:
                moves.append((src, on_c, int(rng.integers(n)), weights[rng.integers(len(weights))]))
        if src + 1 < n:  # a chain of progress, so that acceptance is often reachable
            c = int(rng.integers(len(letters)))
            moves.append((src, lambda L, c=c: L == letters[c], src + 1, weights[rng.integers(len(weights))]))
    eps = [
        (int(rng.integers(n)), int(rng.integers(n)), weights[rng.integers(1, len(weights))])
        for _ in range(int(rng.integers(0, 3)))
    ]
    return make_tables(n, 0, accepting, letters, moves, eps)


def random_ts(rng: np.random.Generator) -> TransitionSystem:
    """A grid with obstacles, or a random digraph with some zero-length arcs."""
    if rng.random() < 0.5:
        shape = tuple(int(v) for v in rng.integers(2, 8, size=2))
        blocked = rng.random(shape) < 0.2
        blocked.flat[0] = False
        return grid_ts(blocked, connectivity=int(rng.choice([4, 8])))
    n = int(rng.integers(2, 30))
    m = int(rng.integers(n, 3 * n))
    # a random cycle keeps most nodes reachable; the other arcs are arbitrary
    cycle = rng.permutation(n)
    tails = np.concatenate([cycle, rng.integers(n, size=m)])
    heads = np.concatenate([np.roll(cycle, 1), rng.integers(n, size=m)])
    lengths = rng.choice([0.0, 1.0, 1.5, 2.0, 3.25], size=len(tails))
    indptr, indices, weights = csr_from_arcs(n, tails, heads, lengths)
    return TransitionSystem(indptr, indices, weights, keys=list(range(n)), pos=np.zeros((n, 2)))


def random_task(seed: int) -> ProductTask:
    """A random product task: random TS, random labels over {a, b, c}, random PA, random lambda."""
    rng = np.random.default_rng(seed)
    ts = random_ts(rng)
    ts.start = int(rng.integers(ts.n_nodes))
    labels = {p: rng.choice(ts.n_nodes, size=int(rng.integers(0, 6)), replace=True).tolist() for p in "abc"}
    node_letter, letters = labelled(ts, labels, ["a", "b", "c"])
    lam = float(rng.choice([0.0, 0.5, 1.0, 3.0]))
    return ProductTask(ts, random_tables(rng, letters), node_letter, lam=lam)


def replay_cost(task: ProductTask, result: SearchResult) -> float:
    """Check that ``result.path`` is a product path from an initial state to a goal; its cost."""
    path = result.path
    first = path[0]
    starts = {(x, q, e): g for x, q, g, e in task.initial_states()}
    cost = starts[(first.node, first.state, first.edge)]
    for prev, step in zip(path, path[1:]):
        moves = [
            c
            for x2, q2, c, e, eps in task.successors(prev.node, prev.state)
            if (x2, q2, e, eps) == (step.node, step.state, step.edge, step.epsilon)
        ]
        assert moves, f"no move {prev} -> {step}"
        assert not task.is_goal(prev.state), "the path runs on past a goal"
        cost += min(moves)
    assert task.is_goal(path[-1].state)
    return cost


def close(a: float, b: float) -> bool:
    return a == b or math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9)
