"""Issue #28, the rest of part 1: a sampled atlas grid ([sample] in an atlas file) and Sobol
indices of a Saltelli design (``[sample] method = "saltelli"``) in Sweep.sensitivity, the study
report and the atlas report."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pandas as pd
import pytest

import swarmsearch as ss
from conftest import cli, stop_after
from swarmsearch.atlas import load_atlas, run_atlas
from swarmsearch.study import load_study
from swarmsearch.study.data import open_study
from swarmsearch.study.run import run_study
from swarmsearch.study.sensitivity import sensitivity
from swarmsearch.study.spec import Study

pytestmark = pytest.mark.skipif(importlib.util.find_spec("scipy") is None, reason="scipy is not installed")

ATLAS = """name = "sampled"
scenario = "surf-zone-thesis"
replications = 4
first_round = 2
seed = 3
[set]
"mission.duration_s" = 1800
"lane.length_ft" = 300
[sample]
method = "{method}"
points = {points}
[grid]
"lane.width_ft" = {{ low = 100, high = 300 }}
"fleet.vehicles" = {{ low = 10, high = 40 }}
[optimize]
"search.tbhc_s" = [5, 17]
"""

SALTELLI = """name = "saltelli"
scenario = "surf-zone-thesis"
replications = 2
seed = 5
[set]
"mission.duration_s" = 900
[sample]
method = "saltelli"
points = 16
[axes]
"fleet.vehicles" = { low = 5, high = 30 }
"sensor.obstacle_radius_m" = { low = 0.5, high = 2.0 }   # no obstacles in this lane: it changes nothing
"""


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


# -- a sampled atlas grid ------------------------------------------------------------------------
def test_sampled_atlas_points_are_the_sampled_designs_crossed_with_the_candidates(tmp_path):
    atlas = load_atlas(write(tmp_path / "a.toml", ATLAS.format(method="lhs", points=5)))
    assert atlas.check() == []
    study = Study({"scenario": "surf-zone-thesis", "seed": 3, "sample": {"method": "lhs", "points": 5},
                   "axes": {"lane.width_ft": {"low": 100, "high": 300}, "fleet.vehicles": {"low": 10, "high": 40}}})
    assert [p.params for p in atlas.points] == [c.params for c in study.cells]  # seeded by the atlas's seed
    assert len(atlas.points) == 5 and atlas.candidates == [{"search.tbhc_s": 5}, {"search.tbhc_s": 17}]
    for point in atlas.points:
        for k, candidate in enumerate(atlas.candidates):
            assert atlas.study.cells[atlas.cell(point.index, k)].params == {**point.params, **candidate}
    assert atlas.cost() == 5 * 2 * 4  # two candidates: both run to the end
    other = load_atlas(tmp_path / "a.toml", seed=4)
    assert [p.params for p in other.points] != [p.params for p in atlas.points] and other.hash != atlas.hash
    grid = load_atlas(write(tmp_path / "g.toml", 'scenario = "surf-zone-thesis"\n[grid]\n"fleet.vehicles" = [5, 9]\n'
                                                 '[optimize]\n"search.tbhc_s" = [5, 9]\n'))
    assert grid.design is None and len(grid.points) == 2  # a listed grid is the product, as before
    example = load_atlas(Path(__file__).resolve().parents[1] / "examples" / "atlas-sampled.toml")
    assert example.check() == [] and len(example.points) == 20 and example.cost() == 20_000


def test_sampled_atlas_runs_resumes_and_reports(tmp_path):
    path = write(tmp_path / "a.toml", ATLAS.format(method="lhs", points=5))
    out, whole = tmp_path / "out", tmp_path / "whole"
    with pytest.raises(KeyboardInterrupt):
        run_atlas(load_atlas(path), out, threads=1, on_chunk=stop_after(6))
    resumed = run_atlas(load_atlas(path), out, threads=1)
    assert resumed.chunks_before == 6
    fresh = run_atlas(load_atlas(path), whole, threads=2)
    assert [(r.params, r.best, r.value) for r in resumed.results] == [(r.params, r.best, r.value) for r in fresh.results]
    pd.testing.assert_frame_equal(pd.read_parquet(out / "atlas.parquet"), pd.read_parquet(whole / "atlas.parquet"))
    assert run_atlas(load_atlas(path), out, threads=1).chunks_computed == 0  # nothing left
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["content"]["design"]["method"] == "lhs" and manifest["cells"] == 10
    page = (out / "atlas.html").read_text()
    assert "lhs, 5 points over lane width [100 ft–300 ft] (whole numbers) × vehicles [10–40]" in page
    assert page.count("data:image/png;base64,") == 2 and "Sobol indices" not in page  # best TBHC, the objective
    frame = pd.read_parquet(out / "atlas.parquet")
    assert list(frame["fleet.vehicles"]) == [p.params["fleet.vehicles"] for p in load_atlas(path).points]
    proc = cli("atlas", str(path), "--out", str(out))  # the command resumes it and prints the table
    assert proc.returncode == 0, proc.stderr
    assert "lane width" in proc.stdout and "best TBHC" in proc.stdout


def test_saltelli_atlas_gives_sobol_indices_of_the_objective(tmp_path):
    path = write(tmp_path / "s.toml", ATLAS.format(method="saltelli", points=4).replace("replications = 4",
                                                                                       "replications = 2"))
    atlas = load_atlas(path)
    assert atlas.check() == [] and len(atlas.points) == 4 * (2 + 2)
    summary = run_atlas(atlas, tmp_path / "out", threads=2)
    values = [r.value for r in summary.results]
    assert len(set(values)) > 1
    page = (tmp_path / "out" / "atlas.html").read_text()
    assert "saltelli, 4 points (16 grid points: A, B and AB per key)" in page
    assert "<h2>Sobol indices</h2>" in page and page.count("data:image/png;base64,") == 3


def test_sampled_atlas_problems_are_named(tmp_path):
    def problems(text: str) -> str:
        return "\n".join(load_atlas(write(tmp_path / "x.toml", text)).check())

    head = 'scenario = "surf-zone-thesis"\nreplications = 4\nfirst_round = 2\n'
    listed = problems(head + '[sample]\npoints = 4\n[grid]\n"fleet.vehicles" = [5, 9]\n'
                             '"lane.width_ft" = { low = 100, high = 200 }\n[optimize]\n"search.tbhc_s" = [5, 9]\n')
    assert "grid fleet.vehicles = [5, 9]: a sampled atlas ([sample]) draws every grid key from a range" in listed
    sampled_choice = problems(head + '[sample]\npoints = 4\n[grid]\n"fleet.vehicles" = { low = 5, high = 9 }\n'
                                     '[optimize]\n"search.tbhc_s" = { low = 5, high = 9 }\n')
    assert "optimize search.tbhc_s: {low, high} is a range to sample, which only [grid] takes" in sampled_choice
    assert "optimize: expected at least one setting" not in sampled_choice
    no_grid = problems(head + '[sample]\npoints = 4\n[optimize]\n"search.tbhc_s" = [5, 9]\n')
    assert "sample: given, but [grid] is empty" in no_grid
    no_sample = problems(head + '[grid]\n"fleet.vehicles" = { low = 5, high = 9 }\n[optimize]\n"search.tbhc_s" = [5, 9]\n')
    assert no_sample.startswith("grid fleet.vehicles: a {low, high} range is sampled: add a [sample] table")
    bad = problems(head + '[sample]\nmethod = "saltelli"\npoints = 6\n[grid]\n"fleet.vehicles" = { low = 9, high = 5 }\n'
                          '[optimize]\n"search.tbhc_s" = [5, 9]\n')
    for expected in ("sample.points = 6: the saltelli design needs a power of 2", "grid fleet.vehicles: low = 9 is "
                     "not below high = 5"):
        assert expected in bad
    typo = problems(head + '[sample]\npoints = 4\n[grid]\n"fleet.vehicle" = { low = 5, high = 9 }\n'
                           '[optimize]\n"search.tbhc_s" = [5, 9]\n')
    assert "grid fleet.vehicle: fleet.vehicle is not a scenario setting" in typo and "did you mean fleet.vehicles" in typo
    assert "sample: expected a table" in problems(head + 'sample = 3\n[grid]\n"fleet.vehicles" = [5]\n'
                                                         '[optimize]\n"search.tbhc_s" = [5, 9]\n')


# -- Sobol indices ---------------------------------------------------------------------------------
def _synthetic(measure) -> tuple[pd.DataFrame, dict, list[str]]:
    """The cells of a Saltelli design of 64 rows over three axes, with ``measure(params)`` as their mean."""
    study = Study({"scenario": "surf-zone-thesis", "seed": 2, "sample": {"method": "saltelli", "points": 64},
                   "axes": {"sensor.target_radius_m": {"low": -1.0, "high": 1.0}, "sensor.pcc": {"low": -1.0, "high": 1.0},
                            "search.tbhc_s": {"low": 3, "high": 11}}})
    assert len(study.cells) == 64 * 5
    cells = pd.DataFrame([{"cell": c.index, "n": 4, **c.params, "mean_m": measure(c.params)} for c in study.cells])
    return cells, study.content()["design"], [a.path for a in study.axes]


def test_sobol_indices_of_known_functions():
    # A measure of one axis only: that axis has S1 = ST = 1, the others exactly 0 (their AB cells
    # are the A cells). Scrambled Sobol points at n = 64 estimate the 1s to about 0.01 (1.009 and
    # 0.998 here); 0.1 is the tolerance, and the reported 95% half-width must cover the truth.
    cells, design, paths = _synthetic(lambda p: p["sensor.target_radius_m"] ** 2)
    table = sensitivity(cells, paths, "m", sampled=True, design=design).set_index("axis")
    one = table.loc["sensor.target_radius_m"]
    for key in ("s1", "st"):
        assert abs(one[key] - 1.0) < 0.1 and abs(one[key] - 1.0) < one[f"{key}_ci95"]
    for path in ("sensor.pcc", "search.tbhc_s"):
        assert table.loc[path, "s1"] == 0.0 and table.loc[path, "st"] == 0.0
    # a pure interaction x1 * x2 over [-1, 1]^2: no first-order share (S1 = 0), all of it total (ST = 1)
    cells, design, paths = _synthetic(lambda p: p["sensor.target_radius_m"] * p["sensor.pcc"])
    table = sensitivity(cells, paths, "m", sampled=True, design=design).set_index("axis")
    for path in ("sensor.target_radius_m", "sensor.pcc"):
        assert abs(table.loc[path, "s1"]) < 0.1 and abs(table.loc[path, "st"] - 1.0) < 0.15
    assert table.loc["search.tbhc_s", "st"] == 0.0
    # an LHS design has no Sobol columns (the output keys appear only with the Saltelli design)
    assert "s1" not in sensitivity(cells, paths, "m", sampled=True, design={"method": "lhs", "points": 5}).columns
    missing = cells.copy()
    missing.loc[3, "n"] = 0
    missing.loc[3, "mean_m"] = float("nan")
    assert sensitivity(missing, paths, "m", sampled=True, design=design)["s1"].isna().all()  # a cell not run yet


def test_saltelli_study_sweep_and_report_show_sobol_indices(tmp_path):
    path = write(tmp_path / "s.toml", SALTELLI)
    study = load_study(path)
    assert study.check() == [] and len(study.cells) == 16 * 4
    out = tmp_path / "out"
    run_study(study, out, threads=2)
    data = open_study(out)
    assert data.design["method"] == "saltelli" and data.complete
    sw = ss.Sweep.load(out)
    table = sw.sensitivity("identified").set_index("axis")
    assert {"s1", "s1_ci95", "st", "st_ci95"} <= set(table.columns)
    # the obstacle sensor changes nothing without obstacles: exactly 0; the fleet size takes it all
    assert table.loc["sensor.obstacle_radius_m", "s1"] == 0.0 and table.loc["sensor.obstacle_radius_m", "st"] == 0.0
    assert table.loc["fleet.vehicles", "st"] > 0.5
    proc = cli("report", str(out), "--measure", "identified")
    assert proc.returncode == 0, proc.stderr
    page = (out / "report.html").read_text()
    assert "Sobol indices of the Saltelli design (16 rows of A and B" in page and '<th class="num">ST</th>' in page
    assert "saltelli, 16 points" in page
