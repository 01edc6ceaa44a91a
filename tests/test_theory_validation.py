"""The engine against random-search theory (issue #5), end to end through ``swarmsearch.run``.

An idealised scenario — one zone, the fleet searching from uniform points at t = 0, detection
counted in passing (no stop, no classification delay), PCC 1, threats placed uniformly anew in
every replication — should follow Koopman's q(t) = n0 (1 - exp(-alpha t)), alpha = U 2 r p N / A.
Tolerance at t = 1/alpha, 2/alpha, 3/alpha: 3 Monte Carlo standard errors of the mean curve, and
no tighter than 2 % of q(t). Two known biases sit inside the 2 %: the sensor looks once a second
(every 0.30 m), which narrows the swept width by about 1 % at a 2 ft radius, and the sensor
circle reaches past the field's edge near the walls (docs/theory.md).
"""

from __future__ import annotations

import numpy as np
import pytest

import swarmsearch as ss
from swarmsearch import theory

IDEAL = {
    "lane.width_m": 200.0,
    "lane.length_m": 200.0,
    "lane.zones": 1,
    "fleet.vehicles": 20,
    "fleet.start": "uniform",
    "search.position_check_s": 0,
    "sensor.on_detection": "count",
    "sensor.pcc": 1.0,
    "targets.layout": "uniform",
    "targets.count": 200,
    "avoidance.vehicle_distance_m": 0.0,
    "mission.duration_s": 16_500,
    "mission.end_when_all_identified": False,
}


def idealised(tbhc_s: int) -> ss.Scenario:
    sc = ss.scenarios.load("surf-zone-thesis")
    for key, value in {**IDEAL, "search.tbhc_s": tbhc_s}.items():
        sc = sc.set(key, value)
    return sc


def compare(sc: ss.Scenario, replications: int = 400) -> list[tuple[float, float, float]]:
    """(simulated mean, theory, SE) at t = 1/alpha, 2/alpha, 3/alpha (nearest minute)."""
    result = ss.run(sc, replications=replications, seed=1, progress=False)
    alpha = theory.figures(sc).alpha_per_s
    curve = theory.random_search_curve(sc)
    ident = result.curves.pivot(index="replication", columns="minute", values="identified").to_numpy()
    out = []
    for k in (1, 2, 3):
        minute = int(round(k / alpha / 60))
        col = ident[:, minute]
        out.append((col.mean(), float(curve["random_search"][minute]), col.std(ddof=1) / np.sqrt(len(col))))
    return out


def test_well_mixed_random_search_follows_koopman():
    # 60-s legs (18 m) in a 200 m field: well mixed over the mission, little self-overlap
    for sim, q, se in compare(idealised(60)):
        tol = max(3 * se, 0.02 * q)
        assert abs(sim - q) < tol, f"simulated {sim:.2f} vs theory {q:.2f} (SE {se:.2f})"


def test_the_comparison_can_tell_a_path_that_re_sweeps_itself():
    # Control: with a turn every 3 s the path folds back over its own swath, and the same
    # comparison must reject it (the curve falls far below the theory at 1/alpha).
    sim, q, se = compare(idealised(3), replications=100)[0]
    assert sim < q - max(3 * se, 0.02 * q) - 10, f"simulated {sim:.2f} vs theory {q:.2f}"


def test_idealised_options_are_validated():
    sc = ss.scenarios.load("surf-zone-thesis")
    with pytest.raises(ss.ScenarioError) as err:
        sc.set("fleet.start", "anywhere").set("sensor.on_detection", "maybe").set("targets.layout", "grid").validate()
    assert set(err.value.paths()) >= {"fleet.start", "sensor.on_detection", "targets.layout"}


def test_uniform_targets_are_placed_anew_each_replication():
    sc = idealised(60).set("mission.duration_s", 600)
    a = ss.Scenario.from_dict(sc.to_dict(), sc.base_dir)
    from swarmsearch import _native

    t0 = _native.core().trace(a.to_json(), str(a.base_dir), 1, 0, 60)["targets"]
    t1 = _native.core().trace(a.to_json(), str(a.base_dir), 1, 1, 60)["targets"]
    again = _native.core().trace(a.to_json(), str(a.base_dir), 1, 0, 60)["targets"]
    assert len(t0["x_m"]) == 200
    assert np.all((t0["x_m"] >= 0) & (t0["x_m"] <= 200) & (t0["y_m"] >= 0) & (t0["y_m"] <= 200))
    assert not np.array_equal(t0["x_m"], t1["x_m"])
    assert np.array_equal(t0["x_m"], again["x_m"])
    # the per-target table has one row per slot, with no fixed position
    r = ss.run(sc, replications=4, seed=1, progress=False)
    assert len(r.targets) == 200 and r.targets["x_m"].isna().all()
