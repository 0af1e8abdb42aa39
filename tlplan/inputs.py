"""Reading the user's files safely: only regular files (or ``-``, stdin), through a size cap.

A device (``/dev/zero``), a FIFO without a writer or a directory is refused
before it is opened, so reading can neither hang nor grow without bound.
"""

from __future__ import annotations

import os
import stat
import sys
from pathlib import Path

from tlplan.errors import TlplanError

STDIN = "-"
MiB = 1 << 20
#: The largest problem file (YAML) read.
MAX_PROBLEM_BYTES = 64 * MiB
#: The largest plan (``tlplan solve`` JSON) read by ``verify`` and ``plot``.
MAX_SOLUTION_BYTES = 256 * MiB
#: The largest HOA automaton file read.
MAX_AUTOMATON_BYTES = 64 * MiB

_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISSOCK, "a socket"),
)


def is_stdin(path: str | Path) -> bool:
    return str(path) == STDIN


def check_regular(path: str | Path, what: str, error: type[TlplanError] = TlplanError) -> int:
    """The size of ``path`` if it is a regular file (symlinks followed); else ``error``."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise error(f"{path}: no such {what}") from None
    except OSError as err:
        raise error(f"{path}: cannot read the {what}: {err.strerror or err}") from None
    for test, kind in _KINDS:
        if test(st.st_mode):
            raise error(f"{path}: is {kind}, not a {what} (only regular files are read)")
    return st.st_size


def read_bytes(path: str | Path, what: str, max_bytes: int, error: type[TlplanError] = TlplanError) -> bytes:
    """The bytes of a regular file, or of stdin for ``-``, refusing more than ``max_bytes``.

    Parameters
    ----------
    path : str or Path
        A file, or ``-`` for stdin.
    what : str
        What the file is, for messages ("problem file").
    max_bytes : int
    error : TlplanError subclass
        The class of the errors raised (it decides the exit status).
    """
    too_big = f"{'stdin' if is_stdin(path) else path}: the {what} is larger than {max_bytes // MiB} MiB"
    if is_stdin(path):
        data = sys.stdin.buffer.read(max_bytes + 1) if sys.stdin is not None else b""
    else:
        if check_regular(path, what, error) > max_bytes:
            raise error(too_big)
        try:
            with open(path, "rb") as file:
                data = file.read(max_bytes + 1)
        except OSError as err:
            raise error(f"{path}: cannot read the {what}: {err.strerror or err}") from None
    if len(data) > max_bytes:
        raise error(too_big)
    return data
