"""Sensitivity of a measure to a study's axes (issue #28): main effects and standardised
regression coefficients, from the per-cell means (``Sweep.sensitivity``, the report's section).

* **Main effect** of an axis: the mean of the measure's cell means at each value of the axis
  (over every other axis), and the spread between the lowest and the highest of those means. A
  sampled design has (nearly) one cell per value, so its points are put in up to four bins of
  equal count by the axis's value and the bins' means are compared instead.
* **Standardised regression coefficient** (SRC): the coefficient of the axis in the least-squares
  fit of the cell means on every numeric axis, both standardised (mean 0, sd 1): the change in the
  measure, in its sds, for one sd of the axis, the others held fixed. Their squares sum to about
  R² when the model is near linear (R² is given, to judge).
* **Sobol indices** (a ``saltelli`` design only, :mod:`.sobol`): first-order ``s1`` and total
  ``st``, each with a 95% half-width.

Proportions (``p_all_identified``...) are read as they are; other measures as ``mean_<measure>``.
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from .sobol import COLUMNS, is_saltelli, sobol_table

BINS = 4  # a sampled design's main effect: bins of equal count per axis


def measure_column(cells: pd.DataFrame, measure: str) -> str:
    """The cells' column of ``measure`` (``mean_<measure>`` or a proportion ``p_...``); ValueError if none."""
    for column in (f"mean_{measure}", measure):
        if column in cells.columns and (column.startswith("mean_") or column.startswith("p_")):
            return column
    known = sorted({c[5:] for c in cells.columns if c.startswith("mean_")} | {c for c in cells.columns
                                                                            if c.startswith("p_")})
    raise ValueError(f"no measure {measure!r} in the cells (one of {', '.join(known)})")


def _numeric(values: pd.Series) -> bool:
    return all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in values)


def _levels(x: pd.Series, y: np.ndarray, sampled: bool) -> list[tuple[Any, float]]:
    """(value or bin, mean of y) in order of the axis's value."""
    if not sampled:
        out = []
        for value in pd.unique(x):
            out.append((value, float(np.mean(y[(x == value).to_numpy()]))))
        if _numeric(x):
            out.sort(key=lambda item: item[0])
        return out
    order = np.argsort(x.to_numpy(np.float64), kind="stable")
    bins = min(BINS, x.nunique())
    out = []
    for part in np.array_split(order, bins):
        values = x.to_numpy(np.float64)[part]
        shown = f"{values.min():.3g}" if values.min() == values.max() else f"{values.min():.3g}–{values.max():.3g}"
        out.append((shown, float(np.mean(y[part]))))
    return out


def sensitivity(cells: pd.DataFrame, axis_paths: list[str], measure: str, sampled: bool = False,
                design: Mapping[str, Any] | None = None) -> pd.DataFrame:
    """Per axis: ``low`` and ``high`` (the lowest and highest main-effect means), ``effect``
    (high - low), the value (or bin) at each (``at_low``, ``at_high``), ``src`` (standardised
    regression coefficient; NaN for a non-numeric or constant axis) and ``r2`` (of the fit);
    with a Saltelli ``design`` (the manifest's), also ``s1``, ``s1_ci95``, ``st``, ``st_ci95`` (NaN
    until every cell has run); sorted by ``effect``, largest first. ``cells``: a sweep's ``cells``."""
    column = measure_column(cells, measure)
    every = cells.sort_values("cell")[column].to_numpy(np.float64) if "cell" in cells.columns else None
    cells = cells[cells["n"] > 0].dropna(subset=[column])
    y = cells[column].to_numpy(np.float64)
    rows = []
    for path in axis_paths:
        levels = _levels(cells[path], y, sampled)
        low = min(levels, key=lambda item: item[1])
        high = max(levels, key=lambda item: item[1])
        rows.append({"axis": path, "low": low[1], "high": high[1], "effect": high[1] - low[1],
                     "at_low": str(low[0]), "at_high": str(high[0]), "levels": len(levels)})
    table = pd.DataFrame.from_records(rows, columns=["axis", "low", "high", "effect", "at_low", "at_high", "levels"])
    src, r2 = _src(cells, axis_paths, y)
    table["src"] = [src.get(path, np.nan) for path in axis_paths]
    table["r2"] = r2
    if is_saltelli(design) and every is not None:
        indices = sobol_table(every, design)
        for key in COLUMNS:
            table[key] = [indices.get(path, {}).get(key, np.nan) for path in axis_paths]
    table.attrs.update(measure=measure, column=column, mean=float(np.mean(y)) if len(y) else np.nan)
    return table.sort_values("effect", ascending=False, kind="stable").reset_index(drop=True)


def _src(cells: pd.DataFrame, axis_paths: list[str], y: np.ndarray) -> tuple[dict[str, float], float]:
    """Standardised regression coefficients of the numeric, varying axes, and the fit's R²."""
    used = [p for p in axis_paths if _numeric(cells[p]) and cells[p].nunique() > 1]
    sd_y = float(np.std(y)) if len(y) else 0.0
    if not used or sd_y == 0.0 or len(y) <= len(used):
        return {}, float("nan")
    x = np.column_stack([cells[p].to_numpy(np.float64) for p in used])
    x = (x - x.mean(axis=0)) / x.std(axis=0)
    z = (y - y.mean()) / sd_y
    coef, *_ = np.linalg.lstsq(x, z, rcond=None)
    fit = x @ coef
    r2 = 1.0 - float(np.sum((z - fit) ** 2)) / float(np.sum(z ** 2))
    return dict(zip(used, (float(c) for c in coef))), r2
