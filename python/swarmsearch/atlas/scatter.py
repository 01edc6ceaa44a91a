"""A sampled atlas's figures (issue #28): its grid points are scattered, not on a lattice, so
each figure is a scatter of the points over each pair of grid keys (the first key of a pair up,
the second across), coloured by the best setting (discrete colours, a legend) or by the
objective (a colour bar with its unit); a grid of one key puts the value up instead."""

from __future__ import annotations

import itertools
import math
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from ..labels import axis_label, format_value

if TYPE_CHECKING:  # pragma: no cover
    from .spec import Atlas

__all__ = ["scatter_figure"]

MAX_PAIRS = 6  # panels: the pairs of the first four grid keys


def _label(path: str) -> str:
    """An axis title with the key's unit, from how its values are shown (``lane width (ft)``)."""
    shown = format_value(path, 1)
    return f"{axis_label(path)} ({shown[2:]})" if shown.startswith("1 ") else axis_label(path)


def scatter_figure(atlas: Atlas, frame: pd.DataFrame, column: str, title: str, fmt: str, categories: bool = False,
                   unit: str = ""):
    """``column`` at every sampled grid point (see the module's docstring); None for a setting of
    words (a policy: the table shows it) or an atlas without a grid."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    keys = [p for p, _ in atlas.grid]
    data = pd.to_numeric(frame[column], errors="coerce")
    if not keys or data.isna().all():
        return None
    if categories:
        chosen = sorted(set(data.dropna().tolist()))
        palette = [f"C{i % 10}" for i in range(len(chosen))]
        colour = dict(zip(chosen, palette))
    else:
        low, high = float(np.nanmin(data)), float(np.nanmax(data))
        if high == low:  # every point the same: a scale around it
            low, high = low - 0.005 * max(abs(low), 1), high + 0.005 * max(abs(high), 1)
    pairs = list(itertools.combinations(keys[:4], 2))[:MAX_PAIRS] or [(None, keys[0])]
    across = min(len(pairs), 3)
    down = math.ceil(len(pairs) / across)
    figure = Figure(figsize=(1.5 + 4.4 * across, 0.8 + 3.8 * down), layout="constrained")
    FigureCanvasAgg(figure)
    image = None
    for index, (up, side) in enumerate(pairs):
        ax = figure.add_subplot(down, across, index + 1)
        x = pd.to_numeric(frame[side], errors="coerce")
        y = data if up is None else pd.to_numeric(frame[up], errors="coerce")
        if categories:
            ax.scatter(x, y, c=[colour.get(v, "0.6") for v in data], s=36, edgecolors="black", linewidths=0.4)
        else:
            image = ax.scatter(x, y, c=data, cmap="viridis", vmin=low, vmax=high, s=36, edgecolors="black",
                               linewidths=0.4)
        ax.set_xlabel(_label(side), fontsize=9)
        ax.set_ylabel(title + (f" ({unit})" if unit and not categories else "") if up is None else _label(up),
                      fontsize=9)
        ax.tick_params(labelsize=8)
        ax.grid(alpha=0.25)
    if categories:
        handles = [Line2D([], [], marker="o", ls="", color=c, markeredgecolor="black", label=format(v, fmt))
                   for v, c in colour.items()]
        figure.legend(handles=handles, title=title.removeprefix("best "), loc="outside right upper", fontsize=9,
                      title_fontsize=9)
    elif image is not None:
        bar = figure.colorbar(image, ax=figure.axes, shrink=0.8)
        bar.set_label(f"{title} ({unit})" if unit else title, fontsize=9)
    design = atlas.design or {}
    figure.suptitle(f"{title} at {len(frame)} sampled grid points ({design.get('method', 'sampled')})", fontsize=10)
    return figure
