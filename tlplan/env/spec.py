"""Small checks of the ``environment:`` mapping shared by the loaders.

The problem layer validates types and unknown keys; these helpers only make
sure a wrong type still ends in a :class:`~tlplan.errors.ProblemError` with
its key path instead of a traceback.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from tlplan.errors import EnvironmentLoadError, ProblemError
from tlplan.inputs import check_regular


def require_int(value: Any, path: tuple, *, minimum: int | None = None) -> int:
    """``value`` as an int (bools refused), optionally ``>= minimum``."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise ProblemError(f"expected an integer, got {value!r}", path=path)
    if minimum is not None and value < minimum:
        raise ProblemError(f"expected an integer >= {minimum}, got {value}", path=path)
    return value


def require_pair(value: Any, path: tuple, what: str = "cell [row, col]") -> tuple[int, int]:
    """A list of two ints, as a tuple; ``what`` names it in the error message."""
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise ProblemError(f"expected a {what}, got {value!r}", path=path)
    return require_int(value[0], path), require_int(value[1], path)


def require_mapping(value: Any, path: tuple) -> dict:
    """``value`` if it is a mapping (an absent one is ``{}``)."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise ProblemError(f"expected a mapping, got {value!r}", path=path)
    return value


def require_list(value: Any, path: tuple) -> list:
    """``value`` if it is a list (an absent one is ``[]``)."""
    if value is None:
        return []
    if not isinstance(value, (list, tuple)):
        raise ProblemError(f"expected a list, got {value!r}", path=path)
    return list(value)


def resolve_file(value: Any, base_dir: Path, path: tuple) -> Path:
    """The file named by ``value`` (relative to ``base_dir``); it must exist."""
    if not isinstance(value, (str, Path)) or not str(value):
        raise ProblemError(f"expected a file name, got {value!r}", path=path)
    file = Path(value).expanduser()
    if not file.is_absolute():
        file = Path(base_dir) / file
    check_regular(file, "file", EnvironmentLoadError)
    return file
