import numpy as np
import pytest
from env_support import count_calls, load_mapping

from tlplan.env import dimacs, load_environment
from tlplan.env.dimacs import read_dimacs, write_dimacs
from tlplan.env.synthetic import road_network
from tlplan.errors import EnvironmentLoadError, ProblemError
from tlplan.specs import DimacsSpec, EnvironmentSpec

GR = """c a tiny graph
p sp 4 6
a 1 2 5
a 2 1 5
a 2 3 2.5
a 3 4 1
a 4 1 7
a 2 3 9
"""
CO = """p aux sp co 4
v 3 30 -3
v 1 10 -1
v 2 20 -2
v 4 40 -4
"""


@pytest.fixture
def tiny(tmp_path):
    (tmp_path / "g.gr").write_text(GR)
    (tmp_path / "g.co").write_text(CO)
    return tmp_path


def test_reads_arcs_keeping_the_shortest_parallel_arc(tiny):
    ts = read_dimacs(tiny / "g.gr", tiny / "g.co")
    assert ts.kind == "dimacs" and ts.keys.tolist() == [1, 2, 3, 4] and ts.keys.dtype == np.int32
    heads, lengths = ts.neighbours(1)
    assert heads.tolist() == [0, 2] and lengths.tolist() == [5.0, 2.5]
    assert ts.pos.tolist() == [[10, -1], [20, -2], [30, -3], [40, -4]]


def test_without_coordinates_positions_are_zero(tiny):
    assert not read_dimacs(tiny / "g.gr").pos.any()


def test_load_environment_with_ids_and_relative_paths(tiny):
    spec = {"dimacs": {"graph": "g.gr", "coordinates": "g.co"}, "labels": {"a": [3, "4"]}, "start": 2}
    ts = load_mapping(spec, tiny, tiny / "cache")
    assert ts.start == 1 and ts.labels["a"].tolist() == [2, 3]
    assert ts.meta["source"] == str(tiny / "g.gr")


def test_unknown_node_id_is_a_problem_error(tiny):
    spec = {"dimacs": {"graph": "g.gr"}, "labels": {"a": [3, 99]}, "start": 1}
    with pytest.raises(ProblemError, match="node 99 is not in the graph") as info:
        load_mapping(spec, tiny, tiny / "cache")
    assert info.value.path == ("environment", "labels", "a", 1)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a 1 2 3\n", "no problem line"),
        (GR.replace("a 4 1 7\n", ""), "declares 6 arcs, the file has 5"),
        (GR.replace("a 3 4 1", "a 3 5 1"), "node ids must be integers in 1..4"),
        (GR.replace("a 3 4 1", "a 3 4 -1"), ">= 0"),
        (GR.replace("a 3 4 1", "a 3 four 1"), "malformed line"),
    ],
)
def test_corrupt_graph_files(tmp_path, text, message):
    (tmp_path / "bad.gr").write_text(text)
    with pytest.raises(EnvironmentLoadError, match=message) as info:
        read_dimacs(tmp_path / "bad.gr")
    assert str(tmp_path / "bad.gr") in str(info.value)


def test_corrupt_coordinates(tiny):
    (tiny / "bad.co").write_text(CO.replace("v 4 40 -4\n", "v 1 40 -4\n"))
    with pytest.raises(EnvironmentLoadError, match="one 'v' line"):
        read_dimacs(tiny / "g.gr", tiny / "bad.co")


def test_missing_file(tmp_path):
    """The problem layer checks its files exist; the loader checks again when it opens them."""
    spec = EnvironmentSpec(map=DimacsSpec(graph=tmp_path / "nope.gr"), start=1)
    with pytest.raises(EnvironmentLoadError, match="nope.gr: no such file"):
        load_environment(spec, tmp_path)


def test_write_then_read_round_trips(tmp_path):
    ts = road_network(500, 1400, seed=3)
    write_dimacs(ts, tmp_path / "r.gr", tmp_path / "r.co", comment="synthetic\nseed 3")
    back = read_dimacs(tmp_path / "r.gr", tmp_path / "r.co")
    assert (tmp_path / "r.gr").read_text().startswith("c synthetic\nc seed 3\np sp 500 1400\na ")
    for name in ("indptr", "indices", "weights", "pos"):
        assert np.array_equal(getattr(ts, name), getattr(back, name))


def test_second_load_comes_from_the_cache(tiny, monkeypatch):
    calls = count_calls(monkeypatch, dimacs, "read_dimacs")
    spec = {"dimacs": {"graph": "g.gr", "coordinates": "g.co"}, "start": 1}
    first = load_mapping(spec, tiny, tiny / "cache")
    second = load_mapping(spec, tiny, tiny / "cache")
    assert len(calls) == 1
    assert np.array_equal(second.keys, first.keys) and np.array_equal(second.weights, first.weights)
    (tiny / "g.gr").write_text(GR.replace("a 3 4 1", "a 3 4 2"))  # new content, new entry
    assert load_mapping(spec, tiny, tiny / "cache").neighbours(2)[1].tolist() == [2.0]
    assert len(calls) == 2


INTEGER_GR = GR.replace("2.5", "3")


@pytest.mark.parametrize(
    "variant",
    [
        INTEGER_GR,  # canonical: the compiled scanner
        INTEGER_GR.replace("\n", "\r\n"),  # Windows line ends, still canonical
        INTEGER_GR.replace("a 3 4 1\n", "a 3 4 1\nc a comment among the arcs\n\n"),  # the general reader
        INTEGER_GR.replace("a 1 2 5", "a  1\t2 5  "),  # blanks of any width
    ],
)
def test_every_layout_reads_the_same_graph(tmp_path, variant):
    (tmp_path / "canonical.gr").write_text(INTEGER_GR)
    (tmp_path / "variant.gr").write_bytes(variant.encode())
    want, got = read_dimacs(tmp_path / "canonical.gr"), read_dimacs(tmp_path / "variant.gr")
    for name in ("indptr", "indices", "weights"):
        assert np.array_equal(getattr(want, name), getattr(got, name))


def test_scanner_agrees_with_the_general_reader(tmp_path):
    ts = road_network(300, 800, seed=5)
    write_dimacs(ts, tmp_path / "r.gr", tmp_path / "r.co")
    fast = dimacs._read_table(tmp_path / "r.gr", dimacs._PROBLEM_GR, "p sp", b"a", (2, 1))
    general = dimacs._read_table_general(tmp_path / "r.gr", dimacs._PROBLEM_GR, "p sp", (2, 1))
    assert fast[0] == general[0] == (300, 800)
    assert np.array_equal(fast[1], general[1]) and np.array_equal(fast[2], general[2])
    assert fast[1].dtype == np.int32


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (INTEGER_GR.replace("a 3 4 1", "a 3 0 1"), "node ids must be integers in 1..4"),
        (INTEGER_GR.replace("p sp 4 6", "p sp 4 5"), "declares 5 arcs, the file has 6"),
        (INTEGER_GR.replace("p sp 4 6", "p sp 4 400000000"), "declares 400000000 arcs, the file has 6"),
        (INTEGER_GR.replace("a 4 1 7\n", ""), "declares 6 arcs, the file has 5"),
        ("", "no problem line"),
    ],
)
def test_corrupt_canonical_files(tmp_path, text, message):
    (tmp_path / "bad.gr").write_text(text)
    with pytest.raises(EnvironmentLoadError, match=message):
        read_dimacs(tmp_path / "bad.gr")


def test_coordinates_with_a_missing_node(tiny):
    (tiny / "bad.co").write_text(CO.replace("v 4 40 -4\n", ""))
    with pytest.raises(EnvironmentLoadError, match="one 'v' line"):
        read_dimacs(tiny / "g.gr", tiny / "bad.co")
