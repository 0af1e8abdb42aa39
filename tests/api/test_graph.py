"""tlplan.plan_on_graph on networkx and osmnx graphs, against networkx's own shortest paths."""

from __future__ import annotations

import math
from pathlib import Path

import networkx as nx
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import tlplan

ROOT = Path(__file__).resolve().parents[2]
OSM_FILE = ROOT.parent / "shared" / "data" / "osm" / "aguascalientes.osm.bz2"


def line_graph() -> nx.DiGraph:
    graph = nx.DiGraph()
    graph.add_weighted_edges_from([(0, 1, 2.0), (1, 2, 2.0), (0, 2, 5.0), (2, 3, 1.0)], weight="length")
    return graph


def test_a_task_on_a_small_digraph():
    plan = tlplan.plan_on_graph(line_graph(), "F (a & F b)", labels={"a": [1], "b": [3]}, start=0)
    assert plan.status == "optimal"
    assert plan.nodes == [0, 1, 2, 3] and plan.cost.total == 5.0
    assert plan.robot_word == [(), ("a",), (), ("b",)]
    assert tlplan.verify(None, plan)


def test_parallel_edges_count_by_the_shortest_and_tuple_ids_are_kept():
    graph = nx.MultiDiGraph()
    graph.add_edge((0, 0), (0, 1), length=7.0)
    graph.add_edge((0, 0), (0, 1), length=3.0)
    graph.add_edge((0, 1), (0, 0), length=3.0)
    plan = tlplan.plan_on_graph(graph, "F goal", labels={"goal": (0, 1)}, start=(0, 0))
    assert plan.nodes == [(0, 0), (0, 1)] and plan.cost.total == 3.0
    assert plan.to_dict()["trajectory"][1]["node"] == [0, 1]
    assert tlplan.Plan.from_dict(plan.to_dict()).nodes == plan.nodes


def test_labels_from_a_node_attribute_and_unit_lengths():
    graph = nx.path_graph(["s", "m", "t"])  # undirected: both directions
    graph.nodes["m"]["kind"] = "shop"
    graph.nodes["t"]["kind"] = {"home", "garden"}
    plan = tlplan.plan_on_graph(graph, "F (shop & F home)", labels="kind", start="s", weight=None)
    assert plan.nodes == ["s", "m", "t"] and plan.cost.travel == 2.0
    assert plan.robot_word[-1] == ("garden", "home")
    back = tlplan.plan_on_graph(graph, "F s", labels={"s": ["s"]}, start="t", weight=None)
    assert back.nodes == ["t", "m", "s"]


def test_relaxations_in_every_spelling():
    graph = line_graph()
    rules = ["c->b:4", {"from": "c", "to": "b", "cost": 4}]
    for rule in rules:
        plan = tlplan.plan_on_graph(graph, "F c", labels={"b": [3]}, start=0, relaxations=[rule], lam=0.5)
        assert plan.relaxations[0].rule == "c->b" and plan.cost.total == 5.0 + 0.5 * 4
    from tlplan.relax.wfse import parse_rule

    plan = tlplan.plan_on_graph(graph, "F c", labels={}, start=0, relaxations=[parse_rule("c->~:1")])
    assert plan.nodes == [0] and plan.cost.penalty == 1.0


def test_mistakes_are_errors_that_say_where():
    graph = line_graph()
    with pytest.raises(tlplan.ProblemError, match=r"^start: node 9 is not in the graph$"):
        tlplan.plan_on_graph(graph, "F a", labels={"a": [1]}, start=9)
    with pytest.raises(tlplan.ProblemError, match=r"^labels\.a\[1\]: node 'x' is not in the graph$"):
        tlplan.plan_on_graph(graph, "F a", labels={"a": [1, "x"]}, start=0)
    with pytest.raises(tlplan.ProblemError, match="formula"):
        tlplan.plan_on_graph(graph, "G a", labels={"a": [1]}, start=0)
    with pytest.raises(tlplan.ProblemError, match=r"relaxations\[0\]\.cost"):
        tlplan.plan_on_graph(
            graph, "F a", labels={"a": [1]}, start=0, relaxations=[{"from": "a", "to": "b", "cost": -1}]
        )
    with pytest.raises(tlplan.RelaxationError, match="bad relaxation rule"):
        tlplan.plan_on_graph(graph, "F a", labels={"a": [1]}, start=0, relaxations=["a=>b"])
    with pytest.raises(tlplan.EnvironmentLoadError, match="has no 'time' attribute"):
        tlplan.plan_on_graph(graph, "F a", labels={"a": [1]}, start=0, weight="time")
    with pytest.raises(tlplan.ProblemError, match="no node has the attribute 'colour'"):
        tlplan.plan_on_graph(graph, "F a", labels="colour", start=0)
    with pytest.raises(TypeError):
        tlplan.plan_on_graph({0: [1]}, "F a", labels={"a": [1]}, start=0)


def test_a_proposition_that_holds_nowhere_warns():
    with pytest.warns(tlplan.TaskWarning, match="'b' is not a label"):
        plan = tlplan.plan_on_graph(line_graph(), "F a & F b", labels={"a": [1]}, start=0)
    assert plan.status == "infeasible"
    with pytest.warns(tlplan.TaskWarning, match=r"^labels\.z: proposition 'z' is not used"):
        tlplan.plan_on_graph(line_graph(), "F a", labels={"a": [1], "z": [2]}, start=0)


@st.composite
def weighted_digraphs(draw):
    n = draw(st.integers(2, 9))
    edges = draw(
        st.lists(
            st.tuples(st.integers(0, n - 1), st.integers(0, n - 1), st.integers(0, 20)),
            min_size=1,
            max_size=3 * n,
        )
    )
    graph = nx.MultiDiGraph()
    graph.add_nodes_from(range(n))
    for u, v, w in edges:
        graph.add_edge(u, v, length=float(w))
    targets = draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=3, unique=True))
    return graph, targets, draw(st.integers(0, n - 1))


@pytest.mark.filterwarnings("ignore::tlplan.TaskWarning")
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(case=weighted_digraphs(), engine=st.sampled_from(["kernel", "reference"]))
def test_reaching_a_label_costs_the_networkx_shortest_path(case, engine):
    graph, targets, start = case
    lengths = nx.single_source_dijkstra_path_length(graph, start, weight="length")
    best = min((lengths[t] for t in targets if t in lengths), default=math.inf)
    plan = tlplan.plan_on_graph(graph, "F goal", labels={"goal": targets}, start=start, engine=engine)
    if math.isinf(best):
        assert plan.status == "infeasible"
    else:
        assert plan.status == "optimal" and plan.cost.total == pytest.approx(best)
        assert plan.nodes[0] == start and plan.nodes[-1] in targets


@pytest.fixture(scope="module")
def aguascalientes():
    if not OSM_FILE.exists():
        pytest.skip(f"{OSM_FILE} is not available")
    ox = pytest.importorskip("osmnx")
    return ox.graph_from_xml(OSM_FILE)


def test_an_osmnx_graph_as_it_comes(aguascalientes):
    graph = aguascalientes
    nodes = sorted(max(nx.strongly_connected_components(graph), key=len))
    start, shop, home = nodes[0], nodes[len(nodes) // 2], nodes[-1]
    plan = tlplan.plan_on_graph(graph, "F (a & F b)", labels={"a": [shop], "b": [home]}, start=start)
    expected = nx.shortest_path_length(graph, start, shop, weight="length") + nx.shortest_path_length(
        graph, shop, home, weight="length"
    )
    assert plan.status == "optimal" and plan.cost.total == pytest.approx(expected)
    assert plan.nodes[0] == start and plan.nodes[-1] == home
    assert plan.positions[0] == (graph.nodes[start]["y"], graph.nodes[start]["x"])
    collection = plan.to_geojson()
    assert collection["features"][0]["geometry"]["coordinates"][0] == [graph.nodes[start]["x"], graph.nodes[start]["y"]]
    assert tlplan.verify(None, plan)


def test_labels_from_osm_node_tags(aguascalientes):
    graph = aguascalientes
    signals = [n for n, kind in graph.nodes(data="highway") if kind == "traffic_signals"]
    if not signals:
        pytest.skip("no traffic signals in this extract")
    start = next(n for n in graph.nodes if n not in signals)
    plan = tlplan.plan_on_graph(graph, "F traffic_signals", labels="highway", start=start)
    lengths = nx.single_source_dijkstra_path_length(graph, start, weight="length")
    assert plan.cost.total == pytest.approx(min(lengths.get(n, math.inf) for n in signals))
