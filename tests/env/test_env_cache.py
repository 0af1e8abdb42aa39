import os
import stat

import numpy as np
import pytest

from tlplan.env.cache import GraphCache, default_cache_dir
from tlplan.env.grid import load_grid


@pytest.fixture
def ts():
    return load_grid({"size": [4, 5], "obstacles": [[1, 1]]})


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
    (tmp_path / "k.npz").write_bytes(b"not a zip file")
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
