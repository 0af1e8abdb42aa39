"""Validation of the problem format: every error names file, line, key path and what was expected."""

import pytest

from tlplan.problem import load_problem
from tlplan.specs import (
    DimacsSpec,
    EnvironmentSpec,
    GraphmlSpec,
    GridSpec,
    OsmSpec,
    PointRef,
    RandomLabelsSpec,
    TagRef,
)

TOP_KEYS = "environment, formula, name, relaxations, lambda, gamma, heuristic"


def test_the_example_loads(files, base):
    p = files.load(base)
    assert p.name == "supermarket"
    assert p.environment == EnvironmentSpec(
        map=GridSpec(size=(20, 20), connectivity=4, obstacles=((3, 4),)),
        labels={"bread_s": ((5, 7),), "ice_cream_s": ((12, 3),), "bread_bakery": ((2, 2),)},
        start=(0, 0),
    )
    assert p.env_kind == "grid"
    assert p.formula == "F bread_s & F ice_cream_s"
    assert p.hoa_path is None
    assert p.relaxations == [
        {"from": "bread_s", "to": "bread_bakery", "cost": 5},
        {"from": "ice_cream_s", "to": None, "cost": 12},
    ]
    assert p.lam == 1.0 and p.gamma == 15.0 and p.heuristic is None
    assert p.base_dir == files.dir.resolve()
    assert p.warnings == []


def test_defaults(files):
    p = files.load("""\
        environment:
          grid: {size: [3, 4]}
          start: [0, 0]
        formula: F a
        """)
    assert p.name == "problem"
    assert p.environment == EnvironmentSpec(map=GridSpec(size=(3, 4)), start=(0, 0))
    assert p.environment.labels == {} and p.environment.random_labels is None and p.environment.max_snap_m is None
    assert p.relaxations is None and p.lam == 1.0 and p.gamma is None and p.heuristic is None
    assert isinstance(p.lam, float)


# -- unknown and missing keys --------------------------------------------------------------------


def test_unknown_top_level_key(files, base):
    assert files.error(base + "foo: 1\n") == f"problem.yaml:12: unknown key 'foo' (expected one of: {TOP_KEYS})"


def test_unknown_key_suggests_the_closest(files, base):
    msg = files.error(base.replace("environment:", "enviroment:"))
    assert msg == f"problem.yaml:2: unknown key 'enviroment' (did you mean 'environment'? expected one of: {TOP_KEYS})"


def test_unknown_nested_key(files, base):
    msg = files.error(base.replace("connectivity: 4", "conectivity: 4"))
    assert msg == (
        "problem.yaml:3: environment.grid: unknown key 'conectivity' "
        "(did you mean 'connectivity'? expected one of: size, connectivity, obstacles, obstacle_rects)"
    )


def test_unknown_key_in_rule(files, base):
    msg = files.error(base.replace("cost: 5}", "cost: 5, weight: 2}"))
    assert msg == "problem.yaml:8: relaxations[0]: unknown key 'weight' (expected one of: from, to, cost)"


def test_misspelt_environment_kind(files, base):
    msg = files.error(base.replace("  grid:", "  gird:"))
    assert msg == (
        "problem.yaml:3: environment: unknown key 'gird' (did you mean 'grid'? expected one of: "
        "grid, start, labels, random_labels, osm, max_snap_m, graphml, dimacs)"
    )


def test_missing_start(files, base):
    msg = files.error(base.replace("  start: [0, 0]\n", ""))
    assert msg == "problem.yaml:2: environment: missing required key 'start'"


def test_missing_formula(files, base):
    msg = files.error(base.replace('formula: "F bread_s & F ice_cream_s"\n', ""))
    assert msg == "problem.yaml:1: missing required key 'formula'"


def test_missing_environment_kind(files):
    msg = files.error("formula: F a\nenvironment:\n  start: [0, 0]\n")
    assert msg == "problem.yaml:2: environment: expected exactly one of the keys grid, osm, graphml, dimacs, got none"


def test_two_environment_kinds(files, tmp_path):
    (tmp_path / "m.graphml").write_text("")
    msg = files.error(
        "formula: F a\nenvironment:\n  grid: {size: [2, 2]}\n  graphml: {file: m.graphml}\n  start: [0, 0]\n"
    )
    assert msg == (
        "problem.yaml:4: environment: expected exactly one of the keys grid, osm, graphml, dimacs, "
        "got both grid and graphml"
    )


# -- wrong types and values ----------------------------------------------------------------------


@pytest.mark.parametrize(
    "old, new, expected",
    [
        ("cost: 12", "cost: five", "problem.yaml:9: relaxations[1].cost: expected a number >= 0, got 'five'"),
        ("cost: 12", "cost: -1", "problem.yaml:9: relaxations[1].cost: expected a number >= 0, got -1"),
        ("cost: 12", "cost: -0.5", "problem.yaml:9: relaxations[1].cost: expected a number >= 0, got -0.5"),
        ("cost: 12", "cost: true", "problem.yaml:9: relaxations[1].cost: expected a number >= 0, got true"),
        ("cost: 12", "cost: .inf", "problem.yaml:9: relaxations[1].cost: expected a number >= 0, got inf"),
        ("cost: 12", "cost: .nan", "problem.yaml:9: relaxations[1].cost: expected a number >= 0, got nan"),
        ("cost: 12", "cost: [1]", "problem.yaml:9: relaxations[1].cost: expected a number >= 0, got [1]"),
        ("lambda: 1.0", "lambda: -2", "problem.yaml:10: lambda: expected a number >= 0, got -2"),
        ("gamma: 15", "gamma: lots", "problem.yaml:11: gamma: expected a number >= 0 or null, got 'lots'"),
        (
            "gamma: 15",
            "heuristic: admisible",
            "problem.yaml:11: heuristic: expected one of 'admissible', 'zero', 'paper', got 'admisible' "
            "(did you mean 'admissible'?)",
        ),
        ("name: supermarket", "name: [a]", "problem.yaml:1: name: expected a name, got ['a']"),
        (
            "size: [20, 20]",
            "size: 20x20",
            "problem.yaml:3: environment.grid.size: expected a [rows, cols] size of integers >= 1, got '20x20'",
        ),
        (
            "size: [20, 20]",
            "size: [20, 0]",
            "problem.yaml:3: environment.grid.size: expected a [rows, cols] size of integers >= 1, got [20, 0]",
        ),
        (
            "size: [20, 20]",
            "size: [20, 2.5]",
            "problem.yaml:3: environment.grid.size: expected a [rows, cols] size of integers >= 1, got [20, 2.5]",
        ),
        (
            "connectivity: 4",
            "connectivity: 6",
            "problem.yaml:3: environment.grid.connectivity: expected one of 4, 8, got 6",
        ),
        (
            "obstacles: [[3, 4]]",
            "obstacles: [3, 4]",
            "problem.yaml:3: environment.grid.obstacles: expected a list of [row, col] cells, got [3, 4] "
            "(for one cell write [[3, 4]])",
        ),
        (
            "obstacles: [[3, 4]]",
            "obstacles: [[3, 4], [1, -1]]",
            "problem.yaml:3: environment.grid.obstacles[1]: expected a [row, col] cell of integers >= 0, got [1, -1]",
        ),
        (
            "obstacles: [[3, 4]]",
            "obstacles: {a: 1}",
            "problem.yaml:3: environment.grid.obstacles: expected a list of [row, col] cells, got a mapping {a: 1}",
        ),
        (
            "bread_s: [[5, 7]]",
            "bread_s: [[5, 'x']]",
            "problem.yaml:4: environment.labels.bread_s[0]: expected a [row, col] cell of integers >= 0, got [5, 'x']",
        ),
        (
            "bread_s: [[5, 7]]",
            "bread_s: [5, 7]",
            "problem.yaml:4: environment.labels.bread_s: expected a list of [row, col] cells, got [5, 7] "
            "(for one cell write [[5, 7]])",
        ),
        (
            "bread_s: [[5, 7]]",
            "Bread: [[5, 7]]",
            "problem.yaml:4: environment.labels: expected a proposition name matching [a-z_][a-z0-9_]* as key, "
            "got 'Bread'",
        ),
        (
            "start: [0, 0]",
            "start: [0, 0, 0]",
            "problem.yaml:5: environment.start: expected a [row, col] cell of integers >= 0, got [0, 0, 0]",
        ),
        (
            "start: [0, 0]",
            "start: origin",
            "problem.yaml:5: environment.start: expected a [row, col] cell of integers >= 0, got 'origin'",
        ),
        (
            'formula: "F bread_s & F ice_cream_s"',
            "formula: 3",
            "problem.yaml:6: formula: expected a formula string or {hoa: FILE}, got 3",
        ),
        (
            'formula: "F bread_s & F ice_cream_s"',
            "formula: ''",
            "problem.yaml:6: formula: expected a formula string, got ''",
        ),
        (
            'formula: "F bread_s & F ice_cream_s"',
            "formula: {spot: x}",
            "problem.yaml:6: formula: unknown key 'spot' (expected one of: hoa)",
        ),
        (
            "from: bread_s, to: bread_bakery",
            "from: Bread, to: bread_bakery",
            "problem.yaml:8: relaxations[0].from: expected a proposition name matching [a-z_][a-z0-9_]*, got 'Bread'",
        ),
        (
            "from: bread_s, to: bread_bakery",
            "from: 1, to: bread_bakery",
            "problem.yaml:8: relaxations[0].from: expected a proposition name matching [a-z_][a-z0-9_]* or null, got 1",
        ),
        (
            "  - {from: bread_s, to: bread_bakery, cost: 5}",
            "  - bread_s -> bread_bakery",
            "problem.yaml:8: relaxations[0]: expected a rule {from: PROP, to: PROP, cost: NUMBER}, "
            "got 'bread_s -> bread_bakery'",
        ),
        (
            "{from: bread_s, to: bread_bakery, cost: 5}",
            "{from: bread_s, cost: 5}",
            "problem.yaml:8: relaxations[0]: missing required key 'to'",
        ),
    ],
)
def test_wrong_values(files, base, old, new, expected):
    assert old in base
    assert files.error(base.replace(old, new)) == expected


def test_relaxations_not_a_list(files, base):
    text = base.split("relaxations:")[0] + "relaxations: bread_s -> bread_bakery\n"
    assert files.error(text) == (
        "problem.yaml:7: relaxations: expected a list of rules or {wfse: {...}} or null, got 'bread_s -> bread_bakery'"
    )


def test_rule_with_both_null(files, base):
    msg = files.error(base.replace("from: ice_cream_s, to: null", "from: null, to: null"))
    assert msg == (
        "problem.yaml:9: relaxations[1]: from and to cannot both be null "
        "(a rule substitutes, deletes or inserts one proposition)"
    )


def test_rule_from_equals_to(files, base):
    msg = files.error(base.replace("to: bread_bakery", "to: bread_s"))
    assert (
        msg
        == "problem.yaml:8: relaxations[0]: from and to are the same proposition 'bread_s' (the rule would change nothing)"
    )


def test_insertion_and_empty_relaxations(files, base):
    p = files.load(base.replace("from: ice_cream_s, to: null", "from: null, to: bread_bakery"))
    assert p.relaxations[1] == {"from": None, "to": "bread_bakery", "cost": 12}
    text = base.split("relaxations:")[0] + "relaxations: []\n"
    assert files.load(text).relaxations == []
    text = base.split("relaxations:")[0] + "relaxations:\n"
    assert files.load(text).relaxations is None


# -- grid cross-checks ---------------------------------------------------------------------------


def test_cell_outside_grid(files, base):
    msg = files.error(base.replace("ice_cream_s: [[12, 3]]", "ice_cream_s: [[12, 3], [20, 3]]"))
    assert msg == "problem.yaml:4: environment.labels.ice_cream_s[1]: cell [20, 3] is outside the 20x20 grid"


def test_start_outside_grid(files, base):
    assert (
        files.error(base.replace("start: [0, 0]", "start: [0, 20]"))
        == "problem.yaml:5: environment.start: cell [0, 20] is outside the 20x20 grid"
    )


def test_obstacle_outside_grid(files, base):
    assert (
        files.error(base.replace("obstacles: [[3, 4]]", "obstacles: [[3, 40]]"))
        == "problem.yaml:3: environment.grid.obstacles[0]: cell [3, 40] is outside the 20x20 grid"
    )


def test_start_on_obstacle(files, base):
    assert (
        files.error(base.replace("start: [0, 0]", "start: [3, 4]"))
        == "problem.yaml:5: environment.start: cell [3, 4] is an obstacle"
    )


def test_label_on_obstacle_rectangle(files, base):
    text = base.replace("obstacles: [[3, 4]]}", "obstacles: [[3, 4]], obstacle_rects: [[10, 0, 12, 5]]}")
    assert files.error(text) == "problem.yaml:4: environment.labels.ice_cream_s[0]: cell [12, 3] is an obstacle"


def test_bad_rectangle(files, base):
    text = base.replace("obstacles: [[3, 4]]}", "obstacle_rects: [[10, 5, 12, 0]]}")
    assert files.error(text) == (
        "problem.yaml:3: environment.grid.obstacle_rects[0]: expected an [r0, c0, r1, c1] "
        "rectangle of integers >= 0 with r0 <= r1 and c0 <= c1, got [10, 5, 12, 0]"
    )


# -- random labels -------------------------------------------------------------------------------


def test_random_labels(files, base):
    p = files.load(base.replace("  start:", "  random_labels: {seed: 7, counts: {a: 1, b: [1, 4]}}\n  start:"))
    assert p.environment.random_labels == RandomLabelsSpec(counts={"a": 1, "b": (1, 4)}, seed=7, exclude_start=True)


@pytest.mark.parametrize(
    "spec, expected",
    [
        (
            "{seed: 7, counts: {a: [4, 1]}}",
            "environment.random_labels.counts.a: expected a [min, max] range with 0 <= min <= max, got [4, 1]",
        ),
        ("{seed: 7, counts: {a: -1}}", "environment.random_labels.counts.a: expected an integer >= 0, got -1"),
        ("{seed: -7, counts: {a: 1}}", "environment.random_labels.seed: expected an integer >= 0, got -7"),
        ("{seed: 7}", "environment.random_labels: missing required key 'counts'"),
        (
            "{seed: 7, counts: {A: 1}}",
            "environment.random_labels.counts: expected a proposition name matching [a-z_][a-z0-9_]* as key, got 'A'",
        ),
    ],
)
def test_bad_random_labels(files, base, spec, expected):
    text = base.replace("  start:", f"  random_labels: {spec}\n  start:")
    assert files.error(text) == "problem.yaml:5: " + expected


# -- graphs and maps -----------------------------------------------------------------------------


def test_osm_file_relative_to_problem(files, tmp_path):
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "li.osm.pbf").write_bytes(b"")
    files.write(
        """\
        environment:
          osm: {file: ../maps/li.osm.pbf}
          labels:
            fuel: {tags: {amenity: fuel}}
            home: [123, "n7", {point: [47.1, 9.5]}, {tags: {shop: [bakery, pastry], building: true}}]
          start: {point: [47.14, 9.52]}
        formula: F fuel & F home
        """,
        "problems/p.yaml",
    )
    p = load_problem("problems/p.yaml")
    base = (tmp_path / "problems").resolve()
    assert p.environment.map == OsmSpec(file=base / "../maps/li.osm.pbf", network_type="drive", weight="length")
    assert p.files == {("environment", "osm", "file"): (tmp_path / "maps" / "li.osm.pbf").resolve()}
    assert p.environment.labels["fuel"] == (TagRef({"amenity": "fuel"}),)
    assert p.environment.labels["home"] == (
        123,
        "n7",
        PointRef((47.1, 9.5)),
        TagRef({"shop": ["bakery", "pastry"], "building": True}),
    )
    assert p.environment.start == PointRef((47.14, 9.52))
    assert p.base_dir == (tmp_path / "problems").resolve()


def test_missing_referenced_file(files, tmp_path):
    msg = files.error("environment:\n  osm: {file: ../x.osm.pbf}\n  start: 1\nformula: F a\n")
    assert msg == (
        f"problem.yaml:2: environment.osm.file: no such file '../x.osm.pbf' "
        f"(resolved to {(tmp_path / '..' / 'x.osm.pbf').resolve()})"
    )


def test_referenced_directory(files, tmp_path):
    (tmp_path / "d").mkdir()
    msg = files.error("environment:\n  graphml: {file: d}\n  start: 1\nformula: F a\n")
    assert (
        msg
        == f"problem.yaml:2: environment.graphml.file: 'd' is a directory, not a file (resolved to {tmp_path.resolve() / 'd'})"
    )


@pytest.mark.parametrize(
    "osm, expected",
    [
        (
            "{place: 'Vaduz, Liechtenstein', network_type: fly}",
            "problem.yaml:2: environment.osm.network_type: expected one of 'drive', 'drive_service', 'walk', 'bike', 'all', 'all_public', got 'fly'",
        ),
        (
            "{place: Vaduz, file: x.pbf}",
            "problem.yaml:2: environment.osm: expected exactly one of the keys file, place, got both file and place",
        ),
        (
            "{network_type: drive}",
            "problem.yaml:2: environment.osm: expected exactly one of the keys file, place, got none",
        ),
    ],
)
def test_bad_osm(files, osm, expected):
    assert files.error(f"environment:\n  osm: {osm}\n  start: 1\nformula: F a\n") == expected


@pytest.mark.parametrize(
    "labels, expected",
    [
        ("{a: {tags: {}}}", "environment.labels.a.tags: expected a tag query like {amenity: fuel}, got a mapping {}"),
        (
            "{a: {tags: {amenity: 3}}}",
            "environment.labels.a.tags.amenity: expected a string, a list of strings or true, got 3",
        ),
        (
            "{a: {tag: {amenity: fuel}}}",
            "environment.labels.a: unknown key 'tag' (did you mean 'tags'? expected one of: tags, point)",
        ),
        (
            "{a: {point: [100, 9]}}",
            "environment.labels.a.point: expected a [lat, lon] point in degrees (lat in [-90, 90], lon in [-180, 180]), "
            "got [100, 9]",
        ),
        (
            "{a: [{point: [47, 9], tags: {amenity: fuel}}]}",
            "environment.labels.a[0]: expected exactly one of the keys tags, point, got both tags and point",
        ),
        ("{a: [1.5]}", "environment.labels.a[0]: expected a node id, {tags: {...}} or {point: [lat, lon]}, got 1.5"),
    ],
)
def test_bad_map_labels(files, tmp_path, labels, expected):
    (tmp_path / "m.pbf").write_bytes(b"")
    assert (
        files.error(f"environment:\n  osm: {{file: m.pbf}}\n  labels: {labels}\n  start: 1\nformula: F a\n")
        == "problem.yaml:3: " + expected
    )


def test_dimacs(files, tmp_path):
    (tmp_path / "X.gr").write_text("")
    (tmp_path / "X.co").write_text("")
    p = files.load(
        "environment:\n  dimacs: {graph: X.gr, coordinates: X.co}\n  labels: {a: [1, 2], b: 5}\n"
        "  start: 1\nformula: F a & F b\n"
    )
    assert p.env_kind == "dimacs"
    assert p.environment.map == DimacsSpec(graph=tmp_path / "X.gr", coordinates=tmp_path / "X.co")
    assert p.environment.labels == {"a": (1, 2), "b": (5,)}
    assert set(p.files) == {("environment", "dimacs", "graph"), ("environment", "dimacs", "coordinates")}
    msg = files.error(
        "environment:\n  dimacs: {graph: X.gr}\n  labels: {a: {tags: {amenity: fuel}}}\n  start: 1\nformula: F a\n"
    )
    assert msg == "problem.yaml:3: environment.labels.a: unknown key 'tags' (expected one of: point)"


def test_graphml(files, tmp_path):
    (tmp_path / "city.graphml").write_text("")
    p = files.load("environment:\n  graphml: {file: city.graphml}\n  start: '42'\nformula: F a\n")
    assert p.environment.map == GraphmlSpec(file=tmp_path / "city.graphml", weight="length")
    assert p.environment.start == "42"


# -- formula given as an automaton and explicit WFSE ---------------------------------------------


def test_hoa_formula(files, tmp_path):
    (tmp_path / "a.hoa").write_text('HOA: v1\nStates: 1\nStart: 0\nAP: 2 "a" "b"\nAcceptance: 0 t\n--BODY--\n--END--\n')
    p = files.load(
        "environment:\n  grid: {size: [2, 2]}\n  labels: {a: [[0, 1]], b: [[1, 1]]}\n  start: [0, 0]\n"
        "formula: {hoa: a.hoa}\n"
    )
    assert p.formula is None
    assert p.hoa_path == (tmp_path / "a.hoa").resolve()
    assert p.formula_atoms == ("a", "b")
    assert p.warnings == []
    msg = files.error("environment:\n  grid: {size: [2, 2]}\n  start: [0, 0]\nformula:\n  hoa: b.hoa\n")
    assert msg == f"problem.yaml:5: formula.hoa: no such file 'b.hoa' (resolved to {(tmp_path / 'b.hoa').resolve()})"


WFSE = """\
environment:
  grid: {size: [5, 5]}
  labels: {a: [[1, 1]], b: [[2, 2]]}
  start: [0, 0]
formula: F a
relaxations:
  wfse:
    states: [z0, z1]
    initial: z0
    final: [z0, z1]
    transitions:
      - {src: z0, dst: z1, from: a, to: b, cost: 5}
      - {src: z1, dst: z1, from: a, to: null, cost: 1}
"""


def test_explicit_wfse(files):
    p = files.load(WFSE)
    assert p.relaxations["wfse"]["states"] == ["z0", "z1"]
    assert p.relaxations["wfse"]["transitions"][0] == {"src": "z0", "dst": "z1", "from": "a", "to": "b", "cost": 5}
    assert p.warnings == []


@pytest.mark.parametrize(
    "old, new, expected",
    [
        (
            "initial: z0",
            "initial: z2",
            "problem.yaml:9: relaxations.wfse.initial: unknown state 'z2' (states: 'z0', 'z1')",
        ),
        (
            "final: [z0, z1]",
            "final: [z0, z3]",
            "problem.yaml:10: relaxations.wfse.final[1]: unknown state 'z3' (states: 'z0', 'z1')",
        ),
        (
            "states: [z0, z1]",
            "states: [z0, z1, z0]",
            "problem.yaml:8: relaxations.wfse.states[2]: duplicate state 'z0' (also states[0])",
        ),
        (
            "states: [z0, z1]",
            "states: []",
            "problem.yaml:8: relaxations.wfse.states: expected a list of state names with at least 1 item, got []",
        ),
        (
            "{src: z0, dst: z1, from: a",
            "{src: z0, dst: z9, from: a",
            "problem.yaml:12: relaxations.wfse.transitions[0].dst: unknown state 'z9' (states: 'z0', 'z1')",
        ),
        (
            "from: a, to: null, cost: 1",
            "from: a, to: a, cost: 1",
            "problem.yaml:13: relaxations.wfse.transitions[1]: from and to are the same proposition 'a' "
            "(the rule would change nothing)",
        ),
        (
            "from: a, to: null, cost: 1",
            "from: null, to: null, cost: 1",
            "problem.yaml:13: relaxations.wfse.transitions[1]: from and to cannot both be null "
            "(a rule substitutes, deletes or inserts one proposition)",
        ),
        (
            "from: a, to: null, cost: 1",
            "from: a, to: null, cost: -1",
            "problem.yaml:13: relaxations.wfse.transitions[1].cost: expected a number >= 0, got -1",
        ),
        ("    initial: z0\n", "", "problem.yaml:7: relaxations.wfse: missing required key 'initial'"),
        (
            "  wfse:",
            "  wsfe:",
            "problem.yaml:7: relaxations: unknown key 'wsfe' (did you mean 'wfse'? expected one of: wfse)",
        ),
    ],
)
def test_bad_wfse(files, old, new, expected):
    assert old in WFSE
    assert files.error(WFSE.replace(old, new)) == expected


def test_wfse_same_letter_between_states_is_allowed(files):
    p = files.load(WFSE.replace("from: a, to: b, cost: 5", "from: a, to: a, cost: 0"))
    assert p.relaxations["wfse"]["transitions"][0]["to"] == "a"


def test_huge_numbers(files, base):
    msg = files.error(base.replace("lambda: 1.0", "lambda: 1" + "0" * 400))
    assert msg.startswith("problem.yaml:10: lambda: expected a number >= 0, got 1000")
    msg = files.error(base.replace("lambda: 1.0", "lambda: 1" + "0" * 5000))
    assert msg.startswith("problem.yaml:10: malformed YAML: cannot read '1000")


def test_osm_weights_speeds_and_snap_threshold(files, tmp_path):
    (tmp_path / "li.osm.pbf").write_bytes(b"")
    text = """\
        environment:
          osm: {file: li.osm.pbf, weight: travel_time, speeds: {residential: 30}, fallback_speed: 50}
          start: {point: [47.14, 9.52]}
          max_snap_m: 100
        formula: F a
        """
    files.write(text, "p.yaml")
    p = load_problem("p.yaml")
    assert p.environment.map.weight == "travel_time" and p.environment.max_snap_m == 100
    assert p.environment.map.speeds == {"residential": 30.0} and p.environment.map.fallback_speed == 50.0
    msg = files.error(text.replace("travel_time", "fastest"))
    assert "environment.osm.weight" in msg and "length" in msg and "travel_time" in msg
    assert "a speed in km/h" in files.error(text.replace("residential: 30", "residential: fast"))
    assert "max_snap_m" in files.error(text.replace("max_snap_m: 100", "max_snap_m: -1"))
