"""The replay draws the landing craft's corridor ([risk], issue #26): the trace keeps the route
and width (through its file too), and the page shades the corridor and says so in its legend."""

from __future__ import annotations

import numpy as np

import swarmsearch as ss
from replay_browser import Page, browser, near  # noqa: F401
from swarmsearch import replay

LANE_RGB = (0xF4, 0xEC, 0xD9)  # the page's lane colour (tests/test_replay.py)


def test_the_trace_keeps_the_corridor_and_the_page_shades_it(browser, tmp_path):
    sc = ss.scenarios.load("surf-zone-thesis").with_overrides(
        ["mission.duration_s=60", "risk.corridor_m=[[10.0, 0.0], [10.0, 300.0]]", "risk.width_m=8.0"])
    data = replay.load_trace(replay.save_trace(sc, 3, 0, tmp_path, every_s=5))
    assert data["lane"]["corridor"] == {"points_m": [[10.0, 0.0], [10.0, 300.0]], "width_m": 8.0}
    plain = replay.trace(ss.scenarios.load("surf-zone-thesis").with_overrides(["mission.duration_s=60"]), 3, 0, 5)
    assert "corridor" not in plain["lane"]
    out = replay.write_page(data, tmp_path / "risk.html", compress=False)
    view = Page(browser, url=out.as_uri())
    view.ready()
    tx, ty = np.asarray(data["targets"]["x_m"]), np.asarray(data["targets"]["y_m"])
    shaded = clear = 0
    for y in np.linspace(20, 280, 14):
        if np.hypot(tx - 10.0, ty - y).min() < 4 or np.hypot(tx - 30.0, ty - y).min() < 4:
            continue
        # inside the corridor (2 m off its route: not on the dashed line), and 20 m away from it
        assert not any(near(p, LANE_RGB, tol=3) for p in view.rgb(12.0, y, spread=1)), y
        assert any(near(p, LANE_RGB, tol=3) for p in view.rgb(30.0, y, spread=1)), y
        shaded += 1
        clear += 1
    assert shaded > 5 and clear > 5
    assert "craft's corridor (8 m wide)" in view.page.inner_text("body")
    view.close()
