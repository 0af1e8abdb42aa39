"""YAML loading: line numbers, malformed input, duplicates, odd scalars."""

import pytest

from tlplan.errors import ProblemError
from tlplan.problem import load_problem
from tlplan.schema import format_path, parse_yaml


def test_lines_of_key_paths():
    doc = parse_yaml("a: 1\nb:\n  c: [x,\n    y]\n  d:\n    - 1\n    - {e: 2}\n", "f.yaml")
    assert doc.data == {"a": 1, "b": {"c": ["x", "y"], "d": [1, {"e": 2}]}}
    assert doc.line_of(()) == 1
    assert doc.line_of(("a",)) == 1
    assert doc.line_of(("b",)) == 2
    assert doc.line_of(("b", "c", 1)) == 4
    assert doc.line_of(("b", "d", 1, "e")) == 7
    # a path that does not exist: its deepest existing prefix
    assert doc.line_of(("b", "d", 1, "zz", 3)) == 7
    assert doc.line_of(("nope",)) == 1


def test_format_path():
    assert format_path(("relaxations", 1, "cost")) == "relaxations[1].cost"
    assert format_path(("environment", "labels", "bread_s", 0)) == "environment.labels.bread_s[0]"
    assert format_path(("a", "b c")) == "a['b c']"
    assert format_path(()) == ""


def test_malformed_yaml(files):
    msg = files.error("environment:\n  grid: {size: [20, 20]\nformula: F a\n")
    assert msg.startswith("problem.yaml:3: malformed YAML: ")
    assert "expected ',' or '}'" in msg


def test_malformed_yaml_bad_indentation(files):
    msg = files.error("environment:\n  grid: 1\n start: 2\n")
    assert msg.startswith("problem.yaml:3: malformed YAML: ")


def test_tab_indentation(files):
    msg = files.error("environment:\n\tgrid: 1\n")
    assert msg.startswith("problem.yaml:2: malformed YAML: ")


def test_two_documents(files):
    msg = files.error("a: 1\n---\nb: 2\n")
    assert msg.startswith("problem.yaml:2: malformed YAML: ")
    assert "single document" in msg


def test_duplicate_top_level_key(files, base):
    msg = files.error(base + "gamma: 3\n")
    assert msg == "problem.yaml:12: duplicate key 'gamma' (first on line 11)"


def test_duplicate_nested_key(files):
    msg = files.error("environment:\n  start: [0, 0]\n  grid: {size: [2, 2]}\n  start: [1, 1]\nformula: F a\n")
    assert msg == "problem.yaml:4: environment: duplicate key 'start' (first on line 2)"


def test_duplicate_key_in_flow_mapping(files):
    msg = files.error("environment:\n  labels: {a: [[0, 0]], a: [[1, 1]]}\n")
    assert msg == "problem.yaml:2: environment.labels: duplicate key 'a' (first on line 2)"


@pytest.mark.parametrize("text", ["", "\n\n", "# just a comment\n", "---\n", "null\n"])
def test_empty_file(files, text):
    assert (
        files.error(text)
        == "problem.yaml:1: empty problem file (expected a mapping with keys environment, formula, ...)"
    )


@pytest.mark.parametrize("text, got", [("- a\n- b\n", "['a', 'b']"), ("42\n", "42"), ("'F a'\n", "'F a'")])
def test_top_level_not_a_mapping(files, text, got):
    assert files.error(text) == f"problem.yaml:1: expected a mapping with keys environment, formula, ..., got {got}"


def test_missing_file(files):
    with pytest.raises(ProblemError) as info:
        load_problem("nope.yaml")
    assert str(info.value) == "nope.yaml: no such problem file"


def test_directory(files):
    (files.dir / "d.yaml").mkdir()
    with pytest.raises(ProblemError, match="d.yaml: is a directory"):
        load_problem("d.yaml")


def test_not_utf8(files):
    (files.dir / "problem.yaml").write_bytes(b"name: x\nformula: '\xff'\n")
    with pytest.raises(ProblemError) as info:
        load_problem("problem.yaml")
    assert str(info.value) == "problem.yaml:2: not UTF-8 text"


def test_control_character(files):
    (files.dir / "problem.yaml").write_text("name: x\nformula: 'a\x07'\n")
    with pytest.raises(ProblemError) as info:
        load_problem("problem.yaml")
    assert str(info.value).startswith("problem.yaml:2: malformed YAML: ")


def test_non_scalar_key(files):
    msg = files.error("environment:\n  ? [a, b]\n  : 1\n")
    assert msg == "problem.yaml:2: environment: a key must be a plain name, not a list"


def test_unsupported_tag(files):
    assert files.error("environment: !!set {a, b}\n") == "problem.yaml:1: unsupported YAML tag 'tag:yaml.org,2002:set'"
    assert files.error("formula: !foo x\n").startswith("problem.yaml:1: malformed YAML: ")


def test_recursive_alias(files):
    assert files.error("environment: &e\n  x: *e\n") == "problem.yaml:2: malformed YAML: recursive alias"


def test_merge_keys_and_aliases():
    doc = parse_yaml("base: &b {x: 1, y: 2}\nother:\n  <<: *b\n  y: 3\nlist: [*b]\n")
    assert doc.data["other"] == {"x": 1, "y": 3}
    assert doc.data["list"] == [{"x": 1, "y": 2}]


def test_keys_are_strings():
    # YAML 1.1 would read these keys as booleans/ints/null
    assert parse_yaml("on: 1\nno: 2\n3: 3\nnull: 4\n").data == {"on": 1, "no": 2, "3": 3, "null": 4}


def test_exponent_floats_without_dot():
    # PyYAML's resolver reads 1e3 as a string; a plain scalar like that is a number here
    assert parse_yaml("a: 1e3\nb: -2.5E-1\nc: '1e3'\n").data == {"a": 1000.0, "b": -0.25, "c": "1e3"}


def test_bare_word_boolean_hint(files, base):
    msg = files.error(base.replace("to: null", "to: no"))
    assert msg == (
        "problem.yaml:9: relaxations[1].to: expected a proposition name matching [a-z_][a-z0-9_]* "
        'or null, got false (YAML reads the bare word no as false; quote it: "no")'
    )


def test_bad_explicit_scalar_tag(files):
    assert files.error("a: !!int xyz\n") == "problem.yaml:1: malformed YAML: cannot read 'xyz' as !!int"


def test_libyaml_and_pure_python_agree(monkeypatch, base):
    import tlplan.schema as schema

    text = base + "x: &a {p: [1, 'two', 3.5, null, yes, 1e3]}\ny:\n  <<: *a\n  q: |\n    block\n"
    fast = parse_yaml(text)
    monkeypatch.setattr(schema, "_FAST_LOADER", None)
    slow = parse_yaml(text)
    assert (fast.data, fast.lines, fast.raw) == (slow.data, slow.lines, slow.raw)
