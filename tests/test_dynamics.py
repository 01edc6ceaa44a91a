"""Kinematics, navigation error and the lawnmower policy end to end through ``swarmsearch.run``."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

import swarmsearch as ss
from conftest import SHORT_MISSION_S

EXAMPLE = Path(__file__).parent.parent / "examples" / "lawnmower_vs_random.py"


def thesis(**settings) -> ss.Scenario:
    sc = ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", SHORT_MISSION_S)
    for path, value in settings.items():
        sc = sc.set(path.replace("__", "."), value)
    return sc


def test_defaults_resolve_to_no_error_and_random_search():
    r = ss.scenarios.load("surf-zone-thesis").resolved().to_dict()
    assert r["kinematics"]["model"] == "ideal"
    assert r["navigation"]["gps"] == "none"
    assert r["navigation"]["compass_bias_deg"] == 0 and r["navigation"]["compass_noise_deg"] == 0
    assert r["search"]["policy"] == "random"
    assert math.isclose(r["search"]["track_spacing_m"], 2 * r["sensor"]["target_radius_m"])


def test_explicit_no_error_settings_give_the_same_results_as_none():
    a = ss.run(thesis(), replications=4, seed=5)
    b = ss.run(thesis(kinematics__model="ideal", navigation__gps="none", navigation__compass_bias_deg=0.0,
                      search__policy="random"), replications=4, seed=5)
    assert a.summary.equals(b.summary)
    assert np.array_equal(a.curves["identified"], b.curves["identified"])


@pytest.mark.parametrize("settings", [
    {"kinematics__model": "tracked", "kinematics__track_slip": 0.1},
    {"kinematics__model": "steered", "kinematics__max_steer_deg": 20},
    {"navigation__gps": "gauss-markov", "navigation__gps_sigma_m": 0.5, "navigation__compass_bias_deg": 3},
    {"navigation__gps": "bounded", "search__policy": "lawnmower", "search__track_spacing_ft": 3},
])
def test_each_setting_runs_deterministically_and_finds_threats(settings):
    sc = thesis(**settings)
    a = ss.run(sc, replications=3, seed=2, threads=1)
    b = ss.run(sc, replications=3, seed=2, threads=2)
    assert a.summary.equals(b.summary)
    assert (a.summary["identified"] > 0).all()


def test_bad_settings_are_all_reported():
    sc = thesis(kinematics__model="hover", kinematics__track_width_m=-1, navigation__gps="loran",
                navigation__gps_tau_s=0, search__policy="zigzag", navigation__wobble=1)
    with pytest.raises(ss.ScenarioError) as err:
        ss.run(sc, replications=1)
    paths = err.value.paths()
    for p in ["kinematics.model", "kinematics.track_width_m", "navigation.gps", "navigation.gps_tau_s",
              "search.policy", "navigation.wobble"]:
        assert p in paths, (p, paths)


def test_lawnmower_with_p_1_clears_the_lane_near_the_exhaustive_time():
    # eq. 2.1: A / (U 2 r N) = 45.72 * 384.048 / (0.3048 * 1.2192 * 25) = 1890 s = 31.5 min; the
    # lawnmower with perfect navigation and p = 1 identifies every threat within 31.5 min plus
    # the last vehicles' transit (about 10 min) and its classification stops
    sc = ss.scenarios.load("surf-zone-thesis").set("search.policy", "lawnmower").set("sensor.pcc", 1.0)
    res = ss.run(sc, replications=2, seed=1)
    assert res.summary["all_identified"].all()
    assert (res.summary["end_s"] < 1890 + 700 + 300).all(), res.summary["end_s"].tolist()


def load_example():
    spec = importlib.util.spec_from_file_location("lawnmower_vs_random", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_example_sweep_lawnmower_wins_without_error_and_loses_its_edge_with_it():
    # 10 replications per cell at 0 and 10 deg: statistically clear only that (i) with no error
    # the lawnmower is much faster (its time has no spread at p = 1; the random search's is
    # ~150 min with SE ~10), (ii) its time grows by far more than its SE with 10 deg of error,
    # and (iii) crossing() finds a crossing in (0, 10] when the difference changes sign.
    ex = load_example()
    rows = ex.sweep([0, 10], replications=10, seed=3)
    by = {(r["policy"], r["error_deg"]): r for r in rows}
    lawn0, rand0, lawn10 = by[("lawnmower", 0.0)], by[("random", 0.0)], by[("lawnmower", 10.0)]
    assert lawn0["mean_min"] + 4 * (lawn0["se_min"] + rand0["se_min"]) < rand0["mean_min"]
    assert lawn10["mean_min"] - lawn0["mean_min"] > 4 * (lawn10["se_min"] + lawn0["se_min"])
    x = ex.crossing(rows)
    rand10 = by[("random", 10.0)]
    if lawn10["mean_min"] >= rand10["mean_min"]:
        assert x is not None and 0 < x <= 10
    else:
        assert x is None
    # the crossing helper on made-up rows: difference -10 at 4 deg, +10 at 8 deg -> 6 deg
    made = [{"policy": "lawnmower", "error_deg": 4.0, "mean_min": 50.0}, {"policy": "random", "error_deg": 4.0, "mean_min": 60.0},
            {"policy": "lawnmower", "error_deg": 8.0, "mean_min": 70.0}, {"policy": "random", "error_deg": 8.0, "mean_min": 60.0}]
    assert ex.crossing(made) == pytest.approx(6.0)
