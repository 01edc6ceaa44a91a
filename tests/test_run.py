"""The Python API end to end: run a short thesis mission and check the tables agree with each other."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import swarmsearch as ss
from conftest import SHORT_MISSION_S

N = 8


@pytest.fixture(scope="module")
def result() -> ss.Result:
    scenario = ss.scenarios.load("surf-zone-thesis").set("mission.duration_s", SHORT_MISSION_S)
    return ss.run(scenario, replications=N, seed=11)


def test_summary_rows_are_replications_in_order(result):
    s = result.summary
    assert len(s) == N == result.replications
    assert list(s["replication"]) == list(range(N))
    assert np.allclose(s["end_min"], s["end_s"] / 60)
    assert (s["end_s"] > 0).all() and (s["end_s"] <= SHORT_MISSION_S).all()
    assert (s["threats"] == result.threats).all()
    assert (s["identified"] <= s["threats"]).all()
    assert (s["all_identified"] == (s["identified"] == s["threats"])).all()
    assert (s["vehicle_steps"] > 0).all()


def test_result_carries_the_resolved_scenario(result):
    assert result.seed == 11
    assert result.scenario.get("mission.duration_s") == SHORT_MISSION_S
    assert result.scenario.get("lane.zones") == 5
    assert result.wall_s > 0
    assert "surf-zone-thesis" in repr(result)


def test_curves_rise_from_zero_to_the_final_count(result):
    c = result.curves
    assert result.minutes == SHORT_MISSION_S // 60
    assert len(c) == N * (result.minutes + 1)
    wide = c.pivot(index="replication", columns="minute", values="identified")
    assert (wide[0] == 0).all()
    assert (wide.diff(axis=1).iloc[:, 1:] >= 0).all().all()
    assert list(wide[result.minutes]) == list(result.summary["identified"])


def test_targets_agree_with_the_summary(result):
    t, s = result.targets, result.summary
    assert list(t["target"]) == list(range(len(t)))
    assert set(t["kind"]) <= {"threat", "non-threat"}
    assert (t["kind"] == "threat").sum() == result.threats
    assert ((t["p_identified"] >= 0) & (t["p_identified"] <= 1)).all()
    threats = t[t["kind"] == "threat"]
    assert threats["p_identified"].sum() * N == pytest.approx(s["identified"].sum())
    assert t["encounters"].sum() * N == pytest.approx(s["encounters"].sum())
    assert t["to"].sum() * N == pytest.approx(s["to_classifications"].sum())
    assert t["nto"].sum() * N == pytest.approx(s["nto_classifications"].sum())
    width, length = result.scenario.get("lane.width_m"), result.scenario.get("lane.length_m")
    assert t["x_m"].between(0, max(width, length)).all() and t["y_m"].between(0, max(width, length)).all()


def test_stats_clearance_and_json_agree(result):
    stats, clearance, js = result.stats(), result.clearance(), result.to_json_dict()
    s = result.summary
    assert stats["end_min"]["mean"] == pytest.approx(s["end_min"].mean())
    assert stats["identified"]["ci95"] == pytest.approx(1.96 * s["identified"].std(ddof=1) / np.sqrt(N))
    assert stats["vehicle_steps"] == int(s["vehicle_steps"].sum()) == js["vehicle_steps"]
    assert len(clearance) == result.minutes + 1
    assert (clearance["ci95_low"] <= clearance["mean_identified"]).all()
    assert (clearance["mean_identified"] <= clearance["ci95_high"]).all()
    assert clearance["mean_identified"].iloc[-1] == pytest.approx(js["mean_identified"])
    assert js["identified_by_minute"] == pytest.approx(list(clearance["mean_identified"]))
    assert js["mean_classifications"] == pytest.approx(
        (s["to_classifications"] + s["nto_classifications"]).mean()
    )


def test_plot_clearance_labels_axes(result):
    import matplotlib

    matplotlib.use("Agg")
    ax = result.plot_clearance()
    assert ax.get_xlabel() and ax.get_ylabel()
    assert "surf-zone-thesis" in ax.get_title()
    ax = result.plot_clearance(theory=True)
    labels = [line.get_label() for line in ax.get_lines()]
    assert "random-search theory" in labels and "exhaustive search" in labels


def _same(a: ss.Result, b: ss.Result) -> None:
    pd.testing.assert_frame_equal(a.summary, b.summary)
    pd.testing.assert_frame_equal(a.curves, b.curves)
    pd.testing.assert_frame_equal(a.targets, b.targets)


def test_same_seed_same_results_whatever_the_chunking_and_threads(short_thesis):
    reference = ss.run(short_thesis, replications=N, seed=5)
    _same(reference, ss.run(short_thesis, replications=N, seed=5))
    _same(reference, ss.run(short_thesis, replications=N, seed=5, chunk=1))
    _same(reference, ss.run(short_thesis, replications=N, seed=5, chunk=3))
    _same(ss.run(short_thesis, replications=N, seed=5, threads=1),
          ss.run(short_thesis, replications=N, seed=5, threads=2))


def test_a_prefix_of_a_run_is_the_shorter_run(short_thesis):
    longer = ss.run(short_thesis, replications=N, seed=5)
    shorter = ss.run(short_thesis, replications=3, seed=5)
    pd.testing.assert_frame_equal(longer.summary.iloc[:3], shorter.summary)


def test_different_seed_different_results(short_thesis):
    a = ss.run(short_thesis, replications=N, seed=5)
    b = ss.run(short_thesis, replications=N, seed=6)
    assert not a.summary.equals(b.summary)


def test_run_accepts_a_name_a_path_and_a_dict(short_thesis, tmp_path):
    path = tmp_path / "short.toml"
    path.write_text(short_thesis.to_toml())
    by_path = ss.run(path, replications=2, seed=3)
    by_str = ss.run(str(path), replications=2, seed=3)
    by_dict = ss.run(short_thesis.to_dict(), replications=2, seed=3)
    _same(by_path, by_str)
    _same(by_path, by_dict)
    assert ss.run("surf-zone-thesis", replications=1, seed=3).replications == 1


def test_targets_from_a_csv_file_relative_to_the_scenario(tmp_path, short_thesis):
    (tmp_path / "targets.csv").write_text("x_m,y_m,kind\n10,20,threat\n20,40,non-threat\n30,10,threat\n")
    scenario = short_thesis.set("targets.layout", "file").set("targets.file", "targets.csv")
    (tmp_path / "lane.toml").write_text(scenario.to_toml())
    result = ss.run(tmp_path / "lane.toml", replications=2, seed=1)
    t = result.targets
    assert list(t["x_m"]) == [10, 20, 30] and list(t["y_m"]) == [20, 40, 10]
    assert list(t["kind"]) == ["threat", "non-threat", "threat"]
    assert result.threats == 2


@pytest.mark.parametrize(
    "kwargs, word",
    [
        ({"replications": 0}, "replications"),
        ({"replications": 2.5}, "replications"),
        ({"replications": True}, "replications"),
        ({"seed": -1}, "seed"),
        ({"seed": "1"}, "seed"),
        ({"threads": -2}, "threads"),
        ({"chunk": 0}, "chunk"),
    ],
)
def test_bad_run_arguments_are_value_errors(kwargs, word):
    with pytest.raises(ValueError, match=word):
        ss.run("surf-zone-thesis", **kwargs)


def test_invalid_scenario_raises_before_running(short_thesis):
    with pytest.raises(ss.ScenarioError) as err:
        ss.run(short_thesis.set("fleet.vehicles", 0), replications=2)
    assert "fleet.vehicles" in err.value.paths()
