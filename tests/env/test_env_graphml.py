import networkx as nx
import numpy as np
import osmnx
import pytest
from env_support import arc_set, load_mapping, osm_file

from tlplan.env.graphml import read_graphml
from tlplan.errors import EnvironmentLoadError, ProblemError


def write(tmp_path, graph, name="g.graphml"):
    nx.write_graphml(graph, tmp_path / name)
    return tmp_path / name


def test_multi_edges_keep_the_shortest_and_ids_become_ints(tmp_path):
    graph = nx.MultiDiGraph()
    graph.add_edge(10, 20, cost=4.0)
    graph.add_edge(10, 20, cost=2.0)
    graph.add_edge(20, 30, cost=1.0)
    ts = read_graphml(write(tmp_path, graph), weight="cost")
    assert ts.keys == [10, 20, 30] and ts.kind == "graphml"
    assert arc_set(ts) == {(10, 20, 2.0), (20, 30, 1.0)}
    assert not ts.pos.any()


def test_undirected_graph_gets_both_directions_and_string_ids_stay(tmp_path):
    graph = nx.Graph()
    graph.add_node("a", x=9.5, y=47.1)
    graph.add_node("b", x=9.6, y=47.2)
    graph.add_edge("a", "b", length=3)
    ts = load_mapping({"graphml": {"file": str(write(tmp_path, graph))}, "start": "b"}, tmp_path, tmp_path)
    assert arc_set(ts) == {("a", "b", 3.0), ("b", "a", 3.0)}
    assert ts.pos.tolist() == [[47.1, 9.5], [47.2, 9.6]] and ts.keys[ts.start] == "b"


def test_osmnx_graphml_round_trip(tmp_path):
    graph = osmnx.graph_from_xml(osm_file("west-oakland.osm.bz2"))
    osmnx.save_graphml(graph, tmp_path / "wo.graphml")
    ts = read_graphml(tmp_path / "wo.graphml")
    assert ts.meta["crs"] == "EPSG:4326" and set(ts.keys) == set(graph.nodes)
    node = next(iter(graph.nodes))
    assert ts.pos[ts.index_of(node)].tolist() == [graph.nodes[node]["y"], graph.nodes[node]["x"]]
    # osmnx's edge geometry (WKT in the file) and lengths come along.
    u, v, data = next((u, v, d) for u, v, d in graph.edges(data=True) if "geometry" in d and u != v)
    i, j = ts.index_of(u), ts.index_of(v)
    if ts.weights[ts.arc_index(i, j)] == min(d["length"] for d in graph[u][v].values()):
        assert np.allclose(ts.path_points([i, j]), np.array(data["geometry"].coords)[:, ::-1])
    assert np.array_equal(ts.arc_length_m, ts.weights) and ts.geometry_points is not None
    spec = {
        "graphml": {"file": "wo.graphml"},
        "start": {"point": [37.81, -122.29]},
        "labels": {"s": [{"tags": {"highway": "traffic_signals"}}]},
    }
    assert len(load_mapping(spec, tmp_path, tmp_path).labels["s"]) > 0


@pytest.mark.parametrize(
    ("attrs", "message"),
    [({}, "has no 'length' attribute"), ({"length": -1.0}, "finite and >= 0"), ({"length": "far"}, "non-numeric")],
)
def test_bad_weights(tmp_path, attrs, message):
    graph = nx.DiGraph()
    graph.add_edge(1, 2, **attrs)
    with pytest.raises(EnvironmentLoadError, match=message):
        read_graphml(write(tmp_path, graph))


def test_corrupt_file_and_bad_weight_option(tmp_path):
    (tmp_path / "bad.graphml").write_text("<graphml><graph")
    with pytest.raises(EnvironmentLoadError, match="bad.graphml: not a readable GraphML file"):
        read_graphml(tmp_path / "bad.graphml")
    with pytest.raises(ProblemError) as info:
        load_mapping({"graphml": {"file": "bad.graphml", "weight": 3}, "start": 1}, tmp_path, tmp_path)
    assert info.value.path == ("environment", "graphml", "weight")
