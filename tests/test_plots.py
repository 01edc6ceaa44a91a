"""Figures: several results on one axes, the one 95% convention, titles naming the overrides,
trace plots (minutes=, legend outside, path colours), the mapping figure and mapped % with
rocks; the small CLI fixes that go with them (help text, --trace messages, a missing dask).

``python tests/test_plots.py --save DIR`` writes the figures these tests draw, to look at.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from matplotlib.colors import to_rgb

import swarmsearch as ss
from swarmsearch.plots.clearance import CURVE_GID
from swarmsearch.stats import goal

from conftest import cli

MINUTES = 40


def lane(**sets) -> ss.Scenario:
    scenario = ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", MINUTES * 60)
    for key, value in sets.items():
        scenario = scenario.set(key.replace("__", "."), value)
    return scenario


def land(**sets) -> ss.Scenario:
    scenario = ss.scenarios.load("land-puca-thesis").set("mission.duration_s", MINUTES * 60)
    for key, value in sets.items():
        scenario = scenario.set(key.replace("__", "."), value)
    return scenario


@pytest.fixture(scope="module")
def two_lanes():
    return (ss.run(lane(fleet__vehicles=25), replications=6, seed=1),
            ss.run(lane(fleet__vehicles=50), replications=6, seed=1))


@pytest.fixture(scope="module")
def land_result():
    return ss.run(land(), replications=6, seed=2)


def curves(ax):
    return [line for line in ax.get_lines() if line.get_gid() == CURVE_GID]


def goal_lines(ax):
    return [line for line in ax.get_lines() if (line.get_gid() or "").startswith("swarmsearch-goal-")]


# -- several results on one axes -------------------------------------------------------------
def test_two_labelled_results_give_two_legend_entries_in_two_colours(two_lanes):
    a, b = two_lanes
    ax = a.plot_clearance(label="25 vehicles")
    assert b.plot_clearance(ax=ax, label="50 vehicles") is ax
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels.count("25 vehicles") == 1 and labels.count("50 vehicles") == 1
    assert len(labels) == 3  # the two curves and one 95% line
    drawn = curves(ax)
    assert [line.get_label() for line in drawn] == ["25 vehicles", "50 vehicles"]
    assert to_rgb(drawn[0].get_color()) != to_rgb(drawn[1].get_color())
    # each band in its curve's colour
    bands = ax.collections
    assert len(bands) == 2
    for line, band in zip(drawn, bands):
        assert np.allclose(band.get_facecolor()[0][:3], to_rgb(line.get_color()))
    assert len(goal_lines(ax)) == 1  # the 95% line once per axes
    # the title names what both runs share (not the fleet, which differs)
    assert "mission.duration_s=2400" in ax.get_title() and "fleet.vehicles" not in ax.get_title()


def test_color_is_taken_and_the_default_label_names_the_overrides(two_lanes):
    a, b = two_lanes
    ax = a.plot_clearance(color="#123456")
    b.plot_clearance(ax=ax)
    first, second = curves(ax)
    assert to_rgb(first.get_color()) == to_rgb("#123456")
    assert first.get_label() == "mean identified"
    assert "fleet.vehicles=50" in second.get_label()
    assert to_rgb(second.get_color()) != to_rgb(first.get_color())


def test_mapping_figures_share_an_axes_too():
    a = ss.run(lane(obstacles__count=20), replications=4, seed=3)
    b = ss.run(lane(obstacles__count=20, fleet__vehicles=50), replications=4, seed=3)
    ax = a.plot_mapping(label="25")
    b.plot_mapping(ax=ax, label="50", color="C5")
    drawn = curves(ax)
    assert [line.get_label() for line in drawn] == ["25", "50"]
    assert to_rgb(drawn[1].get_color()) == to_rgb("C5")
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["25", "50"]


# -- the 95% convention and the titles ----------------------------------------------------------
def test_the_95_line_is_ceil_of_095_n_on_both_kinds(two_lanes, land_result):
    a = two_lanes[0]
    ax = a.plot_clearance()
    (line,) = goal_lines(ax)
    assert line.get_ydata()[0] == goal(a.threats) == 55  # 57 threats: ceil(54.15)
    assert f"({goal(a.threats)})" in line.get_label()
    ax = land_result.plot_clearance()
    (line,) = goal_lines(ax)
    assert line.get_ydata()[0] == goal(20) == 19
    ticks = ax.get_yticks()
    assert np.allclose(ticks, np.round(ticks))  # whole targets, not half-target ticks
    assert "targets cleared" in ax.get_ylabel()


def test_titles_name_the_overrides(two_lanes, land_result):
    ax = two_lanes[1].plot_clearance()
    assert "fleet.vehicles=50" in ax.get_title() and "mission.duration_s=2400" in ax.get_title()
    ax = land_result.plot_clearance()
    assert "mission.duration_s=2400" in ax.get_title()
    plain = ss.run("surf-zone-thesis", replications=2, seed=1).plot_clearance()
    assert "\n" not in plain.get_title()  # no overrides, no second line


def test_land_has_no_theory_curves(land_result):
    with pytest.raises(ValueError, match="theory"):
        land_result.plot_clearance(theory=True)


# -- trace plots ------------------------------------------------------------------------------------
def test_lane_trace_minutes_legend_outside_and_path_colours(two_lanes):
    from swarmsearch.plots.lane import TARGET_COLOURS

    a = two_lanes[0]
    full = a.plot_trace(0, every_s=10)
    short = a.plot_trace(0, every_s=10, minutes=10)
    paths = lambda ax: [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 5 and ln.get_linestyle() == "-"]
    assert max(len(ln.get_xdata()) for ln in paths(short)) < max(len(ln.get_xdata()) for ln in paths(full))
    assert "first 10 min" in short.get_title()
    legend = short.get_legend()
    assert legend.get_bbox_to_anchor().x0 >= short.get_window_extent().x1 - 1  # outside the map
    figure = short.figure
    figure.canvas.draw()
    assert legend.get_window_extent().x1 <= figure.bbox.x1 + 1  # and not clipped by the figure
    states = [np.array(to_rgb(c)) for c in TARGET_COLOURS.values()]
    for line in paths(short):  # no path in a target state's colour
        rgb = np.array(to_rgb(line.get_color()))
        assert all(np.abs(rgb - s).sum() > 0.3 for s in states)
    with pytest.raises(ValueError, match="minutes"):
        a.plot_trace(0, minutes=0)


def test_land_result_plot_trace_takes_minutes_and_keeps_its_legend(land_result):
    ax = land_result.plot_trace(0, minutes=5)
    assert "first 5 min" in ax.get_title() and "mission.duration_s=2400" in ax.get_title()
    figure = ax.figure
    figure.canvas.draw()
    legend = ax.get_legend()
    assert legend.get_window_extent().x1 <= figure.bbox.x1 + 1
    labels = [t.get_text() for t in legend.get_texts()]
    assert {"fences", "pile (drop-off)", "obstacles", "vehicle path", "carrying"} <= set(labels)


# -- obstacles: mapped % ------------------------------------------------------------------------
def test_stats_and_table_show_mapped_pct_only_with_rocks(tmp_path):
    rocky = ss.run(lane(obstacles__count=20), replications=4, seed=5)
    s = rocky.stats()
    assert s["mapped_pct"]["mean"] == pytest.approx(rocky.to_json_dict()["mean_mapped_pct"])
    assert s["mapped_pct"]["ci95"] == pytest.approx(rocky.to_json_dict()["ci95_mapped_pct"])
    assert "mapped_pct" not in ss.run(lane(), replications=2, seed=5).stats()
    done = cli("run", "-n", "4", "--seed", "5", "--set", f"mission.duration_s={MINUTES * 60}",
               "--set", "obstacles.count=20", "--out", str(tmp_path / "rocks"), "--no-progress")
    assert done.returncode == 0, done.stderr
    assert "obstacles mapped (%)" in done.stdout and f"{s['mapped_pct']['mean']:.1f}" in done.stdout
    assert (tmp_path / "rocks" / "mapping.png").stat().st_size > 5000
    plain = cli("run", "-n", "2", "--set", f"mission.duration_s={MINUTES * 60}", "--out", str(tmp_path / "plain"),
                "--no-progress")
    assert plain.returncode == 0 and "obstacles mapped" not in plain.stdout
    assert not (tmp_path / "plain" / "mapping.png").exists()


# -- the small CLI fixes ----------------------------------------------------------------------------
@pytest.mark.parametrize("command", ["report", "optimize"])
def test_help_prints_one_percent_sign(command):
    text = cli(command, "--help").stdout
    assert "95%" in text and "95%%" not in text


def test_trace_messages_say_what_is_wrong(tmp_path):
    no_out = cli("run", "-n", "3", "--trace", "0")
    assert no_out.returncode == 2 and "needs --out" in no_out.stderr and "got" not in no_out.stderr
    out_of_range = cli("run", "-n", "3", "--trace", "3", "--out", str(tmp_path))
    assert out_of_range.returncode == 2 and "(got 3)" in out_of_range.stderr


def test_missing_dask_exits_2(tmp_path):
    # a Python that cannot import dask: a module of that name that fails to import, put first on the path
    fake = tmp_path / "nodask"
    (fake / "dask").mkdir(parents=True)
    (fake / "dask" / "__init__.py").write_text("raise ImportError('no dask here (test)')\n")
    (fake / "distributed").mkdir()
    (fake / "distributed" / "__init__.py").write_text("raise ImportError('no distributed here (test)')\n")
    study = Path(__file__).parent / "studies" / "small.toml"
    if not study.exists():
        pytest.skip(f"{study} is missing")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(fake), os.environ.get("PYTHONPATH", "")]))
    done = subprocess.run([sys.executable, "-m", "swarmsearch", "study", str(study), "--out", str(tmp_path / "out"),
                           "--dask", "local:2", "--no-progress"], capture_output=True, text=True,
                          stdin=subprocess.DEVNULL, env=env, timeout=120)
    assert done.returncode == 2, done.stderr
    assert "pip install" in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "out").exists()


# -- ScenarioError: the overrides and "did you mean" ------------------------------------------------
def test_scenario_error_names_the_overrides_and_suggests_a_key():
    bad = ss.scenarios.load("surf-zone-thesis").set("fleet.vehicles", 40).set("fleet.vehiclez", 3)
    with pytest.raises(ss.ScenarioError) as err:
        bad.validate()
    text = str(err.value)
    assert "site-packages" not in text and ".toml" not in text.splitlines()[0]
    assert "surf-zone-thesis (bundled) with fleet.vehicles=40, fleet.vehiclez=3" in text
    assert "did you mean fleet.vehicles?" in text
    assert err.value.paths() == ["fleet.vehiclez"]
    done = cli("run", "land-puca-thesis", "-n", "1", "--set", "targets.cont=5")
    assert done.returncode == 2 and "did you mean targets.count?" in done.stderr
    assert "with targets.cont=5" in done.stderr


def save(folder: Path) -> None:
    """The figures above, as PNGs in ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    a = ss.run(lane(fleet__vehicles=25, obstacles__count=20), replications=20, seed=1)
    b = ss.run(lane(fleet__vehicles=50, obstacles__count=20), replications=20, seed=1)
    l = ss.run(land(), replications=20, seed=2)
    ax = a.plot_clearance(label="25 vehicles")
    b.plot_clearance(ax=ax, label="50 vehicles")
    ax.figure.savefig(folder / "two_clearance.png", dpi=100)
    ax = a.plot_mapping(label="25 vehicles")
    b.plot_mapping(ax=ax, label="50 vehicles")
    ax.figure.savefig(folder / "two_mapping.png", dpi=100)
    l.plot_clearance().figure.savefig(folder / "land_clearance.png", dpi=100)
    a.plot_trace(0, minutes=20).figure.savefig(folder / "lane_trace.png", dpi=100)
    l.plot_trace(0, minutes=15).figure.savefig(folder / "land_trace.png", dpi=100)


if __name__ == "__main__":
    if sys.argv[1:2] == ["--save"]:
        save(Path(sys.argv[2]))
