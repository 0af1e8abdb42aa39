import shutil

import networkx as nx
import numpy as np
import osmium
import osmnx
import pytest
import requests
from env_support import arc_set, count_calls, load_mapping, osm_file
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from tlplan.env import load_environment, osm
from tlplan.env.osm import network_conditions, read_osm
from tlplan.errors import EnvironmentLoadError, ProblemError
from tlplan.specs import EnvironmentSpec, OsmSpec


def strongly_connected(ts) -> bool:
    adjacency = csr_matrix((ts.weights + 1, ts.indices, ts.indptr), shape=(ts.n_nodes, ts.n_nodes))
    return connected_components(adjacency, directed=True, connection="strong")[0] == 1


@pytest.mark.parametrize("network_type", ["drive", "walk"])
def test_xml_and_pbf_give_the_same_graph(network_type):
    from_xml = read_osm(osm_file("aguascalientes.osm.bz2"), network_type)
    from_pbf = read_osm(osm_file("aguascalientes.osm.pbf"), network_type)
    assert from_xml.n_nodes > 500
    assert arc_set(from_xml) == arc_set(from_pbf)
    assert np.array_equal(from_xml.pos, from_pbf.pos)


def _osmnx_drive_core(file):
    """osmnx's graph of the file's drive ways: largest strongly connected component, simplified."""
    ways = set(_drive_way_ids(file))
    graph = osmnx.graph_from_xml(file, simplify=False, retain_all=True)
    graph.remove_edges_from([(u, v, k) for u, v, k, d in graph.edges(keys=True, data=True) if d["osmid"] not in ways])
    graph.remove_nodes_from([n for n in list(graph) if graph.degree(n) == 0])
    return osmnx.simplify_graph(osmnx.truncate.largest_component(graph, strongly=True))


def test_graph_is_the_strong_core_of_osmnx_graph():
    """Same nodes and shortest arcs as osmnx: its graph of the filtered ways, largest SCC, simplified."""
    file = osm_file("aguascalientes.osm.bz2")
    graph = _osmnx_drive_core(file)
    expected = {}
    for u, v, d in graph.edges(data=True):
        if u != v:
            expected[(u, v)] = min(expected.get((u, v), np.inf), d["length"])
    ts = read_osm(file, "drive")
    assert set(ts.keys) == set(graph.nodes)
    assert {(u, v): pytest.approx(w) for u, v, w in arc_set(ts)} == expected


def test_arcs_keep_the_street_geometry_and_travel_times_of_osmnx():
    """Each arc's points are osmnx's edge geometry; its travel time osmnx's add_edge_speeds/travel_times."""
    file = osm_file("aguascalientes.osm.bz2")
    graph = _osmnx_drive_core(file)
    osmnx.add_edge_travel_times(osmnx.add_edge_speeds(graph))
    ts = read_osm(file, "drive")
    assert ts.meta["weight"] == "length" and np.array_equal(ts.arc_length_m, ts.weights)
    checked = timed = 0
    for i in range(ts.n_nodes):
        for j in ts.indices[ts.indptr[i] : ts.indptr[i + 1]].tolist():
            e = ts.arc_index(i, j)
            u, v = ts.keys[i], ts.keys[j]
            data = min(graph[u][v].values(), key=lambda d: d["length"])
            points = ts.path_points([i, j])
            expected = np.array(data["geometry"].coords)[:, ::-1] if "geometry" in data else ts.pos[[i, j]]
            assert np.allclose(points, expected, atol=1e-7)
            checked += len(points) > 2
            if isinstance(data["highway"], str):  # osmnx takes a list's first value, in set order
                assert ts.arc_time_s[e] == pytest.approx(data["travel_time"])
                timed += 1
    assert checked > 50 and timed > 0.8 * ts.n_arcs


def test_travel_time_weights_and_speed_overrides(tmp_path):
    spec = {"file": str(osm_file("aguascalientes.osm.pbf")), "weight": "travel_time"}
    fastest = load_mapping({"osm": spec, "start": {"point": [21.88, -102.29]}}, tmp_path, tmp_path)
    assert fastest.meta["weight"] == "travel_time" and np.array_equal(fastest.weights, fastest.arc_time_s)
    speed_kph = fastest.arc_length_m / fastest.arc_time_s * 3.6
    assert np.all((5 < speed_kph) & (speed_kph < 130))
    slow = {**spec, "speeds": {"residential": 5.0}, "fallback_speed": 7.0}
    slowed = load_mapping({"osm": slow, "start": {"point": [21.88, -102.29]}}, tmp_path, tmp_path)
    assert slowed.arc_time_s.sum() > fastest.arc_time_s.sum()
    with pytest.raises(ProblemError, match="speed in km/h > 0"):
        load_mapping({"osm": {**spec, "speeds": {"residential": 0}}, "start": 1}, tmp_path, tmp_path)
    with pytest.raises(ProblemError, match="expected one of 'length', 'travel_time', got 'time'"):
        load_mapping({"osm": {**spec, "weight": "time"}, "start": 1}, tmp_path, tmp_path)


def _drive_way_ids(file):
    conditions = network_conditions("drive")
    for way in osmium.FileProcessor(str(file)).with_filter(osmium.filter.EntityFilter(osmium.osm.WAY)):
        if "highway" in way.tags and all(osm._holds(c, way.tags) for c in conditions):
            yield way.id


def test_osm_ts_fields():
    ts = read_osm(osm_file("west-oakland.osm.bz2"), "drive")
    assert ts.kind == "osm" and ts.meta["crs"] == "EPSG:4326" and ts.meta["network_type"] == "drive"
    assert all(isinstance(k, (int, np.integer)) for k in ts.keys)
    assert np.all((37.7 < ts.pos[:, 0]) & (ts.pos[:, 0] < 37.9) & (-122.4 < ts.pos[:, 1]) & (ts.pos[:, 1] < -122.2))
    assert strongly_connected(ts) and np.all(ts.weights > 0)


def test_walk_network_is_bidirectional_and_drive_has_one_ways():
    walk = read_osm(osm_file("aguascalientes.osm.pbf"), "walk")
    arcs = {(t, h) for t, h, _ in arc_set(walk)}
    assert arcs == {(h, t) for t, h in arcs}
    drive = {(t, h) for t, h, _ in arc_set(read_osm(osm_file("aguascalientes.osm.pbf"), "drive"))}
    assert drive != {(h, t) for t, h in drive}


def test_network_filter_is_osmnx_overpass_filter():
    drive = network_conditions("drive")
    assert ("highway", None, None) in drive and ("access", "!~", "private") in drive
    walk = network_conditions("walk")
    assert not all(osm._holds(c, {"highway": "motorway"}) for c in walk)  # "motor" matches as a substring
    assert all(osm._holds(c, {"highway": "residential"}) for c in walk)
    assert not all(osm._holds(c, {"highway": "residential", "access": "private"}) for c in drive)


def test_clipped_extract_is_refused():
    with pytest.raises(EnvironmentLoadError, match="clipped"):
        read_osm(osm_file("helsinki.osm.pbf"))


@pytest.mark.parametrize(
    ("name", "content"),
    [("trunc.osm.bz2", "truncated"), ("garbage.osm.pbf", b"\x00garbage" * 50), ("garbage.osm", b"<osm><node")],
)
def test_corrupt_files(tmp_path, name, content):
    if content == "truncated":
        content = osm_file("aguascalientes.osm.bz2").read_bytes()[:20000]
    (tmp_path / name).write_bytes(content)
    with pytest.raises(EnvironmentLoadError, match=name):
        read_osm(tmp_path / name)


def test_missing_file_and_bad_options(tmp_path):
    with pytest.raises(EnvironmentLoadError, match="none.osm.pbf: no such file"):
        load_environment(EnvironmentSpec(map=OsmSpec(file=tmp_path / "none.osm.pbf"), start=1), tmp_path)
    with pytest.raises(ProblemError, match="place must be a place name") as info:
        load_mapping({"osm": {"place": "  "}, "start": 1}, tmp_path, tmp_path)
    assert info.value.path == ("environment", "osm", "place")
    with pytest.raises(ProblemError) as info:
        load_mapping({"osm": {"file": "x.osm", "network_type": "boat"}, "start": 1}, tmp_path, tmp_path)
    assert info.value.path == ("environment", "osm", "network_type")
    with pytest.raises(ProblemError, match="exactly one of the keys file, place"):
        load_mapping({"osm": {"network_type": "walk"}, "start": 1}, tmp_path, tmp_path)


def test_cache_hit_skips_the_reader(tmp_path, monkeypatch):
    calls = count_calls(monkeypatch, osm, "read_osm")
    shutil.copy(
        osm_file("west-oakland.osm.bz2"), tmp_path / "wo.osm.bz2"
    )  # a temporary copy, to test keying by content
    spec = {"osm": {"file": str(osm_file("west-oakland.osm.bz2"))}, "start": {"point": [37.81, -122.29]}}
    first = load_mapping(spec, tmp_path, tmp_path / "cache")
    copy = load_mapping(spec | {"osm": {"file": "wo.osm.bz2"}}, tmp_path, tmp_path / "cache")
    assert len(calls) == 1 and np.array_equal(copy.keys, first.keys)
    assert copy.meta["source"] == str(tmp_path / "wo.osm.bz2")
    load_mapping(spec | {"osm": {"file": "wo.osm.bz2", "network_type": "walk"}}, tmp_path, tmp_path / "cache")
    assert len(calls) == 2


def test_offline_place_fails_fast_with_a_clear_message(tmp_path, monkeypatch):
    seen = {}

    def offline(place, **kwargs):
        seen.update(
            timeout=osmnx.settings.requests_timeout, folder=osmnx.settings.cache_folder, cache=osmnx.settings.use_cache
        )
        raise requests.ConnectionError("no route to host")

    monkeypatch.setattr(osmnx, "graph_from_place", offline)
    before = osmnx.settings.requests_timeout
    with pytest.raises(
        EnvironmentLoadError,
        match=r"could not reach OpenStreetMap to download 'Vaduz, Liechtenstein' \(offline\?\); use `file:`",
    ):
        load_mapping({"osm": {"place": "Vaduz, Liechtenstein"}, "start": 1}, tmp_path, tmp_path / "cache")
    assert seen == {"timeout": osm.REQUEST_TIMEOUT, "folder": str(tmp_path / "cache" / "osmnx"), "cache": True}
    assert osmnx.settings.requests_timeout == before


def test_place_graph_keeps_its_strong_core(tmp_path, monkeypatch):
    graph = nx.MultiDiGraph(crs="epsg:4326")
    for node, (lat, lon) in {1: (47.0, 9.5), 2: (47.001, 9.5), 3: (47.002, 9.5), 4: (47.003, 9.5)}.items():
        graph.add_node(node, y=lat, x=lon)
    graph.add_edges_from(
        [
            (1, 2, {"length": 111.0}),
            (2, 1, {"length": 111.0}),
            (2, 3, {"length": 5.0}),
            (3, 2, {"length": 5.0}),
            (3, 4, {"length": 1.0}),
        ]
    )
    monkeypatch.setattr(osmnx, "graph_from_place", lambda place, **kw: graph)
    ts = load_mapping({"osm": {"place": "Somewhere"}, "start": {"point": [47.0, 9.5]}}, tmp_path, tmp_path)
    assert ts.kind == "osm" and list(ts.keys) == [1, 2, 3] and ts.keys[ts.start] == 1
    assert ts.pos[0].tolist() == [47.0, 9.5]


def test_place_graph_keeps_osmnx_geometry_and_travel_times(tmp_path, monkeypatch):
    from shapely import LineString

    graph = nx.MultiDiGraph(crs="epsg:4326")
    for node, (lat, lon) in {1: (47.0, 9.5), 2: (47.001, 9.5)}.items():
        graph.add_node(node, y=lat, x=lon)
    bend = LineString([(9.5, 47.0), (9.5005, 47.0005), (9.5, 47.001)])
    street = {"length": 150.0, "highway": "residential", "maxspeed": "30"}
    graph.add_edge(1, 2, geometry=bend, **street)
    graph.add_edge(2, 1, geometry=LineString(bend.coords[::-1]), **street)
    monkeypatch.setattr(osmnx, "graph_from_place", lambda place, **kw: graph)
    spec = {"osm": {"place": "Somewhere", "weight": "travel_time"}, "start": 1}
    ts = load_mapping(spec, tmp_path, tmp_path)
    assert ts.arc_time_s.tolist() == [pytest.approx(150 / (30 / 3.6))] * 2 and np.array_equal(ts.weights, ts.arc_time_s)
    assert ts.path_points([0, 1]).tolist() == [[47.0, 9.5], [47.0005, 9.5005], [47.001, 9.5]]
    assert ts.path_points([1, 0]).tolist() == [[47.001, 9.5], [47.0005, 9.5005], [47.0, 9.5]]


def test_unknown_place(tmp_path, monkeypatch):
    def nowhere(place, **kwargs):
        raise osmnx._errors.InsufficientResponseError("Nominatim could not geocode query")

    monkeypatch.setattr(osmnx, "graph_from_place", nowhere)
    with pytest.raises(EnvironmentLoadError, match="no usable 'walk' network for 'Atlantis'"):
        load_mapping({"osm": {"place": "Atlantis", "network_type": "walk"}, "start": 1}, tmp_path, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["liechtenstein.osm.pbf", "liechtenstein.osm.bz2"])
def test_liechtenstein_loads_and_then_comes_from_the_cache(tmp_path, name, liechtenstein, monkeypatch):
    spec = {"osm": {"file": str(osm_file(name))}, "start": {"point": [47.141, 9.521]}}
    calls = count_calls(monkeypatch, osm, "read_osm")
    ts = load_mapping(spec, tmp_path, tmp_path)
    again = load_mapping(spec, tmp_path, tmp_path)
    assert len(calls) == 1  # the second load comes from the cache
    assert arc_set(ts) == arc_set(again) == arc_set(liechtenstein)
    assert strongly_connected(ts)
