"""Shared helpers: the bundled thesis scenario shortened to a quick mission, and a CLI runner."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import swarmsearch as ss

TESTS = Path(__file__).parent
BAD_SCENARIOS = TESTS / "bad_scenarios"

# The thesis lane with a 30-minute mission: every test run stays well under a second of engine time.
SHORT_MISSION_S = 1800
SHORT = ["--set", f"mission.duration_s={SHORT_MISSION_S}"]


def cli(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    """Run ``python -m swarmsearch ARGS`` as a separate process (stdin closed, output captured)."""
    return subprocess.run(
        [sys.executable, "-m", "swarmsearch", *args],
        capture_output=True,
        text=True,
        stdin=subprocess.DEVNULL,
        timeout=timeout,
    )


def kill_study_midway(study: Path, out: Path, chunks: int = 3) -> None:
    """Start ``swarmsearch study STUDY --out OUT`` (chunks of 2, one thread) and kill -9 it once
    at least ``chunks`` chunk files are written; fails if the study ends first."""
    command = [sys.executable, "-m", "swarmsearch", "study", str(study), "--out", str(out), "--chunk", "2",
               "--threads", "1", "--no-progress", "-q"]
    proc = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    folder = out / "data" / "replications"
    deadline = time.monotonic() + 120
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if folder.is_dir() and sum(1 for n in os.listdir(folder) if n.startswith("c")) >= chunks:
                break
            time.sleep(0.002)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    assert proc.returncode == -signal.SIGKILL, "the study ended before it could be killed"


def stop_after(chunks: int):
    """An ``on_chunk`` callback for a study or an atlas that presses Ctrl-C (raises
    KeyboardInterrupt) when its ``chunks``-th chunk is done."""
    done = []

    def stop(cell, first, count):
        done.append(cell)
        if len(done) == chunks:
            raise KeyboardInterrupt

    return stop


@pytest.fixture
def short_thesis() -> ss.Scenario:
    """The bundled surf-zone scenario with a 30-minute mission."""
    return ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", SHORT_MISSION_S)
