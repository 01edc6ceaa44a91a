"""Search theory to hold simulated clearance against (II.B, eqs. 2.1–2.3; Washburn, *Search and
Detection*; Gage's coordinated-search gain).

Random search: q(t) = n0 (1 - exp(-alpha t)), alpha = U 2 r p N / A (eq. 2.3).
Exhaustive (lawnmower) search: q(t) = n0 U 2 r p N t / A until it is complete at A / (U 2 r p N).

The figures come from the scenario itself: U its search speed, r its target sensor radius, N its
fleet, A the lane's area, n0 its threats. swarmsearch identifies a threat on a correct TO call,
so p here is the probability of an identification per encounter: detection_p x PCC (an
approximation: a re-encounter gives a threat another chance).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from . import _native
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

    @property
    def alpha_per_s(self) -> float:
        """The characteristic clearance rate alpha = U 2 r p N / A, per second."""
        return self.speed_mps * 2 * self.radius_m * self.p * self.vehicles / self.area_m2

    @property
    def exhaustive_s(self) -> float:
        """Time for an exhaustive search to sweep the area once: A / (U 2 r p N), s."""
        return math.inf if self.alpha_per_s == 0 else 1.0 / self.alpha_per_s


def figures(scenario: Scenario) -> SearchFigures:
    """The scenario's own U, r, p, N, A and n0 (its defaults filled in)."""
    return _figures(scenario, scenario.resolved().to_dict())


def _figures(scenario: Scenario, d: dict) -> SearchFigures:
    threats = int(d["targets"]["count"]) if d["targets"]["layout"] in ("bands", "uniform") else _threats(scenario)
    return SearchFigures(
        speed_mps=float(d["fleet"]["search_speed_mps"]),
        radius_m=float(d["sensor"]["target_radius_m"]),
        p=float(d["sensor"]["detection_p"]) * float(d["sensor"]["pcc"]),
        vehicles=int(d["fleet"]["vehicles"]),
        area_m2=float(d["lane"]["width_m"]) * float(d["lane"]["length_m"]),
        threats=threats,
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
