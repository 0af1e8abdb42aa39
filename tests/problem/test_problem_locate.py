"""Errors raised after validation (environment loader, translator...) get the file and line."""

import pytest

from tlplan.errors import AutomatonError, EnvironmentLoadError, FormulaSyntaxError, ProblemError
from tlplan.problem import with_overrides


def test_locate_env_loader_error(files, base):
    p = files.load(base)
    err = p.locate(ProblemError("cell [5, 7] is an obstacle", path=("environment", "labels", "bread_s", 0)))
    assert isinstance(err, ProblemError)
    assert str(err) == "problem.yaml:4: environment.labels.bread_s[0]: cell [5, 7] is an obstacle"
    assert err.path == ("environment", "labels", "bread_s", 0)
    assert err.reason == "cell [5, 7] is an obstacle"


def test_located_context_manager(files, base):
    p = files.load(base)
    with pytest.raises(ProblemError) as info:
        with p.located(("environment",)):
            raise ProblemError("node 5 is not in the graph", path=("environment", "start"))
    assert str(info.value) == "problem.yaml:5: environment.start: node 5 is not in the graph"


def test_deepest_existing_prefix(files, base):
    p = files.load(base)
    err = p.locate(ProblemError("x", path=("environment", "grid", "obstacle_rects", 3)))
    assert str(err) == "problem.yaml:3: environment.grid.obstacle_rects[3]: x"


def test_relative_and_empty_paths_use_the_prefix(files, base):
    p = files.load(base)
    with pytest.raises(ProblemError) as info:
        with p.located(("environment", "labels")):
            raise ProblemError("no feature", path=("bread_s", 0))
    assert str(info.value) == "problem.yaml:4: environment.labels.bread_s[0]: no feature"
    with pytest.raises(ProblemError) as info:
        with p.located(("relaxations",)):
            raise ProblemError("bad")
    assert str(info.value) == "problem.yaml:7: relaxations: bad"


def test_other_errors_keep_their_class(files, base):
    p = files.load(base)
    with pytest.raises(FormulaSyntaxError) as info:
        with p.located(("formula",)):
            raise FormulaSyntaxError("unexpected ')'", "F a)", 3)
    assert str(info.value) == "problem.yaml:6: formula: unexpected ')'\n  F a)\n     ^"
    assert info.value.column == 3
    with pytest.raises(EnvironmentLoadError, match=r"^problem.yaml:2: environment: map.pbf: corrupt$"):
        with p.located(("environment",)):
            raise EnvironmentLoadError("map.pbf: corrupt")


def test_located_once(files, base):
    p = files.load(base)
    with pytest.raises(AutomatonError) as info:
        with p.located(("formula",)):
            with p.located(("formula",)):
                raise AutomatonError("no states")
    assert str(info.value) == "problem.yaml:6: formula: no states"


def test_non_tlplan_errors_pass_through(files, base):
    p = files.load(base)
    with pytest.raises(KeyError):
        with p.located(()):
            raise KeyError("bug")


def test_with_overrides(files, base):
    p = files.load(base)
    q = with_overrides(p, lam=2, gamma=4, heuristic="paper")
    assert (q.lam, q.gamma, q.heuristic) == (2.0, 4.0, "paper")
    assert (p.lam, p.gamma, p.heuristic) == (1.0, 15.0, None)
    assert with_overrides(p).gamma == 15.0
    with pytest.raises(ProblemError, match=r"^lambda: expected a number >= 0, got -1$"):
        with_overrides(p, lam=-1)
    with pytest.raises(ProblemError, match=r"^heuristic: expected one of 'admissible', 'zero', 'paper', got 'x'$"):
        with_overrides(p, heuristic="x")
    # the located error still works on the copy
    assert str(q.locate(ProblemError("x", path=("gamma",)))) == "problem.yaml:11: gamma: x"
