"""Land (kind = "land-puca") studies: every cell equals ss.run; bit-identical results whatever the
chunking, thread count, resume points or Dask; the land tables and report; clear refusals."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

import swarmsearch as ss
from conftest import TESTS, cli, kill_study_midway, stop_after
from swarmsearch.study.optimize import smallest_fleet
from swarmsearch.study.report import write_report
from swarmsearch.study import load_study
from swarmsearch.study.run import run_study
from swarmsearch.stats import goal
from swarmsearch.study.data import open_study
from test_report import parse

LAND = TESTS / "studies" / "land-small.toml"
SMALL = TESTS / "studies" / "small.toml"
CELLS, REPS = 8, 10


def land_frames_equal(a, b) -> None:
    pd.testing.assert_frame_equal(a.replication_rows, b.replication_rows)
    pd.testing.assert_frame_equal(a.curves, b.curves)
    pd.testing.assert_frame_equal(a.target_rows, b.target_rows)
    pd.testing.assert_frame_equal(a.cell_stats(), b.cell_stats())


@pytest.fixture(scope="module")
def land_local(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("land") / "local"
    run_study(load_study(LAND), out, chunk=3, threads=1)
    return out


def test_land_study_is_land_and_every_cell_equals_swarmsearch_run(land_local):
    study = load_study(LAND)
    assert study.kind == "land-puca" and len(study.cells) == CELLS
    data = open_study(land_local)
    assert data.kind == "land-puca" and data.manifest["scenario_kind"] == "land-puca"
    assert data.complete and len(data.replication_rows) == CELLS * REPS
    assert len(data.target_rows) == CELLS * REPS * 20  # 20 targets, drawn anew every replication
    assert not (land_local / "data" / "obstacles").exists()
    for cell in study.cells:
        direct = ss.run(cell.scenario, replications=study.replications, seed=study.seed)
        got = data.result(cell.index)
        assert type(got) is type(direct)
        pd.testing.assert_frame_equal(got.summary, direct.summary)
        pd.testing.assert_frame_equal(got.curves, direct.curves)
        pd.testing.assert_frame_equal(got.targets, direct.targets)
        assert got.stats() == direct.stats()
        assert got.target_stats() == direct.target_stats()
        row = data.cell_stats().iloc[cell.index]
        s = direct.stats()
        assert row["mean_end_min"] == pytest.approx(s["end_min"]["mean"])
        assert row["ci95_cleared"] == pytest.approx(s["cleared"]["ci95"])
        assert row["p_all_cleared"] == s["p_all_cleared"]
        assert row["pct_minute"] == 50
        assert row["mean_pct_50"] == pytest.approx(direct.cleared_pct_at(50)[0])
        # time to 95% cleared: the first minute with >= 19 of 20 at the pile, else the mission's 60 min
        curves = direct._curves
        hit = curves >= goal(20)
        t95 = np.where(hit.any(axis=1), hit.argmax(axis=1), 60.0)
        assert row["mean_t95_min"] == pytest.approx(t95.mean())
        assert row["p_95_cleared"] == pytest.approx(hit.any(axis=1).mean())
    assert len(pq.read_table(land_local / "cells.parquet")) == CELLS


def test_land_results_do_not_depend_on_chunking_threads_or_resume_points(land_local, tmp_path):
    run_study(load_study(LAND), tmp_path / "big", chunk=10, threads=2)
    land_frames_equal(open_study(land_local), open_study(tmp_path / "big"))

    out = tmp_path / "resumed"
    with pytest.raises(KeyboardInterrupt):
        run_study(load_study(LAND), out, chunk=4, threads=2, on_chunk=stop_after(5))
    part = open_study(out)
    assert not part.complete and int(part.done.sum()) == 4 + 4 + 2 + 4 + 4
    summary = run_study(load_study(LAND), out, chunk=7, threads=1)  # resume with other chunks
    assert summary.chunks_before == 5 and summary.complete
    rows = pd.concat([pq.read_table(p).to_pandas() for p in sorted((out / "data" / "replications").glob("c*.parquet"))])
    assert (rows.groupby(["cell", "replication"]).size() == 1).all() and len(rows) == CELLS * REPS
    land_frames_equal(open_study(land_local), open_study(out))


def test_land_dask_equals_local(land_local, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        summary = run_study(load_study(LAND), tmp_path / "dask", dask=client, chunk=6)
    assert summary.mode == "dask" and summary.complete
    land_frames_equal(open_study(land_local), open_study(tmp_path / "dask"))


def test_land_study_command_and_report(land_local, tmp_path):
    out = tmp_path / "cli"
    done = cli("study", str(LAND), "--out", str(out), "--no-progress")
    assert done.returncode == 0, done.stderr
    assert "% at 50" in done.stdout and "cleared" in done.stdout and "Traceback" not in done.stderr
    land_frames_equal(open_study(land_local), open_study(out))

    done = cli("report", str(out), "-o", str(out / "report.html"))
    assert done.returncode == 0, done.stderr
    page = parse((out / "report.html").read_text(encoding="utf-8"))
    assert page.external == []
    assert [t["caption"] for t in page.tables] == [
        "Table 1.1. Summary of target clearance results: 3 vehicles",
        "Table 1.2. Summary of target clearance results: 5 vehicles",
    ]
    stats = open_study(out).cell_stats()
    for k, table in enumerate(page.tables):
        assert table["header"] == [
            "avoidance", "boundary", "mean time to clear all (min) ± 95% CI",
            "mean targets cleared (of 20) ± 95% CI", "% cleared at 50 min ± 95% CI",
            "mean time to 95% cleared (min) ± 95% CI", "P(all cleared)", "replications",
        ]
        assert [r[:2] for r in table["rows"]] == [["state-based", "reflect"], ["state-based", "state-based"],
                                                  ["behavior-based", "reflect"], ["behavior-based", "state-based"]]
        for row, (_, cell) in zip(table["rows"], stats[stats["fleet.vehicles"] == (3, 5)[k]].iterrows()):
            assert row[2] == f"{cell['mean_end_min']:.2f} ± {cell['ci95_end_min']:.2f}"
            assert row[3] == f"{cell['mean_cleared']:.2f} ± {cell['ci95_cleared']:.2f}"
            assert row[4] == f"{cell['mean_pct_50']:.1f} ± {cell['ci95_pct_50']:.1f}"
            mark = "≥ " if cell["t95_censored_frac"] > 0 else ""  # censored: a lower bound
            assert row[5] == f"{mark}{cell['mean_t95_min']:.2f} ± {cell['ci95_t95_min']:.2f}"
            assert row[6] == f"{cell['p_all_cleared']:.3f}" and row[7] == str(REPS)
    assert len(page.images) == 3  # a clearance panel per fleet size and the summary
    assert page.captions[0].startswith("Figure 1.1. 3 vehicles: clearance rate comparison")
    assert "Summary of clearance rates" in page.captions[2]
    md = write_report([out], fmt="md")
    assert "| avoidance | boundary | mean time to clear all (min) ± 95% CI |" in md
    # a lane and a land study in one report
    lane = tmp_path / "lane"
    run_study(load_study(SMALL, replications=2), lane)
    both = parse(write_report([lane, out]))
    assert [t["caption"].split(".")[0] for t in both.tables] == ["Table 1", "Table 1", "Table 2", "Table 2"]
    assert "mean threats identified (of 57)" in " ".join(both.tables[0]["header"])
    assert "mean targets cleared (of 20) ± 95% CI" in both.tables[2]["header"]


def test_lane_folders_without_a_recorded_kind_read_as_lane(tmp_path):
    out = tmp_path / "lane"
    run_study(load_study(SMALL, replications=2), out)
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["scenario_kind"] == "lane"
    del manifest["scenario_kind"]  # as written before land studies
    (out / "manifest.json").write_text(json.dumps(manifest))
    data = open_study(out)
    assert data.kind == "lane" and data.complete and "mean_identified" in data.cell_stats().columns
    assert run_study(load_study(SMALL, replications=2), out).chunks_computed == 0  # resumable as before
    assert json.loads((out / "manifest.json").read_text())["scenario_kind"] == "lane"  # recorded on resume


def test_kind_cannot_be_an_axis(tmp_path):
    study = tmp_path / "k.toml"
    study.write_text('scenario = "land-puca-thesis"\nreplications = 2\n[axes]\nkind = ["land-puca", "lane"]\n')
    done = cli("study", str(study), "--out", str(tmp_path / "o"))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "axis kind: a study's cells all share the base scenario's kind" in done.stderr


def test_land_axis_problems_are_listed(tmp_path):
    study = tmp_path / "bad.toml"
    study.write_text('scenario = "land-puca-thesis"\nreplications = 2\n[axes]\n'
                     '"avoidance.policy" = ["state-based", "sideways"]\n"search.tbhc_s" = [2, 9]\n'
                     '"lane.zones" = [1, 2]\n')
    done = cli("study", str(study), "--out", str(tmp_path / "o"))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "avoidance.policy" in done.stderr and "sideways" in done.stderr
    assert "axis lane.zones" in done.stderr
    assert not (tmp_path / "o").exists()


def test_bundled_land_study_is_the_thesis_comparison():
    study = load_study("thesis-land").validate()
    assert study.kind == "land-puca" and study.base is not None and study.base.name == "land-puca-thesis"
    assert [(a.path, list(a.values)) for a in study.axes] == [
        ("targets.count", [10, 15, 20, 25, 30, 40]),
        ("search.turn_range_deg", [90, 120]),
        ("boundary.policy", ["reflect", "state-based"]),
    ]
    assert len(study.cells) == 24 and study.group_by == ["targets.count"]
    assert study.cells[0].scenario.resolved().get("mission.duration_s") == 14400  # 4-h runs, cleared counted at 180 min (docs/land.md)


def test_optimize_refuses_land_scenarios():
    done = cli("optimize", "tbhc", "land-puca-thesis", "-n", "2", "--first-round", "1")
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "surf-zone lane only" in done.stderr and "swarmsearch study" in done.stderr
    with pytest.raises(ValueError, match="lane only"):
        smallest_fleet("land-puca-thesis", 1, 5, replications=2)


def test_incomplete_land_study_is_reported_as_such(tmp_path):
    out = tmp_path / "part"

    def stop(cell, first, count):
        if cell == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_study(load_study(LAND), out, chunk=REPS, on_chunk=stop)
    done = cli("report", str(out), "-o", str(out / "r.html"))
    assert done.returncode == 0 and "Traceback" not in done.stderr
    text = (out / "r.html").read_text(encoding="utf-8")
    assert f"Incomplete study: {3 * REPS} of {CELLS * REPS} replications" in text
    rows = [r for t in parse(text).tables for r in t["rows"]]
    assert [r[-1] for r in rows] == [str(REPS)] * 3 + ["0"] * 5
    assert all(c == "–" for c in rows[3][2:-1])
    assert open_study(out).result(0).replications == REPS


def test_land_resume_after_kill_9_and_on_dask_processes(tmp_path):
    slow = TESTS / "studies" / "land-slow.toml"
    out = tmp_path / "killed"
    folder = out / "data" / "replications"
    kill_study_midway(slow, out)
    before = sorted(n for n in os.listdir(folder) if n.startswith("c"))
    assert 3 <= len(before) < 100
    # resumed on a Dask LocalCluster of worker processes, with another chunk size
    pytest.importorskip("distributed")
    done = cli("study", str(slow), "--out", str(out), "--dask", "local:2", "--chunk", "7", "--no-progress", "-q")
    assert done.returncode == 0, done.stderr
    assert f"{len(before)} already done" in done.stderr and "on Dask (2 workers)" in done.stderr
    rows = pd.concat([pq.read_table(folder / n).to_pandas() for n in sorted(os.listdir(folder)) if n.startswith("c")])
    assert (rows.groupby(["cell", "replication"]).size() == 1).all() and len(rows) == 2 * 100
    run_study(load_study(slow), tmp_path / "whole", chunk=50)
    land_frames_equal(open_study(out), open_study(tmp_path / "whole"))
