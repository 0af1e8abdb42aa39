"""The default engine: A* over the implicit product, compiled with numba.

Everything per expanded state runs in :func:`kernel_step`: the TS as CSR
arrays, letters as small ints, the PA as the :class:`LetterTables` arrays, the
open list as an array binary heap keyed ``(f, -g, insertion counter)``, and the
states touched in an open-addressing hash table (``s = x * n_states + q`` ->
entry index) over growable entry arrays, so memory grows with the states
touched, not with ``|X| * |Q|``.  A state whose g strictly improves after it was
closed is re-opened, so the search stays optimal with any admissible heuristic.

The kernel expands a bounded chunk and returns; the Python driver checks the
limits between chunks (see :func:`tlplan.search.limits.run_in_chunks`).  A
search begun by :mod:`tlplan.search.python_astar` (the same store in lists)
continues here from where it stands (``search(..., resume=...)``).
"""

from __future__ import annotations

import time

import numpy as np

from tlplan import jitcache
from tlplan.jitcache import compiled_now, njit
from tlplan.search.dijkstra_kernel import potential
from tlplan.search.heap import heap_pop, heap_push
from tlplan.search.heuristics.table import HeuristicTable
from tlplan.search.limits import BOUND, BUDGET, EXHAUSTED, FOUND, STATUS, LimitWatch, run_in_chunks
from tlplan.search.python_astar import CLOSED, EPS, Search, path_of
from tlplan.search.task import ProductTask, SearchResult

#: Expansions per chunk: small enough to check limits every few milliseconds.
CHUNK = 1 << 16
#: Initial capacity (entries, heap items); arrays double as needed.
INITIAL_CAPACITY = 1 << 12

# Slots of the counters array.
N_ENT, HEAP, COUNTER, EXPANDED, PUSHED, REOPENED, GOAL = range(7)


@njit(cache=True, inline="always")
def evaluate(heur, x, q):
    """:meth:`HeuristicTable.__call__` for compiled code (``heur`` = :meth:`HeuristicTable.arrays`)."""
    c0, row_indptr, row_target, row_const, D, cap, aim_indptr, aim_xy, pos, alpha = heur
    best = c0[q]
    for j in range(row_indptr[q], row_indptr[q + 1]):
        t = row_target[j]
        lower = cap[t]
        if aim_indptr[t + 1] > aim_indptr[t] and lower < np.inf:
            aim = aim_xy[aim_indptr[t] : aim_indptr[t + 1]]
            lower = max(lower - potential(pos, aim, alpha[0], x), 0.0)
        v = min(D[t, x], lower) + row_const[j]
        if v < best:
            best = v
    return best


@njit(cache=True, inline="always")
def _slot(table, ent_state, key):
    """The table slot holding ``key``, or the empty slot where it belongs (linear probing)."""
    mask = len(table) - 1
    h = np.uint64(key) * np.uint64(0x9E3779B97F4A7C15)
    i = np.int64((h ^ (h >> np.uint64(29))) & np.uint64(mask))
    while table[i] >= 0 and ent_state[table[i]] != key:
        i = (i + 1) & mask
    return i


@njit(cache=True)
def _double(a):
    return np.concatenate((a, np.empty_like(a)))


@njit(cache=True, inline="always")
def _has_room(store, extra):
    n = store[10][N_ENT] + extra
    return n <= len(store[1]) and 2 * n <= len(store[0]) and store[10][HEAP] + extra <= len(store[6])


@njit(cache=True)
def _reserve(store, extra):
    """``store`` with room for ``extra`` more entries and heap items (load factor <= 1/2)."""
    table, ent_state, ent_g, ent_parent, ent_edge, ent_flags, hf, hg, hc, he, cnt = store
    need = cnt[N_ENT] + extra
    while need > len(ent_state):
        ent_state, ent_g, ent_parent = _double(ent_state), _double(ent_g), _double(ent_parent)
        ent_edge, ent_flags = _double(ent_edge), _double(ent_flags)
    if 2 * need > len(table):
        cap = len(table)
        while 2 * need > cap:
            cap *= 2
        table = np.full(cap, -1, dtype=np.int64)
        for e in range(cnt[N_ENT]):
            table[_slot(table, ent_state, ent_state[e])] = e
    while cnt[HEAP] + extra > len(hf):
        hf, hg, hc, he = _double(hf), _double(hg), _double(hc), _double(he)
    return table, ent_state, ent_g, ent_parent, ent_edge, ent_flags, hf, hg, hc, he, cnt


@njit(cache=True, inline="always")
def _relax(heur, store, n_states, x, q, g, parent, edge, flags):
    """Record ``(x, q)`` reached at cost ``g`` if that is new or strictly better, and push it."""
    table, ent_state, ent_g, ent_parent, ent_edge, ent_flags, hf, hg, hc, he, cnt = store
    key = x * n_states + q
    i = _slot(table, ent_state, key)
    e = table[i]
    if e >= 0:
        if g >= ent_g[e]:
            return
        if ent_flags[e] & CLOSED:
            cnt[REOPENED] += 1
    h = evaluate(heur, x, q)
    if h == np.inf:
        return  # cannot reach acceptance
    if e < 0:
        e = cnt[N_ENT]
        cnt[N_ENT] += 1
        table[i] = e
        ent_state[e] = key
    ent_g[e], ent_parent[e], ent_edge[e], ent_flags[e] = g, parent, edge, flags
    cnt[HEAP] = heap_push(hf, hg, hc, he, cnt[HEAP], g + h, -g, cnt[COUNTER], e)
    cnt[COUNTER] += 1
    cnt[PUSHED] += 1


@njit(cache=True)
def kernel_init(prob, heur, sizes, lam, store, start):
    """Push the initial states: the PA's initial state reads the start node's letter."""
    step_indptr, step_dst, step_weight, step_edge = prob[4], prob[5], prob[6], prob[7]
    node_letter = prob[3]
    n_states, n_letters, initial = sizes[0], sizes[1], sizes[4]
    r = initial * n_letters + node_letter[start]
    store = _reserve(store, step_indptr[r + 1] - step_indptr[r])
    for j in range(step_indptr[r], step_indptr[r + 1]):
        _relax(heur, store, n_states, start, step_dst[j], lam * step_weight[j], -1, step_edge[j], 0)
    return store


@njit(cache=True)
def kernel_step(prob, heur, sizes, lam, store, budget, bound):
    """Expand at most ``budget`` states; returns ``(code, store)`` (code: FOUND, EXHAUSTED, BUDGET, BOUND).

    BOUND: the next state's ``f`` (its key on the heap) exceeds ``bound``, the
    heuristic's :attr:`~HeuristicTable.bound`; the state stays on the heap.

    Successor order matches :meth:`ProductTask.successors`: waiting, the arcs
    in CSR order, then the deletion moves.
    """
    indptr, indices, weights, node_letter = prob[0], prob[1], prob[2], prob[3]
    step_indptr, step_dst, step_weight, step_edge = prob[4], prob[5], prob[6], prob[7]
    eps_indptr, eps_dst, eps_weight, eps_edge, accepting = prob[8], prob[9], prob[10], prob[11], prob[12]
    n_states, n_letters, max_step, max_eps = sizes[0], sizes[1], sizes[2], sizes[3]
    if not _has_room(store, 0):  # a store adopted from the Python engine comes without its hash table
        store = _reserve(store, 0)
    done = 0
    while store[10][HEAP] > 0:
        ent_g, ent_flags, hf, hg, hc, he, cnt = store[2], store[5], store[6], store[7], store[8], store[9], store[10]
        e = he[0]
        g = ent_g[e]
        if -hg[0] > g or ent_flags[e] & CLOSED:
            cnt[HEAP] = heap_pop(hf, hg, hc, he, cnt[HEAP])  # stale entry
            continue
        s = store[1][e]
        x, q = s // n_states, s % n_states
        if accepting[q]:
            cnt[GOAL] = e
            return FOUND, store
        if hf[0] > bound:
            return BOUND, store
        if done == budget:
            return BUDGET, store
        cnt[HEAP] = heap_pop(hf, hg, hc, he, cnt[HEAP])
        ent_flags[e] |= CLOSED
        done += 1
        cnt[EXPANDED] += 1
        extra = (indptr[x + 1] - indptr[x] + 1) * max_step + max_eps
        if not _has_room(store, extra):
            store = _reserve(store, extra)
        for k in range(indptr[x] - 1, indptr[x + 1]):
            x2, w_ts = (x, 0.0) if k < indptr[x] else (np.int64(indices[k]), weights[k])
            r = q * n_letters + node_letter[x2]
            for j in range(step_indptr[r], step_indptr[r + 1]):
                _relax(heur, store, n_states, x2, step_dst[j], g + (w_ts + lam * step_weight[j]), e, step_edge[j], 0)
        for j in range(eps_indptr[q], eps_indptr[q + 1]):
            _relax(heur, store, n_states, x, eps_dst[j], g + lam * eps_weight[j], e, eps_edge[j], EPS)
    return EXHAUSTED, store


#: The dtypes of :func:`problem_arrays`, in order (the kernel is compiled for exactly these).
PROBLEM_DTYPES = (
    np.int64,  # TS indptr
    np.int32,  # TS indices
    np.float64,  # TS weights
    np.int32,  # letter of each node
    np.int64,  # PA step_indptr, step_dst, step_weight, step_edge
    np.int32,
    np.float64,
    np.int32,
    np.int64,  # PA eps_indptr, eps_dst, eps_weight, eps_edge
    np.int32,
    np.float64,
    np.int32,
    np.bool_,  # accepting
)
HEURISTIC_DTYPES = (np.float64, np.int64, np.int64, np.float64, np.float64, np.float64, np.int64) + (np.float64,) * 3


def problem_arrays(task: ProductTask) -> tuple:
    """The task's arrays with the fixed dtypes the kernel is compiled for (one specialisation)."""
    ts, t = task.ts, task.tables
    arrays: tuple[np.ndarray, ...] = (ts.indptr, ts.indices, ts.weights, task.node_letter, t.step_indptr)
    arrays += (t.step_dst, t.step_weight, t.step_edge, t.eps_indptr, t.eps_dst, t.eps_weight, t.eps_edge, t.accepting)
    return tuple(np.ascontiguousarray(a, dtype=d) for a, d in zip(arrays, PROBLEM_DTYPES))


def _sizes(task: ProductTask) -> np.ndarray:
    t = task.tables
    max_step = int(np.diff(t.step_indptr).max(initial=0))
    max_eps = int(np.diff(t.eps_indptr).max(initial=0))
    return np.array([t.n_states, t.n_letters, max_step, max_eps, t.initial], dtype=np.int64)


def _heuristic_arrays(h: HeuristicTable) -> tuple:
    return tuple(np.ascontiguousarray(a, dtype=d) for a, d in zip(h.arrays(), HEURISTIC_DTYPES))


def _new_store(capacity: int) -> tuple:
    return (
        np.full(2 * capacity, -1, dtype=np.int64),
        np.empty(capacity, dtype=np.int64),
        np.empty(capacity, dtype=np.float64),
        np.empty(capacity, dtype=np.int64),
        np.empty(capacity, dtype=np.int32),
        np.empty(capacity, dtype=np.uint8),
        np.empty(capacity, dtype=np.float64),
        np.empty(capacity, dtype=np.float64),
        np.empty(capacity, dtype=np.int64),
        np.empty(capacity, dtype=np.int64),
        np.zeros(7, dtype=np.int64),
    )


def adopted_store(run: Search) -> tuple:
    """The store of a search begun by the Python engine: its entries and open list as they stand.

    Its hash table has one empty slot, so the first :func:`kernel_step`
    rebuilds it from the entries.  Python's ``heapq`` list is a binary heap
    on the same keys, so it is the kernel's heap as it is.
    """
    n, m = len(run.ent_state), len(run.heap)
    store = (np.full(1, -1, dtype=np.int64), *_new_store(max(INITIAL_CAPACITY, n, m))[1:])
    for array, values in zip(store[1:6], (run.ent_state, run.ent_g, run.ent_parent, run.ent_edge, run.ent_flags)):
        array[:n] = values
    if m:
        for array, values in zip(store[6:10], zip(*run.heap)):
            array[:m] = values
    store[10][:] = (n, m, run.counter, run.expanded, run.pushed, run.reopened, 0)
    return store


def compile_kernel() -> bool:
    """Compile the kernel for its one signature (or load it from numba's cache); whether it compiled.

    A one-node problem with no moves, searched with a zero budget.
    """
    sizes = np.ones(5, dtype=np.int64)
    sizes[2:] = 0
    lengths = {0: 2, 3: 1, 4: 2, 8: 2, 12: 1}  # one node, one PA state, one letter, no arcs, no moves
    prob: tuple[np.ndarray, ...] = tuple(np.zeros(lengths.get(i, 0), dtype=d) for i, d in enumerate(PROBLEM_DTYPES))
    heur = (
        np.zeros(1),
        np.zeros(2, dtype=np.int64),
        np.zeros(0, dtype=np.int64),
        np.zeros(0),
        np.zeros((0, 1)),
        np.zeros(0),
        np.zeros(1, dtype=np.int64),
        np.zeros((0, 2)),
        np.zeros((1, 2)),
        np.zeros(1),
    )
    store = kernel_init(prob, heur, sizes, 1.0, _new_store(1), np.int64(0))
    kernel_step(prob, heur, sizes, 1.0, store, np.int64(0), np.inf)
    return compiled_now(kernel_init, kernel_step)


def search(task: ProductTask, h: HeuristicTable, watch: LimitWatch, resume: Search | None = None) -> SearchResult:
    """A* with heuristic ``h`` on ``task``, in compiled chunks under ``watch``'s limits.

    Loading (or compiling) the kernel is reported as ``jit_s`` and kept out of
    ``runtime_s`` and of the time limit.  ``resume``: a search begun by the
    Python engine, continued from where it stands.
    """
    jit_s, _ = jitcache.compile_part("kernel")
    watch.exclude(jit_s)
    t0 = time.perf_counter()
    prob, heur, sizes, lam = problem_arrays(task), _heuristic_arrays(h), _sizes(task), float(task.lam)
    if resume is None:
        store = kernel_init(prob, heur, sizes, lam, _new_store(INITIAL_CAPACITY), np.int64(task.start))
    else:
        store = adopted_store(resume)

    def step(budget: int) -> int:
        nonlocal store
        code, store = kernel_step(prob, heur, sizes, lam, store, np.int64(budget), float(h.bound))
        return code

    def progress() -> tuple[int, int]:
        return int(store[10][EXPANDED]), sum(a.nbytes for a in store) + h.nbytes

    code, limit = run_in_chunks(step, progress, watch, CHUNK)
    cnt = store[10]
    result = SearchResult(
        status=STATUS[code],
        expanded=int(cnt[EXPANDED]),
        pushed=int(cnt[PUSHED]),
        limit="bound" if code == BOUND else limit,
        runtime_s=time.perf_counter() - t0,
    )
    if code == BOUND:
        result.extra["bound_f"] = float(store[6][0])
    if code == FOUND:
        ent_state, ent_g, ent_parent, ent_edge, ent_flags = store[1:6]
        result.path = path_of(ent_state, ent_parent, ent_edge, ent_flags, cnt[GOAL], task.n_states)
        result.cost = float(ent_g[cnt[GOAL]])
    result.extra.update(
        optimal=h.admissible,
        reopened=int(cnt[REOPENED]),
        states_stored=int(cnt[N_ENT]),
        memory_mb=progress()[1] / 1e6,
        jit_s=jit_s,
    )
    return result
