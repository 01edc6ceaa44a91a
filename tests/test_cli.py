"""The swarmsearch command end to end, as a separate process."""

from __future__ import annotations

import json
import os
import pty
import select
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

import swarmsearch as ss
from conftest import SHORT, SHORT_MISSION_S, cli

N = 8

JSON_KEYS = {
    "replications", "seed", "threats", "mean_end_min", "ci95_end_min", "mean_identified",
    "ci95_identified", "mean_encounters", "mean_classifications", "identified_by_minute",
    "vehicle_steps", "wall_s",
}


def test_run_json_prints_one_consistent_object():
    done = cli("run", "-n", str(N), "--seed", "3", *SHORT, "--json")
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)  # the whole of stdout is one JSON object
    assert JSON_KEYS <= set(out)
    assert out["replications"] == N and out["seed"] == 3
    curve = out["identified_by_minute"]
    assert len(curve) == SHORT_MISSION_S // 60 + 1
    assert np.all(np.diff(curve) >= 0)
    assert curve[-1] == pytest.approx(out["mean_identified"])
    assert 0 <= out["mean_identified"] <= out["threats"]
    assert 0 < out["mean_end_min"] <= SHORT_MISSION_S / 60
    assert out["ci95_end_min"] >= 0 and out["ci95_identified"] >= 0
    assert out["vehicle_steps"] > 0 and out["wall_s"] > 0


def test_run_json_matches_the_python_api():
    done = cli("run", "-n", "4", "--seed", "9", *SHORT, "--json", "--threads", "1")
    assert done.returncode == 0, done.stderr
    api = ss.run(ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", SHORT_MISSION_S),
                 replications=4, seed=9)
    cli_out, api_out = json.loads(done.stdout), api.to_json_dict()
    for key in ("mean_end_min", "mean_identified", "identified_by_minute", "vehicle_steps"):
        assert cli_out[key] == api_out[key]


def test_run_table_without_json():
    done = cli("run", "-n", "2", *SHORT, "--no-progress")
    assert done.returncode == 0, done.stderr
    for words in ("mission end time", "threats identified", "encounters", "false alarms", "vehicle-steps/s"):
        assert words in done.stdout


def test_run_out_writes_five_files_that_read_back(tmp_path):
    out = tmp_path / "results"
    done = cli("run", "-n", str(N), *SHORT, "--out", str(out), "--json")
    assert done.returncode == 0, done.stderr
    js = json.loads(done.stdout)
    names = {p.name for p in out.iterdir()}
    assert names >= {"summary.parquet", "curves.parquet", "targets.csv", "scenario.toml", "clearance.png"}

    summary = pq.read_table(out / "summary.parquet").to_pandas()
    assert len(summary) == N and {"end_s", "end_min", "identified"} <= set(summary.columns)
    curves = pd.read_parquet(out / "curves.parquet")
    assert len(curves) == N * (SHORT_MISSION_S // 60 + 1)
    assert list(curves.columns) == ["replication", "minute", "identified"]
    targets = pd.read_csv(out / "targets.csv")
    assert (targets["kind"] == "threat").sum() == js["threats"]
    assert {"x_m", "y_m", "encounters", "to", "nto"} <= set(targets.columns)
    saved = ss.Scenario.from_toml(out / "scenario.toml")
    assert saved.get("mission.duration_s") == SHORT_MISSION_S
    assert saved.check() == []
    assert (out / "clearance.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_unknown_key_exits_2_naming_the_path():
    done = cli("run", "-n", "2", "--set", "fleet.vehicle=3")
    assert done.returncode == 2
    assert "fleet.vehicle" in done.stderr
    assert "Traceback" not in done.stderr and done.stdout == ""


def test_set_without_equals_exits_2():
    done = cli("run", "-n", "2", "--set", "fleet.vehicles")
    assert done.returncode == 2
    assert "KEY=VALUE" in done.stderr and "Traceback" not in done.stderr


def test_bad_replications_exit_2():
    done = cli("run", "-n", "0", *SHORT)
    assert done.returncode == 2
    assert "replications" in done.stderr and "Traceback" not in done.stderr


def test_validate_and_scenarios():
    ok = cli("validate", "surf-zone-thesis", "--set", "fleet.vehicles=50")
    assert ok.returncode == 0 and ok.stdout.strip() == "ok"
    bad = cli("validate", "surf-zone-thesis", "--set", "sensor.pcc=1.5")
    assert bad.returncode == 2 and "sensor.pcc" in bad.stderr
    listed = cli("scenarios")
    assert listed.returncode == 0 and "surf-zone-thesis" in listed.stdout


def test_validate_defaults_to_the_scenario_run_defaults_to():
    from swarmsearch.cli import build_parser
    parser = build_parser()
    assert parser.parse_args(["validate"]).scenario == parser.parse_args(["run"]).scenario
    bad = cli("validate", "--set", "sensor.pcc=1.5")
    assert bad.returncode == 2 and "sensor.pcc" in bad.stderr and "Traceback" not in bad.stderr
    ok = cli("validate", "--set", "fleet.vehicles=50")
    assert ok.returncode == 0 and ok.stdout.strip() == "ok", ok.stderr


def test_unknown_scenario_name_exits_2():
    done = cli("run", "no-such-scenario", "-n", "1")
    assert done.returncode == 2
    assert "surf-zone-thesis" in done.stderr and "Traceback" not in done.stderr



def test_progress_on_a_terminal_and_ctrl_c_exits_130_without_traceback():
    """On a terminal the bar is drawn (on stderr); Ctrl-C during the first chunk exits 130 cleanly."""
    leader, follower = pty.openpty()
    # as from a terminal, Ctrl-C at its default in the child, also where this test runs in a job
    # that ignores SIGINT (a shell's background job does, and a child inherits that)
    launch = ("import runpy, signal; signal.signal(signal.SIGINT, signal.default_int_handler); "
              "runpy.run_module('swarmsearch', run_name='__main__', alter_sys=True)")
    proc = subprocess.Popen(
        [sys.executable, "-c", launch, "run", "-n", "1000000", *SHORT],
        stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=follower,
    )
    os.close(follower)
    seen, deadline = b"", time.monotonic() + 120
    try:
        while b"replications" not in seen and time.monotonic() < deadline:
            ready, _, _ = select.select([leader], [], [], 1.0)
            if ready:
                seen += os.read(leader, 4096)
        assert b"replications" in seen, seen  # the bar: the engine is running its first chunk
        proc.send_signal(signal.SIGINT)
        while proc.poll() is None and time.monotonic() < deadline:
            if select.select([leader], [], [], 0.2)[0]:
                try:
                    seen += os.read(leader, 4096)
                except OSError:  # the child closed the terminal
                    break
        proc.wait(timeout=max(1.0, deadline - time.monotonic()))
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.communicate()
        os.close(leader)
    text = seen.decode("utf-8", "replace")
    assert proc.returncode == 130, text
    assert "interrupted" in text and "Traceback" not in text
