"""Shared helpers: the bundled thesis scenario shortened to a quick mission, and a CLI runner."""

from __future__ import annotations

import subprocess
import sys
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


@pytest.fixture
def short_thesis() -> ss.Scenario:
    """The bundled surf-zone scenario with a 30-minute mission."""
    return ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", SHORT_MISSION_S)
