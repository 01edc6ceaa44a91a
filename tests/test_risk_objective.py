"""The objective "t_risk" (issue #26): ``swarmsearch optimize tbhc --objective t_risk`` and an
atlas with ``objective = "t_risk"`` rank candidates by the first minute the mean transit risk
to the landing craft is below ``risk.goal``; the atlas equals the optimiser at every grid point,
also when resumed from its folder; both refuse a scenario without ``[risk]``."""

from __future__ import annotations

import tomllib

import pytest

import swarmsearch as ss
from conftest import cli
from swarmsearch import risk as transit
from swarmsearch.atlas import AtlasError, run_atlas
from swarmsearch.atlas.spec import Atlas
from swarmsearch.simulate import run_replications
from swarmsearch.study.optimize import optimize_tbhc

def load_atlas_text(text: str) -> Atlas:
    return Atlas(tomllib.loads(text), ".", "tiny-risk").validate()


TINY = """
name = "tiny-risk"
scenario = "surf-zone-thesis"
objective = "t_risk"
replications = 12
first_round = 4
seed = 3
[set]
"fleet.vehicles" = 100
"sensor.pcc" = 1.0
"mission.duration_s" = 3000
"risk.corridor" = "centre"
"risk.width_m" = 6.0
"risk.actuation_p" = 0.3
"risk.goal" = 0.2
[grid]
"lane.width_ft" = [120, 150]
[optimize]
"search.tbhc_s" = { start = 5, stop = 7, step = 1 }
"""


def test_the_optimiser_ranks_by_the_run_s_own_t_risk():
    sc = load_atlas_text(TINY).point_scenario(0)
    opt = optimize_tbhc(sc, 5, 7, first_round=4, replications=12, seed=3, objective="t_risk")
    assert opt.objective == "t_risk" and opt.replications == 12 and not opt.t_risk["censored"]
    # the winner's t_risk is the one a plain run of it reports
    best = ss.run(sc.set("search.tbhc_s", opt.tbhc_s), replications=12, seed=3)
    assert opt.t_risk == best.stats()["t_risk_min"]
    # and no other candidate of the last round does better on the same replications
    for tbhc in opt.rounds[-1]["candidates"]:
        (raw,) = run_replications(sc.set("search.tbhc_s", tbhc), 3, 0, 12)
        minute, _ = transit.score(transit.risk_rows(raw, 0.3), 0.2, 50)
        assert minute >= opt.t_risk["minute"]
    with pytest.raises(ValueError, match=r"\[risk\]"):
        optimize_tbhc("surf-zone-thesis", 5, 6, first_round=2, replications=2, objective="t_risk")
    with pytest.raises(ValueError, match="objective"):
        optimize_tbhc(sc, 5, 6, first_round=2, replications=2, objective="t99")


def test_the_t_risk_atlas_equals_the_optimiser_at_every_grid_point_and_resumes(tmp_path):
    atlas = load_atlas_text(TINY)
    summary = run_atlas(atlas, tmp_path / "out", threads=1)
    for point, result in enumerate(summary.results):
        opt = optimize_tbhc(atlas.point_scenario(point), 5, 7, first_round=4, replications=12, seed=3,
                            objective="t_risk")
        assert result.best == {"search.tbhc_s": opt.tbhc_s}
        assert result.value == opt.t_risk["minute"]
        assert (result.ci_low, result.ci_high) == (opt.t_risk["low"], opt.t_risk["high"])
        assert result.gap == opt.difference_min and result.gap_ci95 == opt.difference_ci95_min
        assert result.value < 50  # below the goal within the mission (not censored)
    # run again on the same folder: every chunk read back (the risk from the curves' corridor column)
    again = run_atlas(atlas, tmp_path / "out", threads=1)
    assert again.replications_computed == 0
    assert [(r.best, r.value, r.gap) for r in again.results] == [(r.best, r.value, r.gap) for r in summary.results]
    assert "t_risk" in (tmp_path / "out" / "atlas.html").read_text(encoding="utf-8")


def test_a_t_risk_atlas_without_risk_is_refused(tmp_path):
    text = "\n".join(line for line in TINY.splitlines() if not line.startswith('"risk.'))
    with pytest.raises(AtlasError, match="t_risk"):
        Atlas(tomllib.loads(text), ".", "tiny").validate()


def test_the_command_prints_the_t_risk(tmp_path):
    done = cli("optimize", "tbhc", "--range", "5", "6", "-n", "4", "--first-round", "2", "--objective", "t_risk",
               "--set", "fleet.vehicles=100", "--set", "mission.duration_s=1800", "--set", 'risk.corridor="centre"',
               "--set", "risk.width_m=20", "--set", "risk.goal=0.5")
    assert done.returncode == 0, done.stderr
    assert "transit risk < 0.5 from (min)" in done.stdout and "paired bootstrap" in done.stdout
    done = cli("optimize", "tbhc", "--range", "5", "6", "-n", "2", "--first-round", "2", "--objective", "t_risk")
    assert done.returncode == 2 and "[risk]" in done.stderr
