import numpy as np
import pytest
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from tlplan.env.dimacs import read_dimacs, write_dimacs
from tlplan.env.synthetic import road_network


def strongly_connected(ts) -> bool:
    adjacency = csr_matrix((ts.weights, ts.indices, ts.indptr), shape=(ts.n_nodes, ts.n_nodes))
    return connected_components(adjacency, directed=True, connection="strong")[0] == 1


@pytest.mark.parametrize(
    ("n", "m"), [(2, 2), (3, 4), (10, 19), (10, 24), (10, 26), (1000, 2993), (5000, 15000), (5001, 19000)]
)
def test_exact_counts_and_strong_connectivity(n, m):
    ts = road_network(n, m, seed=1)
    assert (ts.n_nodes, ts.n_arcs) == (n, m)
    assert strongly_connected(ts)
    assert np.all(ts.weights >= 1) and np.all(ts.weights == np.round(ts.weights))


def test_mostly_two_way_streets():
    ts = road_network(4000, 12000, seed=2)
    tails = np.repeat(np.arange(ts.n_nodes), np.diff(ts.indptr))
    arcs = set(zip(tails.tolist(), ts.indices.tolist()))
    one_way = sum((h, t) not in arcs for t, h in arcs)
    assert 0 < one_way < 0.15 * ts.n_arcs


def test_lengths_follow_coordinates():
    ts = road_network(900, 2700, seed=4)
    tails = np.repeat(np.arange(ts.n_nodes), np.diff(ts.indptr))
    euclid = np.linalg.norm(ts.pos[tails] - ts.pos[ts.indices], axis=1)
    assert np.all(np.abs(ts.weights - np.maximum(1, np.round(euclid))) < 1e-9)
    assert 60 < ts.weights.mean() < 140  # blocks of about 100 m


def test_deterministic_from_the_seed():
    a, b, c = road_network(800, 2300, seed=5), road_network(800, 2300, seed=5), road_network(800, 2300, seed=6)
    assert np.array_equal(a.indices, b.indices) and np.array_equal(a.pos, b.pos)
    assert not np.array_equal(a.pos, c.pos)


@pytest.mark.parametrize(("n", "m"), [(100, 150), (100, 1000), (1, 0)])
def test_impossible_sizes_are_refused(n, m):
    with pytest.raises(ValueError):
        road_network(n, m)


@pytest.mark.slow
def test_full_size_nyc_stand_in(tmp_path):
    ts = road_network(seed=0)
    assert (ts.n_nodes, ts.n_arcs) == (378_040, 1_131_664)
    assert strongly_connected(ts)
    write_dimacs(ts, tmp_path / "nyc.gr", tmp_path / "nyc.co")
    back = read_dimacs(tmp_path / "nyc.gr", tmp_path / "nyc.co")
    assert np.array_equal(back.indices, ts.indices)


def test_lattice_neighbourhood_is_within_the_radius():
    from tlplan.env.synthetic import lattice_neighbourhood

    ts = road_network(2500, 7000, seed=4)
    centre = 1275
    near = lattice_neighbourhood(2500, centre, 500.0)
    assert 40 < len(near) < 120 and centre in near
    assert np.all(np.linalg.norm(ts.pos[near] - ts.pos[centre], axis=1) <= 500.0)
    assert len(lattice_neighbourhood(2500, 0, 10.0)) == 0
