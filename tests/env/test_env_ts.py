"""The transition system's own computations: the lower bound ``alpha`` on length per straight-line distance."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tlplan.env import ts as ts_module
from tlplan.env.ts import TransitionSystem, csr_from_arcs


def graph(pos, arcs) -> TransitionSystem:
    tails, heads, lengths = (np.array(c) for c in zip(*arcs))
    indptr, indices, weights = csr_from_arcs(len(pos), tails, heads, lengths.astype(float))
    return TransitionSystem(indptr, indices, weights, keys=list(range(len(pos))), pos=np.array(pos, dtype=float))


def test_alpha_is_the_least_ratio_less_a_margin_for_rounding():
    ts = graph([(0, 0), (3, 4), (3, 0)], [(0, 1, 10.0), (1, 2, 2.0), (2, 0, 6.0)])  # ratios 2, 0.5, 2
    assert ts.length_per_distance() == pytest.approx(0.5) and ts.length_per_distance() < 0.5


def test_arcs_between_equal_positions_say_nothing_and_zero_lengths_give_zero():
    assert graph([(0, 0), (0, 0), (1, 0)], [(0, 1, 0.0), (1, 2, 3.0)]).length_per_distance() == pytest.approx(3.0)
    assert graph([(0, 0), (0, 0)], [(0, 1, 5.0)]).length_per_distance() == 0.0
    assert graph([(0, 0), (1, 0)], [(0, 1, 0.0)]).length_per_distance() == 0.0


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(1, 50))
def test_alpha_bounds_every_shortest_path_and_does_not_depend_on_chunking(seed, chunk):
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra

    rng = np.random.default_rng(seed)
    n = 40
    pos = rng.uniform(0, 100, size=(n, 2)).round()
    tails, heads = rng.integers(n, size=150), rng.integers(n, size=150)
    straight = np.hypot(*(pos[tails] - pos[heads]).T)
    lengths = straight * rng.uniform(0.7, 3.0, size=150)
    ts = graph(pos, list(zip(tails, heads, lengths)))
    alpha = ts.length_per_distance()
    whole = ts_module._length_per_distance(ts.indptr, ts.indices, ts.weights, ts.pos)
    ts_module._RATIO_CHUNK, saved = chunk, ts_module._RATIO_CHUNK
    try:
        assert ts_module._length_per_distance(ts.indptr, ts.indices, ts.weights, ts.pos) == whole == alpha
    finally:
        ts_module._RATIO_CHUNK = saved
    d = dijkstra(csr_matrix((ts.weights, ts.indices, ts.indptr), shape=(n, n)))
    apart = np.hypot(pos[:, None, 0] - pos[None, :, 0], pos[:, None, 1] - pos[None, :, 1])
    assert np.all(alpha * apart[np.isfinite(d)] <= d[np.isfinite(d)])
