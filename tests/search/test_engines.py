"""Engines: hand-checked plans, differential agreement, limits, determinism."""

from __future__ import annotations

from unittest import mock

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from search_problems import close, f_a_then_b_relaxed, fa_and_fb, labelled, random_task, replay_cost
from test_heuristics import cost_to_go, line_task

from tlplan import jitcache
from tlplan.env.grid import grid_ts
from tlplan.search import ENGINES, HEURISTICS, Limits, auto, solve
from tlplan.search.heuristics.table import HeuristicTable
from tlplan.search.kernel import INITIAL_CAPACITY
from tlplan.search.task import ProductTask

EXACT = [
    ("reference", "zero"),
    ("kernel", "zero"),
    ("kernel", "admissible"),
    ("reference", "admissible"),
    ("explicit", "zero"),
    ("python", "zero"),
    ("python", "admissible"),
    ("auto", "zero"),
    ("auto", "admissible"),
]


def grid_task(size: int, labels: dict[str, list[int]], tables=fa_and_fb) -> ProductTask:
    ts = grid_ts(np.zeros((size, size), dtype=bool), connectivity=8)
    node_letter, letters = labelled(ts, labels, ["a", "b", "c"])
    return ProductTask(ts, tables(letters), node_letter)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("heuristic", HEURISTICS)
def test_visits_both_in_either_order(engine, heuristic):
    result = solve(line_task({"a": [5], "b": [2]}, n=8, start=3), heuristic, engine)
    assert result.status == "found" and result.cost == 4.0  # 3 -> 2 (b) -> 5 (a)
    assert [s.node for s in result.path] == [3, 2, 3, 4, 5]


@pytest.mark.parametrize("engine", ENGINES)
def test_start_label_is_read_first(engine):
    result = solve(line_task({"a": [0], "b": [0]}), "admissible", engine)
    assert result.cost == 0.0 and len(result.path) == 1 and result.path[0].state == 3


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize(
    "sub, delete, cost, epsilon", [(5.0, 7.0, 7.0, False), (10.0, 7.0, 8.0, True), (10.0, 20.0, 9.0, False)]
)
def test_cheapest_relaxation_wins(engine, sub, delete, cost, epsilon):
    # a at 1, c (may stand in for b) at 2, b at 9: real b costs 9 travel, substitution 2 + sub, deletion 1 + delete
    task = line_task({"a": [1], "c": [2], "b": [9]}, n=10, tables=lambda L: f_a_then_b_relaxed(L, sub, delete))
    result = solve(task, "admissible", engine)
    assert result.cost == cost
    assert any(s.epsilon for s in result.path) == epsilon
    assert close(replay_cost(task, result), cost)


@pytest.mark.parametrize("engine", ENGINES)
def test_infeasible(engine):
    result = solve(line_task({"a": [3]}), "zero", engine)
    assert result.status == "infeasible" and result.path == [] and result.cost == float("inf")


@settings(max_examples=150, deadline=None)
@given(st.integers(0, 2**31 - 1))
@example(4488)  # equal-cost routes whose g differ by one rounding step: the kernel re-opens
def test_engines_agree(seed):
    task = random_task(seed)
    results = {(e, h): solve(task, h, e) for e, h in EXACT + [("kernel", "paper"), ("reference", "paper")]}
    statuses = {r.status for r in results.values()}
    assert len(statuses) == 1
    optimal = results["explicit", "zero"].cost
    for key, result in results.items():
        if result.status == "found":
            assert close(replay_cost(task, result), result.cost), key
            if key[1] == "paper":
                assert result.cost >= optimal - 1e-9 * max(1.0, optimal)
            else:
                assert close(result.cost, optimal), key
    # The same open-list order: with a consistent heuristic both engines find the same path --
    # unless the kernel re-opened a state, which with a consistent heuristic only a rounding
    # difference between two equal-cost routes can cause (Alg. 1 never re-opens; seed 4488).
    for h in ("zero", "admissible"):
        if results["kernel", h].extra["reopened"] == 0:
            assert results["reference", h].path == results["kernel", h].path
    # The Python engine is the kernel, state for state, with any heuristic.
    for h in HEURISTICS:
        assert same_search(solve(task, h, "python", gamma=3), solve(task, h, "kernel", gamma=3))


def same_search(a, b) -> bool:
    """The same plan, cost and effort (what the kernel and the Python engine must share)."""
    keys = ("reopened", "states_stored")
    return (a.status, a.path, a.cost, a.expanded, a.pushed, [a.extra[k] for k in keys]) == (
        b.status,
        b.path,
        b.cost,
        b.expanded,
        b.pushed,
        [b.extra[k] for k in keys],
    )


def noisy_table(task: ProductTask, rng: np.random.Generator) -> HeuristicTable:
    """Admissible but not consistent: a random fraction of the true cost-to-go, state by state."""
    truth = cost_to_go(task)
    D = np.array([[truth[x, q] * rng.random() for x in range(task.ts.n_nodes)] for q in range(task.n_states)])
    return HeuristicTable(
        "noisy",
        np.full(task.n_states, np.inf),
        np.arange(task.n_states + 1),
        np.arange(task.n_states),
        np.zeros(task.n_states),
        D,
        admissible=True,
        consistent=False,
    )


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 6), st.sampled_from(["zero", "admissible", "paper", "noisy"]))
def test_auto_hands_over_to_the_kernel_without_changing_the_search(seed, after, heuristic):
    task = random_task(seed)
    h = noisy_table(task, np.random.default_rng(seed)) if heuristic == "noisy" else heuristic
    expected = solve(task, h, "kernel", gamma=3)
    with mock.patch.object(auto, "HANDOFF_CACHED", after), mock.patch.object(auto, "HANDOFF_COMPILE", after):
        result = solve(task, h, "auto", gamma=3)
    assert same_search(result, expected)
    if expected.expanded != after:  # at exactly `after`, a goal on top of the open list ends it in Python
        assert result.extra["engine"] == ("python" if expected.expanded < after else "python+kernel")
    if result.extra["engine"] == "python+kernel":
        assert result.extra["handoff_expanded"] == after


def test_auto_stays_in_python_on_a_small_search():
    result = solve(grid_task(12, {"a": [30], "b": [140]}), "admissible", "auto")
    assert result.extra["engine"] == "python" and result.extra["jit_s"] == 0.0


def test_auto_hands_over_a_large_search_to_the_kernel():
    task = grid_task(90, {"a": [8099], "b": [89]})
    with mock.patch.object(auto, "HANDOFF_CACHED", 100), mock.patch.object(auto, "HANDOFF_COMPILE", 100):
        result = solve(task, "zero", "auto")
    assert result.extra["engine"] == "python+kernel" and result.extra["handoff_expanded"] == 100
    assert same_search(result, solve(task, "zero", "kernel"))
    assert result.extra["states_stored"] > 2 * INITIAL_CAPACITY  # the adopted store grew in the kernel


def test_auto_hands_over_sooner_when_the_kernel_is_cached(monkeypatch):
    monkeypatch.setattr(jitcache, "is_cached", lambda part: True)
    assert auto.handoff_after() == auto.HANDOFF_CACHED
    monkeypatch.setattr(jitcache, "is_cached", lambda part: False)
    assert auto.handoff_after() == auto.HANDOFF_COMPILE > auto.HANDOFF_CACHED


def test_time_limit_does_not_count_compiling():
    task = grid_task(12, {"a": [30], "b": [140]})
    compile_part = jitcache.compile_part
    # A compile reported as lasting ages: the limit's clock starts after it, so the search still runs.
    with mock.patch.object(jitcache, "compile_part", lambda part: (compile_part(part)[0] + 1e9, False)):
        result = solve(task, "zero", "kernel", limits=Limits(time_s=60))
    assert result.status == "found" and result.extra["jit_s"] > 1e9
    assert solve(task, "zero", "kernel", limits=Limits(time_s=0)).limit == "time"


def test_kernel_reopens_for_an_inconsistent_heuristic():
    rng = np.random.default_rng(3)
    for seed in range(40):
        task = random_task(seed)
        h = noisy_table(task, rng)
        result, optimal = solve(task, h, "kernel"), solve(task, "zero", "explicit")
        assert result.status == optimal.status
        assert result.extra["optimal"]
        if optimal.status == "found":
            assert close(result.cost, optimal.cost)


def test_storage_grows_past_initial_capacity():
    task = grid_task(90, {"a": [8099], "b": [89]})
    kernel, reference = solve(task, "zero", "kernel"), solve(task, "zero", "reference")
    assert kernel.extra["states_stored"] > 2 * INITIAL_CAPACITY
    assert kernel.cost == reference.cost and kernel.path == reference.path


def test_repeated_runs_are_identical():
    task = grid_task(30, {"a": [100, 700], "b": [450, 899], "c": [3]})
    runs = [solve(task, "admissible", "kernel") for _ in range(3)]
    assert all(r.path == runs[0].path and r.cost == runs[0].cost and r.expanded == runs[0].expanded for r in runs)


@pytest.mark.parametrize("engine", ENGINES)
def test_expansion_limit(engine):
    result = solve(grid_task(40, {"a": [1599], "b": [39]}), "zero", engine, limits=Limits(max_expanded=5))
    assert result.status == "limit" and result.limit == "expanded" and result.expanded == 5 and result.path == []


@pytest.mark.parametrize("engine", ENGINES)
def test_time_limit(engine):
    result = solve(grid_task(40, {"a": [1599], "b": [39]}), "zero", engine, limits=Limits(time_s=0))
    assert result.status == "limit" and result.limit == "time"


def test_memory_limit():
    result = solve(grid_task(40, {"a": [1599], "b": [39]}), "admissible", "kernel", limits=Limits(memory_mb=0.01))
    assert result.status == "limit" and result.limit == "memory"


def test_result_extras():
    task = grid_task(12, {"a": [30], "b": [140]})
    extra = solve(task, "paper", "kernel", gamma=3).extra
    assert extra.items() >= {"heuristic": "paper", "engine": "kernel", "gamma": 3.0, "optimal": False}.items()
    assert solve(task, "paper", "python", gamma=3).extra["engine"] == "python"
    assert solve(task, "paper", "explicit").extra["optimal"]
    assert not solve(task, "paper", "reference", gamma=3).extra["optimal"]
    result = solve(task)
    assert result.extra["optimal"] and result.extra["heuristic"] == "admissible" and "gamma" not in result.extra
    assert result.runtime_s >= result.precompute_s > 0
    assert solve(task, engine="explicit").extra["solution_space"]["nodes"] > 0


def test_unknown_names_are_rejected():
    task = line_task({"a": [3]})
    with pytest.raises(ValueError):
        solve(task, "nope")
    with pytest.raises(ValueError):
        solve(task, engine="nope")
