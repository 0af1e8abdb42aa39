"""PNG figures (matplotlib, Agg backend): sweeps and studies (the paper's Figs. 3, 6, 7)
and a plan drawn on its grid or road map (Figs. 2, 4)."""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from tlplan.report.geojson import relaxation_indices, trajectory_indices  # noqa: E402

#: Rows of a sweep or study plotted, with their axis labels, top to bottom.
PANELS = (("cost", "cost J"), ("runtime_s", "runtime (s)"), ("expanded", "nodes expanded"))
DPI = 90


def save_png(fig: Figure, path: str | Path) -> None:
    """Save ``fig`` as a PNG at ``path`` atomically (a temporary file and a rename), then close it."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fig.savefig(fh, format="png", dpi=DPI)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    finally:
        plt.close(fig)


def _panels(title: str, xlabel: str):
    fig, axes = plt.subplots(len(PANELS), 1, sharex=True, figsize=(6.4, 6.8), layout="constrained")
    fig.suptitle(title)
    for ax, (_key, label) in zip(axes, PANELS):
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(xlabel)
    return fig, axes


def plot_sweep(rows: list[dict], path: str | Path, title: str) -> None:
    """Fig. 3 (and Fig. 7): J, runtime and nodes expanded against gamma, h0 dashed.

    The cost panel's right axis reads the relative error Δ = J/J_h0 - 1.
    """
    reference, swept = rows[0], [r for r in rows[1:] if r["cost"] is not None]
    fig, axes = _panels(title, "γ")
    gammas = [r["gamma"] for r in swept]
    for ax, (key, _label) in zip(axes, PANELS):
        ax.plot(
            gammas, [r[key] for r in swept], marker="." if len(swept) < 80 else None, color="tab:blue", label="γ·d_min"
        )
        ax.axhline(reference[key], color="tab:red", linestyle="--", label="h0")
    j0 = reference["cost"]
    if j0:
        axes[0].secondary_yaxis("right", functions=(lambda j: j / j0 - 1, lambda d: (d + 1) * j0)).set_ylabel(
            "Δ = (J − J_h0) / J_h0"
        )
    axes[0].legend(loc="best")
    save_png(fig, path)


def plot_study(rows: list[dict], path: str | Path, title: str, xlabel: str, logx: bool = False) -> None:
    """Fig. 6: J, runtime and nodes expanded of h0 and the paper heuristic per variant."""
    fig, axes = _panels(title, xlabel)
    for heuristic, colour, name in (("zero", "tab:red", "h0"), ("paper", "tab:blue", "γ·d_min")):
        mine = [r for r in rows if r["heuristic"] == heuristic and r["cost"] is not None]
        x = [r["states"] if logx else r["variant"] for r in mine]
        for ax, (key, _label) in zip(axes, PANELS):
            ax.plot(x, [r[key] for r in mine], marker="o", markersize=3, color=colour, label=name)
    if logx:
        for ax in axes:
            ax.set_xscale("log")
        axes[1].set_yscale("log")
        axes[2].set_yscale("log")
    else:  # variants are seeds: whole numbers
        axes[-1].xaxis.set_major_locator(MaxNLocator(integer=True))
    axes[0].legend(loc="best")
    save_png(fig, path)


def plot_solution(planning, doc: dict, path: str | Path) -> None:
    """A plan on its environment: labels (coloured, with a legend), obstacles, the
    start, the trajectory and its relaxation points (circled, with the rule)."""
    ts = planning.ts
    steps = trajectory_indices(ts, doc)
    xy = _xy(ts)
    grid = ts.kind == "grid"
    fig, ax = plt.subplots(figsize=(6.4, 6.4) if grid else (7.5, 6.4), layout="constrained")
    if grid:
        _draw_grid(ax, ts)
    else:
        _draw_map(ax, ts, xy)
    _draw_labels(ax, ts, xy, s=90 if grid else 30)
    if steps:
        route = xy[steps]
        ax.plot(route[:, 0], route[:, 1], color="black", linewidth=2 if grid else 2.5, zorder=4, label="trajectory")
    ax.scatter(*xy[ts.start], marker="*", s=220, color="gold", edgecolor="black", zorder=6, label="start")
    _draw_relaxations(ax, doc, xy, steps)
    cost = doc.get("cost") or {}
    gamma = f", γ={doc['gamma']:g}" if doc.get("gamma") is not None else ""
    ax.set_title(
        f"{doc.get('problem', '')}: {doc.get('heuristic', '')}{gamma}, J = {cost.get('total', float('nan')):g}",
        fontsize=10,
    )
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), fontsize=8, borderaxespad=0)
    save_png(fig, path)


def _xy(ts) -> np.ndarray:
    """Plot coordinates: (col, row) on grids, (lon, lat) on OSM/GraphML maps, the file's (x, y) else."""
    if ts.kind in ("grid", "osm", "graphml"):
        return ts.pos[:, ::-1].astype(np.float64)
    return ts.pos.astype(np.float64)


def _draw_grid(ax, ts) -> None:
    rows, cols = ts.meta["shape"]
    ax.set_xlim(-0.5, cols - 0.5)
    ax.set_ylim(rows - 0.5, -0.5)
    ax.set_aspect("equal")
    ax.set_xticks(np.arange(-0.5, cols, 1), minor=True)
    ax.set_yticks(np.arange(-0.5, rows, 1), minor=True)
    ax.grid(which="minor", color="0.88", linewidth=0.5)
    ax.tick_params(which="minor", length=0)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("column")
    ax.set_ylabel("row")
    obstacles = np.array(ts.meta.get("obstacles") or [], dtype=float).reshape(-1, 2)
    if len(obstacles):
        ax.scatter(obstacles[:, 1], obstacles[:, 0], marker="s", s=90, color="0.25", zorder=2, label="obstacle")


def _draw_map(ax, ts, xy: np.ndarray) -> None:
    tails = np.repeat(np.arange(ts.n_nodes), np.diff(ts.indptr))
    segments = np.stack([xy[tails], xy[ts.indices]], axis=1)
    ax.add_collection(LineCollection(segments, colors="0.7", linewidths=0.5, zorder=1))
    ax.autoscale()
    if ts.meta.get("crs") == "EPSG:4326":
        ax.set_aspect(1 / math.cos(math.radians(float(np.mean(xy[:, 1])))))
        ax.xaxis.set_major_locator(MaxNLocator(5))
        ax.set_xlabel("longitude")
        ax.set_ylabel("latitude")
    else:
        ax.set_aspect("equal")


def _draw_labels(ax, ts, xy: np.ndarray, s: float) -> None:
    colours = plt.get_cmap("tab10" if len(ts.labels) <= 10 else "tab20")
    for i, prop in enumerate(sorted(ts.labels)):
        nodes = ts.labels[prop]
        if len(nodes):
            ax.scatter(
                xy[nodes, 0],
                xy[nodes, 1],
                marker="s",
                s=s,
                color=colours(i % colours.N),
                edgecolor="black",
                linewidth=0.5,
                zorder=3,
                label=prop,
            )


def _draw_relaxations(ax, doc: dict, xy: np.ndarray, steps: list[int]) -> None:
    for j, (relaxation, i) in enumerate(zip(doc.get("relaxations") or [], relaxation_indices(doc, steps))):
        x, y = xy[i]
        ax.scatter(
            x,
            y,
            s=420,
            facecolor="none",
            edgecolor="tab:green",
            linewidth=2.5,
            zorder=5,
            label="relaxation" if j == 0 else None,
        )
        ax.annotate(
            f"{relaxation['rule']} (+{relaxation['cost']:g})",
            (x, y),
            xytext=(8, -12 - 10 * (j % 2)),
            textcoords="offset points",
            fontsize=8,
            color="darkgreen",
            zorder=7,
        )
