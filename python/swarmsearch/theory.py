"""Search theory to hold simulated clearance against (II.B, eqs. 2.1–2.3; Washburn, *Search and
Detection*; Gage's coordinated-search gain).

Random search: q(t) = n0 (1 - exp(-alpha t)), alpha = U W p N / A (eq. 2.3, W = 2r for the
definite sensor; Koopman's random search with any lateral range curve of sweep width W).
Exhaustive (lawnmower) search: q(t) = n0 U W p N t / A until it is complete at A / (U W p N).

The figures come from the scenario itself: U its search speed, W its sensor's sweep width (2r,
the target sensor radius's twice, or a graded law's ``sensor.sweep_width_m``: issue #26), N its
fleet, A the lane's area, n0 its threats. swarmsearch identifies a threat on a correct TO call,
so p here is the probability of an identification per encounter: detection_p x PCC (an
approximation: a re-encounter gives a threat another chance); a graded law's W already holds
its detection, so there p is the PCC.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from . import _native
from .lateral import nominal_sweep_width
from .scenario import Scenario


@dataclass(frozen=True)
class SearchFigures:
    """The quantities of eqs. 2.1–2.3 for one scenario (SI units)."""

    speed_mps: float
    radius_m: float
    p: float
    vehicles: int
    area_m2: float
    threats: int
    #: the sensor's sweep width W (2 r for the definite sensor)
    sweep_width_m: float = math.nan

    @property
    def width_m(self) -> float:
        """W: ``sweep_width_m``, or 2 r where it is not given."""
        return 2 * self.radius_m if math.isnan(self.sweep_width_m) else self.sweep_width_m

    @property
    def alpha_per_s(self) -> float:
        """The characteristic clearance rate alpha = U W p N / A, per second."""
        return self.speed_mps * self.width_m * self.p * self.vehicles / self.area_m2

    @property
    def exhaustive_s(self) -> float:
        """Time for an exhaustive search to sweep the area once: A / (U W p N), s."""
        return math.inf if self.alpha_per_s == 0 else 1.0 / self.alpha_per_s


def figures(scenario: Scenario) -> SearchFigures:
    """The scenario's own U, r, p, N, A and n0 (its defaults filled in)."""
    return _figures(scenario, scenario.resolved().to_dict())


def _figures(scenario: Scenario, d: dict) -> SearchFigures:
    threats = int(d["targets"]["count"]) if d["targets"]["layout"] in ("bands", "uniform") else _threats(scenario)
    sensor = d["sensor"]
    return SearchFigures(
        speed_mps=float(d["fleet"]["search_speed_mps"]),
        radius_m=float(sensor["target_radius_m"]),
        p=float(sensor["detection_p"]) * float(sensor["pcc"]),
        vehicles=int(d["fleet"]["vehicles"]),
        area_m2=float(d["lane"]["width_m"]) * float(d["lane"]["length_m"]),
        threats=threats,
        sweep_width_m=nominal_sweep_width(sensor),
    )


def _threats(scenario: Scenario) -> int:
    t = _native.targets(scenario)
    return sum(1 for k in t["kind"] if k == "threat")


def random_search_curve(scenario: Scenario, minutes: int | None = None) -> pd.DataFrame:
    """Per minute: the random-search expectation and the exhaustive-search line (capped at n0)."""
    d = scenario.resolved().to_dict()  # resolved once: it is a call into the engine
    f = _figures(scenario, d)
    if minutes is None:
        minutes = math.ceil(int(d["mission"]["duration_s"]) / 60)
    t = np.arange(minutes + 1) * 60.0
    random = f.threats * (1.0 - np.exp(-f.alpha_per_s * t))
    exhaustive = np.minimum(f.threats, f.threats * t / f.exhaustive_s)
    return pd.DataFrame({"minute": np.arange(minutes + 1), "random_search": random, "exhaustive_search": exhaustive})


def gage_gain(p: float) -> float:
    """Gage's gain of coordinated over random search at single-look probability p: -ln(1-p)/p."""
    if not 0 < p <= 1:
        raise ValueError(f"p must be in (0, 1], not {p}")
    return math.inf if p == 1 else -math.log(1 - p) / p
