"""Figures of the lane: one replication's trace (the lane, its zones, targets, rock rings and
every vehicle's path) and the obstacle-mapping curve."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import numpy as np

from .._native import trace
from .clearance import band_axes, legend, new_axes, title
from .frame import finish_map

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ..result import Result
    from ..scenario import Scenario

# The targets' states; vehicle paths are shades of blue (path_colours), apart from all three.
TARGET_COLOURS = {"identified": "#2e9e44", "met": "#f5a623", "unmet": "#d62828"}


def plot_mapping(result: Result, ax: Axes | None = None, label: str | None = None,
                 color: str | None = None) -> Axes:
    """Mean percent of obstacles mapped (``result.mapping()``) against mission time, with its 95%
    band; several results can share ``ax`` (each its own colour and legend entry)."""
    ax, _ = band_axes(ax, result, result.mapping(), "mean_mapped_pct", label, color, "mean mapped")
    ax.set_ylim(0, 105)
    ax.set_ylabel("obstacles mapped (%, mean, 95% band)")
    title(ax, result, "obstacle mapping")
    legend(ax)
    return ax


def save_mapping(result: Result, path: str) -> None:
    """Write ``result``'s obstacle-mapping figure to ``path`` (``swarmsearch run --out`` with obstacles)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(7, 4.5), layout="constrained")
    FigureCanvasAgg(figure)
    plot_mapping(result, figure.add_subplot())
    figure.savefig(path, dpi=120)


def path_colours(count: int) -> list:
    """One colour per vehicle path: shades of a blue-purple ramp (no green, orange or red)."""
    import matplotlib

    ramp = matplotlib.colormaps["Blues"]
    return [ramp(0.45 + 0.5 * (v / max(count - 1, 1))) for v in range(count)]


def window(tr: dict, minutes: float | None) -> tuple[np.ndarray, float]:
    """The frames drawn (those up to ``minutes``, all without) and the time they end at (s)."""
    t = np.asarray(tr["t"])
    if minutes is None:
        return np.ones_like(t, dtype=bool), float(tr["end_s"])
    if minutes <= 0:
        raise ValueError(f"minutes must be > 0, not {minutes}")
    end = min(float(tr["end_s"]), minutes * 60.0)
    return t <= end, end


def plot_trace(scenario: Scenario, seed: int, replication: int = 0, ax: Axes | None = None, every_s: int = 5,
               minutes: float | None = None) -> Axes:
    """Lane, zones, targets (by their state at the end of the drawn span), rock rings with their
    mapped estimates, and every vehicle's path — like the thesis's Figs 5.27–5.29 and 5.44–5.46.
    ``minutes`` draws only the first minutes of the mission (three hours of paths are a tangle)."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle

    from .shapes import draw_shapes

    tr = trace(scenario, seed, replication, every_s)
    keep, end = window(tr, minutes)
    lane = tr["lane"]
    ax = new_axes((6.2, 9)) if ax is None else ax
    w, length = lane["width_m"], lane["length_m"]
    shape = json.loads(scenario.to_json()).get("lane", {})  # a polygon lane: its outline and zone pieces
    if "polygon_m" in shape:
        for piece in [ring for zone in shape.get("zone_polygons_m", []) for ring in zone]:
            px, py = zip(*(piece + piece[:1]))
            ax.plot(px, py, color="0.6", linewidth=0.8, linestyle="--")
        outline = shape["polygon_m"] + shape["polygon_m"][:1]
        ax.plot([p[0] for p in outline], [p[1] for p in outline], color="k", linewidth=1)
    else:
        ax.plot([0, w, w, 0, 0], [0, 0, length, length, 0], color="k", linewidth=1)
        for y in lane["zone_bounds_m"][1:-1]:
            ax.axhline(y, color="0.6", linewidth=0.8, linestyle="--")
    x, y = np.asarray(tr["x"])[keep], np.asarray(tr["y"])[keep]
    colours = path_colours(tr["vehicles"])
    for v in range(tr["vehicles"]):
        ax.plot(x[:, v], y[:, v], linewidth=0.5, alpha=0.6, color=colours[v])
    ax.scatter(x[-1], y[-1], marker="o", s=9, color=colours, edgecolors="k", linewidths=0.3, zorder=4)
    rocks = tr.get("rocks", {})
    for i in range(len(rocks.get("x_m", []))):
        ax.add_patch(Circle((rocks["x_m"][i], rocks["y_m"][i]), rocks["diameter_m"][i] / 2, fill=True, color="0.45"))
        if 0 <= rocks["mapped_s"][i] <= end:
            ax.add_patch(Circle((rocks["est_x_m"][i], rocks["est_y_m"][i]), rocks["est_diameter_m"][i] / 2,
                                fill=False, color="#1f6fd1", linewidth=0.8, linestyle="--"))
    shape_handles = draw_shapes(ax, tr.get("shapes", {}), end)
    tg = tr["targets"]
    ident_s, met_s = np.asarray(tg["identified_s"]), np.asarray(tg["first_encounter_s"])
    ident = (ident_s >= 0) & (ident_s <= end)
    met = (met_s >= 0) & (met_s <= end)
    tx, ty = np.asarray(tg["x_m"]), np.asarray(tg["y_m"])
    for mask, key, text in ((ident, "identified", "identified"), (met & ~ident, "met", "met, not identified"),
                            (~met, "unmet", "not met")):
        ax.scatter(tx[mask], ty[mask], marker="x", color=TARGET_COLOURS[key], s=16, label=f"target, {text}", zorder=3)
    handles, _ = ax.get_legend_handles_labels()
    handles.append(Line2D([], [], color=colours[len(colours) // 2], linewidth=1, label="vehicle path"))
    handles.append(Line2D([], [], color="w", marker="o", markeredgecolor="k", markerfacecolor=colours[-1],
                          markersize=4, label="vehicle at the end"))
    if len(rocks.get("x_m", [])):
        handles.append(Circle((0, 0), 1, color="0.45", label="rock"))
        handles.append(Circle((0, 0), 1, fill=False, color="#1f6fd1", linestyle="--", label="rock, as mapped"))
    handles.extend(shape_handles)
    ax.set_aspect("equal")
    ax.set_xlabel("x across the lane (m)")
    ax.set_ylabel("y from the sea (m)")
    shown = f"first {end / 60:g} min" if minutes is not None else f"{tr['end_s'] / 60:.0f} min"
    head = f"{scenario.name}: replication {replication}, {shown}"
    return finish_map(ax, scenario, head, handles)
