"""The statistics every result, study and search reports: means with 95% confidence
half-widths, the Wilson interval of a proportion, and the time until 95% of what is to be found
is found (one convention, below).

Time to 95%: the goal is ``goal(count)`` = ceil(0.95 x count) objects (at least one), read
off the per-minute clearance curve (replication x minute, column m = found by minute m).
``minute_goal_reached`` gives the first minute column at which the curve reaches the goal, NaN
for a replication that never gets there; ``time_to_goal`` counts such a replication as
``censor_min`` (the time is censored at the mission's length). The callers pass the
mission's length as they have always measured it:

* a study (``cells.parquet``, the report: ``mean_t95_min``) censors at the scenario's
  ``mission.duration_s / 60``;
* ``swarmsearch optimize tbhc`` censors at the last minute column of the engine's curves
  (``curves.shape[1] - 1``: ceil(duration / 60) on the lane).

The two agree whenever the mission lasts whole minutes (every bundled scenario and study);
for a mission of, say, 3630 s the study counts 60.5 min and optimize 61 min.
"""

from __future__ import annotations

import math

import numpy as np

Z95 = 1.96
GOAL_FRACTION = 0.95  # "identify all threat objects ... to a 95-percent completion rate" (V.C)


def mean_ci95(values: np.ndarray) -> tuple[float, float]:
    """Mean and 95% confidence half-width (1.96 sd / sqrt(n)); the width is 0 for n = 1."""
    values = np.asarray(values, dtype=np.float64)
    n = values.size
    mean = float(values.mean())
    sd = float(values.std(ddof=1)) if n > 1 else 0.0
    return mean, Z95 * sd / math.sqrt(n)


def band95(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per column of a (replication x minute) matrix: mean, sd and the 95% half-width of the mean
    (sd 0 for a single replication)."""
    matrix = np.asarray(matrix, dtype=np.float64)
    n = matrix.shape[0]
    mean = matrix.mean(axis=0)
    sd = matrix.std(axis=0, ddof=1) if n > 1 else np.zeros_like(mean)
    return mean, sd, Z95 * sd / math.sqrt(n)


def wilson_ci95(successes: int, n: int) -> tuple[float, float]:
    """The Wilson score 95% interval of a proportion."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    z2 = Z95 * Z95
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = Z95 * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def goal(count: int) -> int:
    """Objects that make 95% of ``count`` found (at least one)."""
    return max(1, math.ceil(GOAL_FRACTION * count - 1e-9))


def minute_goal_reached(curves: np.ndarray, count) -> np.ndarray:
    """Per replication (row of ``curves``), the first minute column with at least ``goal(count)``
    found, as float; NaN where the curve never gets there. ``count`` is one number or one per row."""
    curves = np.asarray(curves)
    counts = np.asarray(count, dtype=np.int64).reshape(-1)
    need = np.array([goal(int(c)) for c in counts], dtype=np.int64).reshape(-1, 1)
    reached = curves >= need
    return np.where(reached.any(axis=1), reached.argmax(axis=1).astype(np.float64), np.nan)


def time_to_goal(minutes: np.ndarray, censor_min: float) -> np.ndarray:
    """Times to 95% (from :func:`minute_goal_reached`) with a never-reached replication counted
    as ``censor_min`` (the mission's length, see the module's docstring)."""
    minutes = np.asarray(minutes, dtype=np.float64)
    return np.where(np.isnan(minutes), float(censor_min), minutes)
