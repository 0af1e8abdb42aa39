"""Whatever the file holds, loading it raises ProblemError or succeeds -- never anything else."""

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tlplan.errors import ProblemError
from tlplan.problem import load_problem

KEYS = ["name", "environment", "grid", "osm", "graphml", "dimacs", "size", "connectivity", "obstacles",
        "obstacle_rects", "labels", "random_labels", "seed", "counts", "start", "formula", "hoa", "relaxations",
        "from", "to", "cost", "wfse", "states", "initial", "final", "transitions", "src", "dst", "lambda",
        "gamma", "heuristic", "file", "place", "point", "tags", "a", "b", "x"]
scalars = st.one_of(st.none(), st.booleans(), st.integers(-5, 30), st.floats(allow_nan=True),
                    st.sampled_from(["F a", "a", "z0", "drive", "paper", "", "G b", "F (", "x.gr", "..", "[1]"]),
                    st.text(max_size=8))
values = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.sampled_from(KEYS), inner, max_size=5)), max_leaves=25)
problems = st.fixed_dictionaries({}, optional={k: values for k in ["environment", "formula", "relaxations",
                                                                  "lambda", "gamma", "name", "heuristic"]})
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
        text = text[:pos] + insert + text[pos + cut:]
    _check(files, text)


@SETTINGS
@given(st.binary(max_size=60))
def test_random_bytes(files, data):
    _check(files, data)
