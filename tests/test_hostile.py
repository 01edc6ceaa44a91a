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
