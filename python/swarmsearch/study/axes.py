"""A study file's values: dotted setting paths, nested tables flattened to them, an axis's
values from a list or a ``{start, stop, step}`` range, and values shown as in the file."""

from __future__ import annotations

import json
import math
import numbers
from collections.abc import Mapping
from typing import Any, Callable

RANGE_KEYS = ("start", "stop", "step")
MAX_CELLS = 10_000


def show_value(value: Any) -> str:
    """A value as a study file writes it, for a problem's message (``true``, ``0.5``, ``text``, JSON)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, str):
        return value
    return json.dumps(value)


def _is_number(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def norm_path(path: str) -> str | None:
    """A dotted setting path with its parts stripped (``" fleet . vehicles"``), None if it is not one."""
    parts = [part.strip() for part in str(path).split(".")]
    if not path or any(not part for part in parts):
        return None
    return ".".join(parts)


def flatten(table: Mapping[str, Any], prefix: str, is_leaf: Callable[[Any], bool]) -> list[tuple[str, Any]]:
    """Nested tables to (dotted path, value); ``"fleet.vehicles" = ...`` and ``[x.fleet] vehicles = ...`` alike."""
    out: list[tuple[str, Any]] = []
    for key, value in table.items():
        path = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, Mapping) and not is_leaf(value):
            out.extend(flatten(value, path, is_leaf))
        else:
            out.append((path, value))
    return out


def is_range(value: Any) -> bool:
    """Whether an axis is written as a ``{start, stop, step}`` range."""
    return isinstance(value, Mapping) and bool(set(value) & set(RANGE_KEYS))


def expand_axis(path: str, spec: Any) -> tuple[list[Any], list[str]]:
    """An axis's values from a list or a ``{start, stop, step}`` table (stop included); and problems."""
    if isinstance(spec, list):
        if not spec:
            return [], [f"axis {path}: the list of values is empty"]
        seen: list[Any] = []
        dupes = []
        for value in spec:
            if value in seen and value not in dupes:
                dupes.append(value)
            seen.append(value)
        if dupes:
            return [], [f"axis {path}: repeated value(s) {', '.join(show_value(v) for v in dupes)}"]
        return list(spec), []
    if not is_range(spec):
        return [], [f"axis {path}: expected a list of values or {{start, stop, step}}, not {show_value(spec)}"]
    problems = []
    extra = sorted(set(spec) - set(RANGE_KEYS))
    if extra:
        problems.append(f"axis {path}: unknown key(s) {', '.join(extra)} in {{start, stop, step}}")
    missing = [k for k in RANGE_KEYS if k not in spec]
    if missing:
        problems.append(f"axis {path}: {{start, stop, step}} lacks {', '.join(missing)}")
    for key in RANGE_KEYS:
        if key in spec and not _is_number(spec[key]):
            problems.append(f"axis {path}: {key} = {show_value(spec[key])}: expected a number")
    if problems:
        return [], problems
    start, stop, step = (spec[k] for k in RANGE_KEYS)
    if not all(math.isfinite(v) for v in (start, stop, step)):
        return [], [f"axis {path}: start, stop and step must be finite numbers"]
    if step <= 0:
        return [], [f"axis {path}: step = {show_value(step)}: expected a number > 0"]
    if stop < start:
        return [], [f"axis {path}: stop = {show_value(stop)} is below start = {show_value(start)}"]
    span = (stop - start) / step  # may overflow to inf ({start = -1e308, stop = 1e308, step = 1})
    if not span < MAX_CELLS:
        shown = "more than 1e308" if not math.isfinite(span) else f"{int(math.floor(span + 1e-9)) + 1}"
        return [], [f"axis {path}: {shown} values; at most {MAX_CELLS} cells are allowed"]
    count = int(math.floor(span + 1e-9)) + 1
    if all(isinstance(v, int) for v in (start, stop, step)):
        return [start + i * step for i in range(count)], []
    return [round(start + i * step, 12) for i in range(count)], []


def whole_setting(name: str, value: Any, low: int, high: int) -> tuple[int | None, list[str]]:
    """A study file's whole-number setting in [low, high] (``replications``, ``seed``...), and its problems."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        return None, [f"{name} = {show_value(value)}: expected a whole number in [{low}, {high}]"]
    if not low <= int(value) <= high:
        return None, [f"{name} = {value}: expected a whole number in [{low}, {high}]"]
    return int(value), []
