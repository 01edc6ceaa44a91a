"""Obstacle mapping results: the tables of the thesis's last group of runs (Figs 5.27–5.47),
plus what it lacked — how well each obstacle was measured. The figures are in
:mod:`swarmsearch.plots.lane`. The functions take a result's arrays (not the result)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from .stats import Z95, mean_ci95

OBSTACLE_COLUMNS = [
    "replication", "obstacle", "x_m", "y_m", "diameter_m", "mapped_s", "by_vehicle",
    "est_x_m", "est_y_m", "est_diameter_m", "operational", "partial",
]
# issue #15: the obstacle's kind and, for wall-followed ones, how good the estimate is (older
# saved results lack them: a rock each, NaN, no hull)
SHAPE_COLUMNS = {"kind": "rock", "iou": np.nan, "covered": np.nan, "est_length_m": np.nan, "est_hull_wkt": ""}


def obstacle_table(rows: dict[str, np.ndarray]) -> pd.DataFrame:
    """Per replication and obstacle, with the mapping errors (estimate - truth) added."""
    if not rows:
        return pd.DataFrame(columns=OBSTACLE_COLUMNS)
    df = pd.DataFrame({k: np.asarray(rows[k]) for k in OBSTACLE_COLUMNS})
    for k, default in SHAPE_COLUMNS.items():
        df[k] = np.asarray(rows[k]) if k in rows else default
    if len(df) == 0:
        df["kind"] = df["kind"].astype(object)
    df["mapped"] = df["mapped_s"] >= 0
    df["centre_error_m"] = np.hypot(df["est_x_m"] - df["x_m"], df["est_y_m"] - df["y_m"])
    df["diameter_error_m"] = df["est_diameter_m"] - df["diameter_m"]
    return df


def mapped_pct(counts: np.ndarray | None, mapped_curves: np.ndarray | None) -> np.ndarray | None:
    """Percent of obstacles mapped, replication x minute, from the obstacles of each replication
    (``counts``) and the obstacles mapped by each minute (``mapped_curves``, replication x minute);
    None when there are no obstacles."""
    if mapped_curves is None or counts is None or np.all(np.asarray(counts) == 0):
        return None
    n = np.asarray(counts, dtype=float)[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, 100.0 * mapped_curves / np.where(n > 0, n, 1), np.nan)


def mapped_pct_by_kind(obstacles: pd.DataFrame) -> dict[str, float]:
    """Per obstacle kind: the mean over replications (those that have the kind) of the percent of
    that kind's obstacles mapped by the mission end."""
    if len(obstacles) == 0:
        return {}
    per_rep = obstacles.groupby(["kind", "replication"])["mapped"].mean() * 100.0
    return {str(k): float(v) for k, v in per_rep.groupby(level=0).mean().items()}


def mapping_curve(pct: np.ndarray | None, minutes: int) -> pd.DataFrame:
    """Per minute 0 .. ``minutes``: the mean of ``pct`` (from :func:`mapped_pct`) and its 95% band."""
    minutes = np.arange(minutes + 1)
    if pct is None:
        return pd.DataFrame({"minute": minutes, "mean_mapped_pct": np.nan, "ci95_low": np.nan, "ci95_high": np.nan})
    mean = np.nanmean(pct, axis=0)
    n = pct.shape[0]
    sd = np.nanstd(pct, axis=0, ddof=1) if n > 1 else np.zeros_like(mean)
    half = Z95 * sd / math.sqrt(n)
    return pd.DataFrame({"minute": minutes, "mean_mapped_pct": mean, "ci95_low": mean - half, "ci95_high": mean + half})


def mapping_json(pct: np.ndarray | None) -> dict[str, Any]:
    """`mean_mapped_pct` (at the mission end), its CI, and `mapped_pct_by_minute` of ``pct`` (from
    :func:`mapped_pct`); null without obstacles."""
    if pct is None:
        return {"mean_mapped_pct": None, "ci95_mapped_pct": None, "mapped_pct_by_minute": None}
    mean, ci = mean_ci95(pct[:, -1])
    return {
        "mean_mapped_pct": mean,
        "ci95_mapped_pct": ci,
        "mapped_pct_by_minute": [float(v) for v in np.nanmean(pct, axis=0)],
    }
