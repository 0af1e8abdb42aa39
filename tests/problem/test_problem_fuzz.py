"""Whatever the file holds, loading it raises ProblemError or succeeds -- never anything else."""

import copy

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tlplan.errors import ProblemError
from tlplan.problem import load_problem

KEYS = [
    "name",
    "environment",
    "grid",
    "osm",
    "graphml",
    "dimacs",
    "size",
    "connectivity",
    "obstacles",
    "obstacle_rects",
    "labels",
    "random_labels",
    "seed",
    "counts",
    "start",
    "formula",
    "hoa",
    "relaxations",
    "from",
    "to",
    "cost",
    "wfse",
    "states",
    "initial",
    "final",
    "transitions",
    "src",
    "dst",
    "lambda",
    "gamma",
    "heuristic",
    "file",
    "place",
    "point",
    "tags",
    "a",
    "b",
    "x",
]
scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-5, 30),
    st.floats(allow_nan=True),
    st.sampled_from(["F a", "a", "z0", "drive", "paper", "", "G b", "F (", "x.gr", "..", "[1]"]),
    st.text(max_size=8),
)
values = st.recursive(
    scalars,
    lambda inner: st.one_of(st.lists(inner, max_size=4), st.dictionaries(st.sampled_from(KEYS), inner, max_size=5)),
    max_leaves=25,
)
problems = st.fixed_dictionaries(
    {}, optional={k: values for k in ["environment", "formula", "relaxations", "lambda", "gamma", "name", "heuristic"]}
)
SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def _check(files, text):
    files.write(text) if isinstance(text, str) else (files.dir / "problem.yaml").write_bytes(text)
    try:
        load_problem("problem.yaml")
    except ProblemError as err:
        message = str(err)
        assert message.startswith("problem.yaml")
        assert "Traceback" not in message


@SETTINGS
@given(problems)
def test_random_mappings(files, data):
    _check(files, yaml.safe_dump(data))


@SETTINGS
@given(st.lists(st.tuples(st.integers(0, 400), st.integers(0, 3), st.text(max_size=3)), max_size=4))
def test_random_edits_of_a_valid_file(files, base, edits):
    text = base
    for pos, cut, insert in edits:
        pos = min(pos, len(text))
        text = text[:pos] + insert + text[pos + cut :]
    _check(files, text)


@SETTINGS
@given(st.binary(max_size=60))
def test_random_bytes(files, data):
    _check(files, data)


def _paths(x, prefix=()):
    yield prefix
    if isinstance(x, dict):
        for k, v in x.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from _paths(v, prefix + (i,))


WFSE_DOC = {
    "wfse": {
        "states": ["z0", "z1"],
        "initial": "z0",
        "final": ["z1"],
        "transitions": [{"src": "z0", "dst": "z1", "from": "bread_s", "to": None, "cost": 1}],
    }
}


@SETTINGS
@given(st.data())
def test_random_replacements_in_a_valid_problem(files, base, data):
    doc = yaml.safe_load(base)
    if data.draw(st.booleans()):
        doc["relaxations"] = copy.deepcopy(WFSE_DOC)
    for _ in range(data.draw(st.integers(1, 3))):
        paths = [p for p in _paths(doc) if p]
        path = data.draw(st.sampled_from(paths))
        parent = doc
        for part in path[:-1]:
            parent = parent[part]
        if data.draw(st.booleans()) and isinstance(parent, dict):
            del parent[path[-1]]
        else:
            parent[path[-1]] = data.draw(values)
    _check(files, yaml.safe_dump(doc))
