"""The on-disk cache of converted graphs.

Reading an OSM extract or a million-arc DIMACS file costs seconds; the CSR it
becomes loads from an ``.npz`` in milliseconds.  An entry is keyed by the
BLAKE2b hash of the source files' bytes and of the options that shape the
graph (loader, network type, weight attribute...), plus :data:`FORMAT_VERSION`,
so an edited file or a new tlplan version never sees a stale graph.

The cache is best effort: a corrupt entry is ignored (and rebuilt), and a
directory that cannot be written simply means nothing is cached.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
import zipfile
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from tlplan.env.ts import ARC_FIELDS, TransitionSystem, arc_fields

#: Bump when the converted form changes (loader semantics or array layout).
FORMAT_VERSION = 2  # 2: street geometry, arc lengths and travel times

_CHUNK = 1 << 20


def default_cache_dir() -> Path:
    """``$XDG_CACHE_HOME/tlplan``, or ``~/.cache/tlplan``."""
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "tlplan"


def file_digest(file: Path) -> str:
    """Hex BLAKE2b digest of a file's bytes."""
    digest = hashlib.blake2b(digest_size=20)
    with open(file, "rb") as data:
        while chunk := data.read(_CHUNK):
            digest.update(chunk)
    return digest.hexdigest()


class GraphCache:
    """A directory of ``.npz`` entries.

    Parameters
    ----------
    directory : Path, optional
        Where entries live; default :func:`default_cache_dir`.
    """

    def __init__(self, directory: Path | None = None):
        self.directory = Path(directory) if directory is not None else default_cache_dir()

    def key(self, loader: str, files: Sequence[Path], **options) -> str:
        """The entry name for ``files`` read by ``loader`` with ``options``."""
        ident = {
            "version": FORMAT_VERSION,
            "loader": loader,
            "files": [file_digest(f) for f in files],
            "options": options,
        }
        text = json.dumps(ident, sort_keys=True, default=str)
        return f"{loader}-{hashlib.blake2b(text.encode(), digest_size=16).hexdigest()}"

    def load(self, key: str) -> dict[str, np.ndarray] | None:
        """The arrays of entry ``key``, or ``None`` if absent or unreadable."""
        file = self.directory / f"{key}.npz"
        try:
            with np.load(file, allow_pickle=False) as entry:
                return {name: entry[name] for name in entry.files}
        except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile):
            return None

    def store(self, key: str, arrays: dict[str, np.ndarray]) -> None:
        """Write entry ``key`` atomically; silently skipped if the directory is not writable."""
        tmp = None
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            with tempfile.NamedTemporaryFile(dir=self.directory, suffix=".tmp", delete=False) as out:
                tmp = out.name
                np.savez(out, **arrays)
            os.replace(tmp, self.directory / f"{key}.npz")
        except OSError:
            if tmp is not None:
                Path(tmp).unlink(missing_ok=True)

    def transition_system(self, key: str, build: Callable[[], TransitionSystem], **meta: str) -> TransitionSystem:
        """The cached graph of ``key``, or ``build()`` stored under ``key``.

        ``meta`` (e.g. ``source=...``) is set on the result either way: entries
        are keyed by content, so the same bytes may have been cached from
        another path.
        """
        arrays = self.load(key)
        ts = ts_from_arrays(arrays) if arrays is not None else None
        if ts is None:
            ts = build()
            self.store(key, ts_to_arrays(ts))
        ts.meta.update(meta)
        return ts


def ts_to_arrays(ts: TransitionSystem) -> dict[str, np.ndarray]:
    """The graph part of ``ts`` (no labels, no start) as plain arrays."""
    meta = {k: v for k, v in ts.meta.items() if not k.startswith("_")}
    return {
        "indptr": ts.indptr,
        "indices": ts.indices,
        "weights": ts.weights,
        "keys": np.asarray(ts.keys),
        "pos": ts.pos,
        "kind": np.asarray(ts.kind),
        "meta": np.asarray(json.dumps(meta)),
        **arc_fields(ts),
    }


def ts_from_arrays(arrays: dict[str, np.ndarray]) -> TransitionSystem | None:
    """Inverse of :func:`ts_to_arrays`; ``None`` if the arrays are inconsistent."""
    try:
        indptr, indices, keys = arrays["indptr"], arrays["indices"], arrays["keys"]
        consistent = len(keys) == len(indptr) - 1 and indptr[-1] == len(indices) == len(arrays["weights"])
        streets = {name: arrays[name] for name in ARC_FIELDS if name in arrays}
        consistent = consistent and _streets_consistent(streets, len(indices))
        if not consistent:
            return None
        return TransitionSystem(
            indptr=indptr,
            indices=indices,
            weights=arrays["weights"],
            keys=keys.tolist(),
            pos=arrays["pos"],
            kind=str(arrays["kind"]),
            meta=json.loads(str(arrays["meta"])),
            **streets,
        )
    except (KeyError, ValueError, IndexError):
        return None


def _streets_consistent(streets: dict[str, np.ndarray], n_arcs: int) -> bool:
    """Per-arc arrays of the right lengths; geometry offsets that end where the points do."""
    if any(len(streets[name]) != n_arcs for name in ("arc_length_m", "arc_time_s") if name in streets):
        return False
    if ("geometry_indptr" in streets) != ("geometry_points" in streets):
        return False
    if "geometry_indptr" in streets:
        offsets, points = streets["geometry_indptr"], streets["geometry_points"]
        return len(offsets) == n_arcs + 1 and offsets[0] == 0 and offsets[-1] == len(points) and points.ndim == 2
    return True
