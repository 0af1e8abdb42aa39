"""Human-readable summaries on stderr (rich)."""

from __future__ import annotations

from rich.console import Console
from rich.table import Table


def print_summary(doc: dict, console: Console | None = None) -> None:
    """A short summary of a ``solve`` document: status, cost split, relaxations, effort."""
    console = console or Console(stderr=True)
    stats = doc["stats"]
    table = Table(title=f"tlplan: {doc['problem']}", show_header=False, title_justify="left")
    table.add_column(style="bold")
    table.add_column()
    table.add_row("status", doc["status"] + (f" ({doc['limit']})" if doc.get("limit") else ""))
    if doc["cost"] is not None:
        cost = doc["cost"]
        table.add_row(
            "cost",
            f"{cost['total']:.6g} = travel {cost['travel']:.6g} + {doc['lambda']:g} x penalty {cost['penalty']:.6g}",
        )
        table.add_row("steps", str(len(doc["trajectory"])))
    for r in doc["relaxations"]:
        table.add_row("relaxed", f"step {r['step']} at {r['node']}: {r['rule']} (+{r['cost']:g})")
    heuristic = doc["heuristic"] + (f" (gamma={doc['gamma']:g})" if doc.get("gamma") is not None else "")
    engine = doc["engine"] if stats.get("engine") in (None, doc["engine"]) else f"{doc['engine']} ({stats['engine']})"
    table.add_row("search", f"{heuristic}, {engine}: {stats['expanded']:,} expanded, {stats['pushed']:,} pushed")
    jit = f", compiled code {stats['jit_s']:.3f} s" if stats.get("jit_s") else ""
    table.add_row(
        "time",
        f"search {stats['runtime_s']:.3f} s (precompute {stats['precompute_s']:.3f} s), load {stats['load_s']:.3f} s{jit}",
    )
    console.print(table)
