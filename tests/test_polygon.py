"""Polygon lanes (issue #16, item 1): a lane given as a polygon in metres or as a GeoJSON Polygon in
longitude/latitude, its zones clipped with shapely, release points; the rectangle given as a
polygon behaves as the default rectangle."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import swarmsearch as ss
from conftest import SHORT_MISSION_S, cli
from swarmsearch import area
from swarmsearch.simulate import trace

RECT = [[0.0, 0.0], [45.72, 0.0], [45.72, 384.048], [0.0, 384.048]]
L_SHAPE = [[0, 0], [40, 0], [40, 100], [20, 100], [20, 200], [0, 200]]


def test_zone_strips_are_clipped_to_the_polygon():
    zones = area.zone_polygons(L_SHAPE, 3)
    assert len(zones) == 3 and all(len(z) == 1 for z in zones)
    from shapely.geometry import Polygon

    pieces = [Polygon(z[0]) for z in zones]
    # the strips tile the L: 40 x 100 + 20 x 100 m^2, the middle one L-shaped (6 vertices)
    assert sum(p.area for p in pieces) == pytest.approx(6000.0)
    assert pieces[1].area == pytest.approx(40 * (100 - 200 / 3) + 20 * (400 / 3 - 100))
    assert len(zones[1][0]) == 6
    # a U: the beachward strip is two pieces
    u = [[0, 0], [30, 0], [30, 100], [20, 100], [20, 50], [10, 50], [10, 100], [0, 100]]
    assert len(area.zone_polygons(u, 2)[1]) == 2


def test_a_polygon_scenario_resolves_with_its_bounding_box_and_zones():
    sc = ss.Scenario({"lane": {"polygon_m": L_SHAPE, "zones": 3}}).resolved()
    lane = sc.get("lane")
    assert lane["width_m"] == 40 and lane["length_m"] == 200
    assert len(lane["zone_polygons_m"]) == 3
    # a resolved scenario resolves to itself (the derived zones agree)
    assert sc.resolved().get("lane") == lane


def test_given_zone_polygons_that_disagree_are_refused():
    sc = ss.Scenario({"lane": {"polygon_m": L_SHAPE, "zones": 2, "zone_polygons_m": [[[[0, 0], [1, 0], [1, 1]]]] * 2}})
    assert "lane.zone_polygons_m" in [p["path"] for p in sc.check()]


def _geojson_rectangle(tmp_path, bearing_deg: float, width: float, length: float):
    """A width x length rectangle on the ground whose length runs along `bearing_deg`, in lon/lat
    (geodesic corners from the WGS 84 ellipsoid, pyproj.Geod)."""
    from pyproj import Geod

    g = Geod(ellps="WGS84")
    lon0, lat0 = -85.75, 30.15  # off Panama City, FL (the thesis's test field)
    right = bearing_deg + 90.0
    lon1, lat1, _ = g.fwd(lon0, lat0, right, width)
    lon2, lat2, _ = g.fwd(lon1, lat1, bearing_deg, length)
    lon3, lat3, _ = g.fwd(lon0, lat0, bearing_deg, length)
    ring = [[lon0, lat0], [lon1, lat1], [lon2, lat2], [lon3, lat3], [lon0, lat0]]
    path = tmp_path / "lane.geojson"
    path.write_text(json.dumps({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [ring]}}]}))
    return path


@pytest.mark.parametrize("bearing", [0.0, 37.0, 250.0])
def test_a_geojson_rectangle_becomes_the_expected_metres(tmp_path, bearing):
    path = _geojson_rectangle(tmp_path, bearing, 45.72, 384.048)
    sc = ss.Scenario({"lane": {"geojson": path.name, "approach_deg": bearing, "zones": 5}}, base_dir=tmp_path).resolved()
    lane = sc.get("lane")
    pts = np.array(lane["polygon_m"])
    # the local transverse Mercator at the centroid distorts 400 m by < 1e-6; the geodesic
    # corners are not exactly a plane rectangle: 1 cm is far above both
    assert lane["width_m"] == pytest.approx(45.72, abs=0.01)
    assert lane["length_m"] == pytest.approx(384.048, abs=0.01)
    corners = sorted(map(tuple, np.round(pts, 1)))
    assert corners == sorted([(0.0, 0.0), (45.7, 0.0), (45.7, 384.0), (0.0, 384.0)])
    assert "geojson" not in lane and "approach_deg" not in lane


def test_the_geojson_lane_runs(tmp_path):
    path = _geojson_rectangle(tmp_path, 120.0, 45.72, 384.048)
    sc = ss.Scenario({"lane": {"geojson": str(path), "approach_deg": 120}, "mission": {"duration_s": 600}})
    r = ss.run(sc, replications=4, seed=1)
    assert r.stats()["encounters"]["mean"] > 0


def test_the_rectangle_as_a_polygon_matches_the_default():
    # Statistical check, fixed seed, 1000 replications each: the two differ only in how a corner
    # reflects (the rectangle: one wall a step; the polygon: every wall the heading points out of),
    # so their means must agree within 3 standard errors of the difference,
    # 3 sqrt(se_a^2 + se_b^2) with se = sd / sqrt(n) (a false failure ~0.3% per measure).
    base = ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", SHORT_MISSION_S)
    poly = base.set("lane", {"polygon_m": RECT, "zones": 5})
    a, b = ss.run(base, replications=1000, seed=11), ss.run(poly, replications=1000, seed=11)
    assert b.scenario.get("lane.width_m") == 45.72 and b.threats == a.threats == 57
    for measure in ("identified", "encounters"):
        x, y = a.summary[measure].to_numpy(float), b.summary[measure].to_numpy(float)
        se = math.sqrt(x.var(ddof=1) / len(x) + y.var(ddof=1) / len(y))
        assert abs(x.mean() - y.mean()) < 3 * se, (measure, x.mean(), y.mean(), se)
    # not the same replications: the paths differ (a corner reflects otherwise)
    assert not np.array_equal(a.summary["encounters"], b.summary["encounters"])


def test_the_bundled_l_shaped_lane_runs_and_clips_its_targets():
    r = ss.run(ss.scenarios.load("surf-zone-l-shaped").set("mission.duration_s", SHORT_MISSION_S), replications=20, seed=3)
    t = r.targets
    assert r.threats == len(t) == 45
    # no target in the cut-out corner (x > 22.86 beyond y = 192.024)
    assert not ((t["x_m"] > 22.86 + 1e-9) & (t["y_m"] > 192.024 + 1e-9)).any()
    assert r.stats()["identified"]["mean"] > 0


def test_release_points_are_used_and_checked():
    sc = ss.Scenario({"lane": {"polygon_m": L_SHAPE, "zones": 1}, "fleet": {"vehicles": 4, "release_points_m": [[10, 0]]},
                      "mission": {"duration_s": 60}})
    tr = trace(sc.resolved(), 1, 0)
    x, y = np.asarray(tr["x"]), np.asarray(tr["y"])
    assert np.allclose(x[0], 10.0) and np.allclose(y[0], 0.0)  # every vehicle from the one point
    assert (y[-1] > 0).all()


@pytest.mark.parametrize("setting, path", [
    ('lane.polygon_m=[[0,0],[40,100],[40,0],[0,100]]', "lane.polygon_m"),      # self-intersecting
    ('lane.polygon_m=[[0,0],[10,0],[20,0]]', "lane.polygon_m"),                # degenerate
    ('lane.polygon_m=[[0,0],[0.5,0],[0.5,0.5]]', "lane.polygon_m"),            # too small
    ('fleet.release_points_m=[[0,0],[100,0]]', "fleet.release_points_m"),      # outside
    ('lane.approach_deg=90', "lane.approach_deg"),                             # without a GeoJSON
])
def test_bad_polygon_settings_exit_2_naming_the_field(setting, path):
    done = cli("validate", "surf-zone-l-shaped", "--set", setting)
    assert done.returncode == 2, done.stdout + done.stderr
    assert path in done.stderr and "Traceback" not in done.stderr


SLANTED = [[0, 0], [45.72, 8], [60, 384.048], [14, 384.048]]
NOTCHED = [[0, 0], [45.72, 0], [45.72, 384.048], [30, 384.048], [30, 200], [15, 200], [15, 384.048], [0, 384.048]]


def test_the_lawnmower_sweeps_polygon_lanes():
    # issue #27: the lawnmower in a slanted lane, a notched one (its notched zones swept from both
    # sides) and the bundled L, five zones each (the package clips the strips), one hour, fixed
    # seed, 150 replications: the fraction of threats identified is no lower than the
    # rectangle's by more than 3 standard errors of the difference, 3 sqrt(se_a^2 + se_b^2)
    # (the notched and L lanes are smaller, so they may do better), and above random search's
    # in the same lane by more than that.
    def fraction(sc):
        r = ss.run(sc.set("mission.duration_s", 3600), replications=150, seed=5)
        x = r.summary["identified"].to_numpy(float) / r.threats
        return x.mean(), x.std(ddof=1) / math.sqrt(len(x))

    base = ss.scenarios.load("surf-zone-thesis").set("search.policy", "lawnmower")
    rect, rect_se = fraction(base)
    lanes = {"slanted": base.set("lane", {"polygon_m": SLANTED, "zones": 5}),
             "notched": base.set("lane", {"polygon_m": NOTCHED, "zones": 5}),
             "L": ss.scenarios.load("surf-zone-l-shaped").set("search.policy", "lawnmower")}
    for name, sc in lanes.items():
        m, se = fraction(sc)
        assert m > rect - 3 * math.hypot(se, rect_se), (name, m, se, rect, rect_se)
        rm, rse = fraction(sc.set("search.policy", "random"))
        assert m > rm + 3 * math.hypot(se, rse), (name, m, rm)


def test_the_trace_plot_draws_the_polygon_outline():
    import matplotlib

    matplotlib.use("Agg")
    from swarmsearch.plots.lane import plot_trace

    sc = ss.Scenario({"lane": {"polygon_m": L_SHAPE, "zones": 3}, "fleet": {"vehicles": 4}, "mission": {"duration_s": 120}})
    ax = plot_trace(sc, 1, 0, every_s=10)
    drawn = [list(zip(*line.get_data())) for line in ax.get_lines()]
    outline = [tuple(map(float, p)) for p in L_SHAPE + L_SHAPE[:1]]
    assert any([tuple(map(float, p)) for p in d] == outline for d in drawn)


@pytest.mark.parametrize("value", [
    "not a list",
    [[0, 0], [1, "a"], [2, 2]],
    [[0, 0], [10, 0]],
    [[math.cos(k / 3000), math.sin(k / 3000)] for k in range(20000)],  # over 10 000 vertices
])
def test_hostile_polygons_are_problems_naming_the_field(value):
    found = ss.Scenario({"lane": {"polygon_m": value, "zones": 3}}).check()
    assert "lane.polygon_m" in [p["path"] for p in found]


@pytest.mark.parametrize("bearing", [37.0, 250.0])
def test_a_projected_lane_releases_from_both_ends_of_its_seaward_side(tmp_path, bearing):
    # issue #27: the projected seaward vertices lie millimetres off y = 0, so only one was "on
    # y = 0" and the whole fleet left from it; now the two ends of the seaward side
    path = _geojson_rectangle(tmp_path, bearing, 45.72, 384.048)
    sc = ss.Scenario({"lane": {"geojson": path.name, "approach_deg": bearing}, "mission": {"duration_s": 60}},
                     base_dir=tmp_path)
    t = trace(sc, seed=1, replication=0)
    start = {(round(float(x), 1), round(float(y), 1)) for x, y in zip(np.asarray(t["x"])[0], np.asarray(t["y"])[0])}
    assert start == {(0.0, 0.0), (45.7, 0.0)}
    # a release point written at the corner, a few millimetres off the projected edge, is accepted
    corners = sorted(sc.resolved().get("lane.polygon_m"), key=lambda p: (p[1], p[0]))[:2]
    assert max(abs(p[1]) for p in corners) > 0  # (the projection does put them off y = 0)
    assert sc.set("fleet.release_points_m", [[round(p[0], 2), 0.0] for p in corners]).check() == []


def test_a_slanted_seaward_edge_releases_from_both_its_ends():
    sc = ss.Scenario({"lane": {"polygon_m": [[0, 0], [60, 10], [60, 300], [0, 300]]}, "mission": {"duration_s": 60}})
    t = trace(sc, seed=1, replication=0)
    assert list(np.asarray(t["x"])[0][:2]) == [0.0, 60.0] and list(np.asarray(t["y"])[0][:2]) == [0.0, 10.0]


@pytest.mark.parametrize("zones", [1, 2, 4])
def test_given_zone_polygons_must_be_the_computed_ones_for_every_zone_count(zones):
    # issue #27: with lane.zones = 1 a 5 m triangle was searched inside a 50 x 100 m lane
    lane = [[0, 0], [50, 0], [50, 100], [0, 100]]
    tiny = [[[[0, 0], [5, 0], [0, 5]]]] * zones
    sc = ss.Scenario({"lane": {"polygon_m": lane, "zones": zones, "zone_polygons_m": tiny}})
    assert [p["path"] for p in sc.check()] == ["lane.zone_polygons_m"]
    with pytest.raises(ss.ScenarioError, match="zone_polygons_m"):
        ss.run(sc.set("mission.duration_s", 60), replications=1)
    # the computed ones (and with one zone the polygon itself) are accepted, and change nothing
    plain = ss.Scenario({"lane": {"polygon_m": lane, "zones": zones}, "mission": {"duration_s": 600}})
    for given in [area.zone_polygons(lane, zones)] + ([[[lane]]] if zones == 1 else []):
        same = plain.set("lane.zone_polygons_m", given)
        assert same.check() == []
        assert ss.run(same, replications=2, seed=3).stats() == ss.run(plain, replications=2, seed=3).stats()


def test_the_replay_draws_the_release_rings_where_the_fleet_is_released(tmp_path):
    # issue #27: the page drew its two rings at (0, 0) and (width, 0) whatever the lane
    from swarmsearch.replay.traces import load_trace, trace as replay_trace, write_trace

    sc = ss.Scenario({"lane": {"polygon_m": [[0, 0], [60, 10], [60, 300], [0, 300]]}, "mission": {"duration_s": 60}})
    data = replay_trace(sc, seed=1, replication=0)
    assert data["lane"]["release_m"] == [[0.0, 0.0], [60.0, 10.0]]
    assert load_trace(write_trace(data, tmp_path / "trace_0.npz"))["lane"]["release_m"] == [[0.0, 0.0], [60.0, 10.0]]
    assert "release_m" not in replay_trace(ss.Scenario({"mission": {"duration_s": 60}}), seed=1, replication=0)["lane"]
