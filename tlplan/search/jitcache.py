"""Where numba keeps compiled kernels.

Imported by :mod:`tlplan.search` before anything imports numba: numba reads
``NUMBA_CACHE_DIR`` when its configuration loads, and without it numba writes
next to the sources, which fails for a read-only install.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path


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
