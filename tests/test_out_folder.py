"""Data safety of a result's folder (issue 27): ``run --out`` into a folder that holds files is
refused without ``--force``; with it the new result is swapped in whole (no stale files of the
old run), and a crash or kill -9 mid-write leaves the old result; ``Result.save`` likewise with
``overwrite=True``."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest

import swarmsearch as ss
from conftest import SHORT, cli
from swarmsearch import stored
from swarmsearch.cli import main
from swarmsearch.folder_swap import FolderInUseError
from swarmsearch.scenario import load as load_scenario

OBSTACLES = ["--set", "obstacles.count=5"]
BASE = ["run", "-n", "6", "--no-progress", "--json", *SHORT]


def _old(tmp_path, name="r"):
    """A run with obstacles and coverage maps in ``tmp_path/name``."""
    out = tmp_path / name
    done = cli(*BASE, "--seed", "1", *OBSTACLES, "--coverage", "100", "--out", str(out))
    assert done.returncode == 0, done.stderr[-2000:]
    names = {p.name for p in out.iterdir()}
    assert {"obstacles.parquet", "coverage.parquet", "swept.parquet", "coverage.png", "mapping.png"} <= names
    return out, names


def _only(tmp_path, *names):
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names)  # no partial folder left visible


def test_run_out_into_a_result_is_refused_without_force(tmp_path):
    out, names = _old(tmp_path)
    before = (out / "summary.parquet").read_bytes()
    done = cli(*BASE, "--seed", "2", "--out", str(out))
    assert done.returncode == 2
    assert f"--out {out}" in done.stderr and "--force" in done.stderr
    assert done.stdout == ""  # refused before the run
    assert {p.name for p in out.iterdir()} == names and (out / "summary.parquet").read_bytes() == before
    back = ss.Result.load(out)
    assert back.seed == 1 and len(back.obstacles) > 0 and back.coverage_maps is not None
    _only(tmp_path, "r")


def test_run_out_force_replaces_the_result_whole(tmp_path):
    out, _ = _old(tmp_path)
    done = cli(*BASE, "--seed", "2", "--out", str(out), "--force")
    assert done.returncode == 0, done.stderr[-2000:]
    names = {p.name for p in out.iterdir()}
    assert not names & {"obstacles.parquet", "mapped.parquet", "coverage.parquet", "swept.parquet",
                        "coverage.png", "mapping.png"}
    back = ss.Result.load(out)
    assert back.seed == 2 and len(back.obstacles) == 0 and back.coverage_maps is None
    _only(tmp_path, "r")


def test_an_empty_folder_is_fine_without_force(tmp_path):
    (tmp_path / "r").mkdir()
    done = cli(*BASE, "--out", str(tmp_path / "r"))
    assert done.returncode == 0, done.stderr[-2000:]
    assert ss.Result.load(tmp_path / "r").replications == 6
    _only(tmp_path, "r")


def test_run_out_through_a_symlink(tmp_path):
    out, names = _old(tmp_path)
    link = tmp_path / "link"
    link.symlink_to(out, target_is_directory=True)
    done = cli(*BASE, "--seed", "2", "--out", str(link))
    assert done.returncode == 2 and "--force" in done.stderr and str(link) in done.stderr
    assert {p.name for p in out.iterdir()} == names and ss.Result.load(out).seed == 1
    done = cli(*BASE, "--seed", "2", "--out", str(link), "--force")
    assert done.returncode == 0, done.stderr[-2000:]
    assert link.is_symlink() and os.readlink(link) == str(out)  # the link kept, its folder replaced
    back = ss.Result.load(link)
    assert back.seed == 2 and len(back.obstacles) == 0 and not (out / "obstacles.parquet").exists()
    _only(tmp_path, "r", "link")


def test_a_crash_mid_write_leaves_the_old_result(tmp_path, monkeypatch, capsys):
    out, names = _old(tmp_path)
    calls = []
    append = stored.RunFolder.append

    def failing(self, name, frame, csv=False):
        calls.append(name)
        if len(calls) > 2:
            raise OSError(28, "No space left on device (simulated)")
        append(self, name, frame, csv)

    monkeypatch.setattr(stored.RunFolder, "append", failing)
    with pytest.raises(OSError, match="simulated"):
        main(["run", "-n", "40", "--seed", "2", "--no-progress", *SHORT, "--out", str(out), "--force"])
    assert len(calls) == 3
    assert {p.name for p in out.iterdir()} == names
    back = ss.Result.load(out)
    assert back.seed == 1 and len(back.obstacles) > 0 and back.coverage_maps is not None
    _only(tmp_path, "r")  # the partial folder removed


def test_a_kill_9_mid_run_leaves_the_old_result(tmp_path):
    out, names = _old(tmp_path)
    before = pd.read_parquet(out / "summary.parquet")
    proc = subprocess.Popen([sys.executable, "-m", "swarmsearch", *BASE, "-n", "200000", "--seed", "2",
                             "--out", str(out), "--force"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, stdin=subprocess.DEVNULL)
    partial = tmp_path / f".r.partial-{proc.pid}"
    deadline = time.monotonic() + 120
    while not (partial / "summary.parquet").exists() and time.monotonic() < deadline:
        assert proc.poll() is None, "the run ended before it could be killed"
        time.sleep(0.05)
    assert (partial / "summary.parquet").exists()
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert {p.name for p in out.iterdir()} == names  # no stray summary or mapped.parquet mixed in
    back = ss.Result.load(out)
    assert back.seed == 1 and len(back.obstacles) > 0
    pd.testing.assert_frame_equal(pd.read_parquet(out / "summary.parquet"), before)


def test_result_save_refuses_a_folder_holding_files_unless_overwrite(tmp_path):
    short = load_scenario("surf-zone-thesis").with_overrides(["mission.duration_s=1800"])
    old = ss.run(short.with_overrides(["obstacles.count=5"]), replications=3, seed=1)
    new = ss.run(short, replications=3, seed=2)
    out = old.save(tmp_path / "r")
    assert len(ss.Result.load(out).obstacles) > 0
    with pytest.raises(FolderInUseError, match="overwrite=True"):
        new.save(out)
    assert ss.Result.load(out).seed == 1
    new.save(out, overwrite=True)
    back = ss.Result.load(out)
    assert back.seed == 2 and len(back.obstacles) == 0 and not (out / "obstacles.parquet").exists()
    assert not (out / "mapped.parquet").exists()
    _only(tmp_path, "r")
    back.save(tmp_path / "again")  # a loaded result saves to another folder
    assert ss.Result.load(tmp_path / "again").seed == 2


def test_a_streamed_run_into_a_folder_holding_files_is_refused(tmp_path):
    short = load_scenario("surf-zone-thesis").with_overrides(["mission.duration_s=1800", "obstacles.count=5"])
    first = ss.run(short, replications=3, seed=1, out=tmp_path / "o")
    first.save(tmp_path / "o")
    names = {p.name for p in (tmp_path / "o").iterdir()}
    with pytest.raises(FolderInUseError, match="already holds files"):
        ss.run(short.with_overrides(["obstacles.count=0"]), replications=3, seed=2, out=tmp_path / "o")
    assert {p.name for p in (tmp_path / "o").iterdir()} == names and ss.Result.load(tmp_path / "o").seed == 1
