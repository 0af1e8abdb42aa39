"""Heuristic tables: values, admissibility and consistency against the explicit product."""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from search_problems import fa_and_fb, labelled, make_tables, random_task

from tlplan.env.grid import grid_ts
from tlplan.search.explicit import SINK, build_product
from tlplan.search.heuristics import admissible, paper, zero
from tlplan.search.kernel import evaluate
from tlplan.search.task import ProductTask

SEEDS = st.integers(0, 2**31 - 1)


def line_task(labels: dict[str, list[int]], n: int = 6, tables=fa_and_fb, start: int = 0) -> ProductTask:
    ts = grid_ts(np.zeros((1, n), dtype=bool))
    ts.start = start
    node_letter, letters = labelled(ts, labels, ["a", "b", "c"])
    return ProductTask(ts, tables(letters), node_letter)


def cost_to_go(task: ProductTask) -> dict[tuple[int, int], float]:
    """Exact cost-to-go of every product state, by Dijkstra backwards from the sink."""
    every = [(x, q) for x in range(task.ts.n_nodes) for q in range(task.n_states)]
    graph, _ = build_product(task, roots=every)
    dist = nx.single_source_dijkstra_path_length(graph.reverse(copy=False), SINK)
    return {s: dist.get(s, math.inf) for s in every}


def test_zero_is_zero():
    task = line_task({"a": [3], "b": [5]})
    h = zero.build(task)
    assert h.admissible and h.consistent
    assert all(h(x, q) == 0.0 for x in range(6) for q in range(4))


def test_d_min_from_tables_counts_pa_moves():
    task = line_task({"a": [3], "b": [5]})
    assert paper.d_min_from_tables(task.tables).tolist() == [2, 1, 1, 0]


def test_paper_scales_d_min():
    task = line_task({"a": [3], "b": [5]})
    h = paper.build(task, gamma=4, d_min=np.array([2.0, 1.0, np.inf, 0.0]))
    assert [h(0, q) for q in range(4)] == [8.0, 4.0, math.inf, 0.0]
    assert not h.admissible and h.extra["gamma"] == 4
    assert paper.build(task).extra["gamma"] == paper.DEFAULT_GAMMA
    assert paper.build(task, gamma=0).admissible


def test_paper_rejects_bad_arguments():
    task = line_task({"a": [3], "b": [5]})
    with pytest.raises(ValueError):
        paper.build(task, d_min=np.zeros(7))
    with pytest.raises(ValueError):
        paper.build(task, gamma=-1)


def test_admissible_is_exact_on_a_line():
    # F a & F b with a at 3 and b at 5: from x, visit both; the bound sees the nearer first.
    task = line_task({"a": [3], "b": [5]})
    h = admissible.build(task)
    assert [h(x, 1) for x in range(6)] == [5.0, 4.0, 3.0, 2.0, 1.0, 0.0]  # saw a: go to b
    assert [h(x, 2) for x in range(6)] == [3.0, 2.0, 1.0, 0.0, 1.0, 2.0]  # saw b: go to a
    assert h(0, 0) == 5.0 and h(4, 3) == 0.0


def test_dense_letter_gets_no_distance_row():
    # "X a"-like: the empty letter (most nodes) moves the PA forward; its distance is taken as 0.
    def tables(letters):
        return make_tables(
            3,
            0,
            {2},
            letters,
            [
                (0, lambda L: not L, 1, 0),
                (0, lambda L: bool(L), 0, 0),
                (1, lambda L: "a" in L, 2, 0),
                (1, lambda L: "a" not in L, 1, 0),
                (2, lambda L: True, 2, 0),
            ],
        )

    task = line_task({"a": [5]}, tables=tables)
    h = admissible.build(task)
    assert h.extra["targets"] == 2 and h.extra["distance_arrays"] == 1  # the dense letter has no array
    # from q0 the empty letter leads to q1, and the empty node nearest to a is 1 away from it
    assert h(0, 0) == 1.0 and h(0, 1) == 5.0


def test_compiled_evaluation_matches_python():
    task = random_task(7)
    h = admissible.build(task)
    for x in range(task.ts.n_nodes):
        for q in range(task.n_states):
            assert evaluate(h.arrays(), x, q) == h(x, q)


@settings(max_examples=60, deadline=None)
@given(SEEDS)
def test_admissible_never_overestimates(seed):
    task = random_task(seed)
    h = admissible.build(task)
    for (x, q), truth in cost_to_go(task).items():
        assert h(x, q) <= truth + 1e-9, (x, q)
        if task.is_goal(q):
            assert h(x, q) == 0.0


@settings(max_examples=60, deadline=None)
@given(SEEDS)
def test_admissible_is_consistent(seed):
    task = random_task(seed)
    h = admissible.build(task)
    for x in range(task.ts.n_nodes):
        for q in np.flatnonzero(~task.tables.accepting):
            here = h(x, int(q))
            for x2, q2, cost, _, _ in task.successors(x, int(q)):
                there = h(x2, q2)
                assert here <= cost + there + 1e-9 or (math.isinf(here) and math.isinf(there))
