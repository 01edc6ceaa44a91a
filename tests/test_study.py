"""Studies: axis expansion and validation, local and Dask runs, resume after kill -9, refusal."""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

import swarmsearch as ss
from conftest import TESTS, cli, kill_study_midway, stop_after
from swarmsearch.study import DaskMissingError, Study, StudyError, expand_axis, load_study, study_names
from swarmsearch.study.run import plan_chunks, run_study
from swarmsearch.study.data import open_study
from swarmsearch.study.store import StudyStore, StudyStoreError, missing_ranges, split_range

STUDIES = TESTS / "studies"
SMALL = STUDIES / "small.toml"
SLOW = STUDIES / "slow.toml"


def write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def frames_equal(a, b) -> None:
    pd.testing.assert_frame_equal(a.replication_rows, b.replication_rows)
    pd.testing.assert_frame_equal(a.curves, b.curves)
    pd.testing.assert_frame_equal(a.target_sums, b.target_sums)


@pytest.fixture(scope="module")
def small_local(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("small") / "local"
    run_study(load_study(SMALL), out, chunk=5)
    return out


# -- axes -------------------------------------------------------------------------------------
def test_axis_lists_and_ranges_expand():
    assert expand_axis("a", [25, 50]) == ([25, 50], [])
    assert expand_axis("a", {"start": 5, "stop": 9, "step": 2}) == ([5, 7, 9], [])
    assert expand_axis("a", {"start": 5, "stop": 10, "step": 2}) == ([5, 7, 9], [])  # stop included if hit
    values, problems = expand_axis("a", {"start": 0.6, "stop": 0.8, "step": 0.1})
    assert problems == [] and values == [0.6, 0.7, 0.8]  # no 0.7000000000000001
    assert expand_axis("a", [[10, 80], [0, 90]]) == ([[10, 80], [0, 90]], [])  # list-valued settings


@pytest.mark.parametrize(
    "spec, words",
    [
        ({"start": 5, "stop": 9, "step": 0}, "step = 0: expected a number > 0"),
        ({"start": 5, "stop": 9, "step": -1}, "step = -1: expected a number > 0"),
        ({"start": 9, "stop": 5, "step": 1}, "below start"),
        ({"start": 5, "stop": 9}, "lacks step"),
        ({"start": 5, "stop": 9, "step": 1, "by": 2}, "unknown key(s) by"),
        ({"start": "a", "stop": 9, "step": 1}, "start = a: expected a number"),
        (7, "expected a list of values or {start, stop, step}, not 7"),
        ("25", "expected a list of values"),
        ([], "empty"),
        ([5, 5, 7], "repeated value(s) 5"),
    ],
)
def test_bad_axes_are_refused(spec, words):
    values, problems = expand_axis("search.tbhc_s", spec)
    assert values == [] and len(problems) == 1
    assert problems[0].startswith("axis search.tbhc_s") and words in problems[0]


def test_cells_are_the_product_first_axis_slowest_and_nested_tables_work(tmp_path):
    quoted = write(tmp_path / "q.toml", 'replications = 2\n[axes]\n"fleet.vehicles" = [10, 20]\n'
                   '"search.tbhc_s" = {start = 5, stop = 9, step = 2}\n')
    nested = write(tmp_path / "n.toml", "replications = 2\n[axes.fleet]\nvehicles = [10, 20]\n"
                   "[axes.search]\ntbhc_s = [5, 7, 9]\n")
    a, b = load_study(quoted), load_study(nested)
    assert a.check() == [] and b.check() == []
    assert [c.params for c in a.cells] == [
        {"fleet.vehicles": v, "search.tbhc_s": t} for v in (10, 20) for t in (5, 7, 9)
    ]
    assert a.cells[4].scenario.get("fleet.vehicles") == 20 and a.cells[4].scenario.get("search.tbhc_s") == 7
    assert a.hash == b.hash  # a range and its list, quoted or nested keys: the same study
    assert a.group_by == ["fleet.vehicles"]


def test_hash_is_of_the_resolved_content(tmp_path):
    base = 'scenario = "surf-zone-thesis"\nreplications = 4\nseed = 3\n[axes]\n"fleet.vehicles" = [10, 20]\n'
    study = load_study(write(tmp_path / "a.toml", base))
    # comments, a name and the default written out do not change what is computed
    same = load_study(write(tmp_path / "b.toml", "# a comment\nname = 'x'\n" + base.replace(
        "seed = 3\n", "seed = 3\n[set]\n'lane.zones' = 5\n")))
    assert study.hash == same.hash
    changed = [
        base.replace("seed = 3", "seed = 4"),
        base.replace("[10, 20]", "[10, 30]"),
        base.replace("[10, 20]", "[20, 10]"),
        base + '"sensor.pcc" = [0.6]\n',
        base.replace("seed = 3\n", "seed = 3\n[set]\n'sensor.pcc' = 0.7\n"),
    ]
    hashes = {load_study(write(tmp_path / f"c{i}.toml", text)).hash for i, text in enumerate(changed)}
    assert len(hashes) == len(changed) and study.hash not in hashes
    assert load_study(tmp_path / "a.toml", seed=4).hash == load_study(tmp_path / "c0.toml").hash
    # the replication count is not part of it: a larger count tops the same folder up (test_topup.py)
    assert load_study(tmp_path / "a.toml", replications=5).hash == study.hash


def test_bundled_studies_are_the_thesis_matrices():
    assert {"thesis-no-obstacles", "thesis-higher-p"} <= set(study_names())
    lane = load_study("thesis-no-obstacles").validate()
    assert len(lane.cells) == 24 and lane.replications == 1000
    assert [a.path for a in lane.axes] == ["fleet.vehicles", "search.turn_range_deg", "search.tbhc_s"]
    assert [list(a.values) for a in lane.axes] == [[25, 50, 75, 100], [120, 90], [5, 7, 9]]
    assert lane.base.get("mission.duration_s") == 14400 and lane.base.get("sensor.pcc") == 0.6
    high = load_study("studies/thesis-higher-p.toml").validate()  # the bundled one, by its repo-style path
    assert len(high.cells) == 8
    assert {c.scenario.get("search.tbhc_s") for c in high.cells} == {9}
    assert [list(a.values) for a in high.axes] == [[25, 50], [14400, 21600], [0.7, 0.8]]


# -- validation -------------------------------------------------------------------------------
BAD_STUDY = """
scenario = "surf-zone-thesis"
replications = 0
seed = -1
colour = "blue"
[axes]
"fleet.vehicle" = [10, 20, 30]
"fleet.vehicles" = [10, -1, 0]
"search.tbhc_s" = { start = 5, stop = 9, step = 0 }
"sensor.pcc" = 0.7
"targets.memory" = ["none", "everything"]
"""


def test_every_problem_is_listed_once(tmp_path):
    study = load_study(write(tmp_path / "bad.toml", BAD_STUDY))
    problems = study.check()
    text = "\n".join(problems)
    assert "replications = 0" in text and "seed = -1" in text and "colour: unknown key" in text
    assert "axis search.tbhc_s: step = 0: expected a number > 0" in text
    assert "axis sensor.pcc: expected a list of values or {start, stop, step}, not 0.7" in text
    unknown = [p for p in problems if "fleet.vehicle:" in p or "fleet.vehicle " in p]
    assert len(unknown) == 1 and "not a scenario setting" in unknown[0]  # once, though 3 values x cells
    assert sum("axis fleet.vehicles = -1" in p for p in problems) == 1
    assert sum("axis fleet.vehicles = 0" in p for p in problems) == 1
    assert sum('axis targets.memory = "everything"' in p for p in problems) == 1
    assert len(problems) == len(set(problems))
    with pytest.raises(StudyError) as err:
        study.validate()
    assert err.value.problems == problems


def test_bad_study_exits_2_without_traceback(tmp_path):
    bad = write(tmp_path / "bad.toml", BAD_STUDY)
    done = cli("study", str(bad), "--out", str(tmp_path / "out"), "--no-progress")
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    for words in ("replications = 0", "fleet.vehicle", "fleet.vehicles = -1", "step = 0", "sensor.pcc",
                  "everything"):
        assert words in done.stderr
    assert not (tmp_path / "out" / "manifest.json").exists()


@pytest.mark.parametrize(
    "text, words",
    [
        ("replications = [", "TOML syntax error"),
        ('scenario = "no-such-scenario"\n', "no-such-scenario"),
        ('scenario = "missing.toml"\n', "cannot read"),
        ("[set]\n'fleet.vehicles' = 0\n", "set fleet.vehicles = 0"),
        ("[axes]\n'fleet.vehicles' = [10]\n[set]\n'fleet.vehicles' = 5\n", "also fixed in [set]"),
        ("[axes]\n'fleet.vehicles' = [10]\n[report]\ngroup_by = ['sensor.pcc']\n", "not one of the axes"),
    ],
)
def test_more_bad_studies(tmp_path, text, words):
    path = write(tmp_path / "s.toml", text)
    done = cli("study", str(path), "--out", str(tmp_path / "out"))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert words in done.stderr


def test_unknown_study_name_exits_2():
    done = cli("study", "no-such-study", "--out", "/nonexistent/x")
    assert done.returncode == 2 and "thesis-no-obstacles" in done.stderr  # lists the bundled ones


# -- running ----------------------------------------------------------------------------------
def test_chunk_planning():
    assert missing_ranges([], 10) == [(0, 10)]
    assert missing_ranges([(0, 3), (5, 2)], 10) == [(3, 5), (7, 10)]
    assert split_range(3, 12, 5) == [(3, 2), (5, 5), (10, 2)]
    study = load_study(SMALL)
    plan = plan_chunks(study, [(0, 0, 5), (1, 0, 12)], 5)
    assert plan[:2] == [(0, 5, 5), (0, 10, 2)] and all(c != 1 for c, _, _ in plan)
    assert sum(n for _, _, n in plan) == 12 * 4 - 5 - 12


def test_every_cell_equals_swarmsearch_run(small_local):
    data = open_study(small_local)
    study = load_study(SMALL)
    assert data.complete and len(data.replication_rows) == 4 * 12
    for cell in study.cells:
        direct = ss.run(cell.scenario, replications=study.replications, seed=study.seed)
        got = data.result(cell.index)
        pd.testing.assert_frame_equal(got.summary, direct.summary)
        pd.testing.assert_frame_equal(got.curves, direct.curves)
        pd.testing.assert_frame_equal(got.targets, direct.targets)
        assert got.stats() == direct.stats()
    stats = data.cell_stats()
    assert list(stats["n"]) == [12] * 4 and (stats["ci95_identified"] >= 0).all()
    assert (small_local / "cells.parquet").exists() and (small_local / "scenario.toml").exists()
    assert len(pq.read_table(small_local / "cells.parquet")) == 4


def test_local_equals_dask_with_any_chunking(small_local, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        summary = run_study(load_study(SMALL), tmp_path / "dask", dask=client, chunk=3)
    assert summary.mode == "dask" and summary.workers == 2 and summary.complete
    frames_equal(open_study(small_local), open_study(tmp_path / "dask"))


def test_cli_dask_local_cluster_of_processes(small_local, tmp_path):
    pytest.importorskip("distributed")
    done = cli("study", str(SMALL), "--out", str(tmp_path / "d"), "--dask", "local:2", "--chunk", "4",
               "--no-progress", "-q")
    assert done.returncode == 0, done.stderr
    assert "on Dask (2 workers)" in done.stderr
    frames_equal(open_study(small_local), open_study(tmp_path / "d"))


def test_missing_dask_is_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # makes `import distributed` fail
    with pytest.raises(DaskMissingError, match=r"pip install 'swarmsearch\[dask\]'"):
        run_study(load_study(SMALL), tmp_path / "x", dask="local:2")


def _chunk_files(out: Path) -> dict[str, int]:
    folder = out / "data" / "replications"
    return {e.name: e.stat().st_mtime_ns for e in os.scandir(folder) if e.name.endswith(".parquet")
            and not e.name.startswith(".")}


def _exactly_once(out: Path, cells: int, replications: int) -> None:
    """Read every chunk file on its own: each (cell, replication) is in exactly one of them."""
    folder = out / "data" / "replications"
    rows = pd.concat([pq.read_table(folder / name).to_pandas() for name in sorted(_chunk_files(out))])
    counts = rows.groupby(["cell", "replication"]).size()
    assert (counts == 1).all()
    assert set(counts.index) == {(c, r) for c in range(cells) for r in range(replications)}


def test_resume_after_kill_9_computes_only_what_is_missing(tmp_path):
    out = tmp_path / "killed"
    kill_study_midway(SLOW, out)
    before = _chunk_files(out)
    total = 2 * 120 // 2
    assert 3 <= len(before) < total

    # resume, with another chunk size: only the missing replications are computed
    done = cli("study", str(SLOW), "--out", str(out), "--chunk", "7", "--no-progress", "-q")
    assert done.returncode == 0, done.stderr
    assert f"{len(before)} already done" in done.stderr
    after = _chunk_files(out)
    assert all(after[name] == mtime for name, mtime in before.items())  # nothing rewritten
    _exactly_once(out, 2, 120)
    assert not [n for n in os.listdir(out / "data" / "replications") if n.startswith(".tmp")]

    # the same numbers as an uninterrupted run
    run_study(load_study(SLOW), tmp_path / "whole", chunk=50)
    frames_equal(open_study(out), open_study(tmp_path / "whole"))


def test_interrupted_run_resumes_and_orphans_are_cleaned(tmp_path):
    out = tmp_path / "ctrl-c"
    with pytest.raises(KeyboardInterrupt):
        run_study(load_study(SMALL), out, chunk=4, on_chunk=stop_after(3))
    data = open_study(out)
    assert not data.complete and int(data.done.sum()) == 12
    assert data.manifest["runs"][-1]["complete"] is False
    # an orphan curves file (a chunk killed between its files) and a temporary file
    (out / "data" / "curves" / "c00003_r0000000_n000004.parquet").write_bytes(b"junk")
    (out / "data" / "replications" / ".tmp-c00003_r0000000_n000004.parquet-1").write_bytes(b"junk")
    summary = run_study(load_study(SMALL), out, chunk=5)
    assert summary.chunks_before == 3 and summary.complete
    _exactly_once(out, 4, 12)
    run_study(load_study(SMALL), tmp_path / "whole")
    frames_equal(open_study(out), open_study(tmp_path / "whole"))


def test_changed_study_is_refused_unless_force(tmp_path):
    study = write(tmp_path / "s.toml", SMALL.read_text())
    out = tmp_path / "out"
    assert cli("study", str(study), "--out", str(out), "-q").returncode == 0
    first_hash = open_study(out).hash
    # a cosmetic change is the same study: resumed (nothing to do), not refused
    write(study, "# reformatted\n" + SMALL.read_text().replace('name = "small"', 'name = "small-renamed"'))
    same = cli("study", str(study), "--out", str(out), "-q")
    assert same.returncode == 0 and "0 chunks computed" in same.stderr
    assert open_study(out).name == "small-renamed" and open_study(out).hash == first_hash
    # a changed axis is refused, with a clear message, and nothing is touched
    write(study, SMALL.read_text().replace("[10, 20]", "[10, 30]"))
    before = _chunk_files(out)
    refused = cli("study", str(study), "--out", str(out), "-q")
    assert refused.returncode == 2 and "Traceback" not in refused.stderr
    assert "different study" in refused.stderr and "--force" in refused.stderr
    assert _chunk_files(out) == before and open_study(out).hash == first_hash
    # so is a changed --seed on the command line (a changed --replications tops up: test_topup.py)
    assert cli("study", str(SMALL), "--out", str(out), "--seed", "9", "-q").returncode == 2
    # --force starts again
    forced = cli("study", str(study), "--out", str(out), "--force", "-q")
    assert forced.returncode == 0, forced.stderr
    data = open_study(out)
    assert data.hash != first_hash and data.complete
    assert {p["fleet.vehicles"] for p in data.params} == {10, 30}


def test_a_second_run_on_the_same_folder_is_refused(tmp_path):
    out = tmp_path / "busy"
    with StudyStore(out).lock():
        done = cli("study", str(SMALL), "--out", str(out), "-q")
        with pytest.raises(StudyStoreError):
            with StudyStore(out).lock():
                pass
    assert done.returncode == 2 and "another swarmsearch study" in done.stderr


def test_study_list_and_missing_out():
    listed = cli("study", "--list")
    assert listed.returncode == 0 and "thesis-no-obstacles" in listed.stdout and "thesis-higher-p" in listed.stdout
    assert cli("study", str(SMALL)).returncode == 2


def test_study_class_reports_problems_without_raising(tmp_path):
    study = Study({"axes": {"fleet.vehicles": [10]}, "replications": 1}, tmp_path)
    assert study.check() == [] and len(study.cells) == 1
    assert np.isclose(study.cells[0].scenario.get("fleet.vehicles"), 10)


# -- beyond the thesis: optimize ----------------------------------------------------------------
def _quick_lane() -> ss.Scenario:
    """A lane that gets to 95% identified within an hour: 100 vehicles, p = 1."""
    return (ss.scenarios.load("surf-zone-thesis").set("fleet.vehicles", 100).set("sensor.pcc", 1.0)
            .set("mission.duration_s", 3600))


def test_optimize_tbhc_by_successive_halving_with_common_random_numbers():
    from swarmsearch.study.optimize import optimize_tbhc
    from swarmsearch.stats import goal

    scenario = _quick_lane()
    opt = optimize_tbhc(scenario, lo=5, hi=8, first_round=4, replications=16, seed=3)
    assert [r["replications"] for r in opt.rounds] == [4, 8, 16]
    assert [len(r["candidates"]) for r in opt.rounds] == [4, 2, 2]
    assert opt.replications_run == 4 * 4 + 2 * 4 + 2 * 8  # a round only adds replications
    assert opt.tbhc_s in opt.rounds[-1]["candidates"] and opt.runner_up in opt.rounds[-1]["candidates"]
    assert opt.rounds[-1]["means"][opt.tbhc_s] <= opt.rounds[-1]["means"][opt.runner_up]
    # the optimum's number is what a plain run of that TBHC gives (replications added in rounds = one run)
    direct = ss.run(scenario.set("search.tbhc_s", opt.tbhc_s), replications=16, seed=3)
    curves = direct._curves >= goal(direct.threats)
    t95 = np.where(curves.any(axis=1), curves.argmax(axis=1), direct.minutes)
    assert opt.mean_t95_min == pytest.approx(t95.mean())
    assert opt.ci95_min > 0 and opt.difference_min >= 0 and opt.difference_ci95_min >= 0


def test_smallest_fleet_bisects():
    from swarmsearch.stats import wilson_ci95
    from swarmsearch.study.optimize import smallest_fleet

    calls = []

    def p_of(vehicles):
        calls.append(vehicles)
        return min(1.0, vehicles / 100)

    size = smallest_fleet("surf-zone-thesis", lo=1, hi=200, probability=0.9, evaluate=p_of)
    assert size.vehicles == 90 and size.probability == pytest.approx(0.9)
    assert len(calls) == len(set(calls)) <= 2 + math.ceil(math.log2(200))
    assert smallest_fleet("surf-zone-thesis", lo=95, hi=200, evaluate=p_of).vehicles == 95
    assert smallest_fleet("surf-zone-thesis", lo=1, hi=80, evaluate=p_of).vehicles is None
    low, high = wilson_ci95(18, 20)
    assert 0.6 < low < 0.9 < high < 1.0


def test_optimize_commands():
    done = cli("optimize", "fleet", "--set", "sensor.pcc=1.0", "--set", "mission.duration_s=3600",
               "--range", "60", "100", "-n", "6", "--probability", "0.5", "-q")
    assert done.returncode in (0, 1), done.stderr
    assert "smallest fleet" in done.stdout or "no fleet" in done.stdout
    bad = cli("optimize", "tbhc", "--range", "9", "5")
    assert bad.returncode == 2 and "lo <= hi" in bad.stderr and "Traceback" not in bad.stderr


def test_fleet_counts_agree_with_their_noun(monkeypatch, capsys):
    from swarmsearch.cli import main
    from swarmsearch.cli import optimize as cli_optimize
    from swarmsearch.study.optimize import FleetSize, smallest_fleet

    lines = []
    smallest_fleet("surf-zone-thesis", lo=1, hi=3, probability=0.5, log=lines.append, evaluate=lambda v: v / 2)
    assert lines == [f"{n}: P(95% identified within the mission) = {p}" for n, p in (("3 vehicles", "1.500"), ("1 vehicle", "0.500"))]
    monkeypatch.setattr(cli_optimize, "smallest_fleet",
                        lambda *a, **k: FleetSize(2, 1.0, (0.6, 1.0), 6, {1: 0.5, 2: 1.0}, 12))
    assert main(["optimize", "fleet", "-q"]) == 0
    out = capsys.readouterr().out
    assert "smallest fleet: 2 vehicles: P(" in out and "\n1 vehicle: P = 0.500" in out, out
    monkeypatch.setattr(cli_optimize, "smallest_fleet", lambda *a, **k: FleetSize(None, None, None, 6, {1: 0.1}, 6))
    assert main(["optimize", "fleet", "--range", "1", "1", "-q"]) == 1
    assert "no fleet of up to 1 vehicle reaches" in capsys.readouterr().out


def test_bundled_obstacle_studies_validate():
    rocks = load_study("thesis-obstacles").validate()
    assert len(rocks.cells) == 12 and rocks.replications == 40 and rocks.group_by == ["search.tbhc_s"]
    assert rocks.base.get("obstacles.shared_map") is True and rocks.base.get("fleet.vehicles") == 25
    series = load_study("thesis-obstacles-tbhc").validate()
    assert list(series.axes[0].values) == list(range(5, 22, 2))


def test_a_scenario_the_engine_refuses_is_a_clear_error_on_dask_too(tmp_path):
    # issue #27: a wire longer than the lane finds no place; the engine refuses it as it runs.
    # Locally and on Dask alike the study exits 2 naming the field (not a chunk's RuntimeError)
    pytest.importorskip("distributed")
    study = tmp_path / "refused.toml"
    study.write_text('name = "refused"\nscenario = "surf-zone-thesis"\nreplications = 2\nseed = 1\n[set]\n'
                     '"mission.duration_s" = 60\n"lane.width_m" = 8\n"lane.length_m" = 8\n"lane.zones" = 1\n'
                     '"targets.layout" = "uniform"\n"targets.count" = 3\n"obstacles.wires" = 1\n'
                     '"obstacles.wire_length_m" = [11, 11.3]\n[axes]\n"search.tbhc_s" = [5, 9]\n')
    for extra in ([], ["--dask", "local:1"]):
        done = cli("study", str(study), "--out", str(tmp_path / f"out{len(extra)}"), "--no-progress", "-q", *extra)
        assert done.returncode == 2, done.stderr
        last = done.stderr.strip().splitlines()[-2:]
        assert "invalid scenario" in last[0] and "obstacles.wire_length_m" in last[1] and "found no place" in last[1], last
