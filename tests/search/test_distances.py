"""Distances: every backend gives the same numbers; the choice between them."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from search_problems import random_ts

from tlplan.search import distances, jitcache
from tlplan.search.distances import BACKENDS, Graph, arcs_graph, nearest_to_each, ts_graph


def test_zero_length_arcs_are_arcs():
    graph = arcs_graph(3, np.array([0, 1]), np.array([1, 2]), np.array([0.0, 1.0]))
    for how in BACKENDS:
        D = nearest_to_each(graph, [[0], [2], []], how)
        assert D.tolist() == [[0.0, 0.0, 1.0], [np.inf, np.inf, 0.0], [np.inf] * 3], how
        D = nearest_to_each(graph, [[2]], how, reverse=True)
        assert D.tolist() == [[1.0, 1.0, 0.0]], how


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31 - 1), st.booleans())
def test_backends_agree(seed, reverse):
    rng = np.random.default_rng(seed)
    graph = ts_graph(random_ts(rng))
    sets = [rng.choice(graph.n_nodes, size=int(rng.integers(0, 4))) for _ in range(3)]
    results = [nearest_to_each(graph, sets, how, reverse) for how in BACKENDS]
    for D in results[1:]:
        np.testing.assert_allclose(D, results[0], rtol=1e-12)


def test_reversed_turns_every_arc_round():
    graph = arcs_graph(3, np.array([0, 0, 2]), np.array([1, 2, 1]), np.array([1.0, 2.0, 3.0]))
    back = graph.reversed()
    arcs = {(int(u), int(v), float(w)) for u in range(3) for v, w in zip(*_arcs(back, u))}
    assert arcs == {(1, 0, 1.0), (2, 0, 2.0), (1, 2, 3.0)}


def _arcs(graph: Graph, u: int):
    lo, hi = graph.indptr[u], graph.indptr[u + 1]
    return graph.indices[lo:hi], graph.weights[lo:hi]


@pytest.mark.parametrize("cached, expected", [(True, "compiled"), (False, "scipy")])
def test_small_work_runs_in_python_large_on_compiled_code_or_scipy(monkeypatch, cached, expected):
    monkeypatch.setattr(jitcache, "is_cached", lambda part: cached)
    monkeypatch.delitem(sys.modules, "numba", raising=False)  # as in a fresh process (restored after)
    assert distances.backend(1000, distances.PYTHON_MAX_WORK // 1000) == "python"
    assert distances.backend(1000, distances.PYTHON_MAX_WORK // 1000 + 1) == "scipy"  # loading numba would not pay
    assert distances.backend(1000, distances.COMPILED_MIN_WORK // 1000) == expected
    monkeypatch.setitem(sys.modules, "numba", object())  # numba loaded already: no cost left to save
    assert distances.backend(1000, distances.PYTHON_MAX_WORK // 1000 + 1) == expected
