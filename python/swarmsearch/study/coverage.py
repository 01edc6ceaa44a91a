"""A study file's ``[coverage]`` table: each cell's coverage maps (a lane study only)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .. import models
from ..coverage import cell_problem
from .axes import show_value


def coverage_table(table: Any, base: Any) -> tuple[float | None, list[float] | None, list[str]]:
    """A study file's ``[coverage]``: (cell_m, times_min or None, problems); ``cell_m`` is
    required, ``times_min`` optional; a lane study only (``base``: the base scenario)."""
    if not isinstance(table, Mapping):
        return None, None, ["coverage: expected a table with cell_m (and optionally times_min)"]
    found = [f"coverage.{k}: unknown key (coverage has cell_m, times_min)" for k in table
             if k not in ("cell_m", "times_min")]
    cell_m = times = None
    problem = cell_problem(table.get("cell_m"))
    if problem:
        found.append(f"coverage.cell_m = {show_value(table.get('cell_m'))}: {problem}")
    else:
        cell_m = float(table["cell_m"])
    given = table.get("times_min")
    if given is not None:
        if not isinstance(given, list) or not given or not all(
                isinstance(t, (int, float)) and not isinstance(t, bool) and t > 0 for t in given):
            found.append(f"coverage.times_min = {show_value(given)}: expected a list of minutes > 0")
        else:
            times = [float(t) for t in given]
    if base is not None and not models.of(base).coverage:
        found.append(f"coverage: a {models.of(base).kind} study has no coverage maps (a lane has)")
    return cell_m, times, found
