"""Figures of the lane: one replication's trace (the lane, its zones, targets, rock rings and
every vehicle's path) and the obstacle-mapping curve."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..simulate import trace

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    from matplotlib.axes import Axes

    from ..scenario import Scenario


def plot_mapping(curve: pd.DataFrame, name: str, replications: int, minutes: int, ax: Axes | None = None) -> Axes:
    """Mean percent of obstacles mapped (``curve``: a Result's ``mapping()``) against mission time."""
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(curve["minute"], curve["mean_mapped_pct"], color="C1", label="mean mapped")
    ax.fill_between(curve["minute"], curve["ci95_low"], curve["ci95_high"], color="C1", alpha=0.25, label="95% CI")
    ax.set_xlim(0, max(minutes, 1))
    ax.set_ylim(0, 105)
    ax.set_xlabel("mission time (min)")
    ax.set_ylabel("obstacles mapped (%)")
    ax.set_title(f"{name}: obstacle mapping ({replications} replications)")
    ax.legend(loc="lower right")
    return ax


def plot_trace(scenario: Scenario, seed: int, replication: int = 0, ax: Axes | None = None, every_s: int = 5) -> Axes:
    """Lane, zones, targets (by outcome), rock rings with their mapped estimates, and every
    vehicle's path — like the thesis's Figs 5.27–5.29 and 5.44–5.46."""
    from matplotlib.patches import Circle

    tr = trace(scenario, seed, replication, every_s)
    lane = tr["lane"]
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(4, 9))
    w, length = lane["width_m"], lane["length_m"]
    ax.plot([0, w, w, 0, 0], [0, 0, length, length, 0], color="k", linewidth=1)
    for y in lane["zone_bounds_m"][1:-1]:
        ax.axhline(y, color="0.6", linewidth=0.8, linestyle="--")
    x, y = np.asarray(tr["x"]), np.asarray(tr["y"])
    for v in range(tr["vehicles"]):
        ax.plot(x[:, v], y[:, v], linewidth=0.5, alpha=0.7)
    rocks = tr.get("rocks", {})
    for i in range(len(rocks.get("x_m", []))):
        ax.add_patch(Circle((rocks["x_m"][i], rocks["y_m"][i]), rocks["diameter_m"][i] / 2, fill=True, color="0.45"))
        if rocks["mapped_s"][i] >= 0:
            ax.add_patch(Circle((rocks["est_x_m"][i], rocks["est_y_m"][i]), rocks["est_diameter_m"][i] / 2,
                                fill=False, color="C3", linewidth=0.8))
    tg = tr["targets"]
    ident = np.asarray(tg["identified_s"]) >= 0
    met = np.asarray(tg["first_encounter_s"]) >= 0
    tx, ty = np.asarray(tg["x_m"]), np.asarray(tg["y_m"])
    ax.scatter(tx[ident], ty[ident], marker="x", color="C2", s=14, label="identified", zorder=3)
    ax.scatter(tx[met & ~ident], ty[met & ~ident], marker="x", color="C1", s=14, label="met, not identified", zorder=3)
    ax.scatter(tx[~met], ty[~met], marker="x", color="C3", s=14, label="never met", zorder=3)
    ax.set_aspect("equal")
    ax.set_xlabel("x across the lane (m)")
    ax.set_ylabel("y from the sea (m)")
    ax.set_title(f"{scenario.name}: replication {replication}, {tr['end_s'] / 60:.0f} min", fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=6)
    return ax
