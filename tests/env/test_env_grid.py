import math
import re

import numpy as np
import pytest

from tlplan.env import load_environment
from tlplan.env.grid import load_grid
from tlplan.errors import ProblemError


def grid_env(**extra):
    spec = {"grid": {"size": [20, 20], "connectivity": 4, "obstacles": [[3, 4]]}, "start": [0, 0]}
    spec.update(extra)
    return spec


def test_four_connected_grid_has_unit_moves_and_no_obstacle_nodes():
    ts = load_grid({"size": [3, 3], "obstacles": [[1, 1]]})
    assert ts.n_nodes == 8 and ts.kind == "grid"
    assert (1, 1) not in ts.keys
    heads, lengths = ts.neighbours(ts.index_of((0, 1)))
    assert [ts.keys[h] for h in heads] == [(0, 0), (0, 2)]
    assert np.all(lengths == 1.0)
    assert ts.meta["shape"] == [3, 3] and ts.meta["obstacles"] == [[1, 1]]
    assert ts.pos[ts.index_of((2, 1))].tolist() == [2.0, 1.0]


def test_eight_connected_grid_cuts_corners_with_sqrt2_diagonals():
    ts = load_grid({"size": [2, 2], "connectivity": 8, "obstacles": [[0, 1]]})
    heads, lengths = ts.neighbours(ts.index_of((0, 0)))
    assert dict(zip((ts.keys[h] for h in heads), lengths)) == {(1, 0): 1.0, (1, 1): math.sqrt(2)}


def test_arcs_are_sorted_by_head_and_symmetric():
    ts = load_grid({"size": [7, 9], "connectivity": 8, "obstacles": [[2, 2], [3, 5]], "obstacle_rects": [[5, 0, 6, 3]]})
    tails = np.repeat(np.arange(ts.n_nodes), np.diff(ts.indptr))
    for i in range(ts.n_nodes):
        heads, _ = ts.neighbours(i)
        assert np.all(np.diff(heads) > 0)
    forward = set(zip(tails.tolist(), ts.indices.tolist()))
    assert forward == {(h, t) for t, h in forward}
    assert (5, 2) not in ts.keys and ts.n_nodes == 63 - 2 - 8


def test_large_grid_has_every_arc():
    ts = load_grid({"size": [1000, 1000], "connectivity": 8})
    assert ts.n_arcs == 2 * (2 * 1000 * 999 + 2 * 999 * 999)


def test_labels_and_start_resolve_to_cells(tmp_path):
    ts = load_environment(grid_env(labels={"bread_s": [[5, 7]], "both": [[5, 7], [12, 3]]}), tmp_path, tmp_path)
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
        ({"start": [0, -1]}, ("environment", "start"), "outside"),
        ({"start": "corner"}, ("environment", "start"), "expected a cell"),
        ({"labels": {"a": [{"point": [1.0, 2.0]}]}}, ("environment", "labels", "a", 0), "on a grid give a cell"),
        ({"labels": {"a": [{"tags": {"amenity": "fuel"}}]}}, ("environment", "labels"), "need an OSM or GraphML map"),
    ],
)
def test_user_mistakes_name_their_key_path(tmp_path, extra, path, message):
    with pytest.raises(ProblemError, match=re.escape(message)) as info:
        load_environment(grid_env(**extra), tmp_path, tmp_path)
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
        load_environment({"grid": grid, "start": [0, 0]}, tmp_path, tmp_path)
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
        load_environment(spec, tmp_path, tmp_path)
    assert info.value.path == ("environment",)


def test_missing_start_is_a_problem_error(tmp_path):
    with pytest.raises(ProblemError, match="start"):
        load_environment({"grid": {"size": [2, 2]}}, tmp_path, tmp_path)
