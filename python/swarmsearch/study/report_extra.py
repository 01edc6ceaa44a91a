"""The study report's sections of issue #28: the replications by precision of each cell, and the
sensitivity of a measure to the axes (main effects, SRCs, the tornado plot)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ..labels import axis_label
from ..report_tables import num, pm
from .sensitivity import measure_column, sensitivity
from .store import StudyStoreError

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from .data import StudyData

Table = tuple[str, list[str], list[list[str]]]


def precision_table(data: StudyData, stats: pd.DataFrame, title: str) -> Table:
    """Per cell: its replications, the half-width reached by the precision measure, and whether it met the target."""
    rule = data.precision
    assert rule is not None
    column = f"ci95_{rule.measure}"
    rows = []
    for _, row in stats.iterrows():
        n = int(row["n"]) if not math.isnan(row["n"]) else 0
        width = float(row[column]) if column in row and n > 1 else math.nan
        met = "yes" if width <= rule.half_width else ("at max" if n >= rule.max else "no")
        rows.append([str(row["label"]), str(n), num(row.get(f"mean_{rule.measure}"), 3), num(width, 3), met])
    header = ["cell", "replications", f"mean {rule.measure}", f"95% half-width (target {rule.half_width:g})",
              "target reached"]
    return (f"{title}. Replications by precision: each cell's count and the half-width of {rule.measure} reached",
            header, rows)


def sensitivity_parts(data: StudyData, stats: pd.DataFrame, measure: str, table_no: str, figure_no: str,
                      figures: bool) -> tuple[Table, list[tuple[str, str]]] | None:
    """The sensitivity table and (with ``figures``) the tornado plot of ``measure``; None for a
    study with fewer than two cells or no axis that varies."""
    try:
        column = measure_column(stats, measure)
    except ValueError as err:
        raise StudyStoreError(f"--measure: {err}") from err
    varying = [p for p in data.axis_paths if stats[p].nunique() > 1]
    if len(stats) < 2 or not varying or stats[column].dropna().empty:
        return None
    sampled = data.design is not None
    table = sensitivity(stats, varying, measure, sampled=sampled, design=data.design)
    digits = 3 if column.startswith("p_") else 2
    sobol = "s1" in table.columns
    rows = [[axis_label(r["axis"]), f"{r['at_low']} → {num(r['low'], digits)}", f"{r['at_high']} → {num(r['high'], digits)}",
             num(r["effect"], digits), num(r["src"], 2)]
            + ([pm(r["s1"], r["s1_ci95"]), pm(r["st"], r["st_ci95"])] if sobol else []) for _, r in table.iterrows()]
    r2 = table["r2"].iloc[0]
    how = "bins of equal count of the sampled points" if sampled else "the axis's values, over the other axes"
    title = (f"Table {table_no}. Sensitivity of {measure}: main effects (mean of the cells' {column} per value, "
             f"{how}) and standardised regression coefficients (fit R² {num(r2, 2)})")
    if sobol:
        title += (f"; first-order (S1) and total (ST) Sobol indices of the Saltelli design ({data.design['points']} "
                  "rows of A and B; ± 95%, bootstrap over the rows; the cell means' noise counts as variance)")
    header = ["axis", "lowest mean (at)", "highest mean (at)", "main effect", "SRC"] + (["S1", "ST"] if sobol else [])
    pictures = []
    if figures:
        from ..plots.tornado import tornado_png

        caption = f"Figure {figure_no}. Tornado plot: main effect of each axis on {measure} (bars: lowest to highest mean)"
        pictures.append((caption, tornado_png(table, f"{measure} ({column})", f"{data.name}: sensitivity of {measure}")))
    return (title, header, rows), pictures
