"""Designs beyond full factorials (issue #28 part 1): sampled designs ([sample], {low, high} axes),
replications by precision (replications = "auto", [precision]) and the sensitivity section."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import swarmsearch as ss
from conftest import cli, stop_after
from swarmsearch.atlas import load_atlas
from swarmsearch.study import StudyError, load_study
from swarmsearch.study.data import StudyStoreError, open_study
from swarmsearch.study.report import write_report
from swarmsearch.study.run import run_study
from swarmsearch.study.sensitivity import sensitivity
from swarmsearch.study.spec import Study

# sampled designs need scipy (a dependency in pyproject.toml); the rest does not
needs_scipy = pytest.mark.skipif(importlib.util.find_spec("scipy") is None, reason="scipy is not installed")

LHS = """name = "lhs"
scenario = "surf-zone-thesis"
replications = {reps}
seed = 7
[set]
"mission.duration_s" = 900
[sample]
method = "lhs"
points = 20
[axes]
"fleet.vehicles" = {{ low = 10, high = 40 }}
"search.tbhc_s" = {{ low = 3, high = 11 }}
"sensor.target_radius_m" = {{ low = 0.3, high = 0.9 }}
"""

AUTO = """name = "auto"
scenario = "surf-zone-thesis"
replications = "auto"
seed = 3
[set]
"mission.duration_s" = 900
[precision]
measure = "identified"
half_width = {width}
chunk = 8
max = 64
[axes]
"fleet.vehicles" = [5, 20]
"""


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def values(out: Path) -> pd.DataFrame:
    return open_study(out).replication_rows


# -- sampled designs -----------------------------------------------------------------------------
@needs_scipy
def test_lhs_points_are_stratified_seeded_and_rounded(tmp_path):
    study = load_study(write(tmp_path / "lhs.toml", LHS.format(reps=1)))
    assert study.check() == []
    assert len(study.cells) == 20 and study.group_by == []
    radius = [c.params["sensor.target_radius_m"] for c in study.cells]
    # a Latin hypercube: one point in each twentieth of the float axis
    assert sorted(int((r - 0.3) / 0.6 * 20) for r in radius) == list(range(20))
    for cell in study.cells:
        assert type(cell.params["fleet.vehicles"]) is int and 10 <= cell.params["fleet.vehicles"] <= 40
        assert type(cell.params["search.tbhc_s"]) is int and 3 <= cell.params["search.tbhc_s"] <= 11
        assert cell.scenario.get("fleet.vehicles") == cell.params["fleet.vehicles"]
    again = load_study(write(tmp_path / "again.toml", LHS.format(reps=1)))
    assert [c.params for c in again.cells] == [c.params for c in study.cells] and again.hash == study.hash
    other = load_study(tmp_path / "lhs.toml", seed=8)
    assert [c.params for c in other.cells] != [c.params for c in study.cells]
    sobol = load_study(write(tmp_path / "sobol.toml", LHS.format(reps=1).replace('"lhs"', '"sobol"')))
    assert sobol.hash != study.hash and len(sobol.cells) == 20


@needs_scipy
def test_sampled_study_runs_resumes_tops_up_and_reports(tmp_path):
    path = write(tmp_path / "lhs.toml", LHS.format(reps=1))
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        run_study(load_study(path), out, threads=1, on_chunk=stop_after(7))
    summary = run_study(load_study(path), out, threads=1)
    assert summary.chunks_before == 7 and summary.complete
    write(path, LHS.format(reps=2))
    summary = run_study(load_study(path), out, threads=1)
    assert summary.extra["topped_up_from"] == 1 and summary.chunks_computed == 20 and summary.complete
    whole = tmp_path / "whole"
    run_study(load_study(path), whole, threads=2)
    pd.testing.assert_frame_equal(values(out), values(whole))
    data = open_study(out)
    assert list(data.done) == [2] * 20 and data.design["method"] == "lhs"
    result = run_study(load_study(path), out)  # nothing left to do
    assert result.chunks_computed == 0
    # a cell is exactly ss.run of its scenario
    cell = load_study(path).cells[3]
    alone = ss.run(cell.scenario, 2, seed=7, threads=1)
    assert alone.summary["identified"].tolist() == data.result(3).summary["identified"].tolist()
    proc = cli("report", str(out), "--measure", "identified")
    assert proc.returncode == 0, proc.stderr
    page = (out / "report.html").read_text()
    assert "sampled design" in page and "lhs, 20 points" in page
    assert "Tornado plot" in page and "Sensitivity of identified" in page and "SRC" in page
    with pytest.raises(StudyStoreError, match="--measure: no measure 'nope'"):
        write_report([out], None, "md", measure="nope")


@needs_scipy
def test_sampled_sweep_is_the_sampled_study(tmp_path):
    path = write(tmp_path / "lhs.toml", LHS.format(reps=2))
    run_study(load_study(path), tmp_path / "out", threads=1)
    sw = ss.sweep(ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", 900),
                  {"fleet.vehicles": {"low": 10, "high": 40}, "search.tbhc_s": {"low": 3, "high": 11},
                   "sensor.target_radius_m": {"low": 0.3, "high": 0.9}},
                  replications=2, seed=7, sample={"method": "lhs", "points": 20}, progress=False)
    pd.testing.assert_frame_equal(sw.data.replication_rows, values(tmp_path / "out"))
    table = sw.sensitivity("identified")
    assert set(table["axis"]) == {"fleet.vehicles", "search.tbhc_s", "sensor.target_radius_m"}
    assert table["effect"].is_monotonic_decreasing and table["src"].notna().all()


@needs_scipy
def test_design_and_axis_problems_are_named(tmp_path):
    base = {"scenario": "surf-zone-thesis"}
    typo = Study({**base, "axes": {"fleet.vehicle": [20, 40]}}).check()
    assert typo == ["axis fleet.vehicle: fleet.vehicle is not a scenario setting (unknown key); "
                    "did you mean fleet.vehicles?"]
    sampled_typo = Study({**base, "sample": {"points": 4}, "axes": {"search.tbhc": {"low": 1, "high": 4}}}).check()
    assert any("did you mean search.tbhc_s" in p for p in sampled_typo)
    atlas = tmp_path / "atlas.toml"
    atlas.write_text('scenario = "surf-zone-thesis"\nreplications = 4\nfirst_round = 2\n[grid]\n'
                     '"fleet.vehicle" = [10, 20]\n[optimize]\n"search.tbhc_s" = [5, 9]\n')
    assert any("did you mean fleet.vehicles?" in p for p in load_atlas(atlas).check())
    no_sample = Study({**base, "axes": {"fleet.vehicles": {"low": 2, "high": 5}}}).check()
    assert "add a [sample] table" in no_sample[0]
    bad = Study({**base, "sample": {"method": "grid", "points": 1, "extra": 1},
                 "axes": {"fleet.vehicles": {"low": 5, "high": 2}, "search.tbhc_s": [1, 2]}}).check()
    text = "\n".join(bad)
    for expected in ("sample.extra: unknown key", "sample.method = grid", "sample.points = 1",
                     "low = 5 is not below high = 2", "axis search.tbhc_s: a sampled design"):
        assert expected in text


# -- replications by precision ---------------------------------------------------------------------
def test_auto_reaches_its_half_width_reproducibly_across_threads(tmp_path):
    path = write(tmp_path / "auto.toml", AUTO.format(width=1.0))
    run_study(load_study(path), tmp_path / "a", threads=1)
    run_study(load_study(path), tmp_path / "b", threads=2)
    a, b = open_study(tmp_path / "a"), open_study(tmp_path / "b")
    pd.testing.assert_frame_equal(a.replication_rows, b.replication_rows)
    stats = a.cell_stats()
    assert a.complete and (stats["ci95_identified"] <= 1.0).all()
    assert all(n % 8 == 0 for n in stats["n"]) and stats["n"].nunique() == 2  # cells stop apart
    for cell, n in zip(stats["cell"], stats["n"]):  # the first whole chunk that meets it
        rows = a.replication_rows[a.replication_rows["cell"] == cell]["identified"].to_numpy(np.float64)
        earlier = [1.96 * rows[:k].std(ddof=1) / math.sqrt(k) for k in range(8, int(n), 8)]
        assert all(w > 1.0 for w in earlier)
    text = write_report([tmp_path / "a"], None, "md")
    assert "Replications by precision" in text and text.count("| yes |") == 2


def test_auto_resumes_and_tops_up_along_the_same_sequence(tmp_path):
    loose = write(tmp_path / "loose.toml", AUTO.format(width=2.0))
    tight = write(tmp_path / "tight.toml", AUTO.format(width=1.0))
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        run_study(load_study(tight), out, threads=1, on_chunk=stop_after(3))
    assert not open_study(out).complete
    assert "some cells have not met the precision rule" in write_report([out], None, "md")
    run_study(load_study(tight), out, threads=1)
    run_study(load_study(tight), tmp_path / "fresh", threads=1)
    pd.testing.assert_frame_equal(values(out), values(tmp_path / "fresh"))
    topped = tmp_path / "topped"
    run_study(load_study(loose), topped, threads=1)
    before = len(values(topped))
    run_study(load_study(tight), topped, threads=1)  # a tighter target continues the sequence
    assert len(values(topped)) > before
    pd.testing.assert_frame_equal(values(topped), values(tmp_path / "fresh"))
    with pytest.raises(StudyError, match="--chunk"):
        run_study(load_study(tight), tmp_path / "x", chunk=4)


def test_auto_sweep_and_run_match_the_study(tmp_path):
    path = write(tmp_path / "auto.toml", AUTO.format(width=1.0))
    run_study(load_study(path), tmp_path / "a", threads=1)
    scenario = ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", 900)
    rule = {"measure": "identified", "half_width": 1.0, "chunk": 8, "max": 64}
    sw = ss.sweep(scenario, {"fleet.vehicles": [5, 20]}, replications="auto", precision=rule, seed=3,
                  progress=False, threads=2)
    pd.testing.assert_frame_equal(sw.data.replication_rows, values(tmp_path / "a"))
    data = open_study(tmp_path / "a")
    one = ss.run(scenario.set("fleet.vehicles", 20), "auto", precision=rule, seed=3, threads=1)
    assert one.replications == int(data.done[1])
    assert one.provenance["precision"]["half_width_reached"] <= 1.0
    plain = ss.run(scenario.set("fleet.vehicles", 20), one.replications, seed=3, threads=1)
    assert one.summary.equals(plain.summary)
    assert one.stats()["identified"]["ci95"] == one.provenance["precision"]["half_width_reached"]
    with pytest.raises(ValueError, match="precision.measure"):
        ss.run(scenario, "auto", precision={"measure": "speed", "half_width": 1})


def test_precision_problems_are_named():
    base = {"scenario": "surf-zone-thesis", "axes": {"fleet.vehicles": [5]}}
    text = "\n".join(Study({**base, "replications": "auto",
                            "precision": {"measure": "t95", "half_width": 0, "max": 1, "bad": 2}}).check())
    for expected in ("precision.bad: unknown key", "precision.measure = 't95'", "precision.half_width = 0",
                     "precision.max = 1"):
        assert expected in text
    assert "precision: given, but replications" in Study({**base, "replications": 5,
                                                          "precision": {"half_width": 1}}).check()[0]
    assert "half_width: missing" in Study({**base, "replications": "auto"}).check()[0]


def test_fixed_studies_keep_their_hash():
    plain = Study({"scenario": "surf-zone-thesis", "replications": 5, "axes": {"fleet.vehicles": [5, 6]}})
    assert "design" not in plain.content() and "precision" not in plain.content()
    auto = Study({"scenario": "surf-zone-thesis", "replications": "auto", "precision": {"half_width": 1},
                  "axes": {"fleet.vehicles": [5, 6]}})
    assert auto.hash == plain.hash  # the rule says how many replications, as a count does
    fixed = Study(auto.data, replications=5)  # -n N runs a study by precision at N
    assert fixed.check() == [] and fixed.precision is None and fixed.replications == 5


# -- sensitivity -----------------------------------------------------------------------------------
def test_sensitivity_main_effects_and_src():
    grid = [(a, b) for a in (1, 2, 3) for b in (10, 20)]
    cells = pd.DataFrame({"cell": range(6), "n": 5, "a": [a for a, _ in grid], "b": [b for _, b in grid]})
    cells["mean_m"] = 2.0 * cells["a"] + 0.1 * cells["b"]
    table = sensitivity(cells, ["a", "b"], "m")
    first = table.iloc[0]
    assert first["axis"] == "a" and first["low"] == pytest.approx(3.5) and first["high"] == pytest.approx(7.5)
    assert first["at_low"] == "1" and first["at_high"] == "3" and first["effect"] == pytest.approx(4.0)
    assert table.iloc[1]["effect"] == pytest.approx(1.0)
    # a linear response: SRC = coefficient x sd(x) / sd(y), R² = 1
    sd_y = cells["mean_m"].std(ddof=0)
    assert first["src"] == pytest.approx(2.0 * cells["a"].std(ddof=0) / sd_y)
    assert table["r2"].iloc[0] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="no measure 'zz'"):
        sensitivity(cells, ["a"], "zz")


def test_land_sweep_by_precision_censors_t95_at_the_mission():
    scenario = ss.scenarios.load("land-puca-thesis")
    rule = {"measure": "t95_min", "half_width": 20.0, "chunk": 4, "max": 12}
    sw = ss.sweep(scenario, {"fleet.vehicles": [2, 6]}, replications="auto", precision=rule, progress=False)
    cells = sw.cells
    assert sw.complete and ((cells["ci95_t95_min"] <= 20.0) | (cells["n"] == 12)).all()
    assert (cells["ci95_t95_min"] > 20.0).any()  # a cell that stopped at max, short of its target
    assert sw.table["t95_min"].isna().any()  # replications that never cleared 95%: counted at the mission's end
    censored = sw.table["t95_min"].fillna(scenario.resolved().get("mission.duration_s") / 60.0)
    for cell, n in zip(cells["cell"], cells["n"]):
        mine = censored[sw.table["cell"] == cell].to_numpy(np.float64)
        assert len(mine) == n and cells.loc[cells["cell"] == cell, "mean_t95_min"].item() == pytest.approx(mine.mean())
