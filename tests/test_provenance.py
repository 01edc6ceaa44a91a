"""run.json beside a saved result, the --json provenance keys, and Result.load round trips."""

from __future__ import annotations

import datetime as dt
import json

import pandas as pd
import pytest

import swarmsearch as ss
from conftest import SHORT, SHORT_MISSION_S, cli
from swarmsearch._native import core_version
from swarmsearch.provenance import RunFolderError, scenario_hash


def test_out_writes_run_json(tmp_path):
    out = tmp_path / "out"
    done = cli("run", "-n", "5", "--seed", "11", *SHORT, "--set", "fleet.vehicles=12", "--out", str(out),
               "--json", "--no-progress")
    assert done.returncode == 0, done.stderr
    record = json.loads((out / "run.json").read_text())
    assert record["swarmsearch"] == ss.__version__ and record["engine"] == core_version()
    assert record["seed"] == 11 and record["replications"] == 5
    assert record["overrides"] == {"mission.duration_s": SHORT_MISSION_S, "fleet.vehicles": 12}
    expected = ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", SHORT_MISSION_S).set("fleet.vehicles", 12)
    assert record["scenario_hash"] == scenario_hash(expected)
    assert record["scenario_hash"] != scenario_hash(ss.scenarios.load("surf-zone-thesis"))
    assert record["command"][1:] == ["run", "-n", "5", "--seed", "11", *SHORT, "--set", "fleet.vehicles=12",
                                     "--out", str(out), "--json", "--no-progress"]
    started = dt.datetime.fromisoformat(record["started"])
    assert abs((dt.datetime.now(dt.timezone.utc) - started).total_seconds()) < 120 and record["wall_s"] > 0
    # --json carries the same overrides and hash
    summary = json.loads(done.stdout)
    assert summary["overrides"] == record["overrides"] and summary["scenario_hash"] == record["scenario_hash"]
    assert summary["seed"] == 11 and summary["replications"] == 5


def test_json_without_overrides():
    done = cli("run", "land-puca-thesis", "-n", "2", "--json", "--no-progress")
    summary = json.loads(done.stdout)
    assert summary["overrides"] == {} and summary["scenario_hash"] == scenario_hash(ss.scenarios.load("land-puca-thesis"))


def test_the_scenario_hash_is_of_the_resolved_scenario(short_thesis):
    default = ss.scenarios.load("surf-zone-thesis").get("fleet.vehicles")
    assert scenario_hash(short_thesis.set("fleet.vehicles", default)) == scenario_hash(short_thesis)
    assert scenario_hash(short_thesis.set("fleet.vehicles", default + 1)) != scenario_hash(short_thesis)


def _same(a: ss.Result, b: ss.Result) -> None:
    assert type(a) is type(b)
    for table in ("summary", "curves", "targets", "obstacles"):
        pd.testing.assert_frame_equal(getattr(a, table), getattr(b, table))
    pd.testing.assert_frame_equal(a.clearance(), b.clearance())
    assert a.stats() == b.stats() and a.to_json_dict() == b.to_json_dict()
    assert (a.seed, a.replications, a.minutes, a.to_find, a.wall_s) == (b.seed, b.replications, b.minutes,
                                                                          b.to_find, b.wall_s)
    assert a.scenario.to_dict() == b.scenario.to_dict()


def test_result_load_round_trip_lane_with_obstacles(short_thesis, tmp_path):
    result = ss.run(short_thesis.set("obstacles.count", 15), replications=6, seed=4)
    result.save(tmp_path / "r")
    back = ss.Result.load(tmp_path / "r")
    _same(result, back)
    assert len(back.obstacles) > 0
    pd.testing.assert_frame_equal(result.mapping(), back.mapping())
    record = json.loads((tmp_path / "r" / "run.json").read_text())
    assert record["overrides"] == {"mission.duration_s": SHORT_MISSION_S, "obstacles.count": 15}  # from Python
    back.save(tmp_path / "again")  # saving a loaded result keeps its record
    assert json.loads((tmp_path / "again" / "run.json").read_text())["started"] == record["started"]


def test_result_load_round_trip_land(tmp_path):
    result = ss.run("land-puca-thesis", replications=4, seed=2)
    result.save(tmp_path / "r")
    back = ss.Result.load(tmp_path / "r")
    _same(result, back)
    assert isinstance(back, ss.LandResult) and back.target_stats() == result.target_stats()


def test_cli_out_folder_loads(tmp_path):
    out = tmp_path / "out"
    assert cli("run", "-n", "3", *SHORT, "--out", str(out), "--no-progress").returncode == 0
    back = ss.Result.load(out)
    direct = ss.run(ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", SHORT_MISSION_S), replications=3)
    pd.testing.assert_frame_equal(back.summary, direct.summary)
    assert back.stats() == direct.stats()


def test_load_of_a_folder_without_run_json_is_a_clear_error(short_thesis, tmp_path):
    ss.run(short_thesis, replications=2).save(tmp_path / "r")
    (tmp_path / "r" / "run.json").unlink()
    with pytest.raises(RunFolderError, match="no run.json"):
        ss.Result.load(tmp_path / "r")
    with pytest.raises(RunFolderError, match="not a folder"):
        ss.Result.load(tmp_path / "nowhere")
