"""Caches that heal: a damaged graph-cache entry is rebuilt from the source, a damaged
compiled-code cache is compiled again, an unwritable one means compiling in memory."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hostile_support import GRID, PROBLEMS, ROOT, capped, run_tlplan, write

TOWN = PROBLEMS / "town-dimacs.yaml"


def damage_indices(a):
    a["indices"] = a["indices"].copy()
    a["indices"][3] = len(a["indptr"]) + 1000


def damage_offsets(a):
    a["indptr"] = a["indptr"].copy()
    a["indptr"][5], a["indptr"][6] = a["indptr"][6], a["indptr"][5] - 1


def damage_weights(a):
    a["weights"] = a["weights"].copy()
    a["weights"][0] = -4.0


def damage_nan_weight(a):
    a["weights"] = a["weights"].copy()
    a["weights"][1] = np.nan


def damage_positions(a):
    a["pos"] = a["pos"].copy()
    a["pos"][2, 0] = np.nan


def damage_shape(a):
    a["pos"] = a["pos"][:-1]


def damage_dtype(a):
    a["indices"] = a["indices"].astype(np.float64)


def damage_reverse(a):
    a["reverse_indices"] = a["reverse_indices"].copy()
    a["reverse_indices"][0] = -7


DAMAGES = [
    damage_indices,
    damage_offsets,
    damage_weights,
    damage_nan_weight,
    damage_positions,
    damage_shape,
    damage_dtype,
]


def entry_of(cache: Path) -> Path:
    """The one DIMACS entry of a cache (a folder of ``.npy`` arrays and ``meta.json``)."""
    [entry] = [p for p in (cache / "tlplan").glob("dimacs-*") if p.is_dir()]
    return entry


def read_entry(entry: Path) -> dict:
    return {p.stem: np.load(p) for p in entry.glob("*.npy")}


def write_entry(entry: Path, arrays: dict, like: Path) -> None:
    entry.mkdir(parents=True)
    shutil.copy(like / "meta.json", entry / "meta.json")
    for name, array in arrays.items():
        np.save(entry / f"{name}.npy", array)


@pytest.fixture(scope="module")
def town_plan(tmp_path_factory):
    cache = tmp_path_factory.mktemp("town-cache")
    run = run_tlplan("solve", TOWN, "-q", cache=cache)
    assert run.code == 0, run.stderr
    return cache, json.loads(run.stdout)


@pytest.mark.parametrize("damage", DAMAGES, ids=[d.__name__ for d in DAMAGES])
def test_damaged_graph_entry_is_rebuilt_from_the_source(damage, town_plan, tmp_path):
    cache, plan = town_plan
    entry = entry_of(cache)
    arrays = read_entry(entry)
    damage(arrays)
    write_entry(tmp_path / "tlplan" / entry.name, arrays, like=entry)
    run = run_tlplan("solve", TOWN, cache=tmp_path)
    assert run.code == 0, run.stderr
    assert "is damaged" in run.stderr and "rebuilt from the source" in run.stderr
    doc = json.loads(run.stdout)
    assert doc["cost"] == plan["cost"] and doc["trajectory"] == plan["trajectory"]
    again = run_tlplan("solve", TOWN, cache=tmp_path)  # the rebuilt entry is stored
    assert again.code == 0 and "damaged" not in again.stderr


def test_truncated_graph_entry_is_rebuilt(town_plan, tmp_path):
    cache, plan = town_plan
    entry = entry_of(cache)
    shutil.copytree(entry, tmp_path / "tlplan" / entry.name)
    indices = tmp_path / "tlplan" / entry.name / "indices.npy"
    indices.write_bytes(indices.read_bytes()[:300])
    run = run_tlplan("solve", TOWN, "-q", cache=tmp_path)
    assert run.code == 0, run.stderr
    assert json.loads(run.stdout)["cost"] == plan["cost"]


#: A compiled function through tlplan's njit, in a file of its own (numba caches by source file).
MODULE = """\
from tlplan.jitcache import njit

@njit(cache=True)
def f(x):
    return x * 2 + 1

print(f(20))
"""


def run_module(folder: Path, numba_dir: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(folder / "compiled_twice.py")],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=ROOT,
        env=dict(os.environ, NUMBA_CACHE_DIR=str(numba_dir)),
        preexec_fn=capped(),
    )


def truncate(path: Path) -> None:
    path.write_bytes(path.read_bytes()[:20])


def flip_bits(path: Path) -> None:
    data = bytearray(path.read_bytes())
    for i in range(len(data) // 2, min(len(data), len(data) // 2 + 64)):
        data[i] ^= 0xFF
    path.write_bytes(bytes(data))


@pytest.mark.parametrize(
    "damage, suffix",
    [(truncate, ".nbi"), (truncate, ".nbc"), (flip_bits, ".nbc"), (flip_bits, ".nbi")],
    ids=["truncated index", "truncated data", "bit-flipped data", "bit-flipped index"],
)
def test_damaged_compiled_code_is_compiled_again(damage, suffix, tmp_path):
    write(tmp_path / "compiled_twice.py", MODULE)
    numba_dir = tmp_path / "numba"
    first = run_module(tmp_path, numba_dir)
    assert first.returncode == 0 and first.stdout == "41\n", first.stderr
    files = list(numba_dir.rglob(f"*{suffix}"))
    assert files, "numba wrote no cache"
    for file in files:
        damage(file)
    healed = run_module(tmp_path, numba_dir)
    assert healed.returncode == 0, healed.stderr
    assert healed.stdout == "41\n"
    if suffix == ".nbc" or damage is truncate:
        assert "is damaged" in healed.stderr and "compiling it again" in healed.stderr
    assert "Traceback" not in healed.stderr
    again = run_module(tmp_path, numba_dir)
    assert again.stdout == "41\n" and "damaged" not in again.stderr


def test_full_disk_while_caching_compiles_in_memory(tmp_path):
    write(
        tmp_path / "compiled_twice.py",
        "import errno\nfrom numba.core import caching\n\n"
        "def full(*args, **kwargs):\n    raise OSError(errno.ENOSPC, 'No space left on device')\n\n\n"
        "caching.IndexDataCacheFile.save = full\n" + MODULE,
    )
    run = run_module(tmp_path, tmp_path / "numba")
    assert run.returncode == 0 and run.stdout == "41\n", run.stderr
    assert "No space left on device" in run.stderr and "compiled in memory only" in run.stderr


def test_unwritable_compiled_code_cache_compiles_in_memory(tmp_path):
    """The default engine on a problem large enough to use the compiled kernel."""
    (tmp_path / "tlplan").mkdir()
    (tmp_path / "tlplan" / "numba").write_text("a file where numba's cache folder should be")
    problem = write(tmp_path / "p.yaml", GRID)
    run = run_tlplan("solve", problem, "--engine", "kernel", cache=tmp_path, timeout=300)
    assert run.code == 0, run.stderr
    assert json.loads(run.stdout)["status"] == "optimal"
    assert "compiling in memory only" in run.stderr
    assert not list((ROOT / "tlplan").rglob("*.nbi")), "numba fell back to caching next to the sources"
