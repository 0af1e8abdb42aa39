"""The distance-table memo: keyed by the graph's and the labels' content, bounded, off by default."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from search_problems import fa_and_fb, labelled

from tlplan.env.grid import grid_ts
from tlplan.search.distances import distances_to_sets
from tlplan.search.heuristics import admissible
from tlplan.search.heuristics.memo import MEMO, DistanceMemo
from tlplan.search.task import ProductTask


def task(labels: dict[str, list[int]], lam: float = 1.0) -> ProductTask:
    ts = grid_ts(np.zeros((4, 5), dtype=bool))
    node_letter, letters = labelled(ts, labels, ["a", "b", "c"])
    return ProductTask(ts, fa_and_fb(letters), node_letter, lam=lam)


@pytest.fixture
def memo():
    """The process memo, on for one test."""
    MEMO.clear()
    MEMO.max_bytes = 1 << 20
    yield MEMO
    MEMO.max_bytes = 0
    MEMO.clear()


def test_same_map_and_labels_share_tables_across_lambda_and_copies(memo):
    first = admissible.build(task({"a": [3], "b": [17]}))
    again = admissible.build(task({"a": [3], "b": [17]}, lam=7.0))  # another load of the same map
    assert (first.extra["distances_reused"], again.extra["distances_reused"]) == (False, True)
    assert again.D is first.D
    other = admissible.build(task({"a": [4], "b": [17]}))
    assert other.extra["distances_reused"] is False and not np.array_equal(other.D, first.D)
    assert (memo.hits, memo.misses) == (1, 2)


def test_tables_equal_those_computed_without_the_memo(memo):
    t = task({"a": [3, 9], "b": [17]})
    shared = admissible.build(t)
    memo.max_bytes = 0
    fresh = admissible.build(copy.deepcopy(t))
    assert np.array_equal(shared.D, fresh.D) and np.array_equal(shared.row_const, fresh.row_const)


def test_an_edited_graph_misses():
    memo = DistanceMemo(max_bytes=1 << 20)
    t = task({"a": [3], "b": [17]})
    sets = [np.array([3]), np.array([17])]
    memo.distances(t.ts, sets, distances_to_sets)
    edited = copy.deepcopy(t.ts)
    edited.weights = edited.weights * 2
    edited.meta.clear()
    table, reused = memo.distances(edited, sets, distances_to_sets)
    assert not reused and table[0, 0] == 2 * memo.distances(t.ts, sets, distances_to_sets)[0][0, 0]


def test_the_bound_drops_the_least_recently_used():
    t = task({"a": [3], "b": [17]})
    one = distances_to_sets(t.ts, [np.array([0])]).nbytes
    memo = DistanceMemo(max_bytes=2 * one)
    for node in (0, 1, 0, 2):  # 0 is used again before 2 arrives: 1 goes
        memo.distances(t.ts, [np.array([node])], distances_to_sets)
    assert [memo.distances(t.ts, [np.array([n])], distances_to_sets)[1] for n in (0, 2, 1)] == [True, True, False]
    assert DistanceMemo().distances(t.ts, [np.array([0])], distances_to_sets)[1] is False  # off by default
