"""Figures of the land field: one replication's trace (fences, the pile, obstacles, targets and
every vehicle's path, like the thesis's Figs 3.4-3.5)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .._native import trace
from .clearance import new_axes
from .frame import finish_map
from .lane import path_colours, window

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ..scenario import Scenario

TARGET_COLOURS = {"cleared": "#2e9e44", "carried": "#f5a623", "unseen": "#d62828"}


def plot_trace(scenario: Scenario, seed: int = 1, replication: int = 0, ax: Axes | None = None,
               every_s: int = 2, minutes: float | None = None) -> Axes:
    """Fences, the pile, obstacles, targets and vehicle paths of one replication, like Figs 3.4–3.5.
    ``minutes`` limits the drawn paths to the first minutes (the thesis's traces are short); the
    targets are shown in their state at the end of the drawn span (at the pile, carried, lying)."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Rectangle

    tr = trace(scenario, seed, replication, every_s)
    keep, end = window(tr, minutes)
    ax = new_axes((8.2, 6)) if ax is None else ax
    side, band = float(tr["side_m"]), float(tr["fence_range_m"])
    ax.add_patch(Rectangle((0, 0), side, side, fill=False, color="k", linewidth=1.5, label="fences"))
    ax.add_patch(Rectangle((band, band), side - 2 * band, side - 2 * band, fill=False, color="0.6",
                           linewidth=0.7, linestyle="--", label="fence range"))
    px, py, pr = tr["pile"]
    ax.add_patch(Circle((px, py), pr, color="#c49a6c", alpha=0.45, label="pile (drop-off)"))
    x, y, loaded = np.asarray(tr["x"])[keep], np.asarray(tr["y"])[keep], np.asarray(tr["loaded"])[keep]
    colours = path_colours(tr["vehicles"])
    for v in range(tr["vehicles"]):
        ax.plot(x[:, v], y[:, v], linewidth=0.6, alpha=0.75, color=colours[v])
        carry = np.where(loaded[:, v], y[:, v], np.nan)
        ax.plot(x[:, v], carry, linewidth=2.0, alpha=0.55, color=colours[v])
        ax.plot(x[0, v], y[0, v], marker="o", markersize=3.5, color=colours[v], markeredgecolor="k",
                markeredgewidth=0.4)
    ob = tr["obstacles"]
    ax.scatter(ob["x_m"], ob["y_m"], marker="s", s=14, color="k", label="obstacles", zorder=3)
    tg = tr["targets"]
    cleared_s, picked_s = np.asarray(tg["cleared_s"]), np.asarray(tg["picked_s"])
    cleared = (cleared_s >= 0) & (cleared_s <= end)
    carried = (picked_s >= 0) & (picked_s <= end) & ~cleared
    tx, ty = np.asarray(tg["x_m"]), np.asarray(tg["y_m"])
    for mask, key, text in ((cleared, "cleared", "cleared (its place)"), (carried, "carried", "being carried"),
                            (~cleared & ~carried, "unseen", "not picked up")):
        ax.scatter(tx[mask], ty[mask], marker="x", s=20, color=TARGET_COLOURS[key], label=f"target, {text}", zorder=3)
    handles, _ = ax.get_legend_handles_labels()
    handles.append(Line2D([], [], color=colours[len(colours) // 2], linewidth=0.8, label="vehicle path"))
    handles.append(Line2D([], [], color=colours[len(colours) // 2], linewidth=2.0, alpha=0.55, label="carrying"))
    handles.append(Line2D([], [], color="w", marker="o", markeredgecolor="k", markerfacecolor=colours[-1],
                          markersize=4, label="start"))
    ax.set_xlim(-0.5, side + 0.5)
    ax.set_ylim(-0.5, side + 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    policy = scenario.resolved().get("avoidance.policy")
    shown = f"first {end / 60:g} min" if minutes is not None else f"{tr['end_s'] / 60:.0f} min"
    head = f"{scenario.name}: replication {replication}, {policy} avoidance, {shown}"
    return finish_map(ax, scenario, head, handles)
