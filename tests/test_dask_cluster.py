"""A study on a real Dask cluster: ``dask scheduler`` and two ``dask worker`` processes on
127.0.0.1 (free ports, bounded in time, stopped by the test), driven through ``--dask tcp://...``.
It must equal the local run, and still complete, exactly once per (cell, replication), when one
worker is killed mid-study."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from conftest import TESTS
from swarmsearch.study import load_study
from swarmsearch.study.data import open_study
from swarmsearch.study.run import run_study

pytest.importorskip("distributed")

STARTUP_S = 60  # the scheduler and both workers must be up within this
STUDY_S = 240  # a study on the cluster must finish within this


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start(args: list[str], log: Path) -> subprocess.Popen:
    """A Dask process in a session of its own (so its nanny and worker die together)."""
    return subprocess.Popen([sys.executable, "-m", *args], stdin=subprocess.DEVNULL, stdout=log.open("wb"),
                            stderr=subprocess.STDOUT, start_new_session=True)


def stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)


class Cluster:
    """A scheduler and two single-threaded workers on 127.0.0.1."""

    def __init__(self, folder: Path) -> None:
        self.address = f"tcp://127.0.0.1:{free_port()}"
        port = self.address.rsplit(":", 1)[1]
        self.scheduler = start(["distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", port,
                                "--dashboard-address", f"127.0.0.1:{free_port()}"], folder / "scheduler.log")
        self.workers = [
            start(["distributed.cli.dask_worker", self.address, "--nthreads", "1", "--nworkers", "1",
                   "--host", "127.0.0.1", "--dashboard-address", f"127.0.0.1:{free_port()}",
                   "--local-directory", str(folder / f"w{i}")], folder / f"worker{i}.log")
            for i in range(2)
        ]
        self.wait_for_workers(2)

    def wait_for_workers(self, n: int) -> None:
        from distributed import Client

        with Client(self.address, timeout=STARTUP_S) as client:
            client.wait_for_workers(n, timeout=STARTUP_S)

    def close(self) -> None:
        for proc in [*self.workers, self.scheduler]:
            stop(proc)


@pytest.fixture
def cluster(tmp_path):
    c = Cluster(tmp_path)
    try:
        yield c
    finally:
        c.close()


def study_cli(study: Path, out: Path, address: str, *extra: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "swarmsearch", "study", str(study), "--out", str(out),
                             "--dask", address, "--no-progress", "-q", *extra],
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def assert_same_study(a: Path, b: Path) -> None:
    x, y = open_study(a), open_study(b)
    pd.testing.assert_frame_equal(x.replication_rows, y.replication_rows)
    pd.testing.assert_frame_equal(x.curves, y.curves)
    pd.testing.assert_frame_equal(x.target_sums, y.target_sums)


def test_study_on_a_real_cluster_equals_the_local_run(cluster, tmp_path):
    study = TESTS / "studies" / "small.toml"
    run_study(load_study(study), tmp_path / "local", chunk=5)
    proc = study_cli(study, tmp_path / "cluster", cluster.address, "--chunk", "3")
    out, err = proc.communicate(timeout=STUDY_S)
    assert proc.returncode == 0, err
    assert_same_study(tmp_path / "local", tmp_path / "cluster")


def test_a_killed_worker_does_not_lose_or_repeat_a_replication(cluster, tmp_path):
    # 2 cells x 240 replications of a 30-minute mission in chunks of 4: 120 Dask tasks, several
    # seconds on two single-threaded workers, so one can be killed part-way.
    study = tmp_path / "kill.toml"
    study.write_text('name = "kill"\nscenario = "surf-zone-thesis"\nreplications = 240\nseed = 3\n'
                     '[set]\n"mission.duration_s" = 1800\n[axes]\n"fleet.vehicles" = [25, 50]\n', encoding="utf-8")
    proc = study_cli(study, tmp_path / "cluster", cluster.address, "--chunk", "4")
    folder = tmp_path / "cluster" / "data" / "replications"
    deadline = time.monotonic() + STUDY_S
    while time.monotonic() < deadline and proc.poll() is None:
        if folder.is_dir() and sum(1 for n in os.listdir(folder) if n.startswith("c")) >= 4:
            break
        time.sleep(0.01)
    assert proc.poll() is None, "the study ended before a worker could be killed"
    stop(cluster.workers[0])
    out, err = proc.communicate(timeout=STUDY_S)
    assert proc.returncode == 0, err

    rows = open_study(tmp_path / "cluster").replication_rows
    assert len(rows) == 2 * 240
    assert not rows.duplicated(["cell", "replication"]).any()
    run_study(load_study(study), tmp_path / "local", chunk=40)
    assert_same_study(tmp_path / "local", tmp_path / "cluster")
