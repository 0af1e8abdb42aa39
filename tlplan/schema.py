"""YAML with line numbers, and a small declarative schema checker.

:func:`parse_yaml` / :func:`load_yaml` turn YAML text into plain Python data
(dicts, lists, scalars) and record, for every *key path* (``("relaxations", 1,
"cost")``), the 1-based line where it is written.  Validators (:class:`Map`,
:class:`ListOf`, :class:`Number`, ...) check that data and raise
:class:`~tlplan.errors.ProblemError` with a reason and the key path;
:meth:`LocatedYAML.locate` turns such an error into the user-facing
``file:LINE: key.path: reason`` message.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Callable, Collection
from dataclasses import dataclass, field
from typing import Any, TypeVar

import yaml
from yaml.nodes import MappingNode, ScalarNode, SequenceNode

from tlplan.errors import ProblemError, TlplanError

E = TypeVar("E", bound=TlplanError)

__all__ = [
    "LocatedYAML",
    "parse_yaml",
    "load_yaml",
    "format_path",
    "fail",
    "show",
    "Validator",
    "Any_",
    "Number",
    "Int",
    "Bool",
    "Str",
    "Enum",
    "Nullable",
    "ListOf",
    "Tuple",
    "Map",
    "DictOf",
    "OneOf",
    "OneOrList",
    "Variant",
]

# ---------------------------------------------------------------------------
# key paths and errors

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_-]*")


def format_path(path) -> str:
    """``("relaxations", 1, "cost")`` -> ``relaxations[1].cost``."""
    out = ""
    for part in path:
        if isinstance(part, int) and not isinstance(part, bool):
            out += f"[{part}]"
        elif isinstance(part, str) and _IDENT.fullmatch(part):
            out += f".{part}" if out else part
        else:
            out += f"[{part!r}]"
    return out


def fail(reason: str, path=(), line: int | None = None):
    """Raise a :class:`ProblemError` for ``path``; ``line`` overrides the
    line that :meth:`LocatedYAML.locate` would look up."""
    err = ProblemError(reason, path=tuple(path))
    err.line = line
    raise err


# ---------------------------------------------------------------------------
# located YAML

_FLOAT_RE = re.compile(r"[-+]?(?:\d[\d_]*(?:\.\d*)?|\.\d+)[eE][-+]?\d+")
_CANONICAL_WORDS = {"true", "false", "null", "~", ""}
_INT_TAG = "tag:yaml.org,2002:int"
_DEC_RE = re.compile(r"-?(?:0|[1-9][0-9]{0,17})")
_MAP_TAG = "tag:yaml.org,2002:map"
_SEQ_TAG = "tag:yaml.org,2002:seq"
_MAX_NODES = 5_000_000
#: Deepest nesting of lists and mappings read (a problem file needs about 6).
MAX_DEPTH = 100
_FAST_LOADER = getattr(yaml, "CSafeLoader", None)
_MAX_FLOAT = 1.7976931348623157e308


@dataclass
class LocatedYAML:
    """Plain data parsed from YAML plus the line of every key path.

    Attributes
    ----------
    data : Any
        The document as dicts (keys are always strings), lists and scalars.
    file : str
        The file name shown in messages (as the user wrote it).
    lines : dict of tuple -> int
        1-based line of each key path: the key's line for mapping entries,
        the item's first line for list items, the document's for ``()``.
    raw : dict of tuple -> str
        Source text of plain scalars that YAML read as a boolean or null
        although they are not spelled ``true``/``false``/``null`` (``no``,
        ``on``, ...), for friendlier messages.
    """

    data: Any
    file: str
    lines: dict = field(default_factory=dict)
    raw: dict = field(default_factory=dict)

    def line_of(self, path) -> int:
        """Line of ``path`` or of its deepest prefix that exists in the file."""
        path = tuple(path)
        while path not in self.lines and path:
            path = path[:-1]
        return self.lines.get(path, 1)

    def message(self, reason: str, path=(), line: int | None = None) -> str:
        """``file:LINE: key.path: reason`` (``key.path: reason`` without a file)."""
        where = format_path(path)
        if not self.file:  # a mapping given in Python: no file, no lines
            return f"{where}: {reason}" if where else reason
        if line is None:
            line = self.line_of(path)
        return f"{self.file}:{line}: {where}: {reason}" if where else f"{self.file}:{line}: {reason}"

    def locate(self, err: E, prefix: tuple = (), top_keys: Collection[str] = ()) -> E:
        """``err`` with ``file:LINE: key.path:`` in front of its message: the one
        place errors get their location.

        A :class:`ProblemError` is placed at its ``path``, taken relative to
        ``prefix`` unless it starts with one of ``top_keys`` (or with ``prefix``'s
        own first key); any other error at ``prefix``.  The result has the same
        class and attributes as ``err``; an error already located is returned as
        it is.
        """
        if err.located:
            return err
        path = tuple(getattr(err, "path", ()) or ())
        if isinstance(err, ProblemError):
            reason = err.reason
            if not path or (path[0] not in top_keys and tuple(prefix[:1]) != path[:1]):
                path = tuple(prefix) + path
        else:
            reason, path = str(err), tuple(prefix)
        new = type(err).__new__(type(err))  # not type(err)(...): subclasses take other arguments
        new.__dict__.update(err.__dict__)
        new.args = (self.message(reason, path, getattr(err, "line", None)),)
        if isinstance(new, ProblemError):
            new.path = path
        new.located = True
        new.__cause__ = err
        return new

    def show(self, value, path=()) -> str:
        """``value`` as shown after "got" in messages."""
        text = show(value)
        word = self.raw.get(tuple(path))
        if word is not None:
            text += f' (YAML reads the bare word {word} as {text}; quote it: "{word}")'
        return text


def show(value, limit: int = 60) -> str:
    """A short, YAML-flavoured rendering of ``value``."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, dict):
        text = "{" + ", ".join(f"{k}: {show(v, limit)}" for k, v in value.items()) + "}"
        text = "a mapping " + text
    elif isinstance(value, list):
        text = "[" + ", ".join(show(v, limit) for v in value) + "]"
    elif isinstance(value, (str, int, float)):
        text = repr(value)
    else:
        text = f"{repr(value)} (a YAML {type(value).__name__})"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _mark_line(exc) -> int | None:
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    return mark.line + 1 if mark is not None else None


def _yaml_problem(exc) -> str:
    """yaml's problem text, with its context (``while parsing a flow mapping
    that starts on line 2``)."""
    problem = exc.problem or str(exc)
    if exc.context:
        context = exc.context
        if (
            exc.context_mark is not None
            and exc.problem_mark is not None
            and exc.context_mark.line != exc.problem_mark.line
        ):
            context += f" that starts on line {exc.context_mark.line + 1}"
        problem += f" ({context})"
    return problem


def parse_yaml(text: str, file: str = "<string>") -> LocatedYAML:
    """Parse one YAML document into a :class:`LocatedYAML`.

    Raises :class:`ProblemError` (already located) for malformed YAML,
    duplicate keys, non-scalar keys, unsupported tags and recursive aliases.
    An empty document gives ``data = None``.
    """
    out = LocatedYAML(None, file)
    count = [0]

    def bad(reason, line):
        err = ProblemError(f"{file}:{line}: {reason}")
        err.located = True
        raise err

    def build(node, path, active):
        count[0] += 1
        if count[0] > _MAX_NODES:
            bad("document too large (more than 5 million YAML nodes; aliases expanding?)", node.start_mark.line + 1)
        line = node.start_mark.line + 1
        if len(path) > MAX_DEPTH:
            bad(f"nested more than {MAX_DEPTH} levels deep", line)
        if isinstance(node, ScalarNode):
            if node.tag == _INT_TAG and _DEC_RE.fullmatch(node.value):  # fast path for the common case
                return int(node.value)
            try:
                value = loader.construct_object(node, deep=True)
            except yaml.YAMLError as exc:
                bad(
                    f"malformed YAML: {_yaml_problem(exc) if isinstance(exc, yaml.MarkedYAMLError) else exc}",
                    _mark_line(exc) or line,
                )
            except (ValueError, TypeError, ArithmeticError):
                bad(
                    f"malformed YAML: cannot read {show(node.value)} as {node.tag.replace('tag:yaml.org,2002:', '!!')}",
                    line,
                )
            if not node.style and isinstance(value, str) and _FLOAT_RE.fullmatch(value):
                value = float(value.replace("_", ""))
            if (
                not node.style
                and (value is None or isinstance(value, bool))
                and node.value.lower() not in _CANONICAL_WORDS
            ):
                out.raw[path] = node.value
            return value
        if id(node) in active:
            bad("malformed YAML: recursive alias", out.lines.get(path, line))
        active = active | {id(node)}
        if isinstance(node, SequenceNode):
            if node.tag != _SEQ_TAG:
                bad(f"unsupported YAML tag {node.tag!r}", line)
            result = []
            for i, item in enumerate(node.value):
                out.lines[path + (i,)] = item.start_mark.line + 1
                result.append(build(item, path + (i,), active))
            return result
        if isinstance(node, MappingNode):
            if node.tag != _MAP_TAG:
                bad(f"unsupported YAML tag {node.tag!r}", line)
            seen = {}
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":
                    continue
                if not isinstance(key_node, ScalarNode):
                    bad(
                        f"{format_path(path) + ': ' if path else ''}a key must be a plain name, "
                        f"not a {'list' if isinstance(key_node, SequenceNode) else 'mapping'}",
                        key_node.start_mark.line + 1,
                    )
                key = key_node.value
                kline = key_node.start_mark.line + 1
                if key in seen:
                    where = f"{format_path(path)}: " if path else ""
                    bad(f"{where}duplicate key {key!r} (first on line {seen[key]})", kline)
                seen[key] = kline
            try:
                loader.flatten_mapping(node)  # YAML merge keys (<<: *anchor)
            except yaml.YAMLError as exc:
                bad(
                    f"malformed YAML: {_yaml_problem(exc) if isinstance(exc, yaml.MarkedYAMLError) else exc}",
                    _mark_line(exc) or line,
                )
            result = {}
            for key_node, value_node in node.value:
                if not isinstance(key_node, ScalarNode):
                    bad("a key must be a plain name", key_node.start_mark.line + 1)
                key = key_node.value
                out.lines[path + (key,)] = key_node.start_mark.line + 1
                result[key] = build(value_node, path + (key,), active)
            return result
        bad("malformed YAML: unexpected node", line)  # pragma: no cover

    loader = None
    try:
        root = None
        if _FAST_LOADER is not None:  # libyaml; on any error, the pure-Python parser words the message
            try:
                loader = _FAST_LOADER(text)
                root = loader.get_single_node()
            except yaml.YAMLError:
                loader = None
        if loader is None:
            loader = yaml.SafeLoader(text)
            root = loader.get_single_node()
    except yaml.MarkedYAMLError as exc:
        bad(f"malformed YAML: {_yaml_problem(exc)}", _mark_line(exc) or 1)
    except RecursionError:
        bad(f"nested more than {MAX_DEPTH} levels deep", 1)
    except yaml.reader.ReaderError as exc:
        line = text.count("\n", 0, exc.position) + 1 if isinstance(exc.position, int) else 1
        bad(f"malformed YAML: {exc.reason}", line)
    except yaml.YAMLError as exc:
        bad(f"malformed YAML: {exc}", 1)
    finally:
        if loader is not None:
            loader.dispose()
    if root is None:
        return out
    out.lines[()] = root.start_mark.line + 1
    out.data = build(root, (), frozenset())
    return out


def load_yaml(path, display: str | None = None) -> LocatedYAML:
    """Read and parse a YAML file (``-``: stdin) through :data:`tlplan.inputs.MAX_PROBLEM_BYTES`;
    ``display`` is the name used in messages."""
    from tlplan.inputs import MAX_PROBLEM_BYTES, read_bytes

    name = display if display is not None else str(path)
    raw = read_bytes(path, "problem file", MAX_PROBLEM_BYTES, ProblemError)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        raise ProblemError(f"{name}:{line}: not UTF-8 text") from None
    return parse_yaml(text, name)


# ---------------------------------------------------------------------------
# validators


def _closest(word, choices) -> str:
    match = difflib.get_close_matches(str(word), [str(c) for c in choices], n=1, cutoff=0.6)
    return f"did you mean {match[0]!r}? " if match else ""


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _is_int(x) -> bool:
    return isinstance(x, int) and not isinstance(x, bool)


class Validator:
    """Base: ``v(value, path, doc) -> normalised value`` or raise ProblemError."""

    what = "a value"

    def accepts(self, x) -> bool:
        """Does ``x`` have the right *shape* (used by :class:`OneOf`)?"""
        return True

    def expected(self, x, path, doc, what=None):
        fail(f"expected {what or self.what}, got {doc.show(x, path)}", path)

    def __call__(self, x, path, doc):  # pragma: no cover - abstract
        raise NotImplementedError


class Any_(Validator):
    def __init__(self, what="a value"):
        self.what = what

    def __call__(self, x, path, doc):
        return x


def _bounds(kind, lo, hi):
    if lo is not None and hi is not None:
        return f"{kind} in [{lo}, {hi}]"
    if lo is not None:
        return f"{kind} >= {lo}"
    if hi is not None:
        return f"{kind} <= {hi}"
    return kind


class Number(Validator):
    """A finite int or float (booleans are not numbers) in ``[min, max]``, and ``> above``."""

    def __init__(self, min=None, max=None, what=None, above=None):
        self.min, self.max, self.above = min, max, above
        self.what = what or (f"a number > {above}" if above is not None else _bounds("a number", min, max))

    def accepts(self, x):
        return _is_number(x)

    def __call__(self, x, path, doc):
        if (
            not _is_number(x)
            or not (math.isfinite(x) if isinstance(x, float) else abs(x) <= _MAX_FLOAT)
            or (self.min is not None and x < self.min)
            or (self.max is not None and x > self.max)
            or (self.above is not None and x <= self.above)
        ):
            self.expected(x, path, doc)
        return x


class Int(Number):
    def __init__(self, min=None, max=None, what=None):
        super().__init__(min, max, what or _bounds("an integer", min, max))

    def accepts(self, x):
        return _is_int(x)

    def __call__(self, x, path, doc):
        if not _is_int(x):
            self.expected(x, path, doc)
        return super().__call__(x, path, doc)


class Bool(Validator):
    what = "true or false"

    def accepts(self, x):
        return isinstance(x, bool)

    def __call__(self, x, path, doc):
        if not isinstance(x, bool):
            self.expected(x, path, doc)
        return x


class Str(Validator):
    """A non-empty string, optionally matching ``pattern`` (full match)."""

    def __init__(self, pattern: str | None = None, what: str | None = None, empty_ok=False):
        self.pattern = re.compile(pattern) if pattern else None
        self.empty_ok = empty_ok
        self.what = what or (f"a string matching {pattern}" if pattern else "a non-empty string")

    def accepts(self, x):
        return isinstance(x, str)

    def __call__(self, x, path, doc):
        if (
            not isinstance(x, str)
            or (not x and not self.empty_ok)
            or (self.pattern is not None and not self.pattern.fullmatch(x))
        ):
            self.expected(x, path, doc)
        return x


class Enum(Validator):
    def __init__(self, *choices):
        self.choices = choices
        self.what = "one of " + ", ".join(show(c) for c in choices)

    def accepts(self, x):
        return any(type(x) is type(c) for c in self.choices)

    def __call__(self, x, path, doc):
        # bools are not the ints 0/1 here
        if not any(x == c and type(x) is type(c) for c in self.choices):
            hint = _closest(x, self.choices) if isinstance(x, str) else ""
            fail(f"expected {self.what}, got {doc.show(x, path)}" + (f" ({hint.strip()})" if hint else ""), path)
        return x


class Nullable(Validator):
    def __init__(self, inner: Validator, what=None):
        self.inner = inner
        self.what = what or f"{inner.what} or null"

    def accepts(self, x):
        return x is None or self.inner.accepts(x)

    def __call__(self, x, path, doc):
        if x is None:
            return None
        if not self.inner.accepts(x):
            self.expected(x, path, doc)
        return self.inner(x, path, doc)


class ListOf(Validator):
    def __init__(self, item: Validator, what=None, min_len=0, check: Callable | None = None):
        self.item, self.min_len, self.check = item, min_len, check
        self.what = what or "a list"

    def accepts(self, x):
        return isinstance(x, list)

    def __call__(self, x, path, doc):
        if not isinstance(x, list):
            self.expected(x, path, doc)
        if self.check is not None:
            self.check(x, path, doc)
        if len(x) < self.min_len:
            fail(
                f"expected {self.what} with at least {self.min_len} item{'s' if self.min_len > 1 else ''}, "
                f"got {doc.show(x, path)}",
                path,
            )
        return [self.item(v, path + (i,), doc) for i, v in enumerate(x)]


class Tuple(Validator):
    """A fixed-length list; any problem is reported for the whole tuple."""

    def __init__(self, *items: Validator, what: str, check: Callable | None = None):
        self.items, self.what, self.check = items, what, check

    def accepts(self, x):
        return isinstance(x, list)

    def __call__(self, x, path, doc):
        if not isinstance(x, list) or len(x) != len(self.items):
            self.expected(x, path, doc)
        try:
            out = [v(e, path + (i,), doc) for i, (v, e) in enumerate(zip(self.items, x))]
        except ProblemError:
            self.expected(x, path, doc)
        if self.check is not None and not self.check(out):
            self.expected(x, path, doc)
        return out


class Map(Validator):
    """A mapping with fixed keys.

    ``optional`` values are validators or ``(validator, default)`` pairs (the
    default is filled in when the key is absent; a plain validator leaves the
    key absent).  ``extra_ok`` keeps unknown keys unchecked instead of refusing them.  ``exactly_one`` lists groups of keys of which exactly one
    must be present; ``at_most_one`` groups of which at most one.
    """

    def __init__(
        self,
        required=None,
        optional=None,
        what="a mapping",
        exactly_one=(),
        at_most_one=(),
        check: Callable | None = None,
        extra_ok: bool = False,
    ):
        self.required = dict(required or {})
        self.optional = dict(optional or {})
        self.what, self.exactly_one, self.at_most_one, self.check = what, exactly_one, at_most_one, check
        self.extra_ok = extra_ok

    @property
    def keys(self):
        return list(self.required) + list(self.optional)

    def accepts(self, x):
        return isinstance(x, dict)

    def check_keys(self, x, path, doc, known):
        for key in x:
            if key not in known:
                hint = _closest(key, known)
                fail(
                    f"unknown key {key!r} ({hint}expected one of: {', '.join(known)})",
                    path,
                    line=doc.lines.get(path + (key,)),
                )

    def __call__(self, x, path, doc):
        if not isinstance(x, dict):
            self.expected(x, path, doc)
        if not self.extra_ok:
            self.check_keys(x, path, doc, self.keys)
        for group in self.exactly_one:
            present = [k for k in group if k in x]
            if not present:
                fail(f"expected exactly one of the keys {', '.join(group)}, got none", path)
            if len(present) > 1:
                fail(
                    f"expected exactly one of the keys {', '.join(group)}, got both {present[0]} and {present[1]}",
                    path,
                    line=doc.lines.get(path + (present[1],)),
                )
        for group in self.at_most_one:
            present = [k for k in group if k in x]
            if len(present) > 1:
                fail(
                    f"the keys {present[0]} and {present[1]} cannot be used together",
                    path,
                    line=doc.lines.get(path + (present[1],)),
                )
        for key in self.required:
            if key not in x:
                fail(f"missing required key {key!r}", path)
        out = {}
        for key, value in x.items():
            v = self.required.get(key) or self.optional.get(key)
            if v is None:  # an extra key (extra_ok): kept as it is
                out[key] = value
                continue
            if isinstance(v, tuple):
                v = v[0]
            out[key] = v(value, path + (key,), doc)
        for key, v in self.optional.items():
            if key not in out and isinstance(v, tuple):
                out[key] = v[1]
        if self.check is not None:
            self.check(out, path, doc)
        return out


class DictOf(Validator):
    """A mapping from free keys (checked by ``key``) to ``value``s."""

    def __init__(self, key: Validator, value: Validator, what="a mapping", min_len=0):
        self.key, self.value, self.what, self.min_len = key, value, what, min_len

    def accepts(self, x):
        return isinstance(x, dict)

    def __call__(self, x, path, doc):
        if not isinstance(x, dict) or len(x) < self.min_len:
            self.expected(x, path, doc)
        out = {}
        for k, v in x.items():
            if not self.key.accepts(k):
                fail(f"expected {self.key.what} as key, got {k!r}", path, line=doc.lines.get(path + (k,)))
            try:
                self.key(k, path + (k,), doc)
            except ProblemError:
                fail(f"expected {self.key.what} as key, got {k!r}", path, line=doc.lines.get(path + (k,)))
            out[k] = self.value(v, path + (k,), doc)
        return out


class OneOf(Validator):
    """The first alternative whose shape fits; if several fit, the first that
    validates (or else the most specific error)."""

    def __init__(self, *alts: Validator, what=None):
        self.alts = alts
        self.what = what or " or ".join(a.what for a in alts)

    def accepts(self, x):
        return any(a.accepts(x) for a in self.alts)

    def __call__(self, x, path, doc):
        fits = [a for a in self.alts if a.accepts(x)]
        if not fits:
            self.expected(x, path, doc)
        errors = []
        for alt in fits:
            try:
                return alt(x, path, doc)
            except ProblemError as err:
                errors.append(err)
        raise max(errors, key=lambda e: len(e.path))


class OneOrList(Validator):
    """One ``item`` or a list of them; normalised to a list."""

    def __init__(self, item: Validator, what=None):
        self.item = item
        self.list = ListOf(item, what)
        self.what = what or f"{item.what} or a list of them"

    def accepts(self, x):
        return isinstance(x, list) or self.item.accepts(x)

    def __call__(self, x, path, doc):
        if isinstance(x, list):
            return self.list(x, path, doc)
        if not self.item.accepts(x):
            self.expected(x, path, doc)
        return [self.item(x, path, doc)]


class Variant(Validator):
    """A mapping whose schema depends on which one of ``selectors`` it has,
    e.g. an environment with exactly one of ``grid``/``osm``/...."""

    def __init__(self, schemas: dict[str, Map], what="a mapping"):
        self.schemas, self.what = schemas, what

    def accepts(self, x):
        return isinstance(x, dict)

    def __call__(self, x, path, doc):
        if not isinstance(x, dict):
            self.expected(x, path, doc)
        present = [k for k in self.schemas if k in x]
        if len(present) == 1:
            return self.schemas[present[0]](x, path, doc)
        known = list(dict.fromkeys(k for m in self.schemas.values() for k in m.keys))
        Map(optional={k: Any_() for k in known}).check_keys(x, path, doc, known)
        names = ", ".join(self.schemas)
        if not present:
            fail(f"expected exactly one of the keys {names}, got none", path)
        fail(
            f"expected exactly one of the keys {names}, got both {present[0]} and {present[1]}",
            path,
            line=doc.lines.get(path + (present[1],)),
        )
