"""Error classes.  Every user mistake raises a :class:`TlplanError`; the CLI
prints its message (no traceback) and exits with its ``exit_code``."""

from __future__ import annotations

from tlplan.settings import EXIT_INPUT


class TlplanError(Exception):
    """Base class of every error caused by the user's input (exit status 2)."""

    exit_code = EXIT_INPUT
    #: Set once ``file:line: key:`` has been put in front of the message (see ``Problem.locate``).
    located: bool = False


class FormulaError(TlplanError):
    """A formula that cannot be used; the message shows a caret under the column.

    Parameters
    ----------
    message : str
        What is wrong.
    text : str
        The whole formula as the user wrote it.
    column : int
        0-based column of the offending token or subformula.
    """

    def __init__(self, message: str, text: str, column: int):
        self.reason = message
        self.text = text
        self.column = column
        super().__init__(f"{message}\n  {text}\n  {' ' * column}^")


class FormulaSyntaxError(FormulaError):
    """The formula does not parse."""


class NotCoSafeError(FormulaError):
    """The formula parses but is not syntactically co-safe."""


class AutomatonError(TlplanError):
    """A malformed automaton file (HOA) or an automaton tlplan cannot use."""


class RelaxationError(TlplanError):
    """A malformed relaxation rule or WFSE."""


class ProblemError(TlplanError):
    """A problem file that fails validation.

    Raised by loaders with ``path``, the key path inside the problem (e.g.
    ``("environment", "labels", "bread_s", 0)``); ``tlplan.problem`` adds the
    file and line, giving ``problem.yaml:14: relaxations[1].cost: expected ...``.
    """

    #: The line to report when the key path alone does not say it (e.g. a YAML syntax error).
    line: int | None = None

    def __init__(self, message: str, path: tuple = ()):
        self.reason = message
        self.path = tuple(path)
        super().__init__(message)


class EnvironmentLoadError(TlplanError):
    """A map or graph file that is missing, corrupt or unusable."""


class SolutionError(TlplanError):
    """A solution file that cannot be read (for ``tlplan verify``)."""


class MissingDependencyError(TlplanError):
    """An optional package is not installed (e.g. Dask for ``tlplan batch``: ``pip install 'tlplan[batch]'``)."""


class OutputError(TlplanError):
    """An output that cannot be written: a bad target found before any work, or a
    failed write (full disk, closed stdout, broken pipe).  Exit status 5."""

    exit_code = 5


class LimitError(TlplanError):
    """A run stopped by a limit outside the search (``--time-limit``, ``--memory-limit``,
    ``--max-states``).  Exit status 4, like a search that reaches a limit.

    Parameters
    ----------
    message : str
    limit : str
        ``"time"``, ``"memory"`` or ``"states"``.
    """

    exit_code = 4

    def __init__(self, message: str, limit: str):
        self.limit = limit
        super().__init__(message)


class CacheWarning(UserWarning):
    """A cache entry (converted graph, compiled code) found damaged, unusable or
    unwritable: it is rebuilt, or the work is done without the cache."""
