"""Distances: every backend gives the same numbers; the choice between them."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from search_problems import random_ts

from tlplan import jitcache
from tlplan.env import ts as ts_module
from tlplan.search import distances
from tlplan.search.distances import BACKENDS, arcs_graph, distances_to_sets, nearest_to_each


def test_zero_length_arcs_are_arcs():
    graph = arcs_graph(3, np.array([0, 1]), np.array([1, 2]), np.array([0.0, 1.0]))
    for how in BACKENDS:
        D = nearest_to_each(graph, [[0], [2], []], how)
        assert D.tolist() == [[0.0, 0.0, 1.0], [np.inf, np.inf, 0.0], [np.inf] * 3], how


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31 - 1), st.booleans())
def test_backends_agree_on_distances_to_sets(seed, numpy_reversal):
    rng = np.random.default_rng(seed)
    ts = random_ts(rng)
    sets = [rng.choice(ts.n_nodes, size=int(rng.integers(0, 4))) for _ in range(3)]
    limit = ts_module.NUMPY_REVERSE_MAX if numpy_reversal else -1  # ts.reversed() by numpy or by scipy
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(ts_module, "NUMPY_REVERSE_MAX", limit)
        results = [distances_to_sets(ts, sets, how) for how in BACKENDS]
    for D in results[1:]:
        np.testing.assert_allclose(D, results[0], rtol=1e-12)
    # distance *to* the set: brute force over the arcs, relaxed until nothing changes
    for i, nodes in enumerate(sets):
        dist = np.full(ts.n_nodes, np.inf)
        dist[nodes] = 0.0
        for _ in range(ts.n_nodes):
            for u in range(ts.n_nodes):
                heads, lengths = ts.neighbours(u)
                if len(heads):
                    dist[u] = min(dist[u], float(np.min(lengths + dist[heads])))
        np.testing.assert_allclose(results[0][i], dist, rtol=1e-12)


@pytest.mark.parametrize("cached, expected", [(True, "compiled"), (False, "scipy")])
def test_small_work_runs_in_python_large_on_compiled_code_or_scipy(monkeypatch, cached, expected):
    monkeypatch.setattr(jitcache, "is_cached", lambda part: cached)
    monkeypatch.delitem(sys.modules, "numba", raising=False)  # as in a fresh process (restored after)
    assert distances.backend(1000, distances.PYTHON_MAX_WORK // 1000) == "python"
    assert distances.backend(1000, distances.PYTHON_MAX_WORK // 1000 + 1) == "scipy"  # loading numba would not pay
    assert distances.backend(1000, distances.COMPILED_MIN_WORK // 1000) == expected
    monkeypatch.setitem(sys.modules, "numba", object())  # numba loaded already: no cost left to save
    assert distances.backend(1000, distances.PYTHON_MAX_WORK // 1000 + 1) == expected
    # a continental map's searches: worth compiling the Dijkstra, cached or not
    assert distances.backend(1000, distances.COMPILE_MIN_WORK // 1000) == "compiled"
