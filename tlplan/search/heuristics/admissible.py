"""An admissible, consistent heuristic from distances to the nodes that move the PA.

See ``docs/heuristics.md`` for the construction and its proof.  In short: a
path from ``(x, q)`` to acceptance either reaches an accepting state through
deletion moves only, or first changes the PA state on a letter ``c`` after an
ε-chain, which needs the robot at a node of letter ``c`` -- at one of the
*targets* of ``c`` (each node of a rare letter is a target of its own, a
common letter's nodes form one) -- travel at least ``D_t(x)``, after which the
cost of the rest is bounded below by ``H(q', t)``, the cost-to-go in a small
abstract graph over ``(PA state, target the robot is at)``.
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass

import numpy as np

from tlplan import jitcache
from tlplan.relax.tables import LetterTables
from tlplan.search.distances import (
    advance_all,
    all_pairs,
    arcs_graph,
    backend,
    capped,
    distances_to_sets,
    nearest,
    reaches_to_sets,
)
from tlplan.search.heuristics.memo import MEMO
from tlplan.search.heuristics.table import HeuristicTable
from tlplan.search.task import ProductTask

#: A letter held by at least this fraction of the nodes gets ``D = 0``
#: (still a lower bound; saves a Dijkstra for, typically, the empty letter).
DENSE_FRACTION = 0.5
#: Letters held by at most this many nodes are split into one target per node...
SPLIT_MAX = 4
#: ...as long as the distance arrays stay within this many per letter (or 16 in all).
SPLIT_BUDGET = 2


@dataclass
class _Moves:
    """Parallel arrays of PA moves: source, letter or target (-1 for deletion), destination, penalty."""

    src: np.ndarray
    letter: np.ndarray
    dst: np.ndarray
    weight: np.ndarray

    def select(self, keep: np.ndarray) -> _Moves:
        return _Moves(self.src[keep], self.letter[keep], self.dst[keep], self.weight[keep])


@dataclass
class _Targets:
    """Where the robot is when a PA move happens: node sets, grouped by letter.

    Target ``t`` is the node set ``nodes[t]`` of letter ``letter[t]``; its
    distances are row ``row[t]`` of ``D``, or ``-1`` for a dense letter (``D = 0``).
    The targets of letter ``c`` are ``first[c] : first[c] + count[c]``.
    """

    letter: np.ndarray
    nodes: list
    row: np.ndarray
    first: np.ndarray
    count: np.ndarray


def build(task: ProductTask) -> HeuristicTable:
    """The admissible heuristic of ``task`` (see the module docstring).

    With the compiled Dijkstra, distances are computed only as far as the
    search can use them (``docs/heuristics.md``, "Bounded precomputation"):
    first until the places and the start are reached, which gives a lower
    bound ``L`` on the optimal cost, then out to the radius each target needs
    for a search bounded by ``L``; the table's :meth:`~HeuristicTable.widen`
    goes further when the search shows the bound too small.  Otherwise (small
    graphs, the scipy fallback, a campaign sharing tables between its cells)
    they are computed whole.
    """
    t0 = time.perf_counter()
    tables = task.tables
    letter_moves, eps_moves = _useful_moves(tables, np.bincount(task.node_letter, minlength=tables.n_letters))
    targets = _targets(task.node_letter, np.unique(letter_moves.letter), tables.n_letters)
    sets = [nodes for nodes, row in zip(targets.nodes, targets.row) if row >= 0]
    how = backend(task.ts.n_arcs, len(sets))
    # Loading the compiled Dijkstra is reported apart, as jit_s, not as precomputation.
    jit_s = jitcache.compile_part("dijkstra")[0] if how == "compiled" else 0.0
    parts = _Parts(task, targets, _per_target(letter_moves, targets), eps_moves, how, jit_s)
    if how != "compiled" or MEMO.max_bytes > 0:
        D, reused = MEMO.distances(task.ts, sets, functools.partial(distances_to_sets, how=how))
        table = parts.table(D, np.full(len(D), np.inf))
        table.extra["distances_reused"] = reused
        table.precompute_s = time.perf_counter() - t0 - jit_s
        return table
    aims = _aims(task, targets, parts.moves, parts.E)
    D, reaches = reaches_to_sets(task.ts, sets, [nodes for nodes, _ in aims])
    advance_all(reaches, [np.inf] * len(reaches), [groups or [*sets, [task.start]] for _, groups in aims])
    parts.aimed(reaches)
    first = parts.table(D, _frontiers(reaches))
    lower = min((g + first(x, q) for x, q, g, _ in task.initial_states()), default=np.inf)
    parts.spent = time.perf_counter() - t0 - jit_s
    return _bounded(parts, D, reaches, lower * (1 + BOUND_SLACK))


#: The first bound is the lower bound L times (1 + this): L itself, up to rounding in the sums.
BOUND_SLACK = 1e-9


@dataclass
class _Parts:
    """What the table is built from, apart from the distances."""

    task: ProductTask
    targets: _Targets
    moves: _Moves
    eps: _Moves
    how: str
    jit_s: float
    spent: float = 0.0

    def __post_init__(self):
        self.E = _epsilon_closure(self.task.tables, self.eps, self.task.lam)
        rows = int((self.targets.row >= 0).sum())
        self.aim_indptr = np.zeros(rows + 1, dtype=np.int64)  # no A* rows (whole or Dijkstra distances)
        self.aim_xy, self.pos, self.alpha = np.zeros((0, 2)), np.zeros((1, 2)), 0.0

    def aimed(self, reaches: list) -> None:
        """Read the rows as the searches of ``reaches`` left them (A* rows with their aim points)."""
        self.aim_indptr = np.cumsum([0] + [len(r.aim) for r in reaches], dtype=np.int64)
        self.aim_xy = np.concatenate([r.aim for r in reaches]) if reaches else np.zeros((0, 2))
        aimed = [r for r in reaches if len(r.aim)]
        if aimed:
            self.pos, self.alpha = aimed[0].pos, aimed[0].alpha

    def lower(self, D: np.ndarray, cap: np.ndarray, row: int, nodes) -> np.ndarray:
        """What row ``row`` of ``D`` (exact up to ``cap[row]``) proves about the distance of ``nodes``."""
        aim = self.aim_xy[self.aim_indptr[row] : self.aim_indptr[row + 1]]
        return capped(D[row], float(cap[row]), nodes, aim, self.pos, self.alpha)

    def table(self, D: np.ndarray, cap: np.ndarray) -> HeuristicTable:
        """The table of distances ``D`` known exactly up to ``cap`` (per row)."""
        tables, lam, targets = self.task.tables, self.task.lam, self.targets
        M = self.M = _target_minima(functools.partial(self.lower, D, cap), targets)
        H = _abstract_cost_to_go(tables, self.moves, self.eps, M, lam)
        c0, row_indptr, row_target, row_const = _rows(tables, self.moves, H, self.E, targets.row, lam)
        return HeuristicTable(
            name="admissible",
            c0=c0,
            row_indptr=row_indptr,
            row_target=row_target,
            row_const=row_const,
            D=D,
            cap=cap,
            admissible=True,
            consistent=True,
            extra={
                "targets": len(targets.row),
                "distance_arrays": len(D),
                "dijkstra": self.how,
                "rows": len(row_target),
                "jit_s": self.jit_s,
            },
            aim_indptr=self.aim_indptr,
            aim_xy=self.aim_xy,
            pos=self.pos,
            alpha=self.alpha,
        )

    def radii(self, table: HeuristicTable, D: np.ndarray, cap: np.ndarray, bound: float) -> np.ndarray:
        """How far each distance row must be exact for a search bounded by ``bound``.

        Row ``t`` serves states ``q`` at cost ``G(q)`` or more (:func:`_cost_to_come`)
        with constants ``K``; beyond ``bound - min(G(q) + K)`` its capped value already
        puts ``f`` above the bound.
        """
        tables, start = self.task.tables, self.task.start
        at_start = np.array([self.lower(D, cap, t, [start])[0] for t in range(len(D))])
        G = _cost_to_come(self.task, self.moves, self.eps, self.M, at_start, self.targets)
        state = np.repeat(np.arange(tables.n_states), np.diff(table.row_indptr))
        least = np.full(len(D), np.inf)
        np.minimum.at(least, table.row_target, G[state] + table.row_const)
        with np.errstate(invalid="ignore"):
            return np.where(np.isinf(least), -np.inf, bound - least)  # a row no reachable state reads: none


def _bounded(parts: _Parts, D: np.ndarray, reaches: list, bound: float) -> HeuristicTable:
    """The table for a search bounded by ``bound``: every distance row advanced as far as it needs."""
    t0 = time.perf_counter()
    while True:
        cap = _frontiers(reaches)
        table = parts.table(D, cap)
        need = parts.radii(table, D, cap, bound)
        if np.all(cap > need):
            break
        advance_all(reaches, need)
    parts.spent += time.perf_counter() - t0
    exact = not np.isfinite(cap).any()
    table.bound = np.inf if exact else bound
    if not exact:
        # Doubling, whatever f the engine stopped at: every engine then sees the same tables.
        table.widen = lambda f: _bounded(parts, D, reaches, 2 * bound if bound > 0 else f)
    table.precompute_s = parts.spent
    table.extra.update(bound=table.bound, radii=[round(float(c), 3) for c in cap])
    return table


def _frontiers(reaches: list) -> np.ndarray:
    return np.array([r.frontier for r in reaches], dtype=np.float64)


def _useful_moves(tables: LetterTables, counts: np.ndarray) -> tuple[_Moves, _Moves]:
    """State-changing moves out of non-accepting states, on letters the environment has."""
    L = tables.n_letters
    row = np.repeat(np.arange(tables.n_states * L, dtype=np.int64), np.diff(tables.step_indptr))
    letter = _Moves(row // max(L, 1), row % max(L, 1), tables.step_dst.astype(np.int64), tables.step_weight)
    letter = letter.select(~tables.accepting[letter.src] & (letter.dst != letter.src) & (counts[letter.letter] > 0))
    src = np.repeat(np.arange(tables.n_states, dtype=np.int64), np.diff(tables.eps_indptr))
    eps = _Moves(src, np.full(len(src), -1), tables.eps_dst.astype(np.int64), tables.eps_weight)
    return letter, eps.select(~tables.accepting[eps.src] & (eps.dst != eps.src))


def _targets(node_letter: np.ndarray, needed: np.ndarray, n_letters: int) -> _Targets:
    """Targets of the letters that move the PA: a dense letter is one target without a
    distance array; rare letters (fewest nodes first, within the budget) one target per
    node; any other letter one target for all its nodes."""
    members = {int(c): np.flatnonzero(node_letter == c) for c in needed}
    dense = {c for c, nodes in members.items() if len(nodes) >= DENSE_FRACTION * len(node_letter)}
    budget = max(16, SPLIT_BUDGET * (len(members) - len(dense)))
    arrays = len(members) - len(dense)
    split = set()
    for c in sorted(set(members) - dense, key=lambda c: (len(members[c]), c)):
        if len(members[c]) <= SPLIT_MAX and arrays + len(members[c]) - 1 <= budget:
            split.add(c)
            arrays += len(members[c]) - 1
    letter: list[int] = []
    nodes: list = []
    first, count = np.zeros(n_letters, dtype=np.int64), np.zeros(n_letters, dtype=np.int64)
    for c in sorted(members):
        groups = [members[c][i : i + 1] for i in range(len(members[c]))] if c in split else [members[c]]
        first[c], count[c] = len(letter), len(groups)
        letter += [c] * len(groups)
        nodes += groups
    is_dense = np.array([c in dense for c in letter], dtype=bool)
    row = np.where(is_dense, -1, np.cumsum(~is_dense) - 1)
    return _Targets(np.array(letter, dtype=np.int64), nodes, row.astype(np.int64), first, count)


def _per_target(moves: _Moves, targets: _Targets) -> _Moves:
    """Each letter move once per target of its letter; ``letter`` then holds the target."""
    reps = targets.count[moves.letter]
    which = np.repeat(np.arange(len(reps)), reps)
    offset = np.arange(len(which)) - np.repeat(np.cumsum(reps) - reps, reps)
    chosen = moves.select(which)
    chosen.letter = targets.first[chosen.letter] + offset
    return chosen


def _target_minima(lower, targets: _Targets) -> np.ndarray:
    """``M[t, u]``: least ``D_u(y)`` (as far as known: ``lower(row, nodes)``) over the nodes ``y`` of
    target ``t`` (0 for dense ``u``)."""
    M = np.zeros((len(targets.row), len(targets.row)))
    for u in np.flatnonzero(targets.row >= 0):
        r = targets.row[u]
        M[:, u] = [lower(r, nodes).min() for nodes in targets.nodes]
    return M


#: A target's search heads for the places where the search will need its distances (an A*)
#: when they are at most this many nodes; otherwise it is a Dijkstra.
AIM_MAX = 16


def _aims(task: ProductTask, targets: _Targets, moves: _Moves, E: np.ndarray) -> list[tuple[list, list]]:
    """Per distance row, ``(aim nodes, stop groups)``: where the states that read the row are entered.

    A state ``q`` is entered where the robot stands when the PA reaches it: at the
    start (an initial state, or deletions from one) or at a node of target ``u``
    (a move at ``u`` into ``q``, or into a state with a deletion chain to ``q``).
    Row ``t`` is read by the states with a deletion chain to a move at ``t``.  Its
    search aims at the entry nodes of those states, when they are few
    (:data:`AIM_MAX`, no dense letter), and phase 1 stops once it has settled one
    node of each of those targets (and the start, if it is one); otherwise
    ``([], [])``: a Dijkstra run until every target and the start are settled.
    """
    tables, T = task.tables, len(targets.row)
    chain = np.isfinite(E)  # chain[q, q1]: deletions lead from q to q1
    entered = np.zeros((tables.n_states, T + 1), dtype=bool)  # column T: the start
    entered[moves.dst, moves.letter] = True
    entered[[q for _, q, _, _ in task.initial_states()], T] = True
    entry = (chain.T.astype(np.int64) @ entered) > 0  # entry[q, u]
    move_at = np.zeros((tables.n_states, T), dtype=bool)
    move_at[moves.src, moves.letter] = True
    reads = ((chain.astype(np.int64) @ move_at) > 0) & ~tables.accepting[:, None]  # reads[q, t]
    serves = (reads.T.astype(np.int64) @ entry) > 0  # serves[t, u]: row t is read where u enters
    aims = []
    for t in np.flatnonzero(targets.row >= 0):
        where = np.flatnonzero(serves[t])
        groups = [np.array([task.start]) if u == T else targets.nodes[u] for u in where]
        few = all(u == T or targets.row[u] >= 0 for u in where) and sum(map(len, groups)) <= AIM_MAX
        aims.append((np.concatenate(groups).tolist(), groups) if few and groups else ([], []))
    return aims


def _abstract_cost_to_go(tables: LetterTables, letter: _Moves, eps: _Moves, M: np.ndarray, lam: float) -> np.ndarray:
    """``H[q, p]``: cheapest cost to acceptance in the graph over (PA state, target the robot is at).

    A move ``q -> q'`` at target ``t`` links ``(q, p)`` to ``(q', t)`` at cost
    ``M[p, t] + lam * w``; a deletion links ``(q, p)`` to ``(q', p)`` at
    ``lam * w``.  Solved by one Dijkstra on the reversed graph.
    """
    L = len(M)
    p = np.arange(L, dtype=np.int64)
    tails = np.concatenate([(letter.src[:, None] * L + p).ravel(), (eps.src[:, None] * L + p).ravel()])
    heads = np.concatenate([np.repeat(letter.dst * L + letter.letter, L), (eps.dst[:, None] * L + p).ravel()])
    cost = np.concatenate(
        [(M[:, letter.letter].T + lam * letter.weight[:, None]).ravel(), np.repeat(lam * eps.weight, L)]
    )
    finite = np.isfinite(cost)
    reverse = arcs_graph(tables.n_states * L, heads[finite], tails[finite], cost[finite])
    goals = (np.flatnonzero(tables.accepting)[:, None] * L + p).ravel()
    return nearest(reverse, goals).reshape(tables.n_states, L)


def _cost_to_come(
    task: ProductTask, letter: _Moves, eps: _Moves, M: np.ndarray, at_start: np.ndarray, targets: _Targets
) -> np.ndarray:
    """``G[q]``: a lower bound on the cost of reaching PA state ``q`` at all, over the abstract graph.

    The graph of :func:`_abstract_cost_to_go` run forwards, with one more "target",
    the start node (``at_start[row]`` away from each target's nodes), where the
    initial moves begin.
    """
    tables, lam = task.tables, task.lam
    T = len(M)
    start_row = np.zeros(T)
    has_row = targets.row >= 0
    start_row[has_row] = at_start[targets.row[has_row]]
    Mx = np.vstack([M, start_row])  # from targets and from the start, to targets
    P = T + 1
    p = np.arange(P, dtype=np.int64)
    tails = np.concatenate([(letter.src[:, None] * P + p).ravel(), (eps.src[:, None] * P + p).ravel()])
    heads = np.concatenate([np.repeat(letter.dst * P + letter.letter, P), (eps.dst[:, None] * P + p).ravel()])
    cost = np.concatenate(
        [(Mx[:, letter.letter].T + lam * letter.weight[:, None]).ravel(), np.repeat(lam * eps.weight, P)]
    )
    dst, weight, _ = tables.step(tables.initial, int(task.node_letter[task.start]))
    source = tables.n_states * P  # one more node: before the first move
    tails = np.concatenate([tails, np.full(len(dst), source)])
    heads = np.concatenate([heads, np.asarray(dst, dtype=np.int64) * P + T])
    cost = np.concatenate([cost, lam * np.asarray(weight, dtype=np.float64)])
    finite = np.isfinite(cost)
    graph = arcs_graph(source + 1, tails[finite], heads[finite], cost[finite])
    return nearest(graph, [source])[:source].reshape(tables.n_states, P).min(axis=1)


def _epsilon_closure(tables: LetterTables, eps: _Moves, lam: float) -> np.ndarray:
    """``E[q, q1]``: cheapest chain of deletion moves from ``q`` to ``q1`` (0 on the diagonal)."""
    return all_pairs(arcs_graph(tables.n_states, eps.src, eps.dst, lam * eps.weight))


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
