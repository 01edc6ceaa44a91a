"""The shared statistics (swarmsearch.stats): the 95% goal, the time to it and its two censorings."""

import math

import numpy as np
import pytest

from swarmsearch.stats import band95, goal, mean_ci95, minute_goal_reached, time_to_goal, wilson_ci95


def test_goal_is_95_percent_rounded_up_and_at_least_one():
    assert goal(57) == 55 and goal(20) == 19 and goal(1) == 1 and goal(0) == 1
    assert goal(100) == 95  # exactly 95 %, not 96 (the 1e-9 guard)


def test_time_to_goal_first_minute_reached_else_censored():
    curves = np.array([[0, 10, 19, 20], [0, 5, 10, 18], [0, 19, 19, 19]])
    minutes = minute_goal_reached(curves, 20)
    assert minutes[0] == 2 and math.isnan(minutes[1]) and minutes[2] == 1
    # one count per replication (the land's summary "targets")
    per_rep = minute_goal_reached(curves, [20, 18, 40])
    assert per_rep[1] == 3 and math.isnan(per_rep[2])
    # optimize censors at the curves' last minute column, a study at duration_s / 60
    assert time_to_goal(minutes, curves.shape[1] - 1).tolist() == [2.0, 3.0, 1.0]
    assert time_to_goal(minutes, 3630 / 60).tolist() == [2.0, 60.5, 1.0]


def test_mean_ci95_band95_and_wilson():
    mean, ci = mean_ci95([1.0, 2.0, 3.0])
    assert mean == 2.0 and ci == pytest.approx(1.96 * 1.0 / math.sqrt(3))
    assert mean_ci95([4.0]) == (4.0, 0.0)
    m, sd, half = band95(np.array([[0, 1], [0, 3]]))
    assert m.tolist() == [0.0, 2.0] and sd[1] == pytest.approx(math.sqrt(2)) and half[0] == 0.0
    low, high = wilson_ci95(9, 10)
    assert 0.59 < low < 0.6 and 0.98 < high < 0.99
    assert wilson_ci95(0, 0) == (0.0, 1.0)
