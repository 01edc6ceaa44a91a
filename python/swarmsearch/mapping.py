"""Obstacle mapping results and vehicle traces: the tables and figures of the thesis's last
group of runs (Figs 5.27–5.47), plus what it lacked — how well each obstacle was measured."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from . import _native

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from .result import Result
    from .scenario import Scenario

OBSTACLE_COLUMNS = [
    "replication", "obstacle", "x_m", "y_m", "diameter_m", "mapped_s", "by_vehicle",
    "est_x_m", "est_y_m", "est_diameter_m", "operational", "partial",
]


def obstacle_table(rows: dict[str, np.ndarray]) -> pd.DataFrame:
    """Per replication and obstacle, with the mapping errors (estimate - truth) added."""
    if not rows:
        return pd.DataFrame(columns=OBSTACLE_COLUMNS)
    df = pd.DataFrame({k: np.asarray(rows[k]) for k in OBSTACLE_COLUMNS})
    df["mapped"] = df["mapped_s"] >= 0
    df["centre_error_m"] = np.hypot(df["est_x_m"] - df["x_m"], df["est_y_m"] - df["y_m"])
    df["diameter_error_m"] = df["est_diameter_m"] - df["diameter_m"]
    return df


def mapped_pct(result: Result) -> np.ndarray | None:
    """Percent of obstacles mapped, replication x minute; None when there are no obstacles."""
    counts = result._summary.get("obstacles")
    if result._mapped_curves is None or counts is None or np.all(np.asarray(counts) == 0):
        return None
    n = np.asarray(counts, dtype=float)[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, 100.0 * result._mapped_curves / np.where(n > 0, n, 1), np.nan)


def mapping_curve(result: Result) -> pd.DataFrame:
    pct = mapped_pct(result)
    minutes = np.arange(result.minutes + 1)
    if pct is None:
        return pd.DataFrame({"minute": minutes, "mean_mapped_pct": np.nan, "ci95_low": np.nan, "ci95_high": np.nan})
    mean = np.nanmean(pct, axis=0)
    n = pct.shape[0]
    sd = np.nanstd(pct, axis=0, ddof=1) if n > 1 else np.zeros_like(mean)
    half = 1.96 * sd / math.sqrt(n)
    return pd.DataFrame({"minute": minutes, "mean_mapped_pct": mean, "ci95_low": mean - half, "ci95_high": mean + half})


def mapping_json(result: Result) -> dict[str, Any]:
    """`mean_mapped_pct` (at the mission end), its CI, and `mapped_pct_by_minute`; null without obstacles."""
    pct = mapped_pct(result)
    if pct is None:
        return {"mean_mapped_pct": None, "ci95_mapped_pct": None, "mapped_pct_by_minute": None}
    final = pct[:, -1]
    n = len(final)
    ci = 1.96 * float(np.std(final, ddof=1)) / math.sqrt(n) if n > 1 else 0.0
    return {
        "mean_mapped_pct": float(np.mean(final)),
        "ci95_mapped_pct": ci,
        "mapped_pct_by_minute": [float(v) for v in np.nanmean(pct, axis=0)],
    }


def plot_mapping(result: Result, ax: Axes | None = None) -> Axes:
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7, 4.5))
    curve = mapping_curve(result)
    ax.plot(curve["minute"], curve["mean_mapped_pct"], color="C1", label="mean mapped")
    ax.fill_between(curve["minute"], curve["ci95_low"], curve["ci95_high"], color="C1", alpha=0.25, label="95% CI")
    ax.set_xlim(0, max(result.minutes, 1))
    ax.set_ylim(0, 105)
    ax.set_xlabel("mission time (min)")
    ax.set_ylabel("obstacles mapped (%)")
    ax.set_title(f"{result.scenario.name}: obstacle mapping ({result.replications} replications)")
    ax.legend(loc="lower right")
    return ax


def trace(scenario: Scenario, seed: int, replication: int, every_s: int = 1) -> dict[str, Any]:
    """The full trace of one replication, straight from the engine."""
    return _native.core().trace(scenario.to_json(), str(scenario.base_dir), int(seed), int(replication), int(every_s))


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
