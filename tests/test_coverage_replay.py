"""The replay viewer's optional coverage overlay (issue #16): a run with ``--coverage`` and
``--trace`` gives a page with a "coverage" checkbox that draws P(swept) per grid cell."""

from __future__ import annotations

import json
import re

import numpy as np
import pandas as pd
import pytest

from conftest import SHORT, cli
from replay_browser import Page, browser  # noqa: F401

LANE_RGB = (0xF4, 0xEC, 0xD9)


@pytest.fixture(scope="module")
def covered(tmp_path_factory):
    out = tmp_path_factory.mktemp("covered")
    done = cli("run", "-n", "6", "--seed", "1", *SHORT, "--coverage", "3", "--coverage-times", "10,30",
               "--trace", "0", "--out", str(out), "--no-progress")
    assert done.returncode == 0, done.stderr
    done = cli("view", str(out))
    assert done.returncode == 0, done.stderr
    return out


def page_data(path) -> dict:
    text = path.read_text(encoding="utf-8")
    return json.loads(re.search(r'<script type="application/json" id="replay-data">(.*?)</script>', text, re.S)[1])


def test_the_page_carries_the_run_maps(covered):
    data = page_data(covered / "replay_0.html")
    frame = pd.read_parquet(covered / "coverage.parquet")
    overlay = data["coverage"]
    assert overlay["cell_m"] == 3.0 and overlay["times_s"] == [600, 1800]
    import base64

    p = np.frombuffer(base64.b64decode(overlay["p_swept"]), dtype=np.uint8) / 255
    np.testing.assert_allclose(p, frame["p_swept"].to_numpy(), atol=0.5 / 255)


def test_a_page_without_coverage_has_no_overlay(tmp_path):
    done = cli("run", "-n", "2", *SHORT, "--trace", "0", "--out", str(tmp_path), "--no-progress")
    assert done.returncode == 0, done.stderr
    assert cli("view", str(tmp_path)).returncode == 0
    assert "coverage" not in page_data(tmp_path / "replay_0.html")


def test_the_checkbox_draws_the_swept_cells(browser, covered):  # noqa: F811
    frame = pd.read_parquet(covered / "coverage.parquet")
    targets = pd.read_csv(covered / "targets.csv")
    end = frame[frame["time_min"] == 30.0]
    # a cell every replication swept by 30 min, away from the targets
    far = [np.hypot(targets["x_m"] - x, targets["y_m"] - y).min() > 4 if len(targets) else True
           for x, y in zip(end["x_m"], end["y_m"])]
    spot = end[(end["p_swept"] == 1.0) & np.asarray(far)].iloc[len(end) // 7 % 5]
    view = Page(browser, url=(covered / "replay_0.html").as_uri())
    view.ready()
    assert view.page.locator("#coverage-control").is_visible()
    view.page.select_option("#trail", "0")
    view.page.keyboard.press("End")
    x, y = float(spot["x_m"]), float(spot["y_m"])
    plain = view.rgb(x, y, spread=0)[0]
    view.page.check("#coverage")
    shaded = view.rgb(x, y, spread=0)[0]
    assert view.page.evaluate("document.getElementById('map').dataset.coverageTime") == "1800"
    assert shaded != plain and shaded[2] > shaded[0], (plain, shaded)  # the overlay's blue over the sand
    # before the first map time (10 min) nothing is drawn
    view.page.locator("#time").fill("300")
    assert view.page.evaluate("document.getElementById('map').dataset.coverageTime") == ""
    view.close()


def test_the_replay_of_a_result_with_coverage_carries_its_maps():
    import swarmsearch as ss
    from conftest import SHORT_MISSION_S

    scenario = ss.scenarios.load("surf-zone-thesis").with_overrides([f"mission.duration_s={SHORT_MISSION_S}"])
    result = ss.run(scenario, replications=3, seed=5, coverage=4.0, coverage_times=[15, 30])
    page = result.replay(1).html
    data = json.loads(re.search(r'<script type="application/json" id="replay-data">(.*?)</script>', page, re.S)[1])
    assert data["coverage"]["times_s"] == [900, 1800] and data["coverage"]["cell_m"] == 4.0
    assert len(data["coverage"]["x_m"]) == result.coverage_maps.cells
    assert "coverage" not in json.loads(re.search(
        r'<script type="application/json" id="replay-data">(.*?)</script>',
        ss.run(scenario, replications=1).replay(0).html, re.S)[1])
