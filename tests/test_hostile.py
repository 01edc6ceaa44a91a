"""Hostile input (issue #18): each case is refused with exit 2 (or a clear error) naming the field,
never a traceback, a hang or a silently changed value."""

from __future__ import annotations

import time

import pytest

from conftest import TESTS, cli
from swarmsearch.study import Study, StudyError, expand_axis
from swarmsearch.study.axes import MAX_CELLS


@pytest.mark.parametrize("value, path", [
    ('["a", 2, 3]', "search.dispersal_heading_deg"),       # once read as [2, 3]
    ('[true, "q", 1, 2]', "obstacles.diameter_range_m"),   # once read as [1, 2]
])
def test_a_pair_with_non_numbers_is_refused_naming_the_field(value, path):
    done = cli("validate", "surf-zone-thesis", "--set", f"{path}={value}")
    assert done.returncode == 2, done.stdout + done.stderr
    assert path in done.stderr and "Traceback" not in done.stderr


def test_an_axis_range_that_overflows_is_a_problem_not_an_overflow_error():
    values, problems = expand_axis("search.tbhc_s", {"start": -1e308, "stop": 1e308, "step": 1})
    assert values == [] and problems == [f"axis search.tbhc_s: more than 1e308 values; at most {MAX_CELLS} cells are allowed"]


def test_too_many_cells_are_refused_before_any_cell_is_checked():
    # 10^6 cells: the count is refused at once (it took 22 minutes when every cell was checked first)
    axes = {"search.tbhc_s": {"start": 1, "stop": 1000, "step": 1}, "fleet.vehicles": {"start": 1, "stop": 1000, "step": 1}}
    started = time.perf_counter()
    with pytest.raises(StudyError, match="1000000 cells; at most 10000"):
        Study({"scenario": "surf-zone-thesis", "replications": 2, "axes": axes}).validate()
    assert time.perf_counter() - started < 5


@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "[10, nan]"])
def test_nan_and_inf_are_refused_naming_the_field(value):
    done = cli("validate", "surf-zone-thesis", "--set", f"search.dispersal_heading_deg={value}")
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "search.dispersal_heading_deg" in done.stderr and "expected a finite number" in done.stderr


def test_nan_in_a_scenario_file_names_the_field(tmp_path):
    path = tmp_path / "nan.toml"
    path.write_text("[sensor]\npcc = nan\n", encoding="utf-8")
    done = cli("run", str(path), "-n", "2", "--no-progress")
    assert done.returncode == 2 and "sensor.pcc = nan: expected a finite number" in done.stderr


@pytest.mark.parametrize("text", [
    "a = " + "[" * 600 + "]" * 600,                  # nested arrays: the TOML parser recursed
    "[" + ".".join(["a"] * 600) + "]\nx = 1\n",       # nested tables
])
def test_a_document_nested_hundreds_deep_is_refused(tmp_path, text):
    for command in ("validate", "study"):
        path = tmp_path / f"{command}.toml"
        path.write_text(text if command == "validate" else 'scenario = "surf-zone-thesis"\n' + text, encoding="utf-8")
        done = cli(command, str(path), *(["--out", str(tmp_path / "o")] if command == "study" else []))
        assert done.returncode == 2, (command, done.stderr[-500:])
        assert "Traceback" not in done.stderr and "nested" in done.stderr


def test_an_override_nested_hundreds_deep_is_refused():
    done = cli("validate", "surf-zone-thesis", "--set", "sensor.pcc=" + "[" * 600 + "]" * 600)
    assert done.returncode == 2 and "Traceback" not in done.stderr and "sensor.pcc: nested too deeply" in done.stderr


def test_out_at_a_file_is_refused_before_the_run(tmp_path):
    target = tmp_path / "a-file"
    target.write_text("x", encoding="utf-8")
    for out in (target, target / "below"):
        done = cli("run", "-n", "2", "--no-progress", "--set", "mission.duration_s=60", "--out", str(out))
        assert done.returncode == 2 and "Traceback" not in done.stderr and f"--out {out}" in done.stderr
    assert target.read_text(encoding="utf-8") == "x"


@pytest.mark.parametrize("what", ["tbhc", "fleet"])
def test_optimize_with_no_replications_is_refused(what):
    done = cli("optimize", what, "-n", "0")
    assert done.returncode == 2 and "-n/--replications: expected a whole number >= 1, not 0" in done.stderr


def test_a_binary_manifest_is_a_clear_error(tmp_path):
    out = tmp_path / "s"
    assert cli("study", str(TESTS / "studies" / "small.toml"), "--out", str(out), "--no-progress", "-q").returncode == 0
    (out / "manifest.json").write_bytes(bytes(range(256)) * 3)
    for args in (("report", str(out), "-o", str(tmp_path / "r.html")), ("study", str(TESTS / "studies" / "small.toml"), "--out", str(out))):
        done = cli(*args)
        assert done.returncode == 2 and "Traceback" not in done.stderr and "not a readable study manifest" in done.stderr


# -- item 1: the study store's chunks are verified whole before they count as done -------------------
SMALL = TESTS / "studies" / "small.toml"


def _small_study(out):
    done = cli("study", str(SMALL), "--out", str(out), "--no-progress", "-q")
    assert done.returncode == 0, done.stderr


def _rows(out):
    import pandas as pd

    return pd.read_parquet(out / "cells.parquet")


@pytest.mark.parametrize("table, damage", [
    ("curves", "truncate"), ("curves", "delete"), ("targets", "truncate"), ("targets", "delete"),
    ("replications", "truncate"), ("curves", "swap"),
])
def test_a_damaged_chunk_is_reported_then_recomputed(tmp_path, table, damage):
    out = tmp_path / "s"
    _small_study(out)
    before = _rows(out)
    folder = out / "data" / table
    names = sorted(folder.iterdir())
    victim = names[1]
    if damage == "truncate":
        victim.write_bytes(victim.read_bytes()[:100])
    elif damage == "delete":
        victim.unlink()
    else:  # another chunk's file of other rows under this chunk's name: the row count gives it away
        victim.write_bytes((out / "data" / "replications" / victim.name).read_bytes())
    report = cli("report", str(out), "-o", str(tmp_path / "r.html"))
    assert report.returncode == 2 and "Traceback" not in report.stderr
    assert "damaged" in report.stderr and victim.name in report.stderr and "recompute" in report.stderr
    again = cli("study", str(SMALL), "--out", str(out), "--no-progress", "-q")
    assert again.returncode == 0, again.stderr
    assert victim.name in again.stderr and "recomputed" in again.stderr and "1 chunks computed" in again.stderr
    after = _rows(out)
    assert after.equals(before)  # the same values as the first run
    assert cli("report", str(out), "-o", str(tmp_path / "r.html")).returncode == 0


def test_a_manifest_cut_to_fewer_cells_is_an_error(tmp_path):
    import json

    out = tmp_path / "s"
    _small_study(out)
    manifest = json.loads((out / "manifest.json").read_text(encoding="utf-8"))
    manifest["cells"] = manifest["cells"][:1]
    (out / "manifest.json").write_text(json.dumps(manifest), encoding="utf-8")
    for args in (("report", str(out), "-o", str(tmp_path / "r.html")), ("study", str(SMALL), "--out", str(out), "-q")):
        done = cli(*args)
        assert done.returncode == 2 and "Traceback" not in done.stderr, done.stderr
        assert "lists 1 cells" in done.stderr and "4" in done.stderr


# -- item 2: the obstacles file is part of the study hash ----------------------------------------------
def test_the_obstacles_file_is_part_of_the_study_hash(tmp_path):
    from swarmsearch.study import load_study

    rocks = tmp_path / "rocks.csv"
    rocks.write_text("x_m,y_m,diameter_m\n10,20,1.5\n", encoding="utf-8")
    (tmp_path / "base.toml").write_text(
        '[mission]\nduration_s = 600\n[obstacles]\nlayout = "file"\nfile = "rocks.csv"\n', encoding="utf-8")
    spec = tmp_path / "study.toml"
    spec.write_text('scenario = "base.toml"\nreplications = 2\nseed = 1\n', encoding="utf-8")
    first = load_study(spec)
    assert "obstacles_file_sha256" in first.content()
    before = first.hash
    rocks.write_text("x_m,y_m,diameter_m\n10,20,2.5\n", encoding="utf-8")
    assert load_study(spec).hash != before
    assert "obstacles_file_sha256" not in first.content(format=1)  # folders of format 1 still match


# -- item 3: report -o at a folder leaves nothing behind -------------------------------------------------
def test_report_at_an_existing_folder_leaves_no_temporary_file(tmp_path):
    out = tmp_path / "s"
    _small_study(out)
    target = tmp_path / "a-folder"
    target.mkdir()
    done = cli("report", str(out), "-o", str(target))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".tmp-")]


# -- item 4: view on a damaged trace exits 2 naming the file and what is wrong ------------------------
@pytest.fixture(scope="module")
def one_trace(tmp_path_factory):
    import swarmsearch as ss
    from swarmsearch import replay

    folder = tmp_path_factory.mktemp("trace")
    scenario = ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", 300)
    return replay.save_trace(scenario, 3, 0, folder, every_s=10)


@pytest.mark.parametrize("damage, words", [
    ("t_text", "t is not numeric"),
    ("x_nan", "x is all NaN"),
    ("x_short", "x holds"),
    ("t_empty", "t holds 0 frames"),
    ("t_back", "t is not increasing"),
])
def test_view_of_a_damaged_trace_exits_2_naming_the_file(tmp_path, one_trace, damage, words):
    import numpy as np

    with np.load(one_trace, allow_pickle=False) as npz:
        arrays = {key: npz[key] for key in npz.files}
    if damage == "t_text":
        arrays["t"] = np.array(["a"] * arrays["t"].size)
    elif damage == "x_nan":
        arrays["x"] = np.full(arrays["x"].shape, np.nan, dtype=np.float32)
    elif damage == "x_short":
        arrays["x"] = arrays["x"].reshape(-1)[:-3]
    elif damage == "t_empty":
        arrays["t"] = arrays["t"][:0]
    else:
        arrays["t"] = arrays["t"][::-1].copy()
    path = tmp_path / "trace_0.npz"
    np.savez_compressed(path, **arrays)
    done = cli("view", str(path), "-o", str(tmp_path / "p.html"))
    assert done.returncode == 2 and "Traceback" not in done.stderr, done.stderr
    assert str(path) in done.stderr and words in done.stderr
    assert not (tmp_path / "p.html").exists()


def _limited_cli(*args, gib=3, timeout=60):
    """``swarmsearch ARGS`` with its address space capped at ``gib`` GiB: a regression that
    allocates the whole result fails instead of exhausting the machine."""
    import resource
    import subprocess
    import sys

    def cap():
        resource.setrlimit(resource.RLIMIT_AS, (gib * 1024**3, gib * 1024**3))

    return subprocess.run([sys.executable, "-m", "swarmsearch", *args], capture_output=True, text=True,
                          stdin=subprocess.DEVNULL, timeout=timeout, preexec_fn=cap)


# -- item 5: --threads is capped at 4 x the cores ------------------------------------------------------
@pytest.mark.parametrize("command", [
    ("run", "-n", "2", "--no-progress"), ("study", str(SMALL), "--out", "unused-out"), ("optimize", "tbhc", "-n", "2"),
    ("atlas", "thesis-atlas", "--out", "unused-out"),
])
def test_threads_far_beyond_the_cores_are_refused(tmp_path, command):
    import os

    started = time.perf_counter()
    done = _limited_cli(*command, "--threads", "10000")
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "--threads" in done.stderr and f"at most {4 * (os.cpu_count() or 1)}" in done.stderr
    assert time.perf_counter() - started < 30 and not (tmp_path / "unused-out").exists()


def test_threads_at_the_cap_are_accepted():
    from swarmsearch.limits import max_threads, threads_problem

    assert threads_problem(max_threads()) is None and threads_problem(0) is None
    assert "at most" in threads_problem(max_threads() + 1) and threads_problem(-1)


# -- item 6: the result's size is estimated before the run -------------------------------------------
@pytest.mark.parametrize("args", [
    ("-n", "100000000"),
    ("-n", "20000", "--set", "mission.duration_s=2592000", "--set", "mission.end_when_all_identified=false"),
])
def test_a_result_too_big_for_memory_is_refused_before_the_run(tmp_path, args):
    started = time.perf_counter()
    done = _limited_cli("run", *args, "--no-progress")  # without --out the result is held in memory
    assert done.returncode == 2 and "Traceback" not in done.stderr, done.stderr[-800:]
    assert "-n" in done.stderr and "mission.duration_s" in done.stderr and "GiB" in done.stderr
    assert time.perf_counter() - started < 30


def test_a_run_whose_files_would_not_fit_the_disk_is_refused_before_the_run():
    import swarmsearch as ss
    from swarmsearch.limits import disk_bytes, disk_problem

    resolved = ss.scenarios.load("surf-zone-thesis").resolved().to_dict()
    need = disk_bytes(resolved, 200000)
    # at least the curves' entries (a byte each), at most the long table uncompressed (16 B each)
    assert 200000 * 241 <= need <= 200000 * 241 * 16
    assert disk_problem(resolved, 200000, free_bytes=need) is None
    problem = disk_problem(resolved, 200000, free_bytes=need - 1)
    assert problem and "-n 200000" in problem and "mission.duration_s" in problem and "--out" in problem


def test_the_size_estimate_covers_the_curves():
    import swarmsearch as ss
    from swarmsearch.limits import MAX_RESULT_BYTES, result_bytes, result_problem

    resolved = ss.scenarios.load("surf-zone-thesis").resolved().to_dict()
    size, minutes = result_bytes(resolved, 1000)
    assert minutes == 241 and size >= 1000 * minutes * 4
    assert result_problem(resolved, 1000) is None
    assert result_problem(resolved, MAX_RESULT_BYTES // (minutes * 4) + 1) is not None


# -- the core's memory classes (abort 134 "memory allocation of N bytes failed" before), under the cap --
def _rocks_csv(tmp_path, diameter):
    path = tmp_path / "rocks.csv"
    path.write_text(f"x_m,y_m,diameter_m\n20,200,{diameter}\n", encoding="utf-8")
    return path


@pytest.mark.parametrize("case, field", [
    (["--set", "lane.width_m=100000", "--set", "lane.length_m=100000"], "lane.width_m"),
    (["--set", "targets.layout=uniform", "--set", "targets.count=1000000", "--set", "fleet.vehicles=100000",
      "--set", "targets.memory=vehicle"], "targets.memory"),
    (["--set", "obstacles.count=100000", "--set", "lane.width_m=20000", "--set", "lane.length_m=20000",
      "--set", "obstacles.diameter_range_m=[9000, 10000]"], "obstacles"),
])
def test_scenarios_too_big_for_memory_are_refused_up_front(case, field):
    done = _limited_cli("run", "-n", "2", "--no-progress", *case)
    assert done.returncode == 2, done.stderr[-800:]
    assert "Traceback" not in done.stderr and field in done.stderr and "GiB" in done.stderr


@pytest.mark.parametrize("diameter", ["1e9", "1e300"])
def test_an_absurd_rock_diameter_in_a_file_is_refused(tmp_path, diameter):
    rocks = _rocks_csv(tmp_path, diameter)
    done = _limited_cli("run", "-n", "2", "--no-progress", "--set", "obstacles.layout=file",
                        "--set", f'obstacles.file="{rocks}"')
    assert done.returncode == 2 and "Traceback" not in done.stderr and "diameter_m" in done.stderr


def test_a_tiny_sensor_at_a_high_speed_is_refused_before_it_seems_to_hang():
    # 100 m/s and a 0.1 mm sensor: a million sub-steps a second per vehicle (it ran for hours)
    started = time.perf_counter()
    done = cli("run", "-n", "1", "--no-progress", "--set", "fleet.search_speed_mps=100",
               "--set", "sensor.target_radius_m=0.0001")
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "fleet.search_speed_mps" in done.stderr and "sub-steps" in done.stderr
    assert time.perf_counter() - started < 30
