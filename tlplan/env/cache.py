"""The on-disk cache of converted graphs.

Reading an OSM extract or a million-arc DIMACS file costs seconds; the CSR it
becomes opens from the cache in milliseconds.  An entry is a folder with one
``.npy`` file per array (plus ``meta.json``), opened memory-mapped: opening a
24-million-node map reads nothing but the headers, and a search pages in only
the parts of the map it touches.  Adding an array to an entry is adding a
file.  An entry is keyed by the BLAKE2b hash of the source files' bytes and of
the options that shape the graph (loader, network type, weight attribute...),
plus :data:`FORMAT_VERSION`, so an edited file or a new tlplan version never
sees a stale graph.

The cache is best effort: an entry that cannot be read, or whose arrays do
not form a graph (:func:`~tlplan.env.ts.structure_problem`: indices out of
range, broken offsets, negative or non-finite lengths, non-finite positions),
is rebuilt from the source with a warning; a directory that cannot be written
simply means nothing is cached.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tlplan.env.ts import ARC_FIELDS, TransitionSystem, arc_fields, structure_problem
from tlplan.errors import CacheWarning

#: Bump when the converted form changes (loader semantics or array layout).
#: 2: street geometry, arc lengths and travel times.
#: 3: one memory-mapped ``.npy`` per array, integer keys as an array, the reversed CSR stored.
#: 4: the arcs' least length per straight-line distance (A*-aimed heuristic precomputation).
FORMAT_VERSION = 4
#: The file of an entry that holds its non-array facts.
_META = "meta.json"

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
    """A directory of entries, each a folder of ``.npy`` arrays.

    Parameters
    ----------
    directory : Path, optional
        Where entries live; default :func:`default_cache_dir`.
    enabled : bool
        False: nothing is read or stored (every graph is built from its source).
    """

    def __init__(self, directory: Path | None = None, enabled: bool = True):
        self.directory = Path(directory) if directory is not None else default_cache_dir()
        self.enabled = enabled

    def key(self, loader: str, files: Sequence[Path], **options) -> str:
        """The entry name for ``files`` read by ``loader`` with ``options``."""
        ident = {
            "version": FORMAT_VERSION,
            "loader": loader,
            "files": [self.digest(f) for f in files],
            "options": options,
        }
        text = json.dumps(ident, sort_keys=True, default=str)
        return f"{loader}-{hashlib.blake2b(text.encode(), digest_size=16).hexdigest()}"

    def digest(self, file: Path) -> str:
        """:func:`file_digest` of ``file``, remembered per (path, size, mtime, inode).

        Hashing a 1.4 GB map takes seconds; a cached load should not.  An edit
        changes the size or the modification time, so it is hashed again.
        """
        st = os.stat(file)
        ident = f"{os.path.realpath(file)}\0{st.st_size}\0{st.st_mtime_ns}\0{st.st_ino}"
        memo = self.directory / "digests" / hashlib.blake2b(ident.encode(), digest_size=16).hexdigest()
        try:
            known = memo.read_text()
            if len(known) == 40:
                return known
        except OSError:
            pass
        digest = file_digest(file)
        try:
            memo.parent.mkdir(parents=True, exist_ok=True)
            with tempfile.NamedTemporaryFile("w", dir=memo.parent, suffix=".tmp", delete=False) as out:
                out.write(digest)
            os.replace(out.name, memo)
        except OSError:
            pass
        return digest

    def load(self, key: str) -> dict[str, np.ndarray] | None:
        """The arrays of entry ``key``, memory-mapped (copy on write), or ``None`` if absent or unreadable."""
        if not self.enabled:
            return None
        folder = self.directory / key
        try:
            names = json.loads((folder / _META).read_text())["arrays"]
            return {name: np.load(folder / f"{name}.npy", mmap_mode="c", allow_pickle=False) for name in names}
        except (OSError, ValueError, EOFError, KeyError, TypeError):
            return None

    def store(self, key: str, arrays: dict[str, np.ndarray]) -> None:
        """Write entry ``key`` atomically; silently skipped if the directory is not writable."""
        if not self.enabled:
            return
        tmp = None
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            tmp = Path(tempfile.mkdtemp(dir=self.directory, suffix=".tmp"))
            for name, array in arrays.items():
                np.save(tmp / f"{name}.npy", np.asarray(array), allow_pickle=False)
            (tmp / _META).write_text(json.dumps({"version": FORMAT_VERSION, "arrays": list(arrays)}))
            final = self.directory / key
            if final.exists():  # a corrupt entry being rebuilt (a folder cannot be replaced in one step)
                shutil.rmtree(final, ignore_errors=True)
            os.replace(tmp, final)
        except OSError:
            if tmp is not None:
                shutil.rmtree(tmp, ignore_errors=True)

    def transition_system(self, key: str, build: Callable[[], TransitionSystem], **meta: str) -> TransitionSystem:
        """The cached graph of ``key``, or ``build()`` stored under ``key``.

        ``meta`` (e.g. ``source=...``) is set on the result either way: entries
        are keyed by content, so the same bytes may have been cached from
        another path.
        """
        arrays = self.load(key)
        ts = ts_from_arrays(arrays) if arrays is not None else None
        problem = structure_problem(ts) if ts is not None else None
        if problem is not None:
            warnings.warn(
                f"the graph cache entry {self.directory / key} is damaged ({problem}); rebuilt from the source",
                CacheWarning,
                stacklevel=2,
            )
            ts = None
        if ts is None:
            ts = build()
            self.store(key, ts_to_arrays(ts))
        ts.meta.update(meta)
        return ts


def ts_to_arrays(ts: TransitionSystem) -> dict[str, np.ndarray]:
    """The graph part of ``ts`` (no labels, no start) as plain arrays, its reversed CSR included."""
    meta = {k: v for k, v in ts.meta.items() if not k.startswith("_")}
    rev_indptr, rev_indices, rev_weights = ts.reversed()
    return {
        "indptr": ts.indptr,
        "indices": ts.indices,
        "weights": ts.weights,
        "keys": np.asarray(ts.keys),
        "pos": ts.pos,
        "reverse_indptr": rev_indptr,
        "reverse_indices": rev_indices,
        "reverse_weights": rev_weights,
        "kind": np.asarray(ts.kind),
        "meta": np.asarray(json.dumps(meta)),
        "length_per_distance": np.asarray(ts.length_per_distance()),
        **arc_fields(ts),
    }


def ts_from_arrays(arrays: dict[str, np.ndarray]) -> TransitionSystem | None:
    """Inverse of :func:`ts_to_arrays`; ``None`` if the arrays are inconsistent.

    Integer node keys stay an array (a 24-million-entry list would take
    seconds and gigabytes); others become a list (tuples come back as lists).
    """
    try:
        indptr, indices, keys = arrays["indptr"], arrays["indices"], arrays["keys"]
        consistent = len(keys) == len(indptr) - 1 and indptr[-1] == len(indices) == len(arrays["weights"])
        streets: dict[str, Any] = {name: arrays[name] for name in ARC_FIELDS if name in arrays}
        consistent = consistent and _streets_consistent(streets, len(indices))
        reverse = tuple(arrays[f"reverse_{name}"] for name in ("indptr", "indices", "weights"))
        consistent = consistent and len(reverse[0]) == len(indptr) and len(reverse[1]) == len(indices)
        if not consistent:
            return None
        ts = TransitionSystem(
            indptr=indptr,
            indices=indices,
            weights=arrays["weights"],
            keys=keys if keys.ndim == 1 and keys.dtype.kind in "iu" else keys.tolist(),
            pos=arrays["pos"],
            kind=str(arrays["kind"]),
            meta=json.loads(str(arrays["meta"])),
            **streets,
        )
        ts.meta["_reverse"] = reverse
        ts.meta["_length_per_distance"] = float(arrays["length_per_distance"])
        return ts
    except (KeyError, ValueError, IndexError, TypeError):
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
