import math
import re

import numpy as np
import pytest
from env_support import load_mapping

from tlplan.env import load_environment
from tlplan.env.grid import load_grid
from tlplan.errors import ProblemError
from tlplan.specs import EnvironmentSpec, GridSpec, PointRef, TagRef


def grid_env(**extra):
    spec = {"grid": {"size": [20, 20], "connectivity": 4, "obstacles": [[3, 4]]}, "start": [0, 0]}
    spec.update(extra)
    return spec


def test_four_connected_grid_has_unit_moves_and_no_obstacle_nodes():
    ts = load_grid(GridSpec(size=(3, 3), obstacles=((1, 1),)))
    assert ts.n_nodes == 8 and ts.kind == "grid"
    assert (1, 1) not in ts.keys
    heads, lengths = ts.neighbours(ts.index_of((0, 1)))
    assert [ts.keys[h] for h in heads] == [(0, 0), (0, 2)]
    assert np.all(lengths == 1.0)
    assert ts.meta["shape"] == [3, 3] and ts.meta["obstacles"] == [[1, 1]]
    assert ts.pos[ts.index_of((2, 1))].tolist() == [2.0, 1.0]


def test_eight_connected_grid_cuts_corners_with_sqrt2_diagonals():
    ts = load_grid(GridSpec(size=(2, 2), connectivity=8, obstacles=((0, 1),)))
    heads, lengths = ts.neighbours(ts.index_of((0, 0)))
    assert dict(zip((ts.keys[h] for h in heads), lengths)) == {(1, 0): 1.0, (1, 1): math.sqrt(2)}


def test_arcs_are_sorted_by_head_and_symmetric():
    ts = load_grid(GridSpec(size=(7, 9), connectivity=8, obstacles=((2, 2), (3, 5)), obstacle_rects=((5, 0, 6, 3),)))
    tails = np.repeat(np.arange(ts.n_nodes), np.diff(ts.indptr))
    for i in range(ts.n_nodes):
        heads, _ = ts.neighbours(i)
        assert np.all(np.diff(heads) > 0)
    forward = set(zip(tails.tolist(), ts.indices.tolist()))
    assert forward == {(h, t) for t, h in forward}
    assert (5, 2) not in ts.keys and ts.n_nodes == 63 - 2 - 8


def test_large_grid_has_every_arc():
    ts = load_grid(GridSpec(size=(1000, 1000), connectivity=8))
    assert ts.n_arcs == 2 * (2 * 1000 * 999 + 2 * 999 * 999)


def test_labels_and_start_resolve_to_cells(tmp_path):
    ts = load_mapping(grid_env(labels={"bread_s": [[5, 7]], "both": [[5, 7], [12, 3]]}), tmp_path, tmp_path)
    assert ts.keys[ts.start] == (0, 0)
    assert [ts.keys[i] for i in ts.labels["both"]] == [(5, 7), (12, 3)]
    assert ts.label_of(ts.index_of((5, 7))) == {"bread_s", "both"}


@pytest.mark.parametrize(
    ("extra", "path", "message"),
    [
        (
            {"labels": {"bread_s": [[25, 3]]}},
            ("environment", "labels", "bread_s", 0),
            "cell [25, 3] is outside the 20x20 grid",
        ),
        ({"labels": {"a": [[0, 1], [3, 4]]}}, ("environment", "labels", "a", 1), "cell [3, 4] is an obstacle"),
        ({"start": [3, 4]}, ("environment", "start"), "obstacle"),
        ({"start": [0, -1]}, ("environment", "start"), "expected a [row, col] cell of integers >= 0"),
        ({"start": "corner"}, ("environment", "start"), "expected a [row, col] cell"),
        ({"labels": {"a": [{"point": [1.0, 2.0]}]}}, ("environment", "labels", "a", 0), "expected a [row, col] cell"),
    ],
)
def test_user_mistakes_name_their_key_path(tmp_path, extra, path, message):
    with pytest.raises(ProblemError, match=re.escape(message)) as info:
        load_mapping(grid_env(**extra), tmp_path, tmp_path)
    assert info.value.path == path


GRID_5 = GridSpec(size=(5, 5), obstacles=((1, 1),))


@pytest.mark.parametrize(
    ("spec", "path", "message"),
    [
        (GridSpec(size=(5, 5), obstacles=((5, 0),)), ("environment", "grid", "obstacles", 0), "cell [5, 0] is outside"),
        (GridSpec(size=(3, 3), obstacle_rects=((1, 1, 4, 2),)), ("environment", "grid", "obstacle_rects", 0), "[4, 2]"),
    ],
)
def test_the_grid_loader_checks_obstacles_against_its_size(spec, path, message):
    """What the problem layer checks too, for specs changed since (a study's smaller grid)."""
    with pytest.raises(ProblemError, match=re.escape(message)) as info:
        load_grid(spec)
    assert info.value.path == path


@pytest.mark.parametrize(
    ("changes", "path", "message"),
    [
        ({"start": (1, 1)}, ("environment", "start"), "cell [1, 1] is an obstacle"),
        ({"labels": {"a": ((0, 0), (7, 2))}}, ("environment", "labels", "a", 1), "cell [7, 2] is outside the 5x5 grid"),
        ({"labels": {"a": (PointRef((1.0, 2.0)),)}}, ("environment", "labels", "a", 0), "on a grid give a cell"),
        ({"labels": {"a": (TagRef({"amenity": "fuel"}),)}}, ("environment", "labels"), "need an OSM or GraphML map"),
    ],
)
def test_references_the_grid_does_not_have(tmp_path, changes, path, message):
    spec = EnvironmentSpec(map=GRID_5, **({"start": (0, 0)} | changes))
    with pytest.raises(ProblemError, match=re.escape(message)) as info:
        load_environment(spec, tmp_path)
    assert info.value.path == path


@pytest.mark.parametrize(
    ("grid", "path"),
    [
        ({"size": [0, 5]}, ("environment", "grid", "size")),
        ({"size": [5]}, ("environment", "grid", "size")),
        ({"size": [5, 5], "connectivity": 6}, ("environment", "grid", "connectivity")),
        ({"size": [5, 5], "obstacles": [[1, 1], [5, 0]]}, ("environment", "grid", "obstacles", 1)),
        ({"size": [5, 5], "obstacles": "all"}, ("environment", "grid", "obstacles")),
        ({"size": [5, 5], "obstacle_rects": [[3, 3, 1, 1]]}, ("environment", "grid", "obstacle_rects", 0)),
    ],
)
def test_bad_grid_specs(tmp_path, grid, path):
    with pytest.raises(ProblemError) as info:
        load_mapping({"grid": grid, "start": [0, 0]}, tmp_path, tmp_path)
    assert info.value.path == path


@pytest.mark.parametrize(
    "spec",
    [
        {"start": [0, 0]},
        {"grid": {"size": [2, 2]}, "dimacs": {"graph": "x.gr"}, "start": [0, 0]},
        "grid",
    ],
)
def test_exactly_one_environment_kind(tmp_path, spec):
    with pytest.raises(ProblemError) as info:
        load_mapping(spec, tmp_path, tmp_path)
    assert info.value.path == ("environment",)


def test_missing_start_is_a_problem_error(tmp_path):
    with pytest.raises(ProblemError, match="start"):
        load_mapping({"grid": {"size": [2, 2]}}, tmp_path, tmp_path)
