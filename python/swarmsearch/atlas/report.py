"""An atlas's outputs: ``atlas.parquet`` (one row per grid point) and ``atlas.html`` (the facts,
the table and one heatmap per chosen setting and of the objective over the grid (a sampled
grid: scatters, :mod:`.scatter`; a Saltelli grid also the Sobol indices of the objective);
figures embedded as base64 PNG like the study report's, nothing fetched).

The table's columns: the grid keys (by dotted path), ``best_<key>`` per optimize key,
``objective``, ``value`` with ``ci_low`` / ``ci_high`` (95%: mean ± 1.96 SE for ``t95``, Wilson
for ``p95``), ``mean_t95_min`` with ``t95_ci95_min`` and ``p95`` (both measures, whichever the
objective), ``replications`` (of the best at the end), ``runner_up_<key>``, ``runner_up_value``,
``runner_up_gap`` (how much worse, paired) with ``runner_up_gap_ci95``, and ``separated`` (the
gap's 95% interval excludes 0: the best is better than the runner-up beyond sampling noise).
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
import pyarrow as pa

from ..plots.panels import png_base64
from ..labels import axis_label, format_value
from ..templating import render
from ..study.store import atomic_write_bytes, atomic_write_table
from .sampled import describe_grid, sobol_section
from .scatter import scatter_figure
from .spec import OBJECTIVES, Atlas

if TYPE_CHECKING:  # pragma: no cover
    from .summary import AtlasSummary

__all__ = ["atlas_frame", "render_html", "write_outputs"]


def atlas_frame(atlas: Atlas, summary: AtlasSummary) -> pd.DataFrame:
    """One row per grid point (see the module's docstring for the columns)."""
    rows = []
    keys = [p for p, _ in atlas.optimize]
    for r in summary.results:
        row: dict[str, Any] = dict(r.params)
        row.update({f"best_{k}": r.best[k] for k in keys})
        row.update(objective=atlas.objective, value=r.value, ci_low=r.ci_low, ci_high=r.ci_high,
                   mean_t95_min=r.mean_t95_min, t95_ci95_min=r.t95_ci95_min, p95=r.p95, replications=r.replications)
        row.update({f"runner_up_{k}": (r.runner_up or {}).get(k) for k in keys})
        row.update(runner_up_value=r.runner_up_value, runner_up_gap=r.gap, runner_up_gap_ci95=r.gap_ci95,
                   separated=bool(r.gap is not None and r.gap_ci95 is not None and r.gap > r.gap_ci95))
        rows.append(row)
    return pd.DataFrame(rows)


UNITS = {"t95": "min", "p95": "probability", "t_risk": "min"}  # each objective's colour-bar unit


def _heatmaps(atlas: Atlas, frame: pd.DataFrame, column: str, title: str, fmt: str, categories: bool = False,
              unit: str = "") -> str | None:
    """:func:`heatmap_figure` (a sampled grid: :func:`.scatter.scatter_figure`) as a PNG (base64), None without one."""
    draw = scatter_figure if atlas.design is not None else heatmap_figure
    figure = draw(atlas, frame, column, title, fmt, categories, unit)
    return None if figure is None else png_base64(figure)


def heatmap_figure(atlas: Atlas, frame: pd.DataFrame, column: str, title: str, fmt: str, categories: bool = False,
                   unit: str = ""):
    """``column`` over the grid: the first grid key down, the second across, one panel per
    combination of the others; None for an atlas without a grid. ``categories``: the values are
    choices (the best setting), one discrete colour each with a legend; else a colour bar
    labelled with ``unit``."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    grid = atlas.grid
    if not grid:
        return None
    rows_key, rows_values = grid[0]
    cols_key, cols_values = grid[1] if len(grid) > 1 else (None, (None,))
    others = grid[2:]
    panels = list(itertools.product(*(v for _, v in others))) or [()]
    data = pd.to_numeric(frame[column], errors="coerce")
    if data.isna().all():  # a setting of words (a policy): the table shows it, a colour scale cannot
        return None
    low, high = float(np.nanmin(data)), float(np.nanmax(data))
    if categories:  # one colour per value chosen anywhere on the grid
        chosen = sorted(set(data.dropna().tolist()))
        palette = [f"C{i % 10}" for i in range(len(chosen))]
        cmap = ListedColormap(palette)
        edges = [-0.5 + i for i in range(len(chosen) + 1)]
        norm = BoundaryNorm(edges, cmap.N)
        index_of = {v: i for i, v in enumerate(chosen)}
    else:
        cmap, norm = "viridis", None
        if high == low:  # every point the same: a scale around it, not an arbitrary unit span
            low, high = low - 0.5 * max(abs(low), 1) * 0.01, high + 0.5 * max(abs(high), 1) * 0.01
    across = min(len(panels), 3)
    down = math.ceil(len(panels) / across)
    figure = Figure(figsize=(2.0 + 4.2 * across * max(1, len(cols_values)) / 4, 1.4 + 3.2 * down * len(rows_values) / 4
                             + 0.6), layout="constrained")
    FigureCanvasAgg(figure)
    image = None
    for index, combo in enumerate(panels):
        ax = figure.add_subplot(down, across, index + 1)
        matrix = np.full((len(rows_values), len(cols_values)), np.nan)
        for i, rv in enumerate(rows_values):
            for j, cv in enumerate(cols_values):
                mask = frame[rows_key] == rv
                if cols_key is not None:
                    mask &= frame[cols_key] == cv
                for (path, _), value in zip(others, combo):
                    mask &= frame[path] == value
                picked = data[mask]
                if len(picked):
                    matrix[i, j] = float(picked.iloc[0])
        shown = np.vectorize(lambda v: np.nan if np.isnan(v) else index_of[v])(matrix) if categories else matrix
        if categories:
            image = ax.imshow(shown, cmap=cmap, norm=norm, aspect="auto", origin="lower")
        else:
            image = ax.imshow(matrix, cmap=cmap, vmin=low, vmax=high, aspect="auto", origin="lower")
        for i in range(matrix.shape[0]):
            for j in range(matrix.shape[1]):
                if not np.isnan(matrix[i, j]):
                    shade = 0.0 if categories else (matrix[i, j] - low) / (high - low)
                    ax.text(j, i, format(matrix[i, j], fmt), ha="center", va="center", fontsize=9,
                            color="black" if shade > 0.6 else "white")
        ax.set_yticks(range(len(rows_values)), [format_value(rows_key, v) for v in rows_values], fontsize=9)
        ax.set_ylabel(axis_label(rows_key), fontsize=9)
        if cols_key is not None:
            ax.set_xticks(range(len(cols_values)), [format_value(cols_key, v) for v in cols_values], fontsize=9)
            ax.set_xlabel(axis_label(cols_key), fontsize=9)
        else:
            ax.set_xticks([])
        if others:
            ax.set_title(", ".join(f"{axis_label(p)} = {format_value(p, v)}" for (p, _), v in zip(others, combo)),
                         fontsize=9)
    if image is not None and categories:
        figure.legend(handles=[Patch(color=c, label=format(v, fmt)) for c, v in zip(palette, chosen)],
                      title=title.removeprefix("best "), loc="outside right upper", fontsize=9, title_fontsize=9)
    elif image is not None:
        bar = figure.colorbar(image, ax=figure.axes, shrink=0.8)
        bar.set_label(f"{title} ({unit})" if unit else title, fontsize=9)
    figure.suptitle(title, fontsize=10)
    return figure


def _py(value: Any) -> Any:
    """A numpy scalar as the Python value (a table cell of a DataFrame row)."""
    return value.item() if isinstance(value, np.generic) else value


def _cell(value: Any, digits: int = 3) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (float, np.floating)):
        return f"{value:.{digits}g}" if abs(value) < 1 else f"{value:.{max(1, digits - 2)}f}"
    return str(value)


def render_html(atlas: Atlas, summary: AtlasSummary, frame: pd.DataFrame, manifest: dict[str, Any]) -> str:
    """The self-contained atlas page (templates/atlas.html.j2)."""
    keys = [p for p, _ in atlas.optimize]
    unit = "min" if atlas.objective in ("t95", "t_risk") else ""
    runs = manifest.get("runs", [])
    facts = [
        ("base scenario", str(manifest["content"]["scenario"].get("name", "")) or "–"),
        ("objective", f"{atlas.objective}: {OBJECTIVES[atlas.objective]}"),
        ("grid", describe_grid(atlas.design) if atlas.design is not None else
         " × ".join(f"{axis_label(p)} [{', '.join(format_value(p, v) for v in vs)}]" for p, vs in atlas.grid) or "none"),
        ("chosen", " × ".join(f"{axis_label(p)} [{', '.join(format_value(p, v) for v in vs)}]"
                              for p, vs in atlas.optimize)),
        ("search", f"successive halving over {summary.candidates} candidates per grid point, {atlas.first_round} "
                   f"to {atlas.replications} replications; the same seed ({atlas.seed}) for every candidate "
                   "(common random numbers)"),
        ("replications", f"{summary.replications_planned:,} in all ({summary.points} grid points)"),
        ("compute time", f"{sum(float(r.get('wall_s', 0)) for r in runs):.1f} s in {len(runs)} run(s)"),
        ("atlas hash", atlas.hash[:16]),
        ("engine", str(manifest.get("engine", "?"))),
    ]
    head = ([axis_label(p) for p, _ in atlas.grid] + [f"best {axis_label(k)}" for k in keys]
            + [f"{atlas.objective} {unit} (95% CI)".replace("  ", " "), "mean t95 (min)", "P(95%)", "n"]
            + [f"runner-up {axis_label(k)}" for k in keys] + ["runner-up worse by (95%)", "separated"])
    body = []
    for _, series in frame.iterrows():
        row = {k: _py(v) for k, v in series.items()}
        cells = [format_value(p, row[p]) for p, _ in atlas.grid] + [format_value(k, row[f"best_{k}"]) for k in keys]
        cells += [f"{_cell(row['value'])} ({_cell(row['ci_low'])}–{_cell(row['ci_high'])})",
                  f"{row['mean_t95_min']:.1f} ± {row['t95_ci95_min']:.1f}", f"{row['p95']:.3f}",
                  str(int(row["replications"]))]
        cells += [format_value(k, row[f"runner_up_{k}"]) if not pd.isna(row[f"runner_up_{k}"]) else "–" for k in keys]
        gap = row["runner_up_gap"]
        cells += ["–" if gap is None or pd.isna(gap) else f"{gap:.3g} ± {row['runner_up_gap_ci95']:.2g}",
                  _cell(bool(row["separated"]))]
        body.append(cells)
    figures = []
    for key in keys:
        png = _heatmaps(atlas, frame, f"best_{key}", f"best {axis_label(key)}", "g", categories=True)
        if png:
            figures.append((f"The best {axis_label(key)} at every grid point.", png))
    png = _heatmaps(atlas, frame, "value", f"{atlas.objective} of the best", ".3g", unit=UNITS.get(atlas.objective, ""))
    if png:
        figures.append((f"The objective ({OBJECTIVES[atlas.objective]}) at the best setting.", png))
    sobol = sobol_section(atlas, frame)
    return render("atlas.html.j2", name=atlas.name, description=atlas.description, facts=facts, head=head,
                  body=body, figures=figures + (sobol[1] if sobol else []), sobol=sobol[0] if sobol else None)


def write_outputs(root: Path, atlas: Atlas, summary: AtlasSummary, manifest: dict[str, Any]) -> pd.DataFrame:
    """Write ``atlas.parquet`` and ``atlas.html`` into the atlas folder; return the table."""
    frame = atlas_frame(atlas, summary)
    atomic_write_table(pa.Table.from_pandas(frame, preserve_index=False), root / "atlas.parquet")
    atomic_write_bytes(root / "atlas.html", render_html(atlas, summary, frame, manifest).encode("utf-8"))
    return frame
