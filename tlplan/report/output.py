"""Writing results safely.

* :func:`check_outputs` refuses, before any work, outputs that cannot be written
  (missing folder, a directory, a read-only place, two outputs onto one file).
* :func:`write_atomic` replaces a regular file atomically (an unnamed temporary
  file linked into place, so not even SIGKILL leaves a ``.tmp`` behind where
  Linux supports it); a device, FIFO or terminal is written in place, never
  replaced; a symlink is written through to its target.
* ``-`` means stdout for every output option (:func:`emit`).

Every failure is an :class:`OutputError` (exit status 5) with a one-line message.
"""

from __future__ import annotations

import errno
import os
import stat
import sys
import tempfile
from collections.abc import Mapping
from pathlib import Path

from tlplan.errors import OutputError

STDOUT = "-"
_STDOUT_NAME = "stdout"


def is_stdout(target: str | Path | None) -> bool:
    """Does ``target`` (as given to an output option) mean stdout?"""
    return target is not None and str(target) == STDOUT


def check_outputs(targets: Mapping[str, str | Path | None], stdout_default: str | None = None) -> None:
    """Check every output a command will write, before it does any work.

    Parameters
    ----------
    targets : mapping of option name -> path as given (None: the option was not given)
    stdout_default : str, optional
        The option whose output goes to stdout when it is not given (the plan of
        ``solve``), so that a second output sent to ``-`` is refused.

    Raises
    ------
    OutputError
        Naming the option: an empty name, a missing folder, a directory, a place
        that cannot be written, or two outputs onto the same file (or stdout).
    """
    taken: dict[object, str] = {}
    ident: object
    for option, target in targets.items():
        if target is None and option != stdout_default:
            continue
        if target is None or is_stdout(target):
            ident, shown = _STDOUT_NAME, "stdout"
        else:
            real = check_target(option, target)
            ident, shown = _identity(real), str(target)
        if ident in taken:
            raise OutputError(f"{option} and {taken[ident]} would both write to {shown}; give distinct outputs")
        taken[ident] = option


def check_target(option: str, target: str | Path) -> Path:
    """The real path (symlinks followed) ``option`` will write to; :class:`OutputError` if it cannot be written."""
    if not str(target):
        raise OutputError(f"{option}: an empty file name")
    real = Path(os.path.realpath(target))
    try:
        mode = os.stat(real).st_mode
    except FileNotFoundError:
        mode = None
    except OSError as err:
        raise OutputError(f"{option}: cannot write {target}: {err.strerror}") from None
    if mode is not None and stat.S_ISDIR(mode):
        raise OutputError(f"{option}: {target} is a directory")
    if mode is not None and stat.S_ISSOCK(mode):
        raise OutputError(f"{option}: {target} is a socket")
    if mode is not None and not stat.S_ISREG(mode):  # a device, FIFO or terminal: written in place
        if not os.access(real, os.W_OK):
            raise OutputError(f"{option}: cannot write {target}: permission denied")
        return real
    parent = real.parent
    if not parent.is_dir():
        what = "is not a directory" if parent.exists() else "does not exist"
        raise OutputError(f"{option}: cannot write {target}: the folder {parent} {what}")
    try:
        _probe(parent)
    except OSError as err:
        raise OutputError(f"{option}: cannot write in {parent}: {err.strerror}") from None
    return real


def _identity(real: Path) -> object:
    try:
        st = os.stat(real)
        return (st.st_dev, st.st_ino)
    except OSError:
        return str(real)


def write_atomic(path: str | Path, content: str | bytes) -> None:
    """Write ``content`` (text is UTF-8) to ``path``: atomically when it is a regular
    file or new, in place when it is a device or FIFO; through a symlink to its target.

    Readers see the old file or the whole new one.  On any exception (including
    KeyboardInterrupt and the SIGTERM the CLI turns into one) nothing is left behind.

    Raises
    ------
    OutputError
        The write failed (no space left, read-only file system, ...).
    """
    data = content.encode("utf-8") if isinstance(content, str) else content
    real = Path(os.path.realpath(path))
    try:
        mode = os.stat(real).st_mode
    except OSError:
        mode = None
    try:
        if mode is not None and not stat.S_ISREG(mode):
            _write_in_place(real, data)
        else:
            _replace(real, data)
    except OSError as err:
        raise OutputError(f"cannot write {path}: {err.strerror or err}") from None


def _write_in_place(real: Path, data: bytes) -> None:
    fd = os.open(real, os.O_WRONLY)
    try:
        _write_all(fd, data)
    finally:
        os.close(fd)


def _replace(real: Path, data: bytes) -> None:
    fd, tmp = _temporary(real.parent, real.name)
    try:
        _write_all(fd, data)
        os.fsync(fd)
        if tmp is None:  # an unnamed O_TMPFILE: give it a name only now, then rename it over the target
            tmp = _unique_name(real)
            folder = os.open(real.parent, os.O_RDONLY | os.O_DIRECTORY)
            try:  # a dir fd makes Python call linkat(AT_SYMLINK_FOLLOW), which links the unnamed file
                os.link(f"/proc/self/fd/{fd}", tmp, src_dir_fd=folder, follow_symlinks=True)
            finally:
                os.close(folder)
        os.replace(tmp, real)
        tmp = None
    finally:
        os.close(fd)
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)


def _temporary(folder: Path, name: str = "tlplan") -> tuple[int, str | None]:
    """An open temporary file in ``folder``: unnamed (``O_TMPFILE``) where the file
    system allows it, else a named ``.NAME.*.tmp`` file; made with the umask's permissions."""
    try:
        return os.open(folder, os.O_TMPFILE | os.O_WRONLY, 0o666), None
    except (AttributeError, OSError) as err:
        if isinstance(err, OSError) and err.errno not in (errno.EOPNOTSUPP, errno.EISDIR, errno.EINVAL):
            raise
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=folder)
    os.fchmod(fd, 0o666 & ~_umask())  # mkstemp makes 0600; a result file is as open() would make it
    return fd, tmp


def _probe(folder: Path) -> None:
    """Create and drop a temporary file in ``folder``: raises the OSError a write there would meet."""
    fd, tmp = _temporary(folder)
    os.close(fd)
    if tmp is not None:
        os.unlink(tmp)


def _unique_name(real: Path) -> str:
    return str(real.parent / f".{real.name}.{os.getpid()}.{os.urandom(4).hex()}.tmp")


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view) :]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def emit(content: str | bytes, path: str | Path | None) -> None:
    """Send a document to ``path`` (see :func:`write_atomic`) or, when ``path`` is None or ``-``, stdout."""
    if path is None or is_stdout(path):
        write_stdout(content)
    else:
        write_atomic(path, content)


def write_stdout(content: str | bytes) -> None:
    """Write to stdout and flush; a closed stdout or a broken pipe is an :class:`OutputError`."""
    stream = sys.stdout
    if stream is None:
        raise OutputError("cannot write to stdout: it is closed")
    try:
        if isinstance(content, bytes):
            stream.flush()
            stream.buffer.write(content)
            stream.buffer.flush()
        else:
            stream.write(content)
            stream.flush()
    except (OSError, ValueError) as err:
        _silence_stdout()
        reason = err.strerror if isinstance(err, OSError) and err.strerror else str(err)
        raise OutputError(f"cannot write to stdout: {reason}") from None


def _silence_stdout() -> None:
    """After a failed write, point fd 1 at the null device so that the interpreter's
    final flush of what is still buffered cannot fail a second time."""
    try:
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, sys.stdout.fileno())
        os.close(null)
    except (OSError, ValueError, AttributeError):
        pass
