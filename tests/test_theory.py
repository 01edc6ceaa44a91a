"""Search theory (eqs. 2.1–2.3) from a scenario's own figures."""
import math

import pytest

import swarmsearch as ss
from swarmsearch import theory


def test_alpha_and_exhaustive_time_from_the_scenarios_figures():
    sc = ss.scenarios.load("surf-zone-thesis")
    f = theory.figures(sc)
    # U = 1 ft/s, r = 2 ft, p = detection 1 x PCC 0.6, N = 25, A = 45.72 m x 384.048 m
    alpha = 0.3048 * 2 * 0.6096 * 0.6 * 25 / (45.72 * 384.048)
    assert f.alpha_per_s == pytest.approx(alpha, rel=1e-12)
    assert f.exhaustive_s == pytest.approx(1 / alpha, rel=1e-12)
    assert f.threats == 57
    # doubling the fleet doubles alpha
    assert theory.figures(sc.set("fleet.vehicles", 50)).alpha_per_s == pytest.approx(2 * alpha)


def test_random_search_curve_shape():
    sc = ss.scenarios.load("surf-zone-thesis")
    c = theory.random_search_curve(sc)
    f = theory.figures(sc)
    assert len(c) == 241 and c["random_search"].iloc[0] == 0
    t = 60 * 120
    assert c.loc[120, "random_search"] == pytest.approx(57 * (1 - math.exp(-f.alpha_per_s * t)))
    assert (c["random_search"].diff().dropna() >= 0).all()
    # the exhaustive line rises linearly, reaches n0 at A / (U 2 r p N) and stays there
    assert (c["exhaustive_search"] >= c["random_search"] - 1e-9).all()
    assert c["exhaustive_search"].iloc[-1] == pytest.approx(min(57, 57 * 14400 / f.exhaustive_s))


def test_gage_gain():
    assert theory.gage_gain(0.5) == pytest.approx(-math.log(0.5) / 0.5)
    assert theory.gage_gain(1e-9) == pytest.approx(1.0, rel=1e-6)
    with pytest.raises(ValueError):
        theory.gage_gain(0.0)
