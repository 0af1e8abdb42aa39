import os
import stat

import numpy as np
import pytest

from tlplan.env.cache import GraphCache, default_cache_dir
from tlplan.env.grid import load_grid
from tlplan.specs import GridSpec


@pytest.fixture
def ts():
    return load_grid(GridSpec(size=(4, 5), obstacles=((1, 1),)))


def test_default_directory_follows_xdg(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert default_cache_dir() == tmp_path / "tlplan"
    monkeypatch.delenv("XDG_CACHE_HOME")
    assert default_cache_dir().parts[-2:] == (".cache", "tlplan")


def test_key_depends_on_content_and_options(tmp_path):
    cache = GraphCache(tmp_path)
    (tmp_path / "a").write_text("one")
    (tmp_path / "b").write_text("one")
    assert cache.key("osm", [tmp_path / "a"], network_type="drive") == cache.key(
        "osm", [tmp_path / "b"], network_type="drive"
    )
    assert cache.key("osm", [tmp_path / "a"], network_type="drive") != cache.key(
        "osm", [tmp_path / "a"], network_type="walk"
    )
    (tmp_path / "b").write_text("two")
    assert cache.key("osm", [tmp_path / "a"]) != cache.key("osm", [tmp_path / "b"])


def test_round_trip_builds_once(tmp_path, ts):
    cache = GraphCache(tmp_path)
    builds = []
    first = cache.transition_system("k", lambda: builds.append(1) or ts)
    second = cache.transition_system("k", lambda: builds.append(1) or ts)
    assert builds == [1] and first is ts
    assert second.keys == [list(k) for k in ts.keys]  # tuples come back as lists: grids are never cached
    assert np.array_equal(second.indptr, ts.indptr) and second.meta["shape"] == [4, 5]
    assert not list(tmp_path.glob("*.tmp"))


def test_corrupt_entry_is_rebuilt(tmp_path, ts):
    cache = GraphCache(tmp_path)
    (tmp_path / "k").mkdir()
    (tmp_path / "k" / "meta.json").write_text("not json")
    builds = []
    cache.transition_system("k", lambda: builds.append(1) or ts)
    assert builds == [1]
    assert cache.load("k") is not None


def test_inconsistent_entry_is_rebuilt(tmp_path, ts):
    cache = GraphCache(tmp_path)
    cache.store(
        "k", {"indptr": np.array([0, 5]), "indices": np.array([1]), "weights": np.array([1.0]), "keys": np.array([1])}
    )
    builds = []
    cache.transition_system("k", lambda: builds.append(1) or ts)
    assert builds == [1]


@pytest.mark.skipif(os.geteuid() == 0, reason="root can write anywhere")
def test_read_only_directory_means_no_caching(tmp_path, ts):
    tmp_path.chmod(stat.S_IRUSR | stat.S_IXUSR)
    try:
        GraphCache(tmp_path / "sub").transition_system("k", lambda: ts)
        cache = GraphCache(tmp_path)
        cache.store("k", {"a": np.zeros(1)})
        assert cache.load("k") is None
    finally:
        tmp_path.chmod(stat.S_IRWXU)


def test_unwritable_directory_means_no_caching(tmp_path, ts):
    (tmp_path / "file").write_text("")
    cache = GraphCache(tmp_path / "file" / "sub")  # a path below a file can never be created
    assert cache.transition_system("k", lambda: ts) is ts
    assert cache.load("k") is None


def test_street_geometry_round_trips_and_old_entries_rebuild(tmp_path):
    from env_support import osm_file

    from tlplan.env import cache as cache_module
    from tlplan.env.osm import read_osm
    from tlplan.env.ts import ARC_FIELDS

    ts = read_osm(osm_file("west-oakland.osm.bz2"))
    cache = GraphCache(tmp_path)
    cache.transition_system("k", lambda: ts)
    again = cache.transition_system("k", lambda: pytest.fail("rebuilt a good entry"))
    for name in ARC_FIELDS:
        assert np.array_equal(getattr(again, name), getattr(ts, name)), name
    assert np.array_equal(again.path_points([0, int(ts.indices[0])]), ts.path_points([0, int(ts.indices[0])]))
    # Offsets that do not end where the points do make the entry unusable.
    arrays = cache.load("k")
    arrays["geometry_indptr"] = arrays["geometry_indptr"][:-1]
    cache.store("k", arrays)
    builds = []
    cache.transition_system("k", lambda: builds.append(1) or ts)
    assert builds == [1]
    # A format without geometry is another key: old entries are never read as new ones.
    old_key = cache.key("osm", [osm_file("west-oakland.osm.bz2")])
    cache_module.FORMAT_VERSION -= 1
    try:
        assert cache.key("osm", [osm_file("west-oakland.osm.bz2")]) != old_key
    finally:
        cache_module.FORMAT_VERSION += 1


def test_entries_open_memory_mapped_with_the_reversed_graph(tmp_path):
    from tlplan.env.synthetic import road_network

    ts = road_network(200, 560, seed=2)
    cache = GraphCache(tmp_path)
    cache.transition_system("k", lambda: ts)
    back = cache.transition_system("k", lambda: pytest.fail("rebuilt"))
    assert isinstance(back.indices, np.memmap) and back.indices.dtype == np.int32
    assert isinstance(back.keys, np.ndarray) and back.index_of(17) == 16
    assert (tmp_path / "k" / "meta.json").exists() and (tmp_path / "k" / "indices.npy").exists()
    for forward, reverse in zip(ts.reversed(), back.reversed()):
        assert np.array_equal(forward, reverse)
    # the reverse of the reverse is the graph itself
    tails = np.repeat(np.arange(ts.n_nodes), np.diff(ts.indptr))
    rev_indptr, rev_indices, rev_weights = back.reversed()
    rev_tails = np.repeat(np.arange(ts.n_nodes), np.diff(rev_indptr))
    assert sorted(zip(tails, ts.indices, ts.weights)) == sorted(zip(rev_indices, rev_tails, rev_weights))


def test_the_least_length_per_distance_is_stored_with_the_map(tmp_path):
    from tlplan.env.synthetic import road_network

    ts = road_network(300, 800, seed=4)
    alpha = ts.length_per_distance()
    cache = GraphCache(tmp_path)
    cache.transition_system("k", lambda: ts)
    back = cache.transition_system("k", lambda: pytest.fail("rebuilt"))
    assert back.meta["_length_per_distance"] == alpha  # read, not computed again
    assert back.length_per_distance() == alpha and 0.9 < alpha <= 1.0  # lengths: rounded straight lines


def test_file_digests_are_remembered_until_the_file_changes(tmp_path, monkeypatch):
    from tlplan.env import cache as cache_module

    (tmp_path / "map").write_text("one")
    cache = GraphCache(tmp_path / "cache")
    hashed = []
    real = cache_module.file_digest
    monkeypatch.setattr(cache_module, "file_digest", lambda f: hashed.append(f) or real(f))
    first = cache.key("dimacs", [tmp_path / "map"])
    assert cache.key("dimacs", [tmp_path / "map"]) == first and len(hashed) == 1
    (tmp_path / "map").write_text("two!")
    assert cache.key("dimacs", [tmp_path / "map"]) != first and len(hashed) == 2


def test_array_keys_are_found_by_binary_search():
    from tlplan.env.ts import TransitionSystem

    ts = TransitionSystem(
        np.zeros(4, dtype=np.int64), np.zeros(0, dtype=np.int32), np.zeros(0), np.array([30, 10, 20]), np.zeros((3, 2))
    )
    assert [ts.index_of(k) for k in (10, 20, 30)] == [1, 2, 0]
    for missing in (15, 40, "10", True):
        with pytest.raises(KeyError):
            ts.index_of(missing)
