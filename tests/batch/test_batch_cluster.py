"""Campaigns on a local Dask cluster of two worker processes: the rows are those of
``tlplan solve`` cell for cell, a rerun skips recorded cells, failing cells are rows."""

from __future__ import annotations

import json

import pytest
import yaml
from batch_support import stable, write_campaign

from tlplan.batch import load_campaign, run_campaign
from tlplan.batch.runner import dask_rows, inline_rows
from tlplan.commands import solve_command
from tlplan.search.heuristics import memo

pytestmark = pytest.mark.timeout(300)

CAMPAIGN = """\
problems: [tiny.yaml, plain.yaml, broken.yaml]
heuristics: [admissible, zero, paper]
gammas: [0, 5]
lambdas: [1, 10]
cells:
  - {problem: tiny.yaml, heuristic: admissible, seed: 5}
  - {problem: tiny.yaml, heuristic: paper, gamma: 2, seed: 6}
  - {problem: plain.yaml, heuristic: zero, seed: 1}
  - {problem: tiny.yaml, heuristic: zero, lambda: 3, max_expanded: 3}
"""


def solved(cell, folder) -> dict:
    """The cell's columns from a `tlplan solve` of the same problem (its seed written into it)."""
    problem = folder / cell.problem
    if cell.seed is not None:
        doc = yaml.safe_load(problem.read_text())
        doc["environment"]["random_labels"]["seed"] = cell.seed
        problem = folder / f"seeded-{cell.seed}-{cell.problem}"
        problem.write_text(yaml.safe_dump(doc))
    out = folder / "solved.json"
    solve_command(
        problem,
        heuristic=cell.heuristic,
        engine=cell.engine,
        gamma=cell.gamma,
        lam=cell.lam,
        time_limit=None,
        max_expanded=cell.max_expanded,
        memory_limit=None,
        cache_dir=folder / "cache",
        output=out,
        geojson=None,
        quiet=True,
    )
    doc = json.loads(out.read_text())
    cost = doc["cost"] or {}
    return {
        "status": doc["status"],
        "cost": cost.get("total"),
        "travel": cost.get("travel"),
        "penalty": cost.get("penalty"),
        "expanded": doc["stats"]["expanded"],
        "pushed": doc["stats"]["pushed"],
    }


def test_rows_equal_sequential_solves_and_a_rerun_skips_them(client, problems):
    campaign = load_campaign(write_campaign(problems, CAMPAIGN))
    output = problems / "results.csv"

    def on_cluster(cells):
        return dask_rows(client, cells, str(problems / "cache"))

    run = run_campaign(campaign, on_cluster, output)
    assert (run.ran, run.skipped) == (len(campaign.cells), 0) == (28, 0)
    assert len({row["worker"] for row in run.rows} - {None}) == 2  # both workers took cells
    by_status = {}
    for cell, row in zip(campaign.cells, run.rows):
        assert (row["problem"], row["heuristic"], row["gamma"], row["lambda"], row["seed"]) == cell.key()[:2] + (
            cell.gamma,
            cell.lam,
            cell.seed,
        )
        by_status.setdefault(row["status"], []).append(row)
        if row["status"] != "error":
            assert {k: row[k] for k in solved(cell, problems)} == solved(cell, problems), cell
    assert sorted(by_status) == ["error", "feasible", "limit", "optimal"]
    errors = by_status["error"]
    assert len(errors) == 9 and run.failed == 9
    assert all("unknown key 'lambdaa'" in r["error"] for r in errors if r["problem"] == "broken.yaml")
    (seeded,) = [r for r in errors if r["problem"] == "plain.yaml"]
    assert "random_labels" in seeded["error"]
    assert by_status["limit"][0]["error"] == "expanded limit reached"

    rerun = run_campaign(campaign, on_cluster, output)
    assert (rerun.ran, rerun.skipped) == (0, 28)
    assert [stable(r) for r in rerun.rows] == [stable(r) for r in run.rows]
    retried = run_campaign(campaign, on_cluster, output, retry_failed=True)
    assert (retried.ran, retried.skipped) == (10, 18)  # 9 errors and the limit
    assert len(output.read_text().splitlines()) == 1 + 28


def test_parquet_results_hold_the_same_rows(client, problems):
    campaign = load_campaign(write_campaign(problems, "problems: [tiny.yaml]\nheuristics: [zero, paper]\n"))
    csv_run = run_campaign(campaign, lambda cells: inline_rows(cells), problems / "r.csv")
    pq_run = run_campaign(campaign, lambda cells: dask_rows(client, cells), problems / "r.parquet")
    assert [stable(r) for r in pq_run.rows] == [stable(r) for r in csv_run.rows]
    again = run_campaign(campaign, lambda cells: dask_rows(client, cells), problems / "r.parquet")
    assert again.ran == 0 and [stable(r) for r in again.rows] == [stable(r) for r in pq_run.rows]


def test_cells_on_one_map_share_its_build_and_distance_tables(problems):
    memo.MEMO.clear()
    text = "problems: [tiny.yaml]\nheuristics: [admissible]\nlambdas: [1, 10, 100]\n"
    rows = [row for _cell, row in inline_rows(load_campaign(write_campaign(problems, text)).cells)]
    assert [r["status"] for r in rows] == ["optimal"] * 3
    assert rows[0]["load_s"] > 0 and [r["load_s"] for r in rows[1:]] == [0.0, 0.0]
    assert (memo.MEMO.misses, memo.MEMO.hits) == (1, 2)
