"""A target sensor's lateral range curve (issue #26; Washburn, *Search and Detection*, §2.2).

``lateral_range(scenario)`` runs straight passes of one searching vehicle past a single target
at a grid of lateral offsets, through the engine's own vehicle and sensor (its sub-steps, its
detection rule and draws; crates/swarmsearch-core/src/lane/lateral.rs), and returns the
detection probability at each offset with its Wilson 95% interval. Its integral over the
offsets (the trapezoid rule) is the sensor's sweep width W: 2R for the definite sensor, less
what the sub-step spacing misses near the circle's edge; ``sweep_width_m`` for a graded law.
This is the user's check of their sensor, and ours (docs/model.md, "Graded detection").
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Sequence

import numpy as np
import pandas as pd

from . import _native
from .errors import whole_number
from .scenario import ScenarioError, as_scenario
from .stats import wilson_ci95

if TYPE_CHECKING:  # pragma: no cover
    from .scenario import ScenarioLike

#: offsets of the default grid, across the sensor's reach (a definite sensor's: 1.25 R)
GRID_POINTS = 201
MAX_SEED = 2**64 - 1


def nominal_sweep_width(sensor: dict) -> float:
    """The sweep width a resolved ``[sensor]`` section states: W for the inverse-cube law, twice
    the trapezoid integral of a table's points, else 2R."""
    law = sensor.get("detection", "definite")
    if law == "table":
        pts = np.asarray(sensor["lateral_range_m"], dtype=np.float64)
        return float(2 * np.sum(np.diff(pts[:, 0]) * (pts[:-1, 1] + pts[1:, 1]) / 2))
    if law != "definite":
        return float(sensor["sweep_width_m"])
    return 2.0 * float(sensor["target_radius_m"])


def _reach(sensor: dict) -> float:
    law = sensor.get("detection", "definite")
    if law == "table":
        return float(sensor["lateral_range_m"][-1][0])
    if law != "definite":
        return float(sensor["max_range_m"])
    return 1.25 * float(sensor["target_radius_m"])


def lateral_range(scenario: ScenarioLike, passes: int = 400, seed: int = 1,
                  offsets: Sequence[float] | None = None, threads: int = 0) -> pd.DataFrame:
    """Straight passes past one target at each lateral offset (m; default: 201 across the
    sensor's reach). Columns ``lateral_m``, ``detections``, ``passes``, ``p_detect`` and its Wilson
    95% interval ``ci95_low``, ``ci95_high``; ``attrs``: ``sweep_width_m`` (the curve's trapezoid
    integral), ``sweep_width_se_m`` (its binomial standard error), ``nominal_sweep_width_m`` (what
    the scenario states: 2R or ``sensor.sweep_width_m``), ``passes``, ``seed``."""
    sc = as_scenario(scenario)
    sc.validate()
    passes = whole_number("passes", passes, 1, 10_000_000, error=ValueError)
    seed = whole_number("seed", seed, 0, MAX_SEED, error=ValueError)
    threads = whole_number("threads", threads, 0, 4096, error=ValueError)
    sensor = sc.resolved().to_dict().get("sensor")
    if not isinstance(sensor, dict) or "target_radius_m" not in sensor:
        raise ScenarioError([{"path": "sensor", "value": "(none)", "allowed": "a lane scenario's target sensor"}])
    # (a land field's sensor is refused by the engine: only a lane scenario has these passes)
    if offsets is None:
        reach = _reach(sensor)
        xs = np.linspace(-reach, reach, GRID_POINTS)
    else:
        xs = np.sort(np.asarray(list(offsets), dtype=np.float64).reshape(-1))
        if xs.size < 2 or not np.all(np.isfinite(xs)):
            raise ValueError(f"offsets must be at least two finite lateral offsets in m, not {list(offsets)!r}")
    hits = np.asarray(_native.core().lateral_range(sc.to_json(), str(sc.base_dir), [float(x) for x in xs], passes, seed,
                                                   threads), dtype=np.int64)
    p = hits / passes
    ci = [wilson_ci95(int(h), passes) for h in hits]
    table = pd.DataFrame({"lateral_m": xs, "detections": hits, "passes": passes, "p_detect": p,
                          "ci95_low": [c[0] for c in ci], "ci95_high": [c[1] for c in ci]})
    weights = _trapezoid_weights(xs)
    table.attrs.update(
        sweep_width_m=float(np.sum(weights * p)),
        sweep_width_se_m=float(math.sqrt(np.sum(weights**2 * p * (1 - p)) / passes)),
        nominal_sweep_width_m=nominal_sweep_width(sensor),
        passes=passes,
        seed=seed,
    )
    return table


def _trapezoid_weights(xs: np.ndarray) -> np.ndarray:
    """Weights w with sum(w f(x)) the trapezoid integral of f over the sorted points xs."""
    h = np.diff(xs)
    w = np.zeros_like(xs)
    w[:-1] += h / 2
    w[1:] += h / 2
    return w
