"""Graded detection, the lateral range curve and clutter (issue #26; docs/model.md, "Graded detection")."""

from __future__ import annotations

import hashlib
import json
import math

import numpy as np
import pytest

import swarmsearch as ss
from swarmsearch import theory

from test_theory_validation import compare, idealised

R = 0.6096  # the thesis's 2 ft sensor radius
DROP = ("wall_s", "vehicle_steps_per_s", "overrides", "scenario_hash")


def thesis() -> ss.Scenario:
    return ss.scenarios.load("surf-zone-thesis")


def graded(sc: ss.Scenario, w: float, max_range: float) -> ss.Scenario:
    return sc.set("sensor.detection", "inverse-cube").set("sensor.sweep_width_m", w).set("sensor.max_range_m", max_range)


def digest(sc: ss.Scenario) -> str:
    d = ss.run(sc, replications=6, seed=11, progress=False).to_json_dict()
    return hashlib.sha256(json.dumps({k: v for k, v in d.items() if k not in DROP}, sort_keys=True).encode()).hexdigest()


def test_stating_the_definite_sensor_gives_the_defaults_bits():
    assert digest(thesis().set("sensor.detection", "definite")) == digest(thesis())
    # and the resolved scenario does not change (no graded key is written for it)
    assert thesis().set("sensor.detection", "definite").resolved().to_dict() == thesis().resolved().to_dict()


def test_the_definite_sensors_sweep_width_is_2r_less_what_the_sub_steps_miss():
    lr = ss.lateral_range(thesis(), passes=400, seed=3)
    w = lr.attrs["sweep_width_m"]
    assert lr.attrs["nominal_sweep_width_m"] == pytest.approx(2 * R)
    assert abs(w - 2 * R) < 0.02 * 2 * R, w
    assert list(lr.columns) == ["lateral_m", "detections", "passes", "p_detect", "ci95_low", "ci95_high"]
    assert (lr["ci95_low"] <= lr["p_detect"]).all() and (lr["p_detect"] <= lr["ci95_high"]).all()
    # the shortfall is the sub-step spacing s: with looks s apart at a uniform phase, a pass at
    # offset x detects with probability min(1, chord / s), chord = 2 sqrt(R^2 - x^2)
    s = 0.3048  # the search speed / 1 sub-step
    x = lr["lateral_m"].to_numpy()
    chord = 2 * np.sqrt(np.clip((R + 5e-6) ** 2 - x**2, 0, None))
    expected = np.minimum(1.0, chord / s)
    assert np.trapezoid(expected, x) < 2 * R  # the spacing explains a shortfall ...
    se = lr.attrs["sweep_width_se_m"]
    assert abs(w - np.trapezoid(expected, x)) < 4 * se + 1e-9, (w, np.trapezoid(expected, x), se)  # ... all of it
    # at the centre every pass detects; beyond R none does
    assert lr["p_detect"].iloc[len(lr) // 2] == 1.0 and lr["p_detect"].iloc[0] == 0.0


@pytest.mark.parametrize("w, max_range", [(2.0, 5.0), (1.2192, 2.4384)])
def test_the_inverse_cube_laws_sweep_width_is_the_one_set(w, max_range):
    lr = ss.lateral_range(graded(thesis(), w, max_range), passes=400, seed=5)
    got, se = lr.attrs["sweep_width_m"], lr.attrs["sweep_width_se_m"]
    assert abs(got - w) < 0.02 * w, (got, se)
    assert se < 0.005 * w  # the tolerance is not the noise
    # graded: the curve falls off smoothly, 1 at the track, 0 at the range
    p = lr["p_detect"].to_numpy()
    assert p[len(p) // 2] == 1.0 and p[0] == 0.0 and 0.05 < p[len(p) // 4] < 0.95


TABLE = [[0.0, 0.95], [0.5, 0.9], [1.0, 0.6], [1.5, 0.3], [2.0, 0.1], [3.0, 0.0]]


def test_a_tabulated_curve_is_the_sensors_curve():
    sc = thesis().set("sensor.detection", "table").set("sensor.lateral_range_m", TABLE)
    lr = ss.lateral_range(sc, passes=1000, seed=4)
    table = np.asarray(TABLE)
    w = 2 * np.sum(np.diff(table[:, 0]) * (table[:-1, 1] + table[1:, 1]) / 2)
    assert lr.attrs["nominal_sweep_width_m"] == pytest.approx(w) and theory.figures(sc).width_m == pytest.approx(w)
    assert abs(lr.attrs["sweep_width_m"] - w) < 0.02 * w, lr.attrs
    # the curve is the table's straight lines between its points: within 4 binomial SE everywhere
    x, p = lr["lateral_m"].to_numpy(), lr["p_detect"].to_numpy()
    want = np.interp(np.abs(x), table[:, 0], table[:, 1])
    se = np.sqrt(np.clip(want * (1 - want), 1e-4, None) / 1000)
    assert np.all(np.abs(p - want) < 4.5 * se + 1e-9), np.max(np.abs(p - want) / se)


@pytest.mark.parametrize("table", [
    [[0.0, 0.9]],  # one point
    [[0.1, 0.9], [1.0, 0.0]],  # not from 0
    [[0.0, 0.5], [1.0, 0.6], [2.0, 0.0]],  # rising
    [[0.0, 1.0], [1.0, 0.0]],  # certain (an infinite rate)
    [[0.0, 0.9], [1.0, 0.1]],  # not 0 at the range
    [[0.0, 0.9], [1.0, 0.5], [1.0, 0.0]],  # offsets not rising strictly
    [[0.0, 0.9], [2000.0, 0.0]],  # beyond 1000 m
    [[0.0, "a"], [1.0, 0.0]],
    "steep",
])
def test_a_bad_table_is_refused_naming_its_key(table):
    with pytest.raises(ss.ScenarioError) as err:
        thesis().set("sensor.detection", "table").set("sensor.lateral_range_m", table).validate()
    assert err.value.paths() == ["sensor.lateral_range_m"]


def test_a_table_needs_its_curve_and_only_a_table_takes_one():
    with pytest.raises(ss.ScenarioError) as err:
        thesis().set("sensor.detection", "table").validate()
    assert err.value.paths() == ["sensor.lateral_range_m"]
    with pytest.raises(ss.ScenarioError) as err:
        thesis().set("sensor.lateral_range_m", TABLE).validate()
    assert err.value.paths() == ["sensor.lateral_range_m"]
    with pytest.raises(ss.ScenarioError) as err:  # the table sets W and the range
        thesis().set("sensor.detection", "table").set("sensor.lateral_range_m", TABLE).set("sensor.max_range_m", 3.0).validate()
    assert err.value.paths() == ["sensor.max_range_m"]
    d = thesis().set("sensor.detection", "table").set("sensor.lateral_range_m", TABLE).resolved().to_dict()["sensor"]
    assert d["detection"] == "table" and d["lateral_range_m"] == TABLE and "sweep_width_m" not in d


def test_lateral_range_at_given_offsets_and_its_errors():
    lr = ss.lateral_range(thesis(), passes=50, seed=1, offsets=[0.7, -0.7, 0.0, 0.3])
    assert list(lr["lateral_m"]) == [-0.7, 0.0, 0.3, 0.7]
    assert list(lr["p_detect"]) == [0.0, 1.0, 1.0, 0.0]
    with pytest.raises(ValueError, match="passes"):
        ss.lateral_range(thesis(), passes=0)
    with pytest.raises(ValueError, match="offsets"):
        ss.lateral_range(thesis(), offsets=[0.0, float("nan")])
    with pytest.raises(ValueError, match="offsets"):
        ss.lateral_range(thesis(), offsets=[0.0, 1e9])
    with pytest.raises(ss.ScenarioError, match="sensor.max_range_m"):
        ss.lateral_range(thesis().set("sensor.max_range_m", 3.0))
    with pytest.raises(ValueError, match="only a lane scenario"):
        ss.lateral_range("land-puca-thesis")
    # the same seed gives the same curve
    a = ss.lateral_range(graded(thesis(), 2.0, 5.0), passes=40, seed=9, threads=1)
    b = ss.lateral_range(graded(thesis(), 2.0, 5.0), passes=40, seed=9, threads=3)
    assert a.equals(b)  # ... whatever the thread count
    assert not a.equals(ss.lateral_range(graded(thesis(), 2.0, 5.0), passes=40, seed=10))


@pytest.mark.parametrize("w, duration_s", [(0.9, 22_500), (1.6, 16_500)])
def test_a_graded_random_search_follows_koopman_with_its_sweep_width(w, duration_s):
    # test_theory_validation's idealised search and tolerance, the sensor graded with W below and
    # above the definite sensor's 2R = 1.2192 m (so a theory on 2R would fail), the inverse-cube
    # law's tail reaching to 2W (docs/theory.md: the walls' share of the bias grows with the reach);
    # the mission long enough to reach 3/alpha
    sc = graded(idealised(60), w, 2 * w).set("mission.duration_s", duration_s)
    assert theory.figures(sc).width_m == pytest.approx(w)
    for sim, q, se in compare(sc):
        tol = max(3 * se, 0.02 * q)
        assert abs(sim - q) < tol, f"simulated {sim:.2f} vs theory {q:.2f} (SE {se:.2f})"


def test_the_theory_overlay_uses_the_sweep_width():
    sc = thesis()
    two_r = theory.figures(sc).alpha_per_s
    g = graded(sc, 3 * R, 6.0)
    assert theory.figures(g).alpha_per_s == pytest.approx(1.5 * two_r / sc.resolved().to_dict()["sensor"]["detection_p"])
    curve = theory.random_search_curve(g)
    f = theory.figures(g)
    assert curve["random_search"].iloc[10] == pytest.approx(f.threats * (1 - math.exp(-f.alpha_per_s * 600)))


@pytest.mark.parametrize("key, value", [
    ("sensor.detection", "cookie"),
    ("sensor.sweep_width_m", -1.0),
    ("sensor.sweep_width_m", float("inf")),
    ("sensor.max_range_m", 0.0),
    ("sensor.max_range_m", 5e3),
    ("sensor.clutter_to_p", 1.5),
    ("sensor.clutter_to_p", float("nan")),
    ("targets.clutter", -3),
    ("targets.clutter", 2.5),
    ("targets.clutter", 10_000_000),
])
def test_each_new_key_is_validated(key, value):
    sc = thesis().set("sensor.detection", "inverse-cube") if key != "sensor.detection" else thesis()
    with pytest.raises(ss.ScenarioError) as err:
        sc.set(key, value).validate()
    assert key in err.value.paths()


def test_cross_field_rules_of_the_graded_keys():
    with pytest.raises(ss.ScenarioError) as err:  # W beyond what the range can sweep
        graded(thesis(), 4.0, 2.0).validate()
    assert err.value.paths() == ["sensor.sweep_width_m"]
    with pytest.raises(ss.ScenarioError) as err:  # detection_p belongs to the definite sensor
        graded(thesis(), 1.0, 3.0).set("sensor.detection_p", 0.5).validate()
    assert err.value.paths() == ["sensor.detection_p"]
    for key in ("sensor.sweep_width_m", "sensor.max_range_m"):  # ignored keys are refused
        with pytest.raises(ss.ScenarioError) as err:
            thesis().set(key, 2.0).validate()
        assert err.value.paths() == [key]
    d = graded(thesis(), 1.0, 3.0).resolved().to_dict()["sensor"]
    assert (d["detection"], d["sweep_width_m"], d["max_range_m"]) == ("inverse-cube", 1.0, 3.0)
    d = thesis().set("sensor.detection", "inverse-cube").resolved().to_dict()["sensor"]
    assert d["sweep_width_m"] == pytest.approx(2 * R) and d["max_range_m"] == pytest.approx(6 * R)


def test_clutter_calls_are_false_alarms_and_cost_classification_time():
    base = graded(thesis(), 1.2192, 2.4384).set("sensor.pcc", 1.0).set("mission.duration_s", 3600)
    plain = ss.run(base, replications=8, seed=2, progress=False)
    assert "clutter_false_alarms" not in plain.summary and "clutter_false_alarms" not in plain.stats()
    assert "mean_clutter_false_alarms" not in plain.to_json_dict()
    assert (plain.summary["false_alarms"] == 0).all()  # PCC 1: no false alarm without clutter
    every = ss.run(base.set("targets.clutter", 40).set("sensor.clutter_to_p", 1.0), replications=8, seed=2, progress=False)
    fa = every.summary["clutter_false_alarms"]
    assert (fa > 0).all() and (every.summary["false_alarms"] == fa).all()
    assert every.to_json_dict()["mean_clutter_false_alarms"] == pytest.approx(fa.mean())
    assert len(every.targets) == len(plain.targets)  # clutter has no per-target row
    # each TO call on clutter takes classification + report time (10 + 10 s) out of the search:
    # the vehicle-seconds in "classify" of replication 0's trace are 20 s a call (PCC 1: all TO),
    # less what the mission's end cuts off
    from swarmsearch import _native

    clutter_sc = base.set("targets.clutter", 40).set("sensor.clutter_to_p", 1.0)
    tr = _native.trace(clutter_sc, 2, 0, 1)
    classify_s = int((tr["mode"] == tr["mode_names"].index("classify")).sum())
    calls, vehicles = int(every.summary["to_classifications"].iloc[0]), tr["vehicles"]
    assert int(fa.iloc[0]) > 50 and 20 * calls - 20 * vehicles <= classify_s <= 20 * calls, (classify_s, calls)
    never = ss.run(base.set("targets.clutter", 40).set("sensor.clutter_to_p", 0.0), replications=8, seed=2, progress=False)
    assert (never.summary["clutter_false_alarms"] == 0).all()
    assert (never.summary["nto_classifications"] > plain.summary["nto_classifications"]).all()


def test_clutter_leaves_the_targets_and_rocks_where_they_were():
    from swarmsearch import _native

    sc = thesis().set("targets.layout", "uniform").set("targets.count", 30).set("obstacles.count", 10).set("mission.duration_s", 60)
    a = _native.trace(sc, 4, 2, 60)
    b = _native.trace(sc.set("targets.clutter", 25), 4, 2, 60)
    assert np.array_equal(b["targets"]["x_m"][:30], a["targets"]["x_m"])
    assert len(b["targets"]["x_m"]) == 55 and list(b["targets"]["kind"][30:]) == ["clutter"] * 25
    assert len(a["rocks"]["x_m"]) == 10 and np.array_equal(a["rocks"]["x_m"], b["rocks"]["x_m"])
