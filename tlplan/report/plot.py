"""Figures: sweeps and studies (the paper's Figs. 3, 6, 7) and a plan drawn on its grid or
road map (Figs. 2, 4).

Figures are :class:`matplotlib.figure.Figure` objects made directly, not through pyplot:
importing this module changes no global matplotlib state (a notebook's backend stays as
it is), and :func:`draw_solution` draws into any ``Axes``.  A figure's format comes from
its file's extension (:data:`FORMATS`); anything else is a :class:`PlotError` before any
work is done.
"""

from __future__ import annotations

import io
import math
import textwrap
from collections.abc import Sequence
from pathlib import Path
from typing import cast

import matplotlib
import numpy as np
from matplotlib.artist import Artist
from matplotlib.collections import LineCollection
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import MaxNLocator

from tlplan.errors import TlplanError
from tlplan.report.geojson import attribution, relaxation_indices, trajectory_indices
from tlplan.report.output import emit, is_stdout

#: Rows of a sweep or study plotted, with their axis labels, top to bottom.
PANELS = (("cost", "cost J"), ("runtime_s", "runtime (s)"), ("expanded", "nodes expanded"))
#: Resolution of raster figures (``--dpi``): a 7.5 x 6.4 in plan is 1125 x 960 px.
DPI = 150
#: The file formats figures are written in, by extension.
FORMATS = ("png", "pdf", "svg")
#: ``--extent``: a map figure zooms to the route (with a margin) or shows the whole map.
EXTENTS = ("route", "map")
#: The relaxation marker's colour, which no label colour is (see :func:`label_colours`).
RELAXATION_COLOUR = "#e6007e"
ROUTE_COLOUR = "black"
#: Legend entries wrap at this many characters.
LEGEND_WIDTH = 34
STREET_COLOUR = "0.78"
OBSTACLE_COLOUR = "0.3"
#: Units of the arc weights, by the OSM ``weight:`` option.
WEIGHT_UNITS = {"length": "m", "travel_time": "s"}
#: Metres per degree of latitude on osmnx's spherical Earth.
_METRES_PER_DEGREE = 6_371_009.0 * math.pi / 180


class PlotError(TlplanError):
    """A figure asked for in a format tlplan cannot write, or an unknown extent."""


def figure_format(path: str | Path) -> str:
    """The format of a figure file, from its extension (``-``, stdout: PNG); :class:`PlotError` for any
    but :data:`FORMATS`."""
    if is_stdout(path):
        return "png"
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in FORMATS:
        given = f"'.{suffix}'" if suffix else "no extension"
        raise PlotError(f"{path}: cannot write a figure with {given}; name it .png, .pdf or .svg")
    return suffix


def save_figure(fig: Figure, path: str | Path, dpi: float = DPI) -> None:
    """Save ``fig`` at ``path`` in the format of its extension (``-``: a PNG on stdout),
    through :func:`~tlplan.report.output.emit`: atomically, or in place for a device or FIFO."""
    fmt = figure_format(path)
    buffer = io.BytesIO()
    fig.savefig(buffer, format=fmt, dpi=dpi, bbox_inches="tight", pad_inches=0.08)  # legends outside the axes
    emit(buffer.getvalue(), path)


def _panels(title: str, xlabel: str):
    fig = Figure(figsize=(6.4, 6.8), layout="constrained")
    axes = fig.subplots(len(PANELS), 1, sharex=True)
    fig.suptitle(title)
    for ax, (_key, label) in zip(axes, PANELS):
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(xlabel)
    return fig, axes


def plot_sweep(rows: list[dict], path: str | Path, title: str, dpi: float = DPI) -> Figure:
    """Fig. 3 (and Fig. 7): J, runtime and nodes expanded against gamma, h0 dashed.

    The cost panel's right axis reads the relative error Δ = J/J_h0 - 1.
    """
    figure_format(path)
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
    save_figure(fig, path, dpi)
    return fig


def plot_study(
    rows: list[dict], path: str | Path, title: str, xlabel: str, logx: bool = False, dpi: float = DPI
) -> Figure:
    """Fig. 6: J, runtime and nodes expanded of h0 and the paper heuristic per variant."""
    figure_format(path)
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
    save_figure(fig, path, dpi)
    return fig


# ---------------------------------------------------------------------------
# a plan on its grid or map


def plot_solution(
    planning, doc: dict, path: str | Path | None = None, *, ax=None, extent: str = "route", dpi: float = DPI
) -> Figure:
    """Draw a plan (:func:`draw_solution`) into ``ax``, or a new figure, and save it to ``path``.

    Parameters
    ----------
    planning : Planning
        The built problem the plan is for.
    doc : dict
        The ``tlplan solve`` document.
    path : str or Path, optional
        Where to write the figure (``.png``, ``.pdf`` or ``.svg``); nothing is written without it.
    ax : matplotlib.axes.Axes, optional
        Draw into this axes instead of a new figure.
    extent : {"route", "map"}
        Map figures: zoom to the route with a margin, or show the whole map.
    dpi : float

    Returns
    -------
    Figure
        The figure drawn into.

    Raises
    ------
    PlotError
        ``path`` has another extension, or ``extent`` is unknown (checked before drawing).
    SolutionError
        The plan's trajectory is not in this environment.
    """
    if path is not None:
        figure_format(path)
    if ax is None:
        grid = planning.ts.kind == "grid"
        ax = Figure(figsize=(7.6, 5.8) if grid else (8.4, 6.4), layout="constrained").subplots()
    draw_solution(ax, planning, doc, extent=extent)
    if path is not None:
        save_figure(ax.figure, path, dpi)
    return ax.figure


def draw_solution(ax, planning, doc: dict, *, extent: str = "route") -> None:
    """Draw a plan on its environment into ``ax``.

    Grids: cells, obstacles filled.  Maps: the streets in the background, a scale bar
    and the data's attribution.  Both: the labelled nodes (a colour per proposition),
    the route (along the streets, arrows giving its direction), the start (a star) and
    the end (a cross), the plan's visits (where the task moved on) numbered in order,
    relaxations ringed; the legend names each visit and the rules applied there, so
    notes never overlap.  The title gives J with its units, or why there is no plan.
    """
    if extent not in EXTENTS:
        raise PlotError(f"extent must be one of {', '.join(EXTENTS)}, got {extent!r}")
    ts = planning.ts
    steps = trajectory_indices(ts, doc)
    relaxed_at = relaxation_indices(doc, steps)
    xy = _xy(ts)
    grid = ts.kind == "grid"
    route = _plot_xy(ts, ts.path_points(steps)) if steps else np.zeros((0, 2))
    if grid:
        route = _side_by_side(route)
    if grid:
        _draw_grid(ax, ts)
    else:
        focus = np.vstack([route, xy[[ts.start]], xy[relaxed_at]]) if extent == "route" else xy
        _draw_map(ax, ts, xy, _bounds(ts, focus if len(route) > 1 else xy))
    handles = _draw_labels(ax, ts, xy, grid)
    if len(route) > 1:
        ax.plot(*route.T, color=ROUTE_COLOUR, linewidth=2.2 if grid else 2.6, zorder=4, solid_capstyle="round")
        _draw_direction(ax, route, grid)
        handles.append(Line2D([], [], color=ROUTE_COLOUR, linewidth=2.4, label="route"))
    handles.append(_marker(ax, xy[ts.start], "*", 220 if grid else 260, "gold", "start"))
    if len(steps) > 1 and steps[-1] != ts.start:
        handles.append(_marker(ax, xy[steps[-1]], "x", 140, "black", "end", linewidth=3))
    handles += _draw_visits(ax, doc, xy, steps, relaxed_at)
    ax.set_title(plan_title(ts, doc), fontsize=10)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1), fontsize=8, borderaxespad=0)
    if not grid:
        _draw_scale_bar(ax, ts)
        credit = attribution(ts)
        if credit:
            ax.text(
                0.995, 0.005, credit, transform=ax.transAxes, ha="right", va="bottom", fontsize=6.5, zorder=9,
                bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "none", "pad": 1.5},
            )  # fmt: skip


def plan_title(ts, doc: dict) -> str:
    """``problem: heuristic, J = ...`` with the units of travel, or why there is no plan."""
    name = doc.get("problem") or "plan"
    cost = doc.get("cost")
    if not cost:
        if doc.get("status") == "infeasible":
            return f"{name}: infeasible (no plan meets the task, even relaxed)"
        return f"{name}: no plan ({doc.get('limit') or doc.get('status')} limit reached)"
    gamma = f", γ = {doc['gamma']:g}" if doc.get("gamma") is not None else ""
    unit = WEIGHT_UNITS.get((doc.get("route") or {}).get("weight") or ts.meta.get("weight"), "")
    travel = f"{cost['travel']:,.1f}{' ' + unit if unit else ''}"
    if cost.get("penalty"):
        lam = doc.get("lambda", 1)
        j = f"J = {cost['total']:,.1f} = travel {travel} + {lam:g} × penalty {cost['penalty']:g}"
    else:
        j = f"J = travel {travel}"
    route = doc.get("route") or {}
    extra = []
    if route.get("length_m") is not None and unit != "m":
        extra.append(f"{route['length_m']:,.0f} m")
    if route.get("travel_time_s") is not None and unit != "s":
        extra.append(f"{_duration(route['travel_time_s'])} at free-flow speed")
    return f"{name}: {doc.get('heuristic', '')}{gamma}, {j}" + (f"\n({', '.join(extra)})" if extra else "")


def _duration(seconds: float) -> str:
    minutes, secs = divmod(round(seconds), 60)
    return f"{minutes} min {secs} s" if minutes else f"{secs} s"


def _xy(ts) -> np.ndarray:
    """Plot coordinates of the nodes: (col, row) on grids, (lon, lat) on OSM/GraphML maps, the file's (x, y) else."""
    return _plot_xy(ts, ts.pos)


def _plot_xy(ts, pos: np.ndarray) -> np.ndarray:
    if ts.kind in ("grid", "osm", "graphml"):
        return np.asarray(pos, dtype=np.float64)[:, ::-1]
    return np.asarray(pos, dtype=np.float64)


def _geographic(ts) -> bool:
    return ts.meta.get("crs") == "EPSG:4326"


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
    obstacles = np.array(ts.meta.get("obstacles") or [], dtype=int).reshape(-1, 2)
    if len(obstacles):
        mask = np.zeros((rows, cols))
        mask[obstacles[:, 0], obstacles[:, 1]] = 1
        ax.imshow(
            np.ma.masked_equal(mask, 0),
            cmap=matplotlib.colors.ListedColormap([OBSTACLE_COLOUR]),
            extent=(-0.5, cols - 0.5, rows - 0.5, -0.5),
            interpolation="nearest",
            zorder=2,
        )


def _bounds(ts, points: np.ndarray) -> tuple[float, float, float, float]:
    """``(x0, x1, y0, y1)`` around ``points`` with a margin: 12 % of the span, at least 150 m on maps."""
    x0, y0 = points.min(axis=0)
    x1, y1 = points.max(axis=0)
    if _geographic(ts):
        lat = math.radians((y0 + y1) / 2)
        min_x, min_y = 150 / (_METRES_PER_DEGREE * math.cos(lat)), 150 / _METRES_PER_DEGREE
    else:
        min_x = min_y = 0.0
    dx, dy = max(0.12 * (x1 - x0), min_x), max(0.12 * (y1 - y0), min_y)
    if dx == dy == 0:
        dx = dy = 1.0
    x0, x1, y0, y1 = x0 - dx, x1 + dx, y0 - dy, y1 + dy
    # No slivers: widen the narrow side to at least 3/4 of the long one (in ground units).
    stretch = math.cos(math.radians((y0 + y1) / 2)) if _geographic(ts) else 1.0
    width, height = (x1 - x0) * stretch, y1 - y0
    if width < 0.75 * height:
        pad = (0.75 * height - width) / stretch / 2
        x0, x1 = x0 - pad, x1 + pad
    elif height < 0.75 * width:
        pad = (0.75 * width - height) / 2
        y0, y1 = y0 - pad, y1 + pad
    return x0, x1, y0, y1


def _draw_map(ax, ts, xy: np.ndarray, bounds: tuple[float, float, float, float]) -> None:
    """The streets (along their geometry) inside ``bounds``, each two-way street drawn once."""
    x0, x1, y0, y1 = bounds
    segments = _street_segments(ts, xy)
    inside = np.any(
        (segments[:, :, 0] >= x0) & (segments[:, :, 0] <= x1) & (segments[:, :, 1] >= y0) & (segments[:, :, 1] <= y1),
        axis=1,
    )
    lines = cast(Sequence[np.ndarray], segments[inside])  # a (k, 2, 2) array is k lines; no list of k views
    ax.add_collection(LineCollection(lines, colors=STREET_COLOUR, linewidths=0.8, zorder=1))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    if _geographic(ts):
        ax.set_aspect(1 / math.cos(math.radians((y0 + y1) / 2)))
        ax.xaxis.set_major_locator(MaxNLocator(5))
        ax.set_xlabel("longitude")
        ax.set_ylabel("latitude")
    else:
        ax.set_aspect("equal")
    ax.ticklabel_format(useOffset=False)


def _street_segments(ts, xy: np.ndarray) -> np.ndarray:
    """Every straight piece of every street, ``(k, 2, 2)`` in plot coordinates."""
    tails = np.repeat(np.arange(ts.n_nodes), np.diff(ts.indptr))
    heads = ts.indices.astype(np.int64)
    code, reverse = tails * ts.n_nodes + heads, heads * ts.n_nodes + tails
    once = (tails < heads) | ~np.isin(reverse, code)  # a two-way street is two arcs; draw one
    if ts.geometry_indptr is None:
        return np.stack([xy[tails[once]], xy[heads[once]]], axis=1)
    arcs = np.flatnonzero(once)
    sizes = np.diff(ts.geometry_indptr)[arcs] + 2  # tail, the points between, head
    arc = np.repeat(np.arange(len(arcs)), sizes)
    j = np.arange(int(sizes.sum())) - np.repeat(np.cumsum(sizes) - sizes, sizes)
    is_tail, is_head = j == 0, j == sizes[arc] - 1
    pos = np.empty((len(arc), 2))
    pos[is_tail], pos[is_head] = ts.pos[tails[arcs]], ts.pos[heads[arcs]]
    between = ~(is_tail | is_head)
    pos[between] = ts.geometry_points[ts.geometry_indptr[arcs][arc[between]] + j[between] - 1]
    points = _plot_xy(ts, pos)
    piece = np.flatnonzero(~is_head)
    return np.stack([points[piece], points[piece + 1]], axis=1)


def label_colours(n: int) -> list:
    """``n`` distinct label colours, none of them grey (streets) or close to :data:`RELAXATION_COLOUR`."""
    if n <= 8:
        palette = _palette("tab10")
        return [palette[i] for i in (0, 1, 2, 3, 4, 5, 8, 9)][:n]
    palette = _palette("tab20")
    usable = [c for i, c in enumerate(palette) if i not in (12, 13, 14, 15)]  # pinks and greys
    return [usable[i % len(usable)] for i in range(n)]


def _palette(name: str) -> Sequence[tuple[float, float, float]]:
    # tab10 and tab20 are ListedColormaps whose colours are RGB tuples.
    return cast(Sequence[tuple[float, float, float]], cast(ListedColormap, matplotlib.colormaps[name]).colors)


def _draw_labels(ax, ts, xy: np.ndarray, grid: bool) -> list:
    props = [p for p in sorted(ts.labels) if len(ts.labels[p])]
    handles: list[Artist] = []
    for prop, colour in zip(props, label_colours(len(props))):
        nodes = ts.labels[prop]
        ax.scatter(
            xy[nodes, 0], xy[nodes, 1], marker="s", s=110 if grid else 34, color=colour, edgecolor="black",
            linewidth=0.5, zorder=3,
        )  # fmt: skip
        handles.append(
            Line2D(
                [], [], marker="s", linestyle="none", markersize=7, color=colour, markeredgecolor="black", label=prop
            )
        )
    if grid and ts.meta.get("obstacles"):
        handles.append(Patch(facecolor=OBSTACLE_COLOUR, label="obstacle"))
    return handles


def _marker(ax, point: np.ndarray, marker: str, size: float, colour: str, name: str, linewidth=1.2) -> Line2D:
    edge = {} if marker == "x" else {"edgecolor": "black"}  # a cross is all edge
    ax.scatter(*point, marker=marker, s=size, color=colour, linewidth=linewidth, zorder=7, **edge)
    return Line2D(
        [], [], marker=marker, linestyle="none", markersize=math.sqrt(size) * 0.8, color=colour,
        markeredgecolor="black", markeredgewidth=linewidth, label=name,
    )  # fmt: skip


def _side_by_side(route: np.ndarray, gap: float = 0.2) -> np.ndarray:
    """A grid route whose moves repeat (it doubles back) shifted sideways by ``gap`` cells per
    repetition, so that each pass stays visible and its arrows readable."""
    moves = [(tuple(a), tuple(b)) for a, b in zip(route[:-1].tolist(), route[1:].tolist()) if a != b]
    seen: dict[tuple, int] = {}
    points = []
    for a, b in moves:
        key = (min(a, b), max(a, b))
        count = seen[key] = seen.get(key, -1) + 1
        normal = np.array([b[1] - a[1], a[0] - b[0]]) / math.dist(a, b)
        shift = normal * gap * count * (1 if a < b else -1)  # the same side whichever way it goes
        points += [np.add(a, shift), np.add(b, shift)]
    return np.array(points).reshape(-1, 2) if points else route


def _draw_direction(ax, route: np.ndarray, grid: bool) -> None:
    """Arrowheads along the route, evenly spaced by length, showing which way it goes."""
    pieces = np.linalg.norm(np.diff(route, axis=0), axis=1)
    along = np.concatenate([[0], np.cumsum(pieces)])
    if along[-1] == 0:
        return
    count = int(min(14, max(3, len(route) // (4 if grid else 2))))
    for at in (np.arange(count) + 0.5) / count * along[-1]:
        k = min(int(np.searchsorted(along, at, side="right")) - 1, len(pieces) - 1)
        while pieces[k] == 0 and k > 0:
            k -= 1
        direction = (route[k + 1] - route[k]) / pieces[k]
        point = route[k] + direction * (at - along[k])
        ax.annotate(
            "", xy=point + direction * along[-1] * 1e-3, xytext=point, zorder=5,
            arrowprops={"arrowstyle": "-|>", "color": ROUTE_COLOUR, "mutation_scale": 13, "linewidth": 0, "shrinkA": 0,
                        "shrinkB": 0},
        )  # fmt: skip


def visits(doc: dict) -> list[tuple[int, list[str], list[dict]]]:
    """The numbered events of a plan, in order: ``(step, propositions, relaxations)`` at each
    of its ``visits`` (where the task moved on) and wherever a rule applied."""
    events: dict[int, tuple[list[str], list[dict]]] = {}
    for visit in doc.get("visits") or []:
        events[visit["step"]] = (list(visit.get("propositions") or []), [])
    for relaxation in doc.get("relaxations") or []:
        events.setdefault(relaxation["step"], ([], []))[1].append(relaxation)
    return [(step, *events[step]) for step in sorted(events)]


def _draw_visits(ax, doc: dict, xy: np.ndarray, steps: list[int], relaxed_at: list[int]) -> list:
    """Numbered circles at the visits (one per node: "2,5" when visited twice), rings where
    rules applied, and a legend entry per visit naming it and its rules."""
    events = visits(doc)
    numbers: dict[int, list[str]] = {}
    handles = []
    for number, (i, props, rules) in enumerate(events, 1):
        numbers.setdefault(steps[i], []).append(str(number))
        what = ", ".join(props) or ("start" if i == 0 else "no label")
        notes = "; ".join(f"{r['rule']} (+{r['cost']:g})" for r in rules)
        text = textwrap.fill(f"{what}: {notes}" if notes else what, LEGEND_WIDTH, subsequent_indent="  ")
        handles.append(Line2D([], [], marker=f"${number}$", linestyle="none", markersize=7, color="black", label=text))
    for node in sorted(set(relaxed_at)):
        ax.scatter(*xy[node], s=520, facecolor="none", edgecolor=RELAXATION_COLOUR, linewidth=2.5, zorder=6)
    if relaxed_at:
        handles.append(
            Line2D([], [], marker="o", linestyle="none", markersize=11, markerfacecolor="none",
                   markeredgecolor=RELAXATION_COLOUR, markeredgewidth=2, label="relaxation")
        )  # fmt: skip
    for node, labels in numbers.items():
        near_top = ax.transLimits.transform(xy[node])[1] > 0.93  # keep the number off the title
        ax.annotate(
            ",".join(labels), xy[node], xytext=(0, -11 if near_top else 11), textcoords="offset points",
            ha="center", va="top" if near_top else "bottom",
            fontsize=7.5, fontweight="bold", zorder=8,
            bbox={"boxstyle": "circle,pad=0.2" if len(labels) == 1 else "round,pad=0.2", "facecolor": "white",
                  "edgecolor": "black", "linewidth": 0.8},
        )  # fmt: skip
    return handles


def _draw_scale_bar(ax, ts) -> None:
    """A bar of a round length (1, 2 or 5 x 10^k m) about a fifth of the figure's width."""
    if not _geographic(ts):
        return
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    metres_per_x = _METRES_PER_DEGREE * math.cos(math.radians((y0 + y1) / 2))
    target = (x1 - x0) * metres_per_x / 5
    magnitude = 10 ** math.floor(math.log10(target))
    length = max(m * magnitude for m in (1, 2, 5) if m * magnitude <= target)
    text = f"{length / 1000:g} km" if length >= 1000 else f"{length:g} m"
    ax.add_artist(
        AnchoredSizeBar(
            ax.transData, length / metres_per_x, text, loc="lower left", pad=0.4, borderpad=0.6, sep=3,
            frameon=True, size_vertical=(y1 - y0) / 250, fontproperties={"size": 7.5},
        )
    )  # fmt: skip
