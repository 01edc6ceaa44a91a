"""The tornado plot of a sensitivity table (:mod:`swarmsearch.study.sensitivity`): one bar per
axis from its lowest to its highest main-effect mean, the widest on top, about the overall mean."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    from matplotlib.axes import Axes


def tornado(table: pd.DataFrame, ax: Axes, xlabel: str, title: str) -> Axes:
    """Draw ``table`` (rows sorted by effect, largest first) on ``ax``; each bar is labelled with
    the values at its ends and, where there is one, the axis's SRC."""
    from ..labels import axis_label

    rows = table.iloc[::-1]  # matplotlib draws the first bar at the bottom
    centre = table.attrs.get("mean", float("nan"))
    for k, (_, row) in enumerate(rows.iterrows()):
        ax.barh(k, row["high"] - row["low"], left=row["low"], color="C0" if row.get("src", 0) >= 0 else "C3",
                alpha=0.8, height=0.6)
        ax.text(row["low"], k, f"{row['at_low']} ", ha="right", va="center", fontsize=8)
        note = f" {row['at_high']}"
        found = [f"SRC {row['src']:+.2f}"] if not math.isnan(row.get("src", float("nan"))) else []
        found += [f"{k.upper()} {row[k]:.2f}" for k in ("s1", "st") if not math.isnan(row.get(k, float("nan")))]
        if found:
            note += f"  ({', '.join(found)})"
        ax.text(row["high"], k, note, ha="left", va="center", fontsize=8)
    ax.set_yticks(range(len(rows)), [axis_label(a) for a in rows["axis"]])
    if not math.isnan(centre):
        ax.axvline(centre, color="0.4", lw=1, ls="--", label=f"mean over cells ({centre:.3g})")
        ax.legend(loc="lower right", fontsize=8)
    low, high = float(table["low"].min()), float(table["high"].max())
    pad = 0.35 * (high - low) if high > low else 1.0
    ax.set_xlim(low - pad, high + pad)
    ax.set_xlabel(xlabel)
    ax.set_title(title, fontsize=10)
    return ax


def sobol_bars(table: pd.DataFrame, ax: Axes, measure: str) -> Axes:
    """The Sobol indices of ``table`` (its ``s1``, ``st`` and their 95% half-widths) as paired bars,
    in the tornado's order (the widest main effect on top)."""
    import numpy as np

    from ..labels import axis_label

    rows = table.iloc[::-1]
    at = np.arange(len(rows))
    ax.barh(at + 0.18, rows["st"], xerr=rows["st_ci95"], height=0.34, color="C1", label="total (ST)", capsize=2)
    ax.barh(at - 0.18, rows["s1"], xerr=rows["s1_ci95"], height=0.34, color="C0", label="first order (S1)",
            capsize=2)
    ax.set_yticks(at, [axis_label(a) for a in rows["axis"]])
    ends = np.concatenate([rows["s1"] - rows["s1_ci95"], rows["st"] - rows["st_ci95"], rows["s1"] + rows["s1_ci95"],
                           rows["st"] + rows["st_ci95"]]).astype(np.float64)
    ax.set_xlim(min(0.0, float(np.nanmin(ends))) - 0.05, max(1.0, float(np.nanmax(ends))) + 0.05)
    ax.axvline(0.0, color="0.4", lw=1)
    ax.set_xlabel(f"share of the variance of {measure} (bars: 95%)")
    ax.legend(loc="best", fontsize=8)
    ax.set_title("Sobol indices", fontsize=10)
    return ax


def tornado_png(table: pd.DataFrame, xlabel: str, title: str) -> str:
    """The tornado plot as base64 PNG (the study report's); beside it the Sobol indices, where
    the table has them (a Saltelli design, every cell run)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from .panels import png_base64

    sobol = "s1" in table.columns and table["s1"].notna().any()
    figure = Figure(figsize=(13.0 if sobol else 8.5, 1.4 + 0.6 * len(table)), layout="constrained")
    FigureCanvasAgg(figure)
    if sobol:
        left, right = figure.subplots(1, 2, width_ratios=[3, 2])
        tornado(table, left, xlabel, title)
        sobol_bars(table, right, xlabel.split(" (")[0])
    else:
        tornado(table, figure.add_subplot(), xlabel, title)
    return png_base64(figure)
