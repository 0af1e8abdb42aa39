"""Bounded precomputation: distances computed only as far as the search needs them.

The admissible heuristic takes this path with the compiled Dijkstra (large maps);
here the choice is forced on small maps, whose places lie near the start, so that
the bound is active (docs/heuristics.md, "Bounded precomputation").
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from search_problems import close, labelled, make_tables, random_tables, replay_cost

from tlplan.env.grid import grid_ts
from tlplan.search import ENGINES, solve
from tlplan.search.distances import Graph, Reach, aim_potential, arcs_graph, capped, nearest
from tlplan.search.heuristics import admissible
from tlplan.search.task import ProductTask


@pytest.fixture(autouse=True)
def compiled_dijkstra(monkeypatch):
    monkeypatch.setattr(admissible, "backend", lambda n_arcs, n_searches: "compiled")
    monkeypatch.setattr(admissible.MEMO, "max_bytes", 0)  # a campaign's memo (turned on by other tests) computes whole


def local_task(seed: int, spread: int) -> ProductTask:
    """A 30x30 grid with obstacles; places of a, b, c within ``spread`` cells of a start near a corner."""
    rng = np.random.default_rng(seed)
    blocked = rng.random((30, 30)) < 0.15
    blocked[:3, :3] = False
    ts = grid_ts(blocked, connectivity=int(rng.choice([4, 8])))
    rows, cols = np.array(ts.keys).T
    ts.start = int(np.flatnonzero((rows < 3) & (cols < 3))[0])
    near = np.flatnonzero((rows < spread) & (cols < spread))
    labels = {p: rng.choice(near, size=int(rng.integers(0, 4))).tolist() for p in "abc"}
    node_letter, letters = labelled(ts, labels, ["a", "b", "c"])
    return ProductTask(ts, random_tables(rng, letters), node_letter, lam=float(rng.choice([0.0, 1.0, 3.0])))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31 - 1), st.sampled_from([4, 8, 30]))
def test_bounded_heuristic_is_optimal_with_every_engine(seed, spread):
    task = local_task(seed, spread)
    optimal = solve(task, "zero", "kernel")
    results = {engine: solve(task, "admissible", engine) for engine in ENGINES}
    for engine, result in results.items():
        assert result.status == optimal.status, engine
        if result.status == "found":
            assert close(result.cost, optimal.cost), engine
            assert close(replay_cost(task, result), result.cost), engine
    # the Python engine reads the (aimed, capped) table as the kernel does: the same search
    assert results["python"].expanded == results["kernel"].expanded


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_bounded_table_is_admissible_and_consistent(seed):
    task = local_task(seed, 6)
    table = admissible.build(task)
    exact = solve(task, "zero", "explicit")
    if exact.status != "found":
        return
    for x in range(task.ts.n_nodes):
        for q in range(task.n_states):
            h = table(x, q)
            for x2, q2, cost, _, _ in task.successors(x, q):
                if not task.is_goal(q):
                    assert h <= cost + table(x2, q2) + 1e-9
    start = min(g + table(x, q) for x, q, g, _ in task.initial_states())
    assert start <= exact.cost + 1e-9


def detour_task() -> ProductTask:
    """Reach a, never stepping on b: a wall of b between the start and a (the abstract bound ignores it)."""
    blocked = np.zeros((30, 30), dtype=bool)
    ts = grid_ts(blocked, connectivity=4)
    index = {tuple(k): i for i, k in enumerate(ts.keys)}
    wall = [index[(r, 5)] for r in range(20)]
    node_letter, letters = labelled(ts, {"a": [index[(0, 10)]], "b": wall}, ["a", "b"])
    a, b = (lambda L: "a" in L), (lambda L: "b" in L)
    moves = [(0, lambda L: a(L) and not b(L), 1, 0), (0, lambda L: not a(L) and not b(L), 0, 0), (1, a, 1, 0)]
    return ProductTask(ts, make_tables(2, 0, {1}, letters, moves), node_letter)


def test_a_bound_too_small_is_widened_until_the_plan_is_optimal():
    task = detour_task()
    result = solve(task, "admissible", "kernel")
    assert result.cost == solve(task, "zero", "kernel").cost == 10 + 2 * 20
    assert result.extra["bound_rounds"] > 1  # the first bound, 10, is the distance through the wall
    assert result.extra["bound"] is None or result.extra["bound"] >= result.cost


def test_local_places_touch_a_local_part_of_the_map():
    blocked = np.zeros((200, 200), dtype=bool)
    ts = grid_ts(blocked, connectivity=4)
    index = {tuple(k): i for i, k in enumerate(ts.keys)}
    a, b = (lambda L: "a" in L), (lambda L: "b" in L)
    node_letter, letters = labelled(ts, {"a": [index[(3, 4)]], "b": [index[(6, 1)]]}, ["a", "b"])
    moves = [(0, lambda L: a(L), 1, 0), (0, lambda L: not a(L), 0, 0), (1, b, 2, 0), (1, lambda L: not b(L), 1, 0)]
    task = ProductTask(ts, make_tables(3, 0, {2}, letters, moves + [(2, a, 2, 0)]), node_letter)
    result = solve(task, "admissible", "kernel")
    assert result.cost == 7 + 6
    assert result.extra["bound"] == pytest.approx(13) and max(result.extra["radii"]) < 30  # of 398 across


def test_reach_pauses_resumes_and_bounds_from_below():
    rng = np.random.default_rng(3)
    n = 300
    graph = arcs_graph(n, rng.integers(n, size=1500), rng.integers(n, size=1500), rng.choice([0.0, 1.0, 2.5], 1500))
    exact = nearest(graph, [0, 7])
    reach = Reach(Graph(graph.indptr, graph.indices, graph.weights), [0, 7])
    for radius in (0.0, 1.0, 2.5, 4.0, np.inf):
        reach.advance(radius)
        assert reach.frontier > radius or reach.frontier == np.inf
        lower = np.minimum(reach.dist, reach.frontier)
        assert np.all(lower <= exact)
        assert np.array_equal(lower[exact <= radius], exact[exact <= radius])
    assert np.array_equal(reach.dist, exact)
    stopped = Reach(graph, [0])
    stopped.advance(stop=[[5], [9]])
    assert stopped.dist[5] <= stopped.frontier and stopped.dist[9] <= stopped.frontier


def plane_graph(seed: int, n: int = 300):
    """Random arcs between random points, at least as long as the straight line (alpha = 1)."""
    rng = np.random.default_rng(seed)
    pos = rng.uniform(0, 50, size=(n, 2))
    tails, heads = rng.integers(n, size=1500), rng.integers(n, size=1500)
    lengths = np.hypot(*(pos[tails] - pos[heads]).T) * rng.choice([1.0, 1.2, 2.0], 1500)
    return arcs_graph(n, tails, heads, lengths), pos


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(1, 3))
def test_an_aimed_reach_bounds_from_below_consistently_and_is_exact_where_settled(seed, n_aims):
    graph, pos = plane_graph(seed)
    exact = nearest(graph, [0, 7])
    aim = pos[np.arange(10, 10 + n_aims)]
    reach = Reach(graph, [0, 7], aim=aim, pos=pos, alpha=1 - 1e-9)
    potential = aim_potential(reach.pos, reach.aim, reach.alpha, np.arange(len(pos)))
    tails = np.repeat(np.arange(graph.n_nodes), np.diff(graph.indptr))
    for radius in (0.0, 5.0, 20.0, 60.0, np.inf):
        reach.advance(radius)
        assert reach.frontier > radius or reach.frontier == np.inf
        lower = capped(reach.dist, reach.frontier, np.arange(len(pos)), reach.aim, reach.pos, reach.alpha)
        assert np.all(lower <= exact + 1e-9)
        settled = reach.dist + potential <= reach.frontier
        assert np.allclose(lower[settled], exact[settled])
        # consistent along every arc (distances from the sources: lower(head) <= lower(tail) + length)
        assert np.all(lower[graph.indices] <= lower[tails] + graph.weights + 1e-9)
    assert np.array_equal(reach.dist, exact)


def test_an_aimed_reach_stops_once_its_aim_points_are_settled():
    graph, pos = plane_graph(5)
    exact = nearest(graph, [0])
    reach = Reach(graph, [0], aim=pos[[5, 9]], pos=pos, alpha=1 - 1e-9)
    reach.advance(stop=[[5], [9]])
    assert reach.dist[5] == exact[5] and reach.dist[9] == exact[9]
    assert np.isfinite(reach.dist).sum() < np.isfinite(exact).sum()  # it did not run dry


def country_task(aim_max: int, monkeypatch) -> tuple[ProductTask, object]:
    """a, then b, then c, at far corners of an open 120x120 grid, from the fourth corner."""
    monkeypatch.setattr(admissible, "AIM_MAX", aim_max)
    ts = grid_ts(np.zeros((120, 120), dtype=bool), connectivity=8)
    index = {tuple(k): i for i, k in enumerate(ts.keys)}
    ts.start = index[(0, 0)]
    places = {"a": [index[(119, 0)]], "b": [index[(119, 119)]], "c": [index[(60, 119)]]}
    node_letter, letters = labelled(ts, places, ["a", "b", "c"])
    has = {p: (lambda L, p=p: p in L) for p in "abc"}
    moves = [(q, lambda L, p=p: has[p](L), q + 1, 0) for q, p in enumerate("abc")]
    moves += [(q, lambda L, p=p: not has[p](L), q, 0) for q, p in enumerate("abc")]
    task = ProductTask(ts, make_tables(4, 0, {3}, letters, moves + [(3, lambda L: True, 3, 0)]), node_letter)
    return task, admissible.build(task)


def test_aimed_searches_touch_less_of_the_map_for_the_same_plan(monkeypatch):
    aimed_task, aimed = country_task(admissible.AIM_MAX, monkeypatch)
    discs_task, discs = country_task(0, monkeypatch)
    assert len(aimed.aim_xy) == 3 and len(discs.aim_xy) == 0
    touched = [np.isfinite(table.D).sum() for table in (aimed, discs)]
    assert touched[0] < 0.6 * touched[1]
    optimal = solve(aimed_task, "zero", "kernel").cost
    for engine in ENGINES:
        assert close(solve(aimed_task, "admissible", engine).cost, optimal), engine
        assert close(solve(discs_task, "admissible", engine).cost, optimal), engine


def test_an_interrupt_cancels_the_searches_instead_of_waiting_for_them():
    import signal
    import threading

    from tlplan.search.distances import advance_all, reversed_graph

    ts = grid_ts(np.zeros((1000, 1000), dtype=bool), connectivity=4)
    reaches = [Reach(reversed_graph(ts), [corner]) for corner in (0, ts.n_nodes - 1)]
    main = threading.get_ident()

    def interrupt_once_started():
        while not all(np.isfinite(r.dist).sum() > 10_000 for r in reaches):
            pass
        signal.pthread_kill(main, signal.SIGUSR1)

    def raise_interrupt(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGUSR1, raise_interrupt)
    try:
        threading.Thread(target=interrupt_once_started, daemon=True).start()
        with pytest.raises(KeyboardInterrupt):
            advance_all(reaches, [np.inf, np.inf])
    finally:
        signal.signal(signal.SIGUSR1, previous)
    assert all(r.cancel[0] == 1 and r.size > 0 for r in reaches)  # paused part-way, not run dry
