"""Rows of sweeps and studies (``tlplan.studies``) as CSV and rich tables."""

from __future__ import annotations

import csv
import io

__all__ = ["rows_csv", "rows_table"]


def rows_csv(rows: list[dict]) -> str:
    """The rows as CSV text (a header line, empty cells for None)."""
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return out.getvalue()


def rows_table(rows: list[dict], title: str):
    """The rows as a rich table: J, relative error (%), effort and time."""
    from rich.table import Table

    table = Table(title=title, title_justify="left")
    columns = [k for k in ("variant", "states") if k in rows[0]] + [
        "heuristic",
        "gamma",
        "cost",
        "rel_error",
        "expanded",
        "pushed",
        "runtime_s",
    ]
    headers = {"cost": "J", "rel_error": "Δ", "runtime_s": "time (s)"}
    for key in columns:
        table.add_column(headers.get(key, key), justify="left" if key == "heuristic" else "right")
    for row in rows:
        table.add_row(*(_cell(key, row[key]) for key in columns))
    return table


def _cell(key: str, value) -> str:
    if value is None:
        return "-" if key != "cost" else "infeasible"
    if key == "rel_error":
        return f"{100 * value:.2f}%"
    if key in ("expanded", "pushed", "states"):
        return f"{value:,}"
    if key == "runtime_s":
        return f"{value:.3f}"
    return f"{value:g}" if isinstance(value, float) else str(value)
