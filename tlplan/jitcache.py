"""numba's cache of tlplan's compiled code: where it is, whether it holds our code, warming it.

Nothing here imports numba until something is compiled: the compiled modules
(:mod:`~tlplan.search.heap`, :mod:`~tlplan.search.kernel`,
:mod:`~tlplan.search.dijkstra_kernel`; :mod:`tlplan.env.dimacs_lines` sets the
cache with :func:`configure` itself) decorate with :func:`njit`, which points
numba's cache at ours (:func:`configure`) before numba loads -- numba reads
``NUMBA_CACHE_DIR`` once, and without it writes next to the sources, which
fails for a read-only install.

Whether a compiled part is cached is answered without numba, from a *marker*
that :func:`compile_part` writes next to numba's files once the part has been
compiled (or loaded) in a process.  The marker holds a fingerprint of what
numba's cache depends on -- the compiled sources' sizes and times, numba's and
Python's versions, the CPU -- so an edited or reinstalled tlplan, another numba
or a cache carried to another machine reads as "not cached".  A missing,
unreadable or foreign marker only ever means "not cached": asking never fails.
A marker that says "cached" about a numba cache that cannot in fact be loaded
costs a compile, which numba then does by itself.
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib
import json
import os
import platform
import sys
import time
from pathlib import Path

from tlplan import guard
from tlplan.errors import CacheWarning

#: The compiled parts: name -> (module, its function that compiles or loads it, what it is,
#: about how many seconds compiling it takes on this project's 2-core machine).
PARTS = {
    "kernel": ("tlplan.search.kernel", "compile_kernel", "the search kernel", 15),
    "dijkstra": ("tlplan.search.dijkstra_kernel", "compile_dijkstra", "the heuristic's Dijkstra", 2),
    "dimacs": ("tlplan.env.dimacs_lines", "compile_scanner", "the DIMACS reader", 3),
}
#: Sources of compiled code, in the tlplan package (numba keys its cache on a source file's time and size).
SOURCES = ("search/heap.py", "search/kernel.py", "search/dijkstra_kernel.py", "env/dimacs_lines.py")


def numba_cache_dir() -> Path:
    """``$XDG_CACHE_HOME/tlplan/numba``, or ``~/.cache/tlplan/numba``."""
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "tlplan" / "numba"


def configure() -> None:
    """Point numba's cache at :func:`numba_cache_dir` unless the user chose one."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    os.environ["NUMBA_CACHE_DIR"] = str(numba_cache_dir())
    if "numba" in sys.modules:  # imported earlier by another layer: make it re-read the environment
        from numba.core import config

        config.reload_config()


def cache_dir() -> Path:
    """Where numba's cache of tlplan's code is (``NUMBA_CACHE_DIR`` after :func:`configure`)."""
    configure()
    return Path(os.environ["NUMBA_CACHE_DIR"])


def njit(*args, **kwargs):
    """``numba.njit``, with numba's cache pointed at ours before numba is imported,
    and made to heal (:func:`heal_numba_cache`)."""
    configure()
    import numba

    heal_numba_cache()
    return numba.njit(*args, **kwargs)


# -- healing -----------------------------------------------------------------


def heal_numba_cache() -> None:
    """Make numba's cache a cache, never a failure (done once, before anything is compiled).

    * A cache file that cannot be loaded (truncated, bit-flipped: pickle or
      LLVM errors) is reported with a warning, the function's cache entry is
      flushed and the function compiled again (and stored again).
    * A cache that cannot be written (read-only or missing folder, full disk)
      means compiling in memory, with one warning; nothing is written next to
      tlplan's sources.
    """
    from numba.core import caching, dispatcher

    if getattr(caching.Cache, "_tlplan_healing", False):
        return
    load, save, enable = caching.Cache.load_overload, caching.Cache.save_overload, dispatcher.Dispatcher.enable_caching

    def load_overload(self, sig, target_context):
        try:
            return load(self, sig, target_context)
        except Exception as err:  # noqa: BLE001 - any failure to load is a damaged cache
            _warn_once(
                f"damaged:{self._cache_path}",
                f"numba's cache of {self._py_func.__qualname__} in {self._cache_path} is damaged "
                f"({type(err).__name__}: {str(err).splitlines()[0] if str(err) else ''}); compiling it again",
            )
            with contextlib.suppress(Exception):
                self.flush()
            return None

    def save_overload(self, sig, data):
        try:
            save(self, sig, data)
        except OSError as err:
            _warn_once("unwritable", f"cannot write numba's cache ({err.strerror or err}); compiled in memory only")

    def enable_caching(self):
        if not _writable(cache_dir()):
            _warn_once("unwritable", f"cannot write numba's cache in {cache_dir()}; compiling in memory only")
            self._cache = caching.NullCache()
            return
        try:
            enable(self)
        except RuntimeError as err:  # "no locator available": no place to cache at all
            _warn_once("unwritable", f"cannot cache compiled code ({err}); compiling in memory only")
            self._cache = caching.NullCache()

    setattr(caching.Cache, "load_overload", load_overload)  # noqa: B010 - patching numba's class
    setattr(caching.Cache, "save_overload", save_overload)  # noqa: B010
    setattr(dispatcher.Dispatcher, "enable_caching", enable_caching)  # noqa: B010
    setattr(caching.Cache, "_tlplan_healing", True)  # noqa: B010


_warned: set[str] = set()


def _warn_once(key: str, message: str) -> None:
    import warnings

    if key not in _warned:
        _warned.add(key)
        warnings.warn(message, CacheWarning, stacklevel=3)


def _writable(folder: Path) -> bool:
    """Whether files can be created in ``folder`` (made if missing)."""
    import tempfile

    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            return True
    except OSError:
        return False


def fingerprint() -> str:
    """What numba's cache of our code depends on, as one digest."""
    from importlib.metadata import PackageNotFoundError, version

    package = Path(__file__).resolve().parent
    facts = [sys.version, platform.machine(), _cpu_model()]
    try:
        facts.append(version("numba"))
    except PackageNotFoundError:
        facts.append("no numba")
    for name in SOURCES:
        try:
            st = (package / name).stat()
            facts.append(f"{name} {st.st_size} {st.st_mtime_ns}")
        except OSError:
            facts.append(f"{name} missing")
    return hashlib.blake2b("\n".join(facts).encode(), digest_size=16).hexdigest()


def _marker(part: str) -> Path:
    return cache_dir() / f"tlplan-{part}.json"


def is_cached(part: str) -> bool:
    """Whether numba's cache holds ``part`` (a key of :data:`PARTS`) for this tlplan, numba and CPU."""
    try:
        return json.loads(_marker(part).read_text()).get("fingerprint") == fingerprint()
    except (OSError, ValueError, AttributeError):
        return False


def compile_part(part: str) -> tuple[float, bool]:
    """Compile ``part`` into numba's cache, or load it from there; ``(seconds, compiled)``.

    On a terminal the CLI shows the message logged here when a compile is
    expected (the part is not :func:`is_cached`).  The marker is written after
    the part works in this process; a cache that cannot be written leaves none.
    """
    module, function, what, estimate_s = PARTS[part]
    expected = not is_cached(part)
    if expected:
        import logging  # here: a run that compiles nothing need not load it

        logging.getLogger(__name__).info(
            "compiling %s, once (about %d s); `tlplan warmup` does this ahead of time", what, estimate_s
        )
    t0 = time.perf_counter()
    with guard.clock_paused():
        compiled = getattr(importlib.import_module(module), function)()
    seconds = time.perf_counter() - t0
    if expected or compiled:
        _write_marker(part, seconds, compiled)
    return seconds, compiled


def _write_marker(part: str, seconds: float, compiled: bool) -> None:
    marker = _marker(part)
    tmp = marker.with_name(f".{marker.name}.{os.getpid()}")
    try:
        marker.parent.mkdir(parents=True, exist_ok=True)
        tmp.write_text(json.dumps({"fingerprint": fingerprint(), "seconds": round(seconds, 3), "compiled": compiled}))
        os.replace(tmp, marker)
    except OSError:  # a read-only cache: nothing is cached, and the next run will know it
        with contextlib.suppress(OSError):
            tmp.unlink(missing_ok=True)


def warmup() -> dict[str, dict]:
    """Compile (or load) every part; per part ``{"seconds", "compiled"}``."""
    done = {}
    for part in PARTS:
        seconds, compiled = compile_part(part)
        done[part] = {"seconds": round(seconds, 3), "compiled": compiled}
    return done


def compiled_now(*dispatchers) -> bool:
    """Whether any of these numba functions was compiled (not loaded from the cache) in this process."""
    return any(sum(d.stats.cache_misses.values()) > 0 for d in dispatchers)


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()
