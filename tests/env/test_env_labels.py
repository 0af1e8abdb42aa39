import re
import warnings

import numpy as np
import pytest
from env_support import load_mapping, osm_file

from tlplan.env import LabelWarning, SnapWarning, load_environment
from tlplan.env.labels import NodeResolver
from tlplan.env.osm import read_osm
from tlplan.errors import ProblemError
from tlplan.specs import EnvironmentSpec, OsmSpec, PointRef

GRID = {"grid": {"size": [10, 10], "obstacles": [[0, 1]]}, "start": [0, 0]}


def aguascalientes(**extra):
    return {"osm": {"file": str(osm_file("aguascalientes.osm.pbf"))}, "start": {"point": [21.88, -102.29]}} | extra


def test_random_labels_are_deterministic_and_on_free_nodes(tmp_path):
    spec = GRID | {"labels": {"a": [[5, 5]]}, "random_labels": {"seed": 7, "counts": {"a": 1, "b": [1, 4], "c": 3}}}
    first = load_mapping(spec, tmp_path, tmp_path)
    second = load_mapping(spec, tmp_path, tmp_path)
    other = load_mapping(
        spec | {"random_labels": {"seed": 8, "counts": {"a": 1, "b": [1, 4], "c": 3}}}, tmp_path, tmp_path
    )
    assert {p: v.tolist() for p, v in first.labels.items()} == {p: v.tolist() for p, v in second.labels.items()}
    assert {p: v.tolist() for p, v in first.labels.items()} != {p: v.tolist() for p, v in other.labels.items()}
    assert len(first.labels["a"]) == 2 and 1 <= len(first.labels["b"]) <= 4 and len(first.labels["c"]) == 3
    placed = np.concatenate(list(first.labels.values()))
    assert len(np.unique(placed)) == len(placed) and first.start not in placed
    assert all(v.dtype == np.int32 and np.all(np.diff(v) > 0) for v in first.labels.values())


def test_random_labels_may_use_the_start(tmp_path):
    spec = {
        "grid": {"size": [1, 2]},
        "start": [0, 0],
        "random_labels": {"seed": 1, "counts": {"a": 2}, "exclude_start": False},
    }
    assert load_mapping(spec, tmp_path, tmp_path).labels["a"].tolist() == [0, 1]


@pytest.mark.parametrize(
    ("random", "path"),
    [
        ({"seed": 1, "counts": {"a": 200}}, ("environment", "random_labels", "counts", "a")),
        ({"seed": 1, "counts": {"a": [3, 1]}}, ("environment", "random_labels", "counts", "a")),
        ({"seed": -1, "counts": {}}, ("environment", "random_labels", "seed")),
        ({"seed": 1, "counts": {"a": "many"}}, ("environment", "random_labels", "counts", "a")),
    ],
)
def test_bad_random_labels(tmp_path, random, path):
    with pytest.raises(ProblemError) as info:
        load_mapping(GRID | {"random_labels": random}, tmp_path, tmp_path)
    assert info.value.path == path


def test_tags_points_and_ids_mix(tmp_path):
    ts = read_osm(osm_file("aguascalientes.osm.pbf"))
    node = int(ts.keys[17])
    spec = aguascalientes(
        labels={
            "school": {"tags": {"amenity": ["school", "college"]}},
            "shop": [node, {"point": ts.pos[3].tolist()}, {"tags": {"shop": True}}],
        }
    )
    env = load_mapping(spec, tmp_path, tmp_path)
    assert 5 < len(env.labels["school"]) <= 17  # 14 + 2 + 1 features, some snap to the same node
    assert {17, 3} <= set(env.labels["shop"].tolist()) and len(env.labels["shop"]) > 2


def test_tag_query_matching_nothing_warns(tmp_path):
    with pytest.warns(LabelWarning, match="environment.labels.fuel.0: no feature matches"):
        env = load_mapping(aguascalientes(labels={"fuel": [{"tags": {"amenity": "fuel"}}]}), tmp_path, tmp_path)
    assert env.labels["fuel"].tolist() == []


def test_tag_features_are_cached(tmp_path, monkeypatch):
    from tlplan.env import osm

    spec = aguascalientes(labels={"s": {"tags": {"amenity": "school"}}})
    first = load_mapping(spec, tmp_path, tmp_path)
    monkeypatch.setattr(osm, "_objects", lambda *a, **k: pytest.fail("the file was read again"))
    assert load_mapping(spec, tmp_path, tmp_path).labels["s"].tolist() == first.labels["s"].tolist()


@pytest.mark.parametrize(
    ("labels", "path", "message"),
    [
        ({"a": [{"tags": {}}]}, ("environment", "labels", "a", 0, "tags"), "expected a tag query like {amenity: fuel}"),
        ({"a": [{"tags": {"amenity": 3}}]}, ("environment", "labels", "a", 0, "tags", "amenity"), "a list of strings"),
        ({"a": [{"point": [121.0, 3.0]}]}, ("environment", "labels", "a", 0, "point"), "a [lat, lon] point in degrees"),
        ({"a": [{"where": 1}]}, ("environment", "labels", "a", 0), "unknown key 'where'"),
        ({"a": [{"tags": {"shop": True}, "near": 3}]}, ("environment", "labels", "a", 0), "unknown key 'near'"),
        ({"a": [12]}, ("environment", "labels", "a", 0), "node 12 is not in the graph (use {point"),
        ({"a": [True]}, ("environment", "labels", "a", 0), "expected a node id"),
    ],
)
def test_bad_map_labels(tmp_path, labels, path, message):
    with pytest.raises(ProblemError) as info:
        load_mapping(aguascalientes(labels=labels), tmp_path, tmp_path)
    assert info.value.path == path and message in str(info.value)


def test_points_on_a_lat_lon_map_are_in_degrees(tmp_path):
    """The problem layer checks osm points; a GraphML map's are [y, x] until the loader knows its crs."""
    osm = OsmSpec(file=osm_file("aguascalientes.osm.pbf"))
    spec = EnvironmentSpec(map=osm, start=PointRef((21.88, -102.29)), labels={"a": (PointRef((121, 3)),)})
    with pytest.raises(ProblemError, match=re.escape("point [121, 3] is not a [lat, lon] in degrees")) as info:
        load_environment(spec, tmp_path)
    assert info.value.path == ("environment", "labels", "a", 0, "point")


def test_nearest_uses_great_circle_distance():
    ts = read_osm(osm_file("aguascalientes.osm.pbf"))
    resolver = NodeResolver(ts)
    idx = resolver.nearest(ts.pos[[5, 9]] + 1e-7, ("p",))
    assert idx.tolist() == [5, 9]


@pytest.mark.slow
def test_liechtenstein_city_labels(tmp_path, liechtenstein):
    spec = {
        "osm": {"file": str(osm_file("liechtenstein.osm.pbf"))},
        "start": {"point": [47.141, 9.521]},
        "labels": {
            name: {"tags": tags}
            for name, tags in {
                "fuel": {"amenity": "fuel"},
                "bakery": {"shop": "bakery"},
                "books": {"shop": "books"},
            }.items()
        },
    }
    env = load_mapping(spec, tmp_path, tmp_path)
    assert 10 <= len(env.labels["fuel"]) <= 14 and len(env.labels["bakery"]) == 8 and len(env.labels["books"]) == 3


def test_areas_are_placed_at_osmnx_centroids():
    """Polygons at their area centroid, ways at their line's, nodes where they are: as osmnx."""
    import osmnx

    from tlplan.env.osm import feature_points

    tags = {"amenity": ["school", "place_of_worship", "parking"], "leisure": "park"}
    expected = osmnx.features_from_xml(osm_file("aguascalientes.osm.bz2"), tags=tags)
    with pytest.warns(UserWarning, match="geographic CRS"):
        centroids = expected.geometry.centroid
    (ours,) = feature_points(str(osm_file("aguascalientes.osm.pbf")), [tags])
    assert len(ours) == len(expected) and any(expected.geometry.geom_type == "Polygon")
    key = lambda points: sorted(map(tuple, np.round(points, 6)))  # noqa: E731
    assert key(ours) == key(np.column_stack([centroids.y, centroids.x]))


def test_relations_count_as_their_areas_only():
    """Liechtenstein's tagged relations: multipolygons (a school, a parking) come again
    as areas and count once; a hiking route tagged tourism=Balzers is no feature (osmnx
    drops it too).  Reading them used to fail on the relation, which has no nodes."""
    import osmnx

    from tlplan.env.osm import feature_points

    tags = {"amenity": "school", "tourism": True}
    expected = osmnx.features_from_xml(osm_file("liechtenstein.osm.bz2"), tags=tags)
    with pytest.warns(UserWarning, match="geographic CRS"):
        centroids = expected.geometry.centroid
    (ours,) = feature_points(str(osm_file("liechtenstein.osm.pbf")), [tags])
    key = lambda points: sorted(map(tuple, np.round(points, 6)))  # noqa: E731
    assert len(ours) == len(expected) and key(ours) == key(np.column_stack([centroids.y, centroids.x]))


def test_snap_distances_are_reported_and_far_snaps_warn(tmp_path):
    near, far = [21.8825, -102.2955], [22.5, -102.29]  # far: 60 km north of the extract
    spec = aguascalientes(labels={"a": {"point": near}, "school": {"tags": {"amenity": "school"}}})
    with pytest.warns(SnapWarning, match=r"environment.start: \[22.5, -102.29\] is 6\d.\d km from the nearest node"):
        env = load_mapping(spec | {"start": {"point": far}}, tmp_path, tmp_path)
    assert env.snapping["start"]["snap_distance_m"] > 60_000 and env.snapping["max_snap_m"] == 250
    school = env.snapping["labels"]["school"]
    assert school["features"] >= school["nodes"] == len(env.labels["school"]) > 0
    assert 0 <= school["snap_distance_m"]["mean"] <= school["snap_distance_m"]["max"]
    assert env.snapping["labels"]["a"]["features"] == 1
    with warnings.catch_warnings():
        warnings.simplefilter("error", SnapWarning)  # a looser threshold: no warning
        env = load_mapping(spec | {"max_snap_m": 100_000, "start": {"point": far}}, tmp_path, tmp_path)
    assert env.snapping["max_snap_m"] == 100_000
    grid = load_mapping(GRID, tmp_path, tmp_path)
    assert grid.snapping == {}
