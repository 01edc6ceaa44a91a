"""Figures of the land field: one replication's trace (fences, the pile, obstacles, targets and
every vehicle's path, like the thesis's Figs 3.4-3.5)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..simulate import trace

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ..scenario import Scenario


def plot_trace(scenario: Scenario, seed: int = 1, replication: int = 0, ax: Axes | None = None,
               every_s: int = 2, minutes: float | None = None) -> Axes:
    """Fences, the pile, obstacles, targets and vehicle paths of one replication, like Figs 3.4–3.5.
    ``minutes`` limits the drawn paths to the first minutes (the thesis's traces are short)."""
    from matplotlib.patches import Circle, Rectangle

    tr = trace(scenario, seed, replication, every_s)
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6.5, 6))
    side, band = float(tr["side_m"]), float(tr["fence_range_m"])
    ax.add_patch(Rectangle((0, 0), side, side, fill=False, color="k", linewidth=1.5, label="fences"))
    ax.add_patch(Rectangle((band, band), side - 2 * band, side - 2 * band, fill=False, color="0.6",
                           linewidth=0.7, linestyle="--", label="fence range"))
    px, py, pr = tr["pile"]
    ax.add_patch(Circle((px, py), pr, color="C1", alpha=0.35, label="pile (drop-off)"))
    t = np.asarray(tr["t"])
    keep = t <= minutes * 60 if minutes is not None else np.ones_like(t, dtype=bool)
    x, y, loaded = np.asarray(tr["x"])[keep], np.asarray(tr["y"])[keep], np.asarray(tr["loaded"])[keep]
    for v in range(tr["vehicles"]):
        ax.plot(x[:, v], y[:, v], linewidth=0.6, alpha=0.8, color=f"C{v % 10}")
        carry = np.where(loaded[:, v], y[:, v], np.nan)
        ax.plot(x[:, v], carry, linewidth=1.6, alpha=0.5, color=f"C{v % 10}")
        ax.plot(x[0, v], y[0, v], marker="o", markersize=3, color=f"C{v % 10}")
    ob = tr["obstacles"]
    ax.scatter(ob["x_m"], ob["y_m"], marker="s", s=14, color="k", label="obstacles", zorder=3)
    tg = tr["targets"]
    cleared = np.asarray(tg["cleared_s"]) >= 0
    if minutes is not None:
        cleared &= np.asarray(tg["cleared_s"]) <= minutes * 60
    tx, ty = np.asarray(tg["x_m"]), np.asarray(tg["y_m"])
    ax.scatter(tx[cleared], ty[cleared], marker="x", s=18, color="C2", label="target, cleared", zorder=3)
    ax.scatter(tx[~cleared], ty[~cleared], marker="x", s=18, color="C3", label="target, not cleared", zorder=3)
    ax.set_xlim(-0.5, side + 0.5)
    ax.set_ylim(-0.5, side + 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    policy = scenario.resolved().get("avoidance.policy")
    shown = f"first {minutes:g} min" if minutes is not None else f"{tr['end_s'] / 60:.0f} min"
    ax.set_title(f"{scenario.name}: replication {replication}, {policy} avoidance, {shown}", fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7)
    return ax
