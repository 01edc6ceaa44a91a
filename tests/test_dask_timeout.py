"""A study on a Dask scheduler with no worker (issue #18): it says what it waits for and, after
``--dask-timeout``, exits 2 keeping the chunks done so far."""

from __future__ import annotations

import os
import subprocess
import sys
import time

import pytest

from conftest import TESTS, kill_study_midway

pytest.importorskip("distributed")

from test_dask_cluster import STARTUP_S, free_port, start, stop  # noqa: E402


def test_a_scheduler_without_workers_times_out_keeping_the_chunks(tmp_path):
    study = TESTS / "studies" / "small.toml"
    out = tmp_path / "s"
    kill_study_midway(study, out, chunks=3)
    folder = out / "data" / "replications"
    address = f"tcp://127.0.0.1:{free_port()}"
    scheduler = start(["distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", address.rsplit(":", 1)[1],
                       "--dashboard-address", f"127.0.0.1:{free_port()}"], tmp_path / "scheduler.log")
    try:
        from distributed import Client

        with Client(address, timeout=STARTUP_S):
            pass
        before = sorted(os.listdir(folder))
        started = time.monotonic()
        done = subprocess.run([sys.executable, "-m", "swarmsearch", "study", str(study), "--out", str(out),
                               "--dask", address, "--dask-timeout", "3", "--no-progress", "-q"],
                              capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=120)
        assert done.returncode == 2, done.stderr
        assert "Traceback" not in done.stderr
        assert "waiting for a Dask worker" in done.stderr and "--dask-timeout" in done.stderr
        assert "chunks done so far are kept" in done.stderr
        assert time.monotonic() - started < 90
        assert sorted(n for n in os.listdir(folder) if not n.startswith(".")) == [n for n in before if not n.startswith(".")]
    finally:
        stop(scheduler)
    again = subprocess.run([sys.executable, "-m", "swarmsearch", "study", str(study), "--out", str(out), "--no-progress",
                            "-q"], capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=120)
    assert again.returncode == 0 and "already done" in again.stderr


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf"])
def test_a_bad_dask_timeout_is_refused(tmp_path, value):
    done = subprocess.run([sys.executable, "-m", "swarmsearch", "study", str(TESTS / "studies" / "small.toml"),
                           "--out", str(tmp_path / "s"), "--dask", "local:1", "--dask-timeout", value],
                          capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=60)
    assert done.returncode == 2 and "--dask-timeout" in done.stderr and "Traceback" not in done.stderr
