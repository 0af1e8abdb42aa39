"""A YAML problem file -> a validated :class:`Problem`.

Everything that can be checked without loading a map is checked here, before
any work: the shape of every key (see ``docs/problem-format.md``), grid cells
inside the grid and off obstacles, referenced files present, the formula
parsing and being co-safe, relaxation rules being sensible.  Every error is a
:class:`~tlplan.errors.ProblemError` whose message reads
``problem.yaml:14: relaxations[1].cost: expected a number >= 0, got 'five'``.

Errors found later (by the environment loader, the translator...) carry a key
path; :meth:`Problem.located` adds the file and line to them.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Iterable, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tlplan.errors import FormulaError, ProblemError, TlplanError
from tlplan.inputs import MAX_AUTOMATON_BYTES, is_stdin, read_bytes
from tlplan.schema import (
    Bool,
    DictOf,
    Enum,
    Int,
    ListOf,
    LocatedYAML,
    Map,
    Nullable,
    Number,
    OneOf,
    OneOrList,
    Str,
    Tuple,
    Variant,
    fail,
    format_path,
    load_yaml,
    parse_yaml,
    show,
)
from tlplan.settings import ARC_WEIGHTS, DEFAULT_LAMBDA, DEFAULT_NETWORK_TYPE, ENV_KINDS, HEURISTICS, NETWORK_TYPES
from tlplan.specs import (
    DimacsSpec,
    EnvironmentSpec,
    GraphmlSpec,
    GridSpec,
    LabelRef,
    MapSpec,
    NodeRef,
    OsmSpec,
    PointRef,
    RandomLabelsSpec,
    TagRef,
)

__all__ = ["Problem", "load_problem", "parse_problem", "task_problem", "with_overrides", "PROP_PATTERN"]

PROP_PATTERN = r"[a-z_][a-z0-9_]*"
#: Maps whose points snap to nodes by great-circle distance, so ``max_snap_m`` applies.
_SNAPPING_KINDS = ("osm", "graphml")
#: The most cells a grid may have (a cell costs ~300 bytes once built: 10 million are ~3 GB).
MAX_GRID_CELLS = 10_000_000

# ---------------------------------------------------------------------------
# the schema

PROP = Str(PROP_PATTERN, what=f"a proposition name matching {PROP_PATTERN}")
FILE = Str(what="a file name")
SPEED = Number(above=0, what="a speed in km/h > 0")
CELL = Tuple(Int(min=0), Int(min=0), what="a [row, col] cell of integers >= 0")


def _single_cell_hint(value, path, doc):
    if len(value) == 2 and all(isinstance(v, int) and not isinstance(v, bool) for v in value):
        fail(f"expected a list of [row, col] cells, got {show(value)} (for one cell write [{show(value)}])", path)


CELLS = ListOf(CELL, what="a list of [row, col] cells", check=_single_cell_hint)
RECT = Tuple(
    Int(min=0),
    Int(min=0),
    Int(min=0),
    Int(min=0),
    what="an [r0, c0, r1, c1] rectangle of integers >= 0 with r0 <= r1 and c0 <= c1",
    check=lambda r: r[0] <= r[2] and r[1] <= r[3],
)
LATLON = Tuple(
    Number(min=-90, max=90),
    Number(min=-180, max=180),
    what="a [lat, lon] point in degrees (lat in [-90, 90], lon in [-180, 180])",
)
XY = Tuple(Number(), Number(), what="a [lat, lon] (or [y, x]) point of numbers")
TAG_VALUE = OneOf(
    Str(),
    Enum(True),
    ListOf(Str(), what="a non-empty list of strings", min_len=1),
    what="a string, a list of strings or true",
)
TAGS = DictOf(Str(what="a tag key"), TAG_VALUE, what="a tag query like {amenity: fuel}", min_len=1)


def _node_ref(point, tags: bool):
    """Validator of one node reference (or label entry) on a graph."""
    if tags:
        entry = Map(
            optional={"tags": TAGS, "point": point},
            exactly_one=[("tags", "point")],
            what="{tags: {...}} or {point: [lat, lon]}",
        )
        return OneOf(Int(), Str(), entry, what="a node id, {tags: {...}} or {point: [lat, lon]}")
    entry = Map(required={"point": point}, what="{point: [lat, lon]}")
    return OneOf(Int(), Str(), entry, what="a node id or {point: [lat, lon]}")


COUNT = OneOf(
    Int(min=0),
    Tuple(Int(min=0), Int(min=0), what="a [min, max] range with 0 <= min <= max", check=lambda r: r[0] <= r[1]),
    what="a count (an integer >= 0) or a [min, max] range",
)
RANDOM_LABELS = Map(
    required={"counts": DictOf(PROP, COUNT, what="a mapping of propositions to counts")},
    optional={"seed": (Int(min=0), 0), "exclude_start": (Bool(), True)},
    what="a mapping {seed: N, counts: {...}}",
)

KIND_SCHEMAS = {
    "grid": Map(
        required={"size": Tuple(Int(min=1), Int(min=1), what="a [rows, cols] size of integers >= 1")},
        optional={
            "connectivity": (Enum(4, 8), 4),
            "obstacles": (CELLS, []),
            "obstacle_rects": ListOf(RECT, what="a list of [r0, c0, r1, c1] rectangles"),
        },
        what="a grid mapping {size: [rows, cols], ...}",
    ),
    "osm": Map(
        optional={
            "file": FILE,
            "place": Str(what="a place name"),
            "network_type": (Enum(*NETWORK_TYPES), DEFAULT_NETWORK_TYPE),
            "weight": (Enum(*ARC_WEIGHTS), ARC_WEIGHTS[0]),
            "speeds": DictOf(Str(what="a highway type"), SPEED, what="a mapping of highway types to km/h"),
            "fallback_speed": SPEED,
        },
        exactly_one=[("file", "place")],
        what="an osm mapping {file: FILE} or {place: NAME}",
    ),
    "graphml": Map(
        required={"file": FILE},
        optional={"weight": (Str(what="an edge attribute name"), "length")},
        what="a graphml mapping {file: FILE}",
    ),
    "dimacs": Map(required={"graph": FILE}, optional={"coordinates": FILE}, what="a dimacs mapping {graph: FILE.gr}"),
}
_LABEL_VALUES = {
    "grid": CELLS,
    "osm": OneOrList(_node_ref(LATLON, True), what="a list of node ids, {tags: {...}} or {point: [lat, lon]}"),
    "graphml": OneOrList(_node_ref(XY, True), what="a list of node ids, {tags: {...}} or {point: [lat, lon]}"),
    "dimacs": OneOrList(_node_ref(XY, False), what="a list of node ids or {point: [lat, lon]}"),
}
_STARTS = {
    "grid": CELL,
    "osm": _node_ref(LATLON, False),
    "graphml": _node_ref(XY, False),
    "dimacs": _node_ref(XY, False),
}
ENVIRONMENT = Variant(
    {
        kind: Map(
            required={kind: KIND_SCHEMAS[kind], "start": _STARTS[kind]},
            optional={
                "labels": (DictOf(PROP, _LABEL_VALUES[kind], what="a mapping of propositions to nodes"), {}),
                "random_labels": RANDOM_LABELS,
                **({"max_snap_m": Number(min=0, what="a distance in metres >= 0")} if kind in _SNAPPING_KINDS else {}),
            },
            what="an environment mapping",
        )
        for kind in ENV_KINDS
    },
    what="an environment mapping with one of grid, osm, graphml, dimacs",
)

FORMULA = OneOf(
    Str(what="a formula string"),
    Map(required={"hoa": FILE}, what="{hoa: FILE}"),
    what="a formula string or {hoa: FILE}",
)


def _check_edit(value, path, doc, same_ok=False):
    a, b = value["from"], value["to"]
    if a is None and b is None:
        fail("from and to cannot both be null (a rule substitutes, deletes or inserts one proposition)", path)
    if a == b and not same_ok:
        fail(f"from and to are the same proposition {a!r} (the rule would change nothing)", path)


RULE = Map(
    required={"from": Nullable(PROP), "to": Nullable(PROP), "cost": Number(min=0)},
    what="a rule {from: PROP, to: PROP, cost: NUMBER}",
    check=_check_edit,
)
STATE = OneOf(Str(), Int(), what="a state name (a string or an integer)")
TRANSITION = Map(
    required={"src": STATE, "dst": STATE, "from": Nullable(PROP), "to": Nullable(PROP), "cost": Number(min=0)},
    what="a transition {src, dst, from, to, cost}",
    check=lambda v, p, d: _check_edit(v, p, d, same_ok=v["src"] != v["dst"]),
)


def _check_wfse(w, path, doc):
    states = {}
    for i, s in enumerate(w["states"]):
        if s in states:
            fail(f"duplicate state {show(s)} (also states[{states[s]}])", path + ("states", i))
        states[s] = i
    names = ", ".join(show(s) for s in states)

    def known(s, where):
        if s not in states:
            fail(f"unknown state {show(s)} (states: {names})", path + where)

    known(w["initial"], ("initial",))
    for i, s in enumerate(w["final"]):
        known(s, ("final", i))
    for i, t in enumerate(w["transitions"]):
        known(t["src"], ("transitions", i, "src"))
        known(t["dst"], ("transitions", i, "dst"))


WFSE = Map(
    required={
        "states": ListOf(STATE, what="a list of state names", min_len=1),
        "initial": STATE,
        "final": ListOf(STATE, what="a list of state names", min_len=1),
        "transitions": ListOf(TRANSITION, what="a list of transitions"),
    },
    what="a WFSE {states, initial, final, transitions}",
    check=_check_wfse,
)
RELAXATIONS = Nullable(
    OneOf(
        ListOf(RULE, what="a list of rules"),
        Map(required={"wfse": WFSE}, what="{wfse: {...}}"),
        what="a list of rules or {wfse: {...}}",
    )
)
#: The keys of a problem besides its environment (what :func:`task_problem` validates).
TASK_KEYS = {
    "name": Str(what="a name"),
    "relaxations": (RELAXATIONS, None),
    "lambda": (Number(min=0), DEFAULT_LAMBDA),
    "gamma": (Nullable(Number(min=0)), None),
    "heuristic": (Nullable(Enum(*HEURISTICS)), None),
}
TOP = Map(
    required={"environment": ENVIRONMENT, "formula": FORMULA},
    optional=TASK_KEYS,
    what="a mapping with keys environment, formula, ...",
)
TASK = Map(
    required={"formula": Str(what="a formula string")},
    optional=TASK_KEYS,
    what="a task mapping with keys formula, relaxations, ...",
)

# ---------------------------------------------------------------------------
# the problem


@dataclass
class Problem:
    """A validated problem file.

    Attributes
    ----------
    path : Path
        The problem file, as given.
    base_dir : Path
        Its folder (absolute); relative file names resolve against it.
    name : str
        ``name:`` or the file's stem.
    environment : EnvironmentSpec or None
        The validated ``environment:`` mapping as a typed spec
        (:mod:`tlplan.specs`), defaults filled in (no labels, grid
        ``connectivity`` 4, osm ``network_type`` ``"drive"`` and ``weight``
        ``"length"``, graphml ``weight`` ``"length"``, random_labels ``seed`` 0
        and ``exclude_start`` true); a label given as one entry becomes a
        one-entry tuple, relative file names are joined to ``base_dir``.  None
        for a :func:`task_problem` (its environment is built elsewhere).
    formula : str or None
        The formula text (None when the formula is an automaton file).
    hoa_path : Path or None
        The resolved ``formula: {hoa: FILE}``.
    relaxations : list of dict, dict or None
        Rule dicts ``{"from", "to", "cost"}`` (None for a deletion's ``to`` /
        an insertion's ``from``), or ``{"wfse": {...}}``, or None.
    lam : float
        ``lambda:`` (default 1).
    gamma : float or None
    heuristic : str or None
    warnings : list of str
        ``file:LINE: key.path: ...`` messages about unused propositions etc.
    files : dict of key path -> Path
        Every referenced file, resolved, e.g. ``("environment", "osm", "file")``.
    formula_atoms : tuple of str or None
        The formula's propositions (None if unknown).
    """

    path: Path
    base_dir: Path
    name: str
    environment: EnvironmentSpec | None
    formula: str | None
    hoa_path: Path | None
    relaxations: list | dict | None
    lam: float = DEFAULT_LAMBDA
    gamma: float | None = None
    heuristic: str | None = None
    warnings: list = field(default_factory=list)
    files: dict = field(default_factory=dict)
    formula_atoms: tuple | None = None
    source: LocatedYAML | None = field(default=None, repr=False, compare=False)

    @property
    def env_kind(self) -> str:
        """``"grid"``, ``"osm"``, ``"graphml"`` or ``"dimacs"``; ``"graph"`` for a :func:`task_problem`."""
        return "graph" if self.environment is None else self.environment.kind

    def line_of(self, path) -> int:
        """The line of ``path`` (or of its deepest prefix written in the file)."""
        return self.source.line_of(path) if self.source is not None else 1

    def locate(self, err: TlplanError, prefix: tuple = ()) -> TlplanError:
        """``err`` with ``file:LINE: key.path:`` in front of its message
        (:meth:`LocatedYAML.locate`; a path starting with a top-level key is
        taken as it is, any other relative to ``prefix``)."""
        return err if self.source is None else self.source.locate(err, prefix, top_keys=TOP.keys)

    @contextmanager
    def located(self, prefix: tuple = ()):
        """Re-raise any :class:`TlplanError` raised inside with file and line
        (see :meth:`locate`)::

            with problem.located(("environment",)):
                ts = load_environment(problem.environment, cache_dir)
        """
        try:
            yield self
        except TlplanError as err:
            located = self.locate(err, tuple(prefix))
            if located is err:
                raise
            raise located from err


def load_problem(path: str | Path) -> Problem:
    """Read and validate a problem file (``-``: from stdin; its files are then
    relative to the current directory).

    Raises
    ------
    ProblemError
        For every mistake in the file, with ``file:LINE: key.path: reason``.
    """
    path = Path(path)
    shown = "stdin" if is_stdin(path) else str(path)
    return _validated(load_yaml(path, shown), path, path.parent.resolve(), "stdin" if is_stdin(path) else path.stem)


def parse_problem(source: str | Mapping[str, Any], base_dir: str | Path = ".") -> Problem:
    """Validate a problem given as YAML text or as a mapping (what a problem file holds).

    Relative file names resolve against ``base_dir``.  Errors read as those of
    :func:`load_problem`: ``<string>:LINE: key.path: reason`` for YAML text,
    ``key.path: reason`` for a mapping (which has no lines).

    >>> problem = parse_problem({"environment": {"grid": {"size": [3, 3]}, "start": [0, 0],
    ...                                          "labels": {"a": [[2, 2]]}}, "formula": "F a"})
    >>> problem.name, problem.env_kind, problem.lam
    ('problem', 'grid', 1.0)
    >>> parse_problem({"environment": {"grid": {"size": [3, 3]}, "start": [5, 0]}, "formula": "F a"})
    Traceback (most recent call last):
    ...
    tlplan.errors.ProblemError: environment.start: cell [5, 0] is outside the 3x3 grid
    """
    if isinstance(source, str):
        doc, path = parse_yaml(source, "<string>"), Path("<string>")
    elif isinstance(source, Mapping):
        doc, path = LocatedYAML(_plain(source), ""), Path("<mapping>")
    else:
        raise TypeError(f"expected YAML text or a mapping, got {type(source).__name__}")
    return _validated(doc, path, Path(base_dir).resolve(), "problem")


def task_problem(
    formula: str,
    *,
    relaxations: Any = None,
    lam: float | None = None,
    gamma: float | None = None,
    heuristic: str | None = None,
    name: str = "graph",
    labels: Mapping[str, list] | None = None,
    warn_unused: bool = True,
) -> Problem:
    """A problem without an environment file (the environment is built elsewhere,
    e.g. from a networkx graph): the task's keys validated as in a problem file.

    ``labels`` (proposition -> nodes) only feeds :attr:`Problem.warnings`
    (``warn_unused`` False: no warning for labels the task does not use).
    """
    mapping = {"name": name, "formula": formula, "relaxations": relaxations, "gamma": gamma, "heuristic": heuristic}
    if lam is not None:
        mapping["lambda"] = lam
    doc = LocatedYAML(_plain(mapping), "")
    try:
        top = TASK(doc.data, (), doc)
        problem = Problem(
            path=Path(f"<{name}>"),
            base_dir=Path.cwd(),
            name=top["name"],
            environment=None,
            formula=top["formula"],
            hoa_path=None,
            relaxations=top["relaxations"],
            lam=float(top["lambda"]),
            gamma=None if top["gamma"] is None else float(top["gamma"]),
            heuristic=top["heuristic"],
            formula_atoms=_formula_atoms(top["formula"]),
            source=doc,
        )
    except ProblemError as err:
        raise doc.locate(err) from None
    problem.warnings = _warnings(problem, doc, dict(labels or {}), labels_at=("labels",), warn_unused=warn_unused)
    return problem


def _validated(doc: LocatedYAML, path: Path, base_dir: Path, default_name: str) -> Problem:
    try:
        return _build(doc, path, base_dir, default_name)
    except ProblemError as err:
        raise doc.locate(err) from None


def _plain(value: Any) -> Any:
    """A mapping given in Python as YAML would give it: lists for tuples, str for paths."""
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    return value


def with_overrides(
    problem: Problem, *, lam: float | None = None, gamma: float | None = None, heuristic: str | None = None
) -> Problem:
    """A copy of ``problem`` with command-line values replacing the file's
    (None keeps the file's value).  Raises :class:`ProblemError` for bad values."""
    changes: dict[str, Any] = {}
    for name, value, check in (
        ("lambda", lam, Number(min=0)),
        ("gamma", gamma, Number(min=0)),
        ("heuristic", heuristic, Enum(*HEURISTICS)),
    ):
        if value is not None:
            try:
                check(value, (name,), LocatedYAML(None, ""))
            except ProblemError as err:
                raise ProblemError(f"{name}: {err.reason}", path=(name,)) from None
            changes["lam" if name == "lambda" else name] = float(value) if name != "heuristic" else value
    return dataclasses.replace(problem, **changes)


# ---------------------------------------------------------------------------
# the work


def _build(doc: LocatedYAML, path: Path, base_dir: Path, default_name: str) -> Problem:
    if doc.data is None:
        fail("empty problem file (expected a mapping with keys environment, formula, ...)", (), line=1)
    top = TOP(doc.data, (), doc)
    env = top["environment"]
    kind = next(k for k in ENV_KINDS if k in env)
    if kind == "grid":
        _check_grid(env)
    files: dict[tuple, Path] = {}
    for key in ("file", "graph", "coordinates"):
        if isinstance(env[kind].get(key), str):
            where = ("environment", kind, key)
            files[where] = _existing_file(env[kind][key], base_dir, where)
    hoa_path = None
    formula = top["formula"]
    if isinstance(formula, dict):
        hoa_path = files[("formula", "hoa")] = _existing_file(formula["hoa"], base_dir, ("formula", "hoa"))
        formula, atoms = None, _hoa_atoms(hoa_path)
    else:
        atoms = _formula_atoms(formula)
    problem = Problem(
        path=path,
        base_dir=base_dir,
        name=top.get("name") or default_name,
        environment=_environment_spec(env, kind, base_dir),
        formula=formula,
        hoa_path=hoa_path,
        relaxations=top["relaxations"],
        lam=float(top["lambda"]),
        gamma=None if top["gamma"] is None else float(top["gamma"]),
        heuristic=top["heuristic"],
        files=files,
        formula_atoms=atoms,
        source=doc,
    )
    random_props = env["random_labels"]["counts"] if "random_labels" in env else {}
    problem.warnings = _warnings(problem, doc, env["labels"], random_props)
    return problem


def _environment_spec(env: dict, kind: str, base_dir: Path) -> EnvironmentSpec:
    """The typed spec of a validated ``environment:`` mapping (relative file names joined to ``base_dir``)."""
    random = env.get("random_labels")
    return EnvironmentSpec(
        map=_map_spec(kind, env[kind], base_dir),
        start=_node_spec(env["start"]),
        labels={prop: tuple(_label_spec(entry) for entry in entries) for prop, entries in env["labels"].items()},
        random_labels=None
        if random is None
        else RandomLabelsSpec(
            counts={prop: c if isinstance(c, int) else (c[0], c[1]) for prop, c in random["counts"].items()},
            seed=random["seed"],
            exclude_start=random["exclude_start"],
        ),
        max_snap_m=env.get("max_snap_m"),
    )


def _map_spec(kind: str, options: dict, base_dir: Path) -> MapSpec:
    def file(key: str) -> Path | None:
        return _joined(options[key], base_dir) if key in options else None

    if kind == "grid":
        return GridSpec(
            size=(options["size"][0], options["size"][1]),
            connectivity=options["connectivity"],
            obstacles=tuple((r, c) for r, c in options["obstacles"]),
            obstacle_rects=tuple((r0, c0, r1, c1) for r0, c0, r1, c1 in options.get("obstacle_rects", [])),
        )
    if kind == "osm":
        speeds = options.get("speeds")
        fallback = options.get("fallback_speed")
        return OsmSpec(
            file=file("file"),
            place=options.get("place"),
            network_type=options["network_type"],
            weight=options["weight"],
            speeds={highway: float(kmh) for highway, kmh in speeds.items()} if speeds else None,
            fallback_speed=None if fallback is None else float(fallback),
        )
    if kind == "graphml":
        return GraphmlSpec(file=_joined(options["file"], base_dir), weight=options["weight"])
    return DimacsSpec(graph=_joined(options["graph"], base_dir), coordinates=file("coordinates"))


def _joined(name: str, base_dir: Path) -> Path:
    """A file name of the problem as its loader opens it: ``~`` expanded, relative to ``base_dir``."""
    file = Path(name).expanduser()
    return file if file.is_absolute() else base_dir / file


def _node_spec(value: Any) -> NodeRef:
    """A validated start or label node: a cell (a list on grids), a node id or ``{point: [...]}``."""
    if isinstance(value, dict):
        return PointRef((value["point"][0], value["point"][1]))
    if isinstance(value, list):
        return (value[0], value[1])
    return value


def _label_spec(value: Any) -> LabelRef:
    return TagRef(value["tags"]) if isinstance(value, dict) and "tags" in value else _node_spec(value)


def _existing_file(name: str, base_dir: Path, where: tuple) -> Path:
    file = _joined(name, base_dir).resolve()
    if file.is_dir():
        fail(f"{name!r} is a directory, not a file (resolved to {file})", where)
    if not file.exists():
        fail(f"no such file {name!r} (resolved to {file})", where)
    if not file.is_file():
        fail(f"{name!r} is not a regular file (resolved to {file})", where)
    return file


def _check_grid(env: dict) -> None:
    grid = env["grid"]
    rows, cols = grid["size"]
    if rows * cols > MAX_GRID_CELLS:
        fail(
            f"a {rows}x{cols} grid has {rows * cols:,} cells; at most {MAX_GRID_CELLS:,} are allowed "
            "(use a graph environment for larger maps)",
            ("environment", "grid", "size"),
        )
    obstacles = set()

    def inside(cell, where):
        if cell[0] >= rows or cell[1] >= cols:
            fail(f"cell [{cell[0]}, {cell[1]}] is outside the {rows}x{cols} grid", where)

    for i, cell in enumerate(grid["obstacles"]):
        inside(cell, ("environment", "grid", "obstacles", i))
        obstacles.add(tuple(cell))
    rects = grid.get("obstacle_rects", [])
    for i, (_, _, r1, c1) in enumerate(rects):
        inside((r1, c1), ("environment", "grid", "obstacle_rects", i))

    def free(cell, where):
        inside(cell, where)
        r, c = cell
        if (r, c) in obstacles or any(r0 <= r <= r1 and c0 <= c <= c1 for r0, c0, r1, c1 in rects):
            fail(f"cell [{r}, {c}] is an obstacle", where)

    free(env["start"], ("environment", "start"))
    for prop, cells in env["labels"].items():
        for i, cell in enumerate(cells):
            free(cell, ("environment", "labels", prop, i))


def _formula_module():
    """``tlplan.logic.formula`` if it exists (it is written in parallel)."""
    try:
        from tlplan.logic import formula as module
    except ModuleNotFoundError as err:
        if err.name in ("tlplan.logic.formula", "tlplan.logic"):
            return None
        raise
    return module if hasattr(module, "parse") else None


_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_KEYWORDS = {"true", "false", "and", "or", "not", "xor", "implies", "iff"}


def _formula_atoms(text: str) -> tuple[str, ...] | None:
    """Parse and co-safety-check ``text``; its atoms (regex fallback without the parser)."""
    module = _formula_module()
    if module is None:
        return tuple(sorted({w for w in _WORD.findall(text) if w[0].islower() and w not in _KEYWORDS}))
    try:
        f = module.parse(text)
        if hasattr(module, "check_cosafe"):
            module.check_cosafe(f, text)
    except FormulaError as err:
        fail(str(err), ("formula",))
    return tuple(sorted(module.atoms(f))) if hasattr(module, "atoms") else None


_AP_LINE = re.compile(r"^AP:\s*\d+((?:\s+\"(?:[^\"\\]|\\.)*\")*)", re.M)


def _hoa_atoms(path: Path) -> tuple[str, ...] | None:
    """The ``AP:`` names of a HOA file, or None if they cannot be read."""
    try:
        text = read_bytes(path, "automaton file", MAX_AUTOMATON_BYTES).decode("utf-8", errors="replace")
    except TlplanError as err:
        fail(str(err), ("formula", "hoa"))
    m = _AP_LINE.search(text)
    return tuple(sorted(set(re.findall(r"\"((?:[^\"\\]|\\.)*)\"", m.group(1))))) if m else None


def _warnings(
    problem: Problem,
    doc: LocatedYAML,
    labels: Mapping[str, list],
    random_props: Iterable[str] = (),
    labels_at: tuple = ("environment", "labels"),
    warn_unused: bool = True,
) -> list[str]:
    """Propositions that occur in one place only (they can have no effect).

    ``labels`` are the written ones (proposition -> entries), ``random_props``
    those of ``random_labels``; ``labels_at`` is where the labels are written;
    ``warn_unused`` False keeps quiet about labels no formula or rule uses
    (labels read from node attributes).
    """
    labelled: dict[str, tuple] = {}
    for prop in labels:
        labelled[prop] = labels_at + (prop,)
    for prop in random_props:
        labelled.setdefault(prop, ("environment", "random_labels", "counts", prop))
    edits: list[tuple[str | None, str | None, tuple]] = []  # (from, to, key path)
    relax = problem.relaxations
    if isinstance(relax, list):
        edits = [(r["from"], r["to"], ("relaxations", i)) for i, r in enumerate(relax)]
    elif isinstance(relax, dict):
        edits = [
            (t["from"], t["to"], ("relaxations", "wfse", "transitions", i))
            for i, t in enumerate(relax["wfse"]["transitions"])
        ]
    spec_side = {a for a, _, _ in edits if a is not None}
    robot_side = {b for _, b, _ in edits if b is not None}
    atoms = problem.formula_atoms
    out: list[tuple[int, str]] = []

    def warn(where, text):
        out.append((doc.line_of(where), doc.message(text, where)))

    for prop, cells in labels.items():
        if not cells:
            warn(labels_at + (prop,), f"proposition {prop!r} has an empty list: it holds nowhere")
    for prop, where in labelled.items():
        if warn_unused and atoms is not None and prop not in atoms and prop not in robot_side:
            warn(where, f"proposition {prop!r} is not used by the formula or any relaxation")
    seen: dict[tuple, tuple] = {}
    for a, b, where in edits:
        if a is not None and atoms is not None and a not in atoms:
            warn(where + ("from",), f"proposition {a!r} does not occur in the formula (the rule never applies)")
        if b is not None and b not in labelled:
            warn(where + ("to",), f"proposition {b!r} is not a label of the environment (the rule never applies)")
        if where[0] == "relaxations" and len(where) == 2:
            if (a, b) in seen:
                warn(
                    where,
                    f"a rule from {show(a)} to {show(b)} is already given as {format_path(seen[(a, b)])}"
                    " (the cheaper one is used)",
                )
            seen.setdefault((a, b), where)
    for prop in atoms or ():
        if prop not in labelled and prop not in spec_side:
            warn(
                ("formula",),
                f"proposition {prop!r} is not a label of the environment and no relaxation "
                f"rewrites it (it never holds)",
            )
    out.sort(key=lambda x: x[0])
    return [text for _, text in out]
