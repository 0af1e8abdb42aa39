"""A campaign file: problems and the axes to cross, or an explicit list of cells.

```yaml
name: grids
problems: [grid20.yaml, "grid50*.yaml"]   # files or globs, relative to this file
heuristics: [admissible, zero, paper]
gammas: [4, 15]                           # the paper heuristic's only
lambdas: [1, 10]                          # default: each problem's lambda
seeds: "1:5:1"                            # random_labels seeds (problems that have them)
time_limit: 60                            # per cell, seconds
cells:                                    # more cells, each given in full
  - {problem: grid100.yaml, heuristic: paper, gamma: 100}
```

Every cell is resolved here, in the process that reads the campaign, to the
values it will run with (the problem's own lambda, gamma and heuristic fill
what the campaign leaves open), so that a rerun can tell which cells are
already recorded.  A problem file that does not load becomes cells that fail
with its message; the campaign itself stops only on mistakes in its own file.
"""

from __future__ import annotations

import glob
import os
from dataclasses import dataclass, field
from pathlib import Path

from tlplan.errors import ProblemError, TlplanError
from tlplan.problem import load_problem
from tlplan.schema import Enum, Int, ListOf, Map, Number, OneOrList, Str, Validator, fail, load_yaml
from tlplan.settings import DEFAULT_ENGINE, DEFAULT_HEURISTIC, ENGINES, HEURISTICS, resolve_search


class CampaignError(ProblemError):
    """A mistake in a campaign file (``file:LINE: key.path: reason``)."""


@dataclass(frozen=True)
class Cell:
    """One search of a campaign, with every value it runs with.

    ``problem`` is the file as the results show it (relative to the campaign's
    folder when inside it), ``path`` the file itself.  ``gamma`` is None unless
    the heuristic is ``paper``; ``seed`` is None for the problem's own labels;
    ``side`` makes a grid problem ``side x side`` (``tlplan study env-size``).
    ``error`` is set for a cell that cannot run (its problem does not load).
    """

    problem: str
    path: str
    heuristic: str
    engine: str
    gamma: float | None
    lam: float | None
    seed: int | None
    time_limit: float | None = None
    max_expanded: int | None = None
    memory_limit: float | None = None
    side: int | None = None
    error: str | None = field(default=None, compare=False)

    def key(self) -> tuple:
        """What names the cell in a results file (see :func:`tlplan.report.rows.row_key`)."""
        return (self.problem, self.heuristic, self.engine, self.gamma, self.lam, self.seed)

    def params(self) -> dict:
        """The cell's columns of a results row."""
        return {
            "problem": self.problem,
            "heuristic": self.heuristic,
            "engine": self.engine,
            "gamma": self.gamma,
            "lambda": self.lam,
            "seed": self.seed,
        }


@dataclass
class Campaign:
    """A loaded campaign: its cells in order and what it warns about."""

    name: str
    path: Path
    cells: list[Cell]
    warnings: list[str] = field(default_factory=list)


class Values(Validator):
    """Numbers: one, a list, or a ``"0,1,10:30:10"`` string as ``--gammas`` takes."""

    def __init__(self, integer: bool = False):
        self.integer = integer
        item = Int(min=0) if integer else Number(min=0)
        self.numbers = OneOrList(item)
        self.what = f"{'an integer' if integer else 'a number'}, a list of them or a string such as '1:10:1'"

    def accepts(self, x):
        return isinstance(x, str) or self.numbers.accepts(x)

    def __call__(self, x, path, doc):
        from tlplan.studies import parse_values

        if isinstance(x, str):
            try:
                return parse_values(x, "value list", integer=self.integer)
            except TlplanError as err:
                fail(str(err).removeprefix("value list: "), path)
        values = self.numbers(x, path, doc)
        return [int(v) if self.integer else float(v) for v in values]


_AXES = {
    "heuristics": OneOrList(Enum(*HEURISTICS)),
    "engines": OneOrList(Enum(*ENGINES)),
    "gammas": Values(),
    "lambdas": Values(),
    "seeds": Values(integer=True),
}
_LIMITS = {
    "time_limit": Number(min=0),
    "max_expanded": Int(min=0),
    "memory_limit": Number(min=1),
}
CELL = Map(
    required={"problem": Str(what="a problem file")},
    optional={
        "heuristic": Enum(*HEURISTICS),
        "engine": Enum(*ENGINES),
        "gamma": Number(min=0),
        "lambda": Number(min=0),
        "seed": Int(min=0),
        **_LIMITS,
    },
    what="a cell {problem: FILE, heuristic: ..., gamma: ..., lambda: ..., seed: ...}",
)
CAMPAIGN = Map(
    optional={
        "name": Str(what="a name"),
        "problems": OneOrList(Str(what="a problem file or glob")),
        **_AXES,
        **_LIMITS,
        "cells": ListOf(CELL, what="a list of cells"),
    },
    what="a mapping with keys problems, heuristics, gammas, ... or cells",
)


def load_campaign(path: str | Path) -> Campaign:
    """Read a campaign file and resolve its cells.

    Raises
    ------
    CampaignError
        For a mistake in the campaign file (a key, a value, a glob that matches nothing).
    """
    path = Path(path)
    if not path.is_file():
        raise CampaignError(f"{path}: no such campaign file")
    doc = load_yaml(path, str(path))
    try:
        if not isinstance(doc.data, dict):
            fail("expected a mapping with keys problems, heuristics, gammas, ... or cells", (), line=1)
        spec = CAMPAIGN(doc.data, (), doc)
        if not spec.get("problems") and not spec.get("cells"):
            fail("a campaign needs problems: (files or globs) or cells:", ())
        return _Resolver(path, spec).campaign()
    except ProblemError as err:
        located = doc.locate(err)
        raise CampaignError(str(located), path=located.path) from None


class _Resolver:
    """Turns a validated campaign mapping into cells, loading each problem once."""

    def __init__(self, path: Path, spec: dict):
        self.path, self.spec = path, spec
        self.base_dir = path.parent.resolve()
        self.problems: dict[Path, object] = {}
        self.warnings: list[str] = []
        self.limits = {key: spec.get(key) for key in _LIMITS}

    def campaign(self) -> Campaign:
        cells: dict[tuple, Cell] = {}
        for i, pattern in enumerate(self.spec.get("problems", [])):
            for file in self._expand(pattern, ("problems", i)):
                for cell in self._crossed(file):
                    cells.setdefault(cell.key(), cell)
        for i, entry in enumerate(self.spec.get("cells", [])):
            (file,) = self._expand(entry["problem"], ("cells", i, "problem"), glob_ok=False)
            cell = self._cell(file, entry.get("heuristic"), entry.get("engine"), entry)
            cells.setdefault(cell.key(), cell)
        name = self.spec.get("name") or self.path.stem
        return Campaign(name, self.path, list(cells.values()), self.warnings)

    def _expand(self, pattern: str, where: tuple, glob_ok: bool = True) -> list[Path]:
        full = Path(pattern).expanduser()
        full = full if full.is_absolute() else self.base_dir / full
        if glob_ok and glob.has_magic(str(full)):
            files = sorted(Path(f) for f in glob.glob(str(full)) if Path(f).is_file())
            if not files:
                fail(f"{pattern!r} matches no file", where)
            return files
        if not full.is_file():
            fail(f"{pattern!r}: no such problem file", where)
        return [full]

    def _problem(self, file: Path):
        """The loaded problem, or the error text of a problem that does not load."""
        if file not in self.problems:
            try:
                self.problems[file] = load_problem(file)
            except TlplanError as err:
                self.problems[file] = str(err)
        return self.problems[file]

    def _crossed(self, file: Path) -> list[Cell]:
        problem = self._problem(file)
        seeds = self.spec.get("seeds") or [None]
        env = None if isinstance(problem, str) else problem.environment
        if seeds != [None] and env is not None and env.random_labels is None:
            self.warnings.append(f"{self.path}: seeds: {self._shown(file)} has no random_labels; it runs unseeded")
            seeds = [None]
        cells = []
        for seed in seeds:
            for lam in self.spec.get("lambdas") or [None]:
                for heuristic in self.spec.get("heuristics") or [None]:
                    for engine in self.spec.get("engines") or [None]:
                        gammas = self.spec.get("gammas") or [None]
                        for gamma in gammas if self._heuristic(problem, heuristic) == "paper" else [None]:
                            values = {"seed": seed, "lambda": lam, "gamma": gamma}
                            cells.append(self._cell(file, heuristic, engine, values))
        return cells

    @staticmethod
    def _heuristic(problem, heuristic: str | None) -> str:
        own = None if isinstance(problem, str) else problem.heuristic
        return heuristic or own or DEFAULT_HEURISTIC

    def _cell(self, file: Path, heuristic: str | None, engine: str | None, values: dict) -> Cell:
        problem = self._problem(file)
        loaded = not isinstance(problem, str)
        gamma, lam = values.get("gamma"), values.get("lambda")
        if loaded:
            chosen = resolve_search(problem, heuristic=heuristic, gamma=gamma, lam=lam)
            heuristic, gamma, lam = chosen.heuristic, chosen.gamma, chosen.lam
        else:  # the cell records the file's error; its values stay as the campaign gave them
            heuristic = self._heuristic(problem, heuristic)
            gamma = gamma if heuristic == "paper" else None
        return Cell(
            problem=self._shown(file),
            path=str(file),
            heuristic=heuristic,
            engine=engine or DEFAULT_ENGINE,
            gamma=None if gamma is None else float(gamma),
            lam=None if lam is None else float(lam),
            seed=values.get("seed"),
            error=None if loaded else problem,
            **{key: values.get(key, limit) for key, limit in self.limits.items()},
        )

    def _shown(self, file: Path) -> str:
        relative = os.path.relpath(file, self.base_dir)
        return str(file) if relative.startswith("..") else relative
