"""The land field's replay: ``swarmsearch run land-puca-thesis --trace 0 --out DIR``, then
``swarmsearch view DIR``; the trace, the page's data and the page in Chromium (as tests/test_replay.py
does for the lane)."""

from __future__ import annotations

import base64
import gzip
from pathlib import Path

import numpy as np
import pytest

import swarmsearch as ss
from swarmsearch import replay
from swarmsearch._native import core

from conftest import cli
from replay_browser import Page, browser, decode_page, hex_rgb, near  # noqa: F401

SEED = 3
LAND_S = 1800


def land_scenario() -> ss.Scenario:
    return ss.scenarios.load("land-puca-thesis").set("mission.duration_s", LAND_S)


@pytest.fixture(scope="module")
def land_traced(tmp_path_factory) -> tuple[Path, dict]:
    """``swarmsearch run land-puca-thesis --trace 0 --out DIR`` then ``swarmsearch view DIR``."""
    folder = tmp_path_factory.mktemp("land")
    done = cli("run", "land-puca-thesis", "-n", "2", "--seed", str(SEED), "--set", f"mission.duration_s={LAND_S}",
               "--trace", "0", "--out", str(folder), "--no-progress")
    assert done.returncode == 0, done.stderr
    view = cli("view", str(folder))
    assert view.returncode == 0, view.stderr
    scenario = land_scenario()
    raw = core().trace(scenario.to_json(), str(scenario.base_dir), SEED, 0, 1)
    return folder, raw


def test_land_trace_is_the_engines_and_replication_0_of_the_run(land_traced):
    folder, raw = land_traced
    data = replay.load_trace(folder / "trace_0.npz")
    assert data["kind"] == "land-puca" and (data["seed"], data["replication"]) == (SEED, 0)
    for key in ("t", "x", "y", "mode", "loaded", "cleared"):
        np.testing.assert_array_equal(data[key], np.asarray(raw[key]).reshape(data[key].shape))
    for key in ("x_m", "y_m", "picked_s", "cleared_s"):
        np.testing.assert_array_equal(data["targets"][key], np.asarray(raw["targets"][key]))
    assert data["field"]["pile"] == pytest.approx(list(raw["pile"]))
    assert data["field"]["side_m"] == raw["side_m"] and data["end_s"] == raw["end_s"]
    row = ss.run(land_scenario(), replications=1, seed=SEED).summary.iloc[0]
    assert (data["end_s"], int(data["cleared"][-1])) == (row["end_s"], row["cleared"])
    page = replay.encode(data, every_s=1)
    frames = decode_page(page)
    assert np.abs(frames["x"] - data["x"]).max() <= 0.005 + 1e-6
    np.testing.assert_array_equal(frames["mode"], data["mode"])
    blob = base64.b64decode(page["blob"])
    blob = gzip.decompress(blob)
    loaded = np.frombuffer(blob[-data["x"].size:], dtype="u1").reshape(data["vehicles"], -1).T
    np.testing.assert_array_equal(loaded, data["loaded"])
    assert page["targets_count"] == 20 and len(page["obstacles"]["x_m"]) == 20



def test_land_result_replay_is_the_traced_page(land_traced):
    result = ss.run(land_scenario(), replications=2, seed=SEED)
    shown = result.replay(0)
    assert shown.end_s == result.summary["end_s"][0]
    assert '"kind":"land-puca"' in shown.html and "&lt;canvas" in shown._repr_html_()
    with pytest.raises(replay.TraceError, match="replication"):
        result.replay(2)

def land_group(name: str) -> str:
    """The page's kinds of land modes (replay_template.html's landGroup)."""
    if name == "search":
        return "search"
    if name in ("carry", "drop"):
        return "carry"
    return "return" if name.startswith("return") else "avoid"


def test_land_page_shows_field_pile_obstacles_vehicles_targets_and_curve(browser, land_traced):
    folder, _ = land_traced
    data = replay.load_trace(folder / "trace_0.npz")
    view = Page(browser, url=(folder / "replay_0.html").as_uri())
    view.ready()
    assert view.page.evaluate("window.replay.kind") == "land-puca"
    colours = view.page.evaluate("window.replay.colours")
    side = data["field"]["side_m"]
    # the fence, the pile and an obstacle far from every vehicle and target, in their colours
    assert any(near(p, hex_rgb(colours["fence"]), 30) for p in view.rgb(0.0, side / 2, spread=2))
    px, py, _ = data["field"]["pile"]
    pile = view.rgb(px, py, spread=0)[0]
    assert pile != hex_rgb(colours["ground"]) and not near(pile, hex_rgb(colours["ground"]), 8)
    ob, tg = data["obstacles"], data["targets"]
    i = next(i for i in range(len(ob["x_m"]))
             if np.hypot(data["x"][0] - ob["x_m"][i], data["y"][0] - ob["y_m"][i]).min() > 2
             and np.hypot(tg["x_m"] - ob["x_m"][i], tg["y_m"] - ob["y_m"][i]).min() > 1)
    assert near(view.rgb(float(ob["x_m"][i]), float(ob["y_m"][i]), spread=0)[0], hex_rgb(colours["obstacle"]))
    assert view.page.locator("#curve-title").text_content().startswith("clearance: targets at the pile")
    names = data["mode_names"]
    slider = view.page.locator("#time")
    picked, cleared = tg["picked_s"], tg["cleared_s"]
    loaded_frames = np.flatnonzero(data["loaded"].any(axis=1))
    assert len(loaded_frames) and data["cleared"][-1] > 0  # the checks below see carrying and clearing
    frames = [len(data["t"]) // 4, int(loaded_frames[len(loaded_frames) // 2]), len(data["t"]) - 1]
    for f in frames:
        t = int(data["t"][f])
        slider.fill(str(t))
        panel = view.panel()
        assert panel["identified"] == f"{int(data['cleared'][f])} / 20"
        carried = int(((picked >= 0) & (picked <= t) & ~((cleared >= 0) & (cleared <= t))).sum())
        assert view.page.locator("#p-carried").text_content() == str(carried)
        want: dict[str, int] = {}
        for code in data["mode"][f]:
            want[land_group(names[code])] = want.get(land_group(names[code]), 0) + 1
        assert {k: v for k, v in panel["modes"].items() if v} == want
        for v in range(data["vehicles"]):  # the page's vehicle is the trace's
            shown = view.page.evaluate(f"window.replay.vehicle({v}, {t})")
            assert shown["x"] == pytest.approx(float(data["x"][f][v]), abs=0.01)
            assert shown["mode"] == names[data["mode"][f][v]] and shown["loaded"] == bool(data["loaded"][f][v])
    # a vehicle carrying a target shows the carried colour where it is
    f = frames[1]
    slider.fill(str(int(data["t"][f])))
    v = int(np.flatnonzero(data["loaded"][f])[0])
    assert any(near(p, hex_rgb(colours["carried"]), 20) for p in view.rgb(float(data["x"][f][v]), float(data["y"][f][v])))
    # the targets at the pile are drawn in it (green) by the end
    slider.fill(str(int(data["t"][-1])))
    assert any(near(p, hex_rgb(colours["identified"]), 20) for p in view.rgb(px, py, spread=12))
    # the map takes most of the window (the field beside the panel)
    height = view.page.evaluate("document.getElementById('map').getBoundingClientRect().height")
    assert height > 0.8 * 640
    view.close()


def screenshot(out: Path) -> None:
    """Replication 0 (seed 1) of the bundled land scenario, 2 min 40 s in, as docs/img/replay-land.png."""
    import tempfile

    from playwright.sync_api import sync_playwright

    from replay_browser import CHROMIUM, CHROMIUM_ARGS

    with tempfile.TemporaryDirectory() as tmp:
        path = replay.save_trace(ss.scenarios.load("land-puca-thesis"), 1, 0, tmp)
        page = replay.write_page(replay.load_trace(path), Path(tmp) / "replay.html")
        with sync_playwright() as p:
            b = p.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
            view = b.new_page(viewport={"width": 1280, "height": 720}, device_scale_factor=1)
            view.goto(page.as_uri() + "#t=160")
            view.wait_for_function("window.replay && window.replay.ready")
            out.parent.mkdir(parents=True, exist_ok=True)
            view.screenshot(path=str(out))
            b.close()


if __name__ == "__main__":
    import sys

    if sys.argv[1:] == ["--screenshot"]:
        target = Path(__file__).resolve().parent.parent / "docs" / "img" / "replay-land.png"
        screenshot(target)
        print(target)
