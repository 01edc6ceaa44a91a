"""Communication limits (issue #25 [comms]) through the package: the new outputs appear only when
communication is limited, an unlimited range stated is the default run, the station's count
never exceeds the on-board one, and bad keys are problems with their paths."""

from __future__ import annotations

import subprocess

import pytest

import swarmsearch as ss
from conftest import SHORT_MISSION_S


def run(**sets) -> ss.Result:
    scenario = ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", SHORT_MISSION_S)
    for key, value in sets.items():
        scenario = scenario.set(key.replace("__", "."), value)
    return ss.run(scenario, replications=6, seed=5)


def headline(result: ss.Result) -> dict:
    out = result.to_json_dict()
    for key in ("wall_s", "vehicle_steps_per_s"):
        out.pop(key, None)
    return out


def test_default_has_no_onboard_count_and_unlimited_stated_is_the_default():
    default = run()
    assert "mean_identified_onboard" not in headline(default)
    assert "identified_onboard" not in default.summary.columns
    stated = run(comms__range_m="unlimited", comms__station_range_m="unlimited", comms__period_s=0, comms__loss_p=0.0)
    assert headline(stated) == headline(default)
    assert "comms" not in stated.scenario.to_dict()


def test_a_limited_station_reports_both_counts():
    r = run(comms__range_m=10.0, comms__station_range_m=40.0)
    s = r.summary
    assert (s["identified"] <= s["identified_onboard"]).all()
    assert s["identified_onboard"].sum() > s["identified"].sum()
    j = headline(r)
    assert j["mean_identified_onboard"] == pytest.approx(s["identified_onboard"].mean())
    assert j["mean_identified"] == pytest.approx(s["identified"].mean())
    assert "identified_onboard" in r.stats()
    # the resolved scenario keeps the section (an unlimited range as the word)
    assert r.scenario.get("comms.range_m") == 10.0


def test_on_recovery_to_a_deaf_station_identifies_nothing():
    # issue #25: with on-recovery reporting the station learns at recovery what the vehicles it
    # reaches then found; a station range of 0 reaches none, however many threats were called TO
    r = run(failures__rate_per_h=0.5, failures__reporting="on-recovery", comms__range_m=10.0, comms__station_range_m=0.0)
    s = r.summary
    assert (s["identified"] == 0).all() and s["identified_onboard"].sum() > 0
    assert headline(r)["mean_identified"] == 0


def test_bad_comms_keys_are_named():
    p = subprocess.run(["swarmsearch", "validate", "--set", "comms.range_m=-1", "--set", "comms.loss_p=2",
                        "--set", "comms.station_m=[1]"], capture_output=True, text=True)
    assert p.returncode == 2
    for key in ("comms.range_m", "comms.loss_p", "comms.station_m"):
        assert key in p.stderr, p.stderr
    assert "unlimited" in p.stderr


def test_bundled_comms_range_study_validates():
    from swarmsearch.study import load_study

    study = load_study("comms-range").validate()
    assert len(study.cells) == 12 and study.replications == 40 and study.group_by == ["obstacles.count"]
    ranges = [a for a in study.axes if a.path == "comms.range_m"][0].values
    assert list(ranges) == [5.0, 10.0, 25.0, 50.0, 100.0, "unlimited"]
    assert study.base.get("targets.memory") == "fleet" and study.base.get("obstacles.shared_map") is True
