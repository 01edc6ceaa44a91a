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


def test_gather_names_the_failed_chunk_and_cancels_the_rest():
    # the one gather loop of studies and atlases, on stand-ins for Dask's futures and client
    from swarmsearch.study.run import gather
    from swarmsearch.study.spec import ChunkFailedError

    class Future:
        def __init__(self, value):
            self.value, self.released = value, False

        def result(self):
            if isinstance(self.value, Exception):
                raise self.value
            return self.value

        def release(self):
            self.released = True

    class Finished:
        def __init__(self, futures):
            self.left = list(futures)

        def is_empty(self):
            return not self.left

        def has_ready(self):
            return True

        def next_batch(self, block=False):
            return [self.left.pop(0)]

    class Distributed:
        as_completed = Finished

    class Client:
        def __init__(self):
            self.cancelled = []

        def cancel(self, futures):
            self.cancelled.extend(futures)

    good, bad, late = Future("raw"), Future(ValueError("boom")), Future("never read")
    futures = {good: (3, 0, 10), bad: (3, 10, 10), late: (4, 0, 10)}
    handled, steps, client = [], [], Client()
    with pytest.raises(ChunkFailedError, match=r"^chunk 10\.\.19 of atlas cell 3 failed on Dask: ValueError: boom$"):
        gather(Distributed, client, futures, 60.0, "tcp://x", "atlas cell", lambda *a: handled.append(a), steps.append)
    assert handled == [(3, 0, 10, "raw")] and steps == [1] and good.released
    assert client.cancelled == [late]
