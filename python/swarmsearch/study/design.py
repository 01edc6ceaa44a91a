"""Sampled designs: a study's axes as ranges to sample rather than lists (issue #28).

A study file with a ``[sample]`` table gives each axis as ``{low, high}``; the cells are
``points`` points of the box, drawn by ``method``::

    [sample]
    method = "lhs"          # "lhs" (Latin hypercube), "sobol" (scrambled Sobol), "random" or "saltelli"
    points = 20
    [axes]
    "fleet.vehicles" = { low = 10, high = 50 }     # an integer key: whole numbers, each equally likely
    "search.tbhc_s" = { low = 3.0, high = 11.0 }

The samplers are scipy's (``scipy.stats.qmc.LatinHypercube``, ``scipy.stats.qmc.Sobol``;
``numpy.random.Generator.random`` for ``random``), seeded by the study's seed: the same file
gives the same points. A key whose value in the base scenario is a whole number (or whose
``low`` and ``high`` both are) is an integer key: its unit interval is cut into
``high - low + 1`` equal parts, one per whole number. The points are stored in the study's
manifest (its axes list each cell's value), so a study folder keeps its design whatever scipy
later draws, and resume, top-up and reports read it like a factorial study's.

``method = "saltelli"`` (Saltelli et al. 2010, the layout of ``scipy.stats.sobol_indices``) lays
out ``points`` (a power of 2) rows of two matrices A and B, from a scrambled Sobol sequence of
twice the axes, then for each axis i the rows of A with axis i taken from B (AB_i): ``points x
(axes + 2)`` cells, in that order, from which :mod:`.sobol` gives first-order and total Sobol
indices. The atlas crosses a sampled grid with its candidates (``cross``: :func:`crossed`).
"""

from __future__ import annotations

import itertools
import math
import numbers
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from .axes import MAX_CELLS, show_value, whole_setting

METHODS = ("lhs", "sobol", "random", "saltelli")
SAMPLE_KEYS = ("method", "points")
BOUND_KEYS = ("low", "high")


@dataclass(frozen=True)
class Bound:
    """One sampled axis: its dotted path, its range and whether it takes whole numbers."""

    path: str
    low: float
    high: float
    integer: bool


@dataclass(frozen=True)
class Design:
    """A study's ``[sample]`` table: the method and the number of points."""

    method: str
    points: int

    def rows(self, dimensions: int) -> int:
        """The sampled rows: ``points``, or ``points x (dimensions + 2)`` for the Saltelli layout."""
        return self.points * (dimensions + 2) if self.method == "saltelli" else self.points


def design_cells(content: Mapping[str, Any]) -> int:
    """The rows of a design as a manifest records it (:func:`design_content`)."""
    return Design(str(content.get("method")), int(content["points"])).rows(len(content.get("ranges") or []))


def is_bound(value: Any) -> bool:
    """Whether an axis is written as a ``{low, high}`` range to sample."""
    return isinstance(value, Mapping) and bool(set(value) & set(BOUND_KEYS))


def read_design(table: Any) -> tuple[Design | None, list[str]]:
    """The ``[sample]`` table, and its problems."""
    if not isinstance(table, Mapping):
        return None, ["sample: expected a table (method = \"lhs\" | \"sobol\" | \"random\", points = N)"]
    problems = [f"sample.{key}: unknown key (sample has {', '.join(SAMPLE_KEYS)})" for key in table
                if key not in SAMPLE_KEYS]
    method = table.get("method", "lhs")
    if method not in METHODS:
        problems.append(f"sample.method = {show_value(method)}: expected one of {', '.join(METHODS)}")
    if "points" not in table:
        problems.append("sample.points: missing (how many points to sample, e.g. points = 20)")
        points = None
    else:
        points, found = whole_setting("sample.points", table["points"], 2, MAX_CELLS)
        problems += found
    if method == "saltelli" and points is not None and points & (points - 1):
        problems.append(f"sample.points = {points}: the saltelli design needs a power of 2 (16, 32, 64...), "
                        "the balance of its Sobol sequence")
    if problems or points is None:
        return None, problems
    return Design(str(method), points), []


def read_bound(path: str, spec: Any, base_value: Any) -> tuple[Bound | None, list[str]]:
    """One ``{low, high}`` axis of a sampled design (``base_value``: the key's value in the base
    scenario, None if it has none), and its problems."""
    if not is_bound(spec):
        return None, [f"axis {path}: a sampled design ([sample]) takes {{low, high}} ranges, not {show_value(spec)}"]
    problems = [f"axis {path}: unknown key {key} in {{low, high}}" for key in spec if key not in BOUND_KEYS]
    problems += [f"axis {path}: {{low, high}} lacks {key}" for key in BOUND_KEYS if key not in spec]
    for key in BOUND_KEYS:
        value = spec.get(key)
        if key in spec and (isinstance(value, bool) or not isinstance(value, numbers.Real)
                            or not math.isfinite(value)):
            problems.append(f"axis {path}: {key} = {show_value(value)}: expected a finite number")
    if problems:
        return None, problems
    low, high = spec["low"], spec["high"]
    if not low < high:
        return None, [f"axis {path}: low = {show_value(low)} is not below high = {show_value(high)}"]
    if isinstance(base_value, bool):
        return None, [f"axis {path}: a true/false setting cannot be sampled over a range"]
    integer = isinstance(base_value, numbers.Integral) or (
        base_value is None and isinstance(low, numbers.Integral) and isinstance(high, numbers.Integral))
    if integer and (math.ceil(low) > math.floor(high)):
        return None, [f"axis {path}: no whole number between low = {show_value(low)} and high = {show_value(high)}"]
    return Bound(path, float(low), float(high), integer), []


def unit_points(design: Design, dimensions: int, seed: int):
    """``design.rows`` points of the unit cube (rows x dimensions), from the study's seed; for
    ``saltelli`` the rows of A, B, then AB_1 .. AB_d (scipy's ``sample_A_B`` / ``sample_AB``)."""
    import numpy as np

    try:
        from scipy.stats import qmc
    except ImportError as err:  # pragma: no cover - scipy is a dependency
        raise ImportError(f"a sampled design needs scipy ({err}); install it with `pip install scipy`") from err
    rng = np.random.default_rng(seed)
    if design.method == "random":
        return rng.random((design.points, dimensions))
    make = qmc.LatinHypercube if design.method == "lhs" else qmc.Sobol
    width = 2 * dimensions if design.method == "saltelli" else dimensions  # A and B side by side
    try:
        sampler = make(d=width, rng=rng)
    except TypeError:  # scipy before 1.15 calls it seed
        sampler = make(d=width, seed=rng)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # Sobol's balance warning for a count that is not a power of 2
        unit = sampler.random(design.points)
    if design.method != "saltelli":
        return unit
    a, b = unit[:, :dimensions], unit[:, dimensions:]
    pages = [a, b]
    for i in range(dimensions):  # AB_i: A with axis i from B
        page = a.copy()
        page[:, i] = b[:, i]
        pages.append(page)
    return np.vstack(pages)


def scale(bound: Bound, u: float) -> int | float:
    """A unit coordinate ``u`` as the axis's value: whole numbers each over an equal share of [0, 1)."""
    if bound.integer:
        low, high = math.ceil(bound.low), math.floor(bound.high)
        return int(min(high, low + math.floor(u * (high - low + 1))))
    return float(bound.low + u * (bound.high - bound.low))


def sample_values(design: Design, bounds: list[Bound], seed: int) -> list[list[int | float]]:
    """Each axis's value at every point (axis-major: ``values[axis][point]``)."""
    if not bounds:
        return []
    unit = unit_points(design, len(bounds), seed)
    return [[scale(bound, float(unit[i, k])) for i in range(len(unit))] for k, bound in enumerate(bounds)]


def crossed(values: list[tuple[Any, ...]], sampled: int) -> list[tuple[Any, ...]]:
    """Each cell's values: every row of the first ``sampled`` axes (each axis's values per row)
    with every combination of the listed axes after them, the rows slowest (an atlas: point x
    candidate)."""
    rows = list(zip(*values[:sampled]))
    return [row + combo for row in rows for combo in itertools.product(*values[sampled:])]


def design_content(design: Design, bounds: list[Bound]) -> dict[str, Any]:
    """What the manifest (and the hash) records of the design, beside the points themselves."""
    return {"method": design.method, "points": design.points,
            "ranges": [[b.path, b.low, b.high, b.integer] for b in bounds]}


def read_sampled_axes(table: Any, items: list[tuple[str, Any]], base: Any, seed: int | None
                      ) -> tuple[Design | None, list[Bound], list[list[Any]], list[str]]:
    """A sampled study's design, its ranges and each axis's values per point, from the ``[sample]``
    table and the ``[axes]`` items (dotted path, spec) (``base``: the base Scenario or None)."""
    design, problems = read_design(table)
    bounds = []
    for path, spec in items:
        value = None
        if base is not None:
            value = base.get(path, None)
            if value is None:  # a default: the resolved scenario has it
                try:
                    value = base.resolved().get(path, None)
                except Exception:  # noqa: BLE001 - a base with problems: they are reported as such
                    value = None
        bound, found = read_bound(path, spec, value)
        problems += found
        if bound is not None:
            bounds.append(bound)
    if problems or design is None or seed is None:
        return design, bounds, [], problems
    return design, bounds, sample_values(design, bounds, seed), []
