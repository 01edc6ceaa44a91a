"""Coverage and residual-risk maps (issue #16): a hand-computed sweep, the run's results
unchanged, independence of threads and chunking, the files and JSON keys, bad options."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

import swarmsearch as ss
from conftest import SHORT, SHORT_MISSION_S, cli
from swarmsearch.coverage import COLUMNS, CoverageArgumentError

SHORT_SCENARIO = ss.scenarios.load("surf-zone-thesis").with_overrides([f"mission.duration_s={SHORT_MISSION_S}"])
UNIFORM = SHORT_SCENARIO.with_overrides(['targets.layout="uniform"'])

# One vehicle, one zone: a 0.5 m transit sub-step into the zone at (0, 0.5), then dispersal at
# 45 deg and 1 m/s for the rest of the 10 s mission (no target, no turn, no edge).
STRAIGHT = {
    "lane": {"width_m": 20.0, "length_m": 20.0, "zones": 1},
    "fleet": {"vehicles": 1, "transit_speed_mps": 1.0, "search_speed_mps": 1.0},
    "search": {"dispersal_s": 1000, "dispersal_heading_deg": [45.0, 45.0], "tbhc_s": 1000},
    "sensor": {"target_radius_m": 0.6},
    "targets": {"count": 0},
    "mission": {"duration_s": 10},
}


def test_a_straight_run_sweeps_the_hand_computed_cells():
    # The path y = x + 0.5, 9 m long from (0, 0.5): the 1 m cell centres within 0.6 m of it are
    # the diagonals j = i (i = 0..6) and j = i + 1 (i = 0..5), 0.354 m off the line; by t = 5 s
    # the vehicle has swept (0.5, 0.5), (1.5, 1.5), (2.5, 2.5), (0.5, 1.5), (1.5, 2.5), (2.5, 3.5)
    # (the derivation is in crates/swarmsearch-core/tests/coverage.rs). Every replication is
    # the same run, so each fraction is 0 or 1.
    result = ss.run(STRAIGHT, replications=3, seed=1, coverage=1.0, coverage_times=[5 / 60, 10 / 60])
    frame = result.coverage()
    assert list(frame.columns) == list(COLUMNS)
    assert len(frame) == 2 * 400 and set(frame["p_swept"]) == {0.0, 1.0}

    def swept(t_min: float) -> set[tuple[float, float]]:
        rows = frame[np.isclose(frame["time_min"], t_min) & (frame["p_swept"] == 1.0)]
        return set(zip(rows["x_m"], rows["y_m"]))

    assert swept(5 / 60) == {(0.5, 0.5), (1.5, 1.5), (2.5, 2.5), (0.5, 1.5), (1.5, 2.5), (2.5, 3.5)}
    assert swept(10 / 60) == {(i + 0.5, i + 0.5) for i in range(7)} | {(i + 0.5, i + 1.5) for i in range(6)}
    out = result.to_json_dict()
    assert out["mean_swept_pct"] == pytest.approx(100 * 13 / 400)
    assert out["swept_pct_by_minute"] == [0.0, pytest.approx(100 * 13 / 400)]  # minute 0, then the end carried
    assert frame["p_identified"].isna().all() and frame["residual"].isna().all()  # not uniform targets


def test_coverage_changes_no_result_and_ignores_threads_and_chunking():
    plain = ss.run(UNIFORM, replications=12, seed=4)
    a = ss.run(UNIFORM, replications=12, seed=4, coverage=3.0, threads=1, chunk=5)
    b = ss.run(UNIFORM, replications=12, seed=4, coverage=3.0, threads=2, chunk=12)
    pd.testing.assert_frame_equal(plain.summary, a.summary)
    pd.testing.assert_frame_equal(plain.targets, a.targets)
    pd.testing.assert_frame_equal(a.coverage(), b.coverage())
    np.testing.assert_array_equal(a.coverage_maps.swept_curves, b.coverage_maps.swept_curves)


def test_cells_lie_in_the_lane_and_the_fractions_are_consistent():
    result = ss.run(UNIFORM, replications=10, seed=2, coverage=2.5, coverage_times=[10, 30])
    frame = result.coverage()
    lane = result.scenario.get("lane")
    assert frame["x_m"].between(0, lane["width_m"]).all() and frame["y_m"].between(0, lane["length_m"]).all()
    assert frame["p_swept"].between(0, 1).all()
    by_time = {t: g.reset_index(drop=True) for t, g in frame.groupby("time_min")}
    early, late = by_time[10.0], by_time[30.0]
    assert (early["p_swept"] <= late["p_swept"]).all()  # swept stays swept
    # the pooled identified fraction over all cells is exactly the run's identified fraction:
    # every uniform threat falls in one counted cell of the rectangle
    maps = result.coverage_maps
    found = np.nansum(maps.p_identified[-1] * maps.threats)
    assert maps.threats.sum() == 10 * result.threats
    assert found == pytest.approx(result.summary["identified"].sum())
    # swept percent by minute: per replication never falls; its end is mean_swept_pct
    assert (np.diff(maps.swept_pct(), axis=1) >= 0).all()
    assert result.to_json_dict()["mean_swept_pct"] == pytest.approx(maps.swept_pct()[:, -1].mean())


def test_residual_is_density_times_area_times_the_threats_left():
    result = ss.run(UNIFORM, replications=6, seed=3, coverage=5.0, coverage_times=[30])
    lane = result.scenario.get("lane")
    own = result.threats / (lane["width_m"] * lane["length_m"])
    frame = result.coverage()
    full = frame[(frame["x_m"] < 40) & (frame["y_m"] < 380)]  # whole 5 m cells (not clipped by the edge)
    np.testing.assert_allclose(full["residual"], own * 25.0 * (1 - full["p_identified"]))
    doubled = result.coverage(density=2 * own)
    np.testing.assert_allclose(doubled["residual"], 2 * frame["residual"])
    # a clipped cell counts only its part inside: the last column is 45.72 - 45 = 0.72 m wide
    edge = frame[(frame["x_m"] > 45) & (frame["y_m"] < 380)]
    np.testing.assert_allclose(edge["residual"], own * 0.72 * 5.0 * (1 - edge["p_identified"]))
    with pytest.raises(CoverageArgumentError, match="threat density"):
        result.coverage(density=-1)


def test_run_out_and_json_write_the_maps(tmp_path):
    out = tmp_path / "run"
    done = cli("run", "-n", "6", "--seed", "2", *SHORT, "--set", 'targets.layout="uniform"', "--coverage", "4",
               "--coverage-times", "10,30", "--threat-density", "0.01", "--out", str(out), "--json", "--no-progress")
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert {"mean_swept_pct", "ci95_swept_pct", "swept_pct_by_minute", "coverage_cell_m"} <= set(summary)
    assert len(summary["swept_pct_by_minute"]) == SHORT_MISSION_S // 60 + 1
    assert summary["swept_pct_by_minute"][-1] == pytest.approx(summary["mean_swept_pct"])
    schema = pq.read_schema(out / "coverage.parquet")
    assert schema.names == list(COLUMNS)
    assert all(str(schema.field(n).type) == "double" for n in COLUMNS)
    frame = pd.read_parquet(out / "coverage.parquet")
    assert sorted(frame["time_min"].unique()) == [10.0, 30.0]
    assert (out / "coverage.png").stat().st_size > 0
    swept = pd.read_parquet(out / "swept.parquet")
    assert list(swept.columns) == ["replication", "minute", "swept"]
    record = json.loads((out / "run.json").read_text())
    assert record["coverage"]["cell_m"] == 4.0 and record["coverage"]["threat_density_per_m2"] == 0.01
    back = ss.Result.load(out)
    pd.testing.assert_frame_equal(back.coverage(), frame)
    assert back.to_json_dict()["mean_swept_pct"] == pytest.approx(summary["mean_swept_pct"])


def test_no_coverage_by_default():
    result = ss.run(SHORT_SCENARIO, replications=2)
    assert result.coverage_maps is None and "mean_swept_pct" not in result.to_json_dict()
    with pytest.raises(ValueError, match="no coverage maps"):
        result.coverage()


@pytest.mark.parametrize("args, message", [
    (["--coverage", "0"], "coverage: expected a cell size"),
    (["--coverage", "nan"], "coverage: expected a cell size"),
    (["--coverage", "0.001"], "more than 1,000,000"),
    (["--coverage", "5", "--coverage-times", "31"], "coverage times: 31.0 min is after the mission's end"),
    (["--coverage", "5", "--coverage-times", "10,x"], "--coverage-times"),
    (["--coverage", "5", "--coverage-times", "0"], "coverage times: expected minutes > 0"),
    (["--coverage", "5", "--threat-density", "-2"], "threat density"),
    (["--coverage", "0.15", "--coverage-times", ",".join(str(t) for t in range(1, 31))], "map values"),
    (["--coverage-times", "10"], "need coverage=CELL_M"),
])
def test_bad_coverage_options_exit_2_naming_the_option(args, message):
    done = cli("run", "-n", "2", *SHORT, *args, "--no-progress")
    assert done.returncode == 2 and message in done.stderr, done.stderr
    assert "Traceback" not in done.stderr


def test_a_land_scenario_has_no_coverage_maps():
    done = cli("run", "land-puca-thesis", "-n", "2", "--coverage", "3", "--no-progress")
    assert done.returncode == 2 and "a land-puca scenario has no coverage maps" in done.stderr, done.stderr


def test_the_memory_bound_counts_the_swept_curves():
    from swarmsearch.limits import result_problem

    resolved = ss.scenarios.load("surf-zone-thesis").resolved().to_dict()
    assert result_problem(resolved, 1_500_000) is None  # fits without coverage ...
    assert "GiB" in result_problem(resolved, 1_500_000, coverage=True)  # ... not with its curves too


def test_in_a_polygon_lane_only_the_cells_inside_it_are_counted():
    """The L-shaped lane (issue #16): the maps hold exactly the grid cells whose centre lies in
    the polygon, so no cell outside it is ever swept, and some inside are."""
    import shapely

    from swarmsearch.plots.coverage import lane_outline

    result = ss.run("surf-zone-l-shaped", replications=6, seed=4, coverage=2.0, coverage_times=[60])
    frame = result.coverage()
    outline = lane_outline(result.scenario)
    assert outline.area < result.scenario.get("lane.width_m") * result.scenario.get("lane.length_m") * 0.9
    minx, miny, maxx, maxy = outline.bounds
    def centres(top):  # of 2 m cells from 0, the last one cut at the lane's edge
        low = np.arange(np.ceil(top / 2.0)) * 2.0
        return (low + np.minimum(low + 2.0, top)) / 2.0

    xs, ys = np.meshgrid(centres(maxx), centres(maxy))
    inside = shapely.intersects_xy(outline, xs.ravel(), ys.ravel())
    want = set(zip(xs.ravel()[inside].round(6), ys.ravel()[inside].round(6)))
    for _, cells in frame.groupby("time_min"):
        assert set(zip(cells["x_m"].round(6), cells["y_m"].round(6))) == want
    assert (frame["p_swept"] > 0).any()
