"""The transit risk to the landing craft (issue #26, ``[risk]``; swarmsearch.risk): what it
measures against the clearance curves, that it never rises, a corridor away from the targets,
its keys only with ``[risk]``, saved and streamed results, and its validation errors."""

from __future__ import annotations

import numpy as np
import pytest

import swarmsearch as ss


def thesis(**risk) -> ss.Scenario:
    sc = ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", 1500)
    for key, value in risk.items():
        sc = sc.set(f"risk.{key}", value)
    return sc


def whole_lane(**extra) -> ss.Scenario:
    sc = thesis()
    w, length = float(sc.resolved().get("lane.width_m")), float(sc.resolved().get("lane.length_m"))
    return thesis(corridor_m=[[w / 2, 0.0], [w / 2, length]], width_m=2 * (w + length), **extra)


def test_whole_lane_with_sure_actuation_is_one_minus_p_all_identified():
    r = ss.run(whole_lane(actuation_p=1.0), replications=40, seed=3)
    curves = r.curves.pivot(index="replication", columns="minute", values="identified").to_numpy()
    p_all = (curves == r.threats).mean(axis=0)
    risk = np.asarray(r.stats()["risk_by_minute"]["mean"])
    np.testing.assert_allclose(risk, 1.0 - p_all, rtol=0, atol=1e-12)
    assert r.stats()["corridor_threats"]["mean"] == r.threats
    # the minute the risk first falls below the goal, read off that curve, censored as t95
    below = np.flatnonzero(1.0 - p_all < 0.05)
    t = r.stats()["t_risk_min"]
    assert t["minute"] == (below[0] if below.size else r.minutes)
    assert t["censored"] == (below.size == 0)


def test_risk_never_rises_and_the_band_holds_the_mean():
    r = ss.run(thesis(corridor="centre", width_m=30.0, actuation_p=0.3), replications=30, seed=5)
    frame = r.risk()
    assert np.all(np.diff(frame["risk"]) <= 0)
    assert np.all((frame["ci95_low"] <= frame["risk"]) & (frame["risk"] <= frame["ci95_high"]))
    assert frame["risk"].iloc[0] > frame["risk"].iloc[-1]
    t = r.stats()["t_risk_min"]
    assert t["low"] <= t["minute"] <= t["high"]


def test_a_corridor_away_from_every_target_has_no_risk():
    length = float(thesis().resolved().get("lane.length_m"))
    r = ss.run(thesis(corridor_m=[[0.0, 0.0], [0.0, length]], width_m=0.5), replications=5, seed=1)
    assert r.targets["x_m"].min() > 0.25  # the route along the lane's left edge misses them all
    assert r.stats()["risk_by_minute"]["mean"] == [0.0] * (r.minutes + 1)
    assert r.stats()["t_risk_min"]["minute"] == 0 and not r.stats()["t_risk_min"]["censored"]
    # actuation_p = 0: no threat actuates, whatever is left
    r = ss.run(whole_lane(actuation_p=0.0), replications=3, seed=1)
    assert max(r.stats()["risk_by_minute"]["mean"]) == 0.0


def test_keys_only_with_risk_and_the_rest_unchanged():
    plain = ss.run(thesis(), replications=4, seed=2)
    j = plain.to_json_dict()
    assert not [k for k in j if "risk" in k or "corridor" in k]
    assert "t_risk_min" not in plain.stats() and "corridor_left" not in plain.curves.columns
    with pytest.raises(ValueError, match=r"\[risk\]"):
        plain.risk()
    on = ss.run(thesis(corridor="centre", width_m=10.0), replications=4, seed=2).to_json_dict()
    assert {k: v for k, v in on.items() if k in j and k not in ("wall_s", "vehicle_steps_per_s")} == \
        {k: v for k, v in j.items() if k not in ("wall_s", "vehicle_steps_per_s")}
    assert {"risk_by_minute", "ci95_risk_by_minute", "t_risk_min", "t_risk_censored", "risk_goal"} <= set(on)


def test_saved_and_streamed_results_keep_the_risk(tmp_path):
    sc = thesis(corridor="centre", width_m=25.0, actuation_p=0.4, goal=0.2)
    r = ss.run(sc, replications=12, seed=4)
    r.save(tmp_path / "saved")
    assert (tmp_path / "saved" / "risk.png").exists()
    back = ss.Result.load(tmp_path / "saved")
    streamed = ss.run(sc, replications=12, seed=4, out=tmp_path / "streamed", chunk=5)
    for other in (back, streamed):
        assert other.stats()["risk_by_minute"] == r.stats()["risk_by_minute"]
        assert other.stats()["t_risk_min"] == r.stats()["t_risk_min"]


def test_the_figure_draws_the_goal():
    import matplotlib

    matplotlib.use("Agg")
    r = ss.run(thesis(corridor="centre", width_m=25.0, goal=0.5), replications=6, seed=4)
    ax = r.plot_risk()
    assert any((line.get_gid() or "").startswith("swarmsearch-risk-goal") for line in ax.get_lines())
    assert ax.get_ylim()[1] <= 1.05


@pytest.mark.parametrize(
    "risk, path",
    [
        ({"corridor": "centre"}, "risk.width_m"),
        ({"corridor": "centre", "width_m": -1.0}, "risk.width_m"),
        ({"corridor": "centre", "width_m": 5.0, "actuation_p": 2.0}, "risk.actuation_p"),
        ({"corridor": "centre", "width_m": 5.0, "goal": 1.0}, "risk.goal"),
        ({"corridor": "middle", "width_m": 5.0}, "risk.corridor"),
        ({"width_m": 5.0}, "risk.corridor_m"),
        ({"corridor_m": [[1.0, 1.0], [5000.0, 1.0]], "width_m": 5.0}, "risk.corridor_m[1]"),
        ({"corridor_m": [[1.0, 1.0]], "width_m": 5.0}, "risk.corridor_m"),
        ({"corridor_lonlat": [[0.0, 0.0], [0.0, 0.001]], "width_m": 5.0}, "risk.corridor_lonlat"),
    ],
)
def test_bad_risk_keys_are_named(risk, path):
    sc = ss.scenarios.load("surf-zone-thesis")
    for key, value in risk.items():
        sc = sc.set(f"risk.{key}", value)
    with pytest.raises(ss.ScenarioError) as err:
        sc.validate()
    assert path in err.value.paths()


def test_a_corridor_in_lonlat_is_the_same_corridor_in_metres(tmp_path):
    """risk.corridor_lonlat: projected with the lane's own frame (as fleet.release_points_lonlat),
    the same run as the same route in metres; refused without a lane in lon/lat or beside corridor_m."""
    import json

    from pyproj import Geod

    from swarmsearch import area

    g, bearing, lon0, lat0 = Geod(ellps="WGS84"), 120.0, -85.75, 30.15
    lon1, lat1, _ = g.fwd(lon0, lat0, bearing + 90.0, 45.72)
    lon2, lat2, _ = g.fwd(lon1, lat1, bearing, 384.048)
    lon3, lat3, _ = g.fwd(lon0, lat0, bearing, 384.048)
    ring = [[lon0, lat0], [lon1, lat1], [lon2, lat2], [lon3, lat3], [lon0, lat0]]
    (tmp_path / "lane.geojson").write_text(json.dumps({"type": "Polygon", "coordinates": [ring]}))
    base = {"lane": {"geojson": "lane.geojson", "approach_deg": bearing}, "mission": {"duration_s": 900}}
    frame = area.frame_of(ss.Scenario(base, base_dir=tmp_path))
    lon, lat = frame.to_lonlat([20.0, 25.0], [1.0, 380.0])
    x, y = frame.to_lane(lon, lat)
    given = ss.Scenario({**base, "risk": {"corridor_lonlat": [[lon[0], lat[0]], [lon[1], lat[1]]], "width_m": 20.0}},
                        base_dir=tmp_path)
    metres = ss.Scenario({**base, "risk": {"corridor_m": [[x[0], y[0]], [x[1], y[1]]], "width_m": 20.0}}, base_dir=tmp_path)
    assert given.resolved().get("risk") == metres.resolved().get("risk")
    a, b = ss.run(given, replications=3, seed=4), ss.run(metres, replications=3, seed=4)
    assert a.stats()["risk_by_minute"] == b.stats()["risk_by_minute"]
    both = {**base, "risk": {"corridor_lonlat": [[lon[0], lat[0]], [lon[1], lat[1]]], "corridor_m": [[1, 1], [2, 2]],
                             "width_m": 5.0}}
    problems = ss.Scenario(both, base_dir=tmp_path).check()
    assert any(p["path"] == "risk.corridor_lonlat" and "only one of" in p["message"] for p in problems), problems


STUDY = """
name = "risk-study"
scenario = "surf-zone-thesis"
replications = 8
seed = 2
[set]
"fleet.vehicles" = 100
"sensor.pcc" = 1.0
"mission.duration_s" = 2400
"risk.corridor" = "centre"
"risk.width_m" = 6.0
"risk.actuation_p" = 0.3
"risk.goal" = 0.2
[axes]
"search.tbhc_s" = [5, 7]
"""


def test_a_study_reports_the_transit_risk(tmp_path):
    """A study with [risk]: each cell's t_risk_min is its result's (as ss.run gives), the report's
    table has its column and a transit-risk figure per group."""
    from swarmsearch.study import load_study
    from swarmsearch.study.data import open_study
    from swarmsearch.study.report import write_report
    from swarmsearch.study.run import run_study

    (tmp_path / "risk.toml").write_text(STUDY, encoding="utf-8")
    study = load_study(tmp_path / "risk.toml")
    run_study(study, tmp_path / "out", chunk=4)
    data = open_study(tmp_path / "out")
    stats = data.cell_stats()
    for cell in range(2):
        direct = ss.run(study.cells[cell].scenario, replications=8, seed=2).stats()["t_risk_min"]
        assert stats.loc[cell, "t_risk_min"] == direct["minute"] and stats.loc[cell, "t_risk_low_min"] == direct["low"]
        assert data.result(cell).stats()["risk_by_minute"] == ss.run(study.cells[cell].scenario, replications=8,
                                                                     seed=2).stats()["risk_by_minute"]
    text = write_report([tmp_path / "out"], tmp_path / "report.md", "md")
    assert "transit risk below its goal from (min; 95% range)" in text
    html = write_report([tmp_path / "out"], tmp_path / "report.html", "html")
    assert "transit risk to the landing craft" in html


def test_a_polygon_lane_s_centre_line_and_any_threads_or_chunks_give_the_same_risk():
    sc = ss.scenarios.load("surf-zone-l-shaped").set("mission.duration_s", 1200).set("risk.corridor", "centre") \
        .set("risk.width_m", 10.0).set("risk.actuation_p", 0.5)
    route = sc.resolved().get("risk.corridor_m")
    assert len(route) == 65 and route[0][1] < 1e-3 and route[-1][1] > float(sc.resolved().get("lane.length_m")) - 1e-3
    one = ss.run(sc, replications=6, seed=1, threads=1)
    other = ss.run(sc, replications=6, seed=1, threads=2, chunk=1)
    assert one.stats()["corridor_threats"]["mean"] > 0
    assert one.stats()["risk_by_minute"] == other.stats()["risk_by_minute"]
    assert one.curves.equals(other.curves)
