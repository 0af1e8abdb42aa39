"""Campaigns: many searches -- problems x heuristics x gamma x lambda x seeds -- run in
parallel on Dask, their rows streamed to a CSV or Parquet file that a rerun resumes.

* :mod:`tlplan.batch.campaign`: the campaign file -> :class:`Cell` list;
* :mod:`tlplan.batch.cell`: one cell -> one row, reusing a worker's built maps;
* :mod:`tlplan.batch.runner`: where cells run (Dask, or this process);
* :mod:`tlplan.report.rows`: the results file.

See ``docs/batch.md``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

from tlplan.batch.campaign import Campaign, Cell, load_campaign
from tlplan.report.rows import ResultsFile, read_rows, row_key

__all__ = ["Campaign", "Cell", "CampaignRun", "load_campaign", "run_campaign"]

#: Statuses a rerun with ``retry_failed`` runs again.
RETRIED = ("error", "limit")


@dataclass
class CampaignRun:
    """What a campaign run recorded: ``rows`` of the campaign's cells in campaign order."""

    rows: list[dict]
    ran: int
    skipped: int
    failed: int = 0
    output: Path | None = None


def pending_cells(campaign: Campaign, recorded: Iterable[dict], retry_failed: bool = False) -> list[Cell]:
    """The cells of ``campaign`` that have no row in ``recorded`` (or, with
    ``retry_failed``, whose row has status error or limit)."""
    done = {row_key(row): row for row in recorded}
    return [
        cell
        for cell in campaign.cells
        if cell.key() not in done or (retry_failed and done[cell.key()]["status"] in RETRIED)
    ]


def run_campaign(
    campaign: Campaign,
    rows_of: Callable[[list[Cell]], Iterator[tuple[Cell, dict]]],
    output: Path | None = None,
    retry_failed: bool = False,
    on_row: Callable[[dict], None] = lambda row: None,
    on_start: Callable[[int], None] = lambda n: None,
) -> CampaignRun:
    """Run the cells of ``campaign`` not yet recorded in ``output`` and record each row.

    Parameters
    ----------
    rows_of : callable
        ``rows_of(cells)`` runs the cells and yields ``(cell, row)`` as each finishes
        (:func:`tlplan.batch.runner.dask_rows` or :func:`~tlplan.batch.runner.inline_rows`).
    output : Path, optional
        The ``.csv`` or ``.parquet`` results file; rows already in it are kept and
        their cells skipped.  None records nothing (the rows are only returned).
    on_row, on_start : callable
        Called with each new row as it is recorded, and first with the number of cells to run.

    Interrupting (KeyboardInterrupt) closes the results file with every finished
    row in it before the exception goes on.
    """
    recorded = read_rows(output) if output is not None else []
    todo = pending_cells(campaign, recorded, retry_failed)
    rerun = {cell.key() for cell in todo}
    kept = [row for row in recorded if row_key(row) not in rerun]
    results = ResultsFile(output, kept) if output is not None else None
    new: list[dict] = []
    on_start(len(todo))
    try:
        for _cell, row in rows_of(todo):
            if results is not None:
                results.add(row)
            new.append(row)
            on_row(row)
    finally:
        if results is not None:
            results.close()
    by_key = {row_key(row): row for row in kept + new}
    rows = [by_key[cell.key()] for cell in campaign.cells if cell.key() in by_key]
    return CampaignRun(
        rows=rows,
        ran=len(new),
        skipped=len(campaign.cells) - len(todo),
        failed=sum(row["status"] == "error" for row in rows),
        output=output,
    )
