"""``tlplan bench --scale`` end to end, on a small generated map (the real one is USA-sized)."""

from __future__ import annotations

import yaml


def test_scale_bench_reports_first_load_cached_and_local_runs(tlplan, tmp_path):
    report = tmp_path / "benchmarks-scale.md"
    args = ["bench", "--scale", "--scale-nodes", "20000", "--runs", "1", "--output", report]
    run = tlplan(*args, "--workdir", tmp_path / "work", timeout=900)
    assert run.code == 0, run.stderr
    text = report.read_text()
    for row in ("| country-wide | first load | optimal |", "| country-wide | cached | optimal |"):
        assert row in text
    assert "| local | cached | optimal |" in text and "| local | h0 | optimal |" in text
    assert "| local φ1: J equal to h0's |" in text and text.count(" | yes |") >= 1
    assert "| country-wide | cold JIT | optimal |" in text
    chain = next(line for line in text.splitlines() if "scipy's chain of shortest paths" in line)
    assert chain.endswith(" | yes |"), chain
    local = yaml.safe_load((tmp_path / "work" / "phi1-local.yaml").read_text())["environment"]
    assert len(local["labels"]) == 3 and isinstance(local["start"], int)
    assert not list((tmp_path / "work").glob("cache-*"))  # the bench's graph cache is removed after it
    assert not list((tmp_path / "work").glob("xdg-*"))  # and so is its empty numba cache
