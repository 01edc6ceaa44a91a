"""A sampled atlas grid (issue #28): ``[sample] method = "lhs" | "random" | "sobol" | "saltelli",
points = N`` with every grid key a ``{low, high}`` range, as a study's sampled design
(:mod:`swarmsearch.study.design`, seeded by the atlas's seed); the grid points are the sampled
rows, each crossed with every candidate of ``[optimize]``, so the cells are stored, resumed and
reported like any atlas's. This module checks what the atlas file says of it and describes it.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..labels import axis_label, format_value
from ..study.design import design_cells, is_bound
from ..study.axes import show_value

__all__ = ["sample_problems", "describe_grid"]


def sample_problems(data: Mapping[str, Any], grid: dict[str, Any], optimize: dict[str, Any]) -> list[str]:
    """What makes no sense in a sampled (or not) atlas's ``[grid]`` and ``[optimize]``; the
    ``{low, high}`` entries of ``optimize`` are removed (reported here, not as scenario keys)."""
    problems = []
    for path, value in list(optimize.items()):
        if is_bound(value):
            problems.append(f"optimize {path}: {{low, high}} is a range to sample, which only [grid] takes (with "
                            "[sample]); the candidates to choose from are a list or {start, stop, step}")
            del optimize[path]
    if "sample" not in data:
        return problems
    if not isinstance(data["sample"], Mapping):
        return problems  # the study reports it ("sample: expected a table ...")
    if not grid:
        problems.append("sample: given, but [grid] is empty: a sampled atlas draws its grid points from "
                        '{low, high} ranges, e.g. "lane.width_ft" = { low = 100, high = 300 }')
    for path, value in grid.items():
        if not is_bound(value):
            problems.append(f"grid {path} = {show_value(value)}: a sampled atlas ([sample]) draws every grid key "
                            f"from a range: give {path} = {{ low = ..., high = ... }}, or drop [sample] for a grid "
                            "of listed values")
    return problems


def describe_grid(design: Mapping[str, Any]) -> str:
    """A sampled grid in words: method, points and each key's range (the report's facts)."""
    ranges = " × ".join(f"{axis_label(p)} [{format_value(p, lo)}–{format_value(p, hi)}]{' (whole numbers)' if whole else ''}"
                        for p, lo, hi, whole in design["ranges"])
    layout = f" ({design_cells(design)} grid points: A, B and AB per key)" if design["method"] == "saltelli" else ""
    return f"{design['method']}, {design['points']} points{layout} over {ranges}"


def sobol_section(atlas: Any, frame: Any) -> tuple[tuple[str, list[str], list[list[str]]], list[tuple[str, str]]] | None:
    """A Saltelli grid's Sobol indices of the objective at the best setting over the grid keys:
    (caption, header, rows) and the figure; None for another grid, or before every point is known."""
    import pandas as pd

    from ..plots.panels import png_base64
    from ..plots.tornado import sobol_bars
    from ..report_tables import pm
    from ..study.sobol import is_saltelli, sobol_table

    design = atlas.design
    if not is_saltelli(design):
        return None
    indices = sobol_table(pd.to_numeric(frame["value"], errors="coerce").to_numpy(), design)
    if not indices:
        return None
    table = pd.DataFrame([{"axis": path, **found} for path, found in indices.items()])
    caption = (f"Sobol indices of {atlas.objective} at the best setting over the grid keys (Saltelli design, "
               f"{design['points']} rows of A and B; ± 95%, bootstrap over the rows): S1, the share of its "
               "variance a key explains alone; ST, the share it takes part in with every interaction. The "
               "objective's noise at each point counts as variance.")
    rows = [[axis_label(r["axis"]), pm(r["s1"], r["s1_ci95"]), pm(r["st"], r["st_ci95"])] for _, r in table.iterrows()]
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(7.5, 1.4 + 0.6 * len(table)), layout="constrained")
    FigureCanvasAgg(figure)
    sobol_bars(table.iloc[::-1], figure.add_subplot(), atlas.objective)
    return (caption, ["grid key", "first order S1", "total ST"], rows), [(caption, png_base64(figure))]
