"""Beyond the thesis: the best time between heading changes, and the smallest sufficient fleet.

``optimize_tbhc`` looks for the TBHC (whole seconds) that minimises the mean time until 95% of
the lane's threats are identified. It evaluates a grid of TBHC values by successive halving:
every candidate runs a few replications, the better half goes on with twice as many, and so
on until one is left. All candidates run replications 0, 1, 2... of the same seed (common
random numbers), and a round only adds replications to those already run, so the comparison
is paired and nothing is computed twice. A replication that never reaches 95% counts as the
mission's last minute column (the time is censored there; swarmsearch.stats); P(95% reached) is reported beside it.
With ``objective="t_risk"`` (a scenario with ``[risk]``) it minimises instead the first minute the
mean transit risk to the landing craft is below ``risk.goal`` (swarmsearch.risk; ties broken by
the mean risk summed over the minutes), the runner-up's difference with a paired bootstrap CI.

``smallest_fleet`` finds the smallest ``fleet.vehicles`` with P(95% of threats identified
within the mission) >= a probability (0.9 by default), by bisection on the fleet size
(assuming that more vehicles never do worse), each size estimated from the same replications.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import kinds
from .. import risk as transit
from ..labels import vehicles_text
from ..scenario import Scenario, load as load_scenario
from ..simulate import run_replications
from ..stats import mean_ci95, minute_goal_reached, time_to_goal, wilson_ci95

__all__ = ["optimize_tbhc", "smallest_fleet", "TbhcOptimum", "FleetSize", "Halving", "goal_times", "vehicles_text",
           "wilson_ci95"]  # wilson_ci95: swarmsearch.stats


def check_optimizable(scenario: Scenario) -> None:
    """Refuse a land scenario: both searches measure the lane's threats identified."""
    kind = kinds.kind_of(scenario)
    if kind not in kinds.KINDS or not kinds.of(kind).optimizable:
        raise ValueError(
            f"swarmsearch optimize works on the surf-zone lane only; {scenario.name or 'this scenario'} is "
            f"kind = {scenario.get('kind')!r} (the land field). Compare land settings with a study instead: "
            "`swarmsearch study thesis-land --out DIR` (a parameter matrix, docs/studies.md)")


def goal_times(raw: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """Per replication of one engine chunk: the minutes to 95% identified, a replication that never
    gets there counted as the curves' last minute column (see swarmsearch.stats), and whether it got there."""
    curves = np.asarray(raw["curves"])
    minute = minute_goal_reached(curves, int(raw["threats"]))
    return time_to_goal(minute, curves.shape[1] - 1), ~np.isnan(minute)


class Halving:
    """Successive halving over a list of candidates: every candidate runs ``first_round``
    replications; the better half (rounded up, at least two) goes on with twice as many, and so on
    until one is left or ``replications`` is reached. Who evaluates the candidates is the
    caller's (replications 0 .. count - 1 of one seed for each: common random numbers)."""

    def __init__(self, candidates: list[Any], first_round: int, replications: int):
        self.candidates = list(candidates)
        self.count = first_round
        self.replications = replications
        self.rounds: list[dict[str, Any]] = []
        self.ranked: list[Any] = []
        self.done = False

    def rank(self, key: Callable[[Any], Any], means: dict[Any, float]) -> list[Any]:
        """Rank this round's candidates by ``key`` (lowest first), record the round (``means``: the
        scores shown), and move on to the next round's candidates and count (or finish)."""
        ranked = sorted(self.candidates, key=key)
        self.rounds.append({"replications": self.count, "candidates": list(self.candidates), "means": means})
        self.ranked = ranked
        if len(self.candidates) == 1 or self.count >= self.replications:
            self.done = True
        else:
            # the better half goes on; the last two both reach the full count, for a paired comparison
            self.candidates = ranked[: max(2, math.ceil(len(self.candidates) / 2))]
            self.count = min(self.replications, self.count * 2)
        return ranked

    @staticmethod
    def cost(candidates: int, first_round: int, replications: int) -> int:
        """The replications a halving over ``candidates`` runs in all (it does not depend on the
        results: each round's number of candidates is fixed)."""
        total, have, count = 0, 0, first_round
        while True:
            total += candidates * (count - have)
            if candidates == 1 or count >= replications:
                return total
            candidates, have, count = max(2, math.ceil(candidates / 2)), count, min(replications, count * 2)


class _Runs:
    """Replications of variants of one scenario, extended on demand (same seed: common random numbers)."""

    def __init__(self, scenario: Scenario, seed: int, threads: int):
        self.scenario = scenario
        self.seed = seed
        self.threads = threads
        self._t95: dict[Any, np.ndarray] = {}
        self._reached: dict[Any, np.ndarray] = {}
        self._risk: dict[Any, np.ndarray] = {}  # [risk]: per replication and minute, the transit risk
        self.replications_run = 0

    def variant(self, path: str, value: Any) -> Scenario:
        return self.scenario.set(path, value)

    def extend(self, key: Any, scenario: Scenario, count: int) -> None:
        """Make sure ``key`` has replications 0 .. count - 1."""
        have = self._t95.get(key, np.empty(0))
        if have.size >= count:
            return
        (raw,) = run_replications(scenario, self.seed, have.size, count - have.size, self.threads)
        t95, reached = goal_times(raw)
        self._t95[key] = np.concatenate([have, t95])
        self._reached[key] = np.concatenate([self._reached.get(key, np.empty(0, dtype=bool)), reached])
        if "corridor_curves" in raw:
            rows = transit.risk_rows(raw, transit.spec_of(scenario)[0])
            self._risk[key] = rows if key not in self._risk else np.concatenate([self._risk[key], rows])
        self.replications_run += count - have.size

    def t95(self, key: Any, count: int) -> np.ndarray:
        return self._t95[key][:count]

    def reached(self, key: Any, count: int) -> np.ndarray:
        return self._reached[key][:count]

    def risk(self, key: Any, count: int) -> np.ndarray:
        return self._risk[key][:count]


@dataclass
class TbhcOptimum:
    """The result of :func:`optimize_tbhc` (times in minutes)."""

    tbhc_s: int
    mean_t95_min: float
    ci95_min: float
    p_reached: float
    replications: int
    runner_up: int | None
    difference_min: float | None  # runner-up minus best, paired over the same replications
    difference_ci95_min: float | None
    rounds: list[dict[str, Any]] = field(default_factory=list)
    replications_run: int = 0
    objective: str = "t95"
    #: objective "t_risk": the best TBHC's t_risk_min (swarmsearch.risk.t_risk: minute, low, high, censored)
    t_risk: dict[str, Any] | None = None


OBJECTIVES = ("t95", "t_risk")


def optimize_tbhc(
    scenario: Scenario | str,
    lo: int = 1,
    hi: int = 20,
    first_round: int = 25,
    replications: int = 400,
    seed: int = 1,
    threads: int = 0,
    log: Callable[[str], None] | None = None,
    objective: str = "t95",
) -> TbhcOptimum:
    """The TBHC in [lo, hi] (whole seconds) with the least mean time to 95% identified.

    Successive halving: ``first_round`` replications for every candidate, then the better
    half (rounded up, at least two) with twice as many, ... up to ``replications``; at that
    size the candidates left are ranked once more and the best wins, with the runner-up's
    paired difference. ``objective="t_risk"`` ranks by the time until the mean transit risk is
    below the goal instead (the scenario needs ``[risk]``); ``mean_t95_min`` is still the best's t95.
    """
    if isinstance(scenario, str):
        scenario = load_scenario(scenario)
    check_optimizable(scenario)
    scenario.validate()
    if not (isinstance(lo, int) and isinstance(hi, int) and 1 <= lo <= hi):
        raise ValueError(f"need whole seconds 1 <= lo <= hi, not lo={lo!r}, hi={hi!r}")
    if not (1 <= first_round <= replications):
        raise ValueError(f"need 1 <= first_round <= replications, not {first_round}, {replications}")
    risk = _risk_objective(scenario, objective)
    censor = -(-int(scenario.resolved().get("mission.duration_s")) // 60)  # the curves' last minute column
    runs = _Runs(scenario, seed, threads)
    halving = Halving(list(range(lo, hi + 1)), first_round, replications)
    while not halving.done:
        candidates, count = halving.candidates, halving.count
        for tbhc in candidates:
            runs.extend(tbhc, runs.variant("search.tbhc_s", tbhc), count)
        if risk is None:
            means = {t: float(runs.t95(t, count).mean()) for t in candidates}
            ranked = halving.rank(lambda t: (means[t], t), means)
        else:
            scores = {t: transit.score(runs.risk(t, count), risk[1], censor) for t in candidates}
            means = {t: scores[t][0] for t in candidates}
            ranked = halving.rank(lambda t: (*scores[t], t), means)
        if log:
            shown = ", ".join(f"{t} s: {means[t]:.1f}" for t in ranked[:6])
            log(f"round {len(halving.rounds)}: {len(candidates)} candidates x {count} replications; best {shown}")
    rounds = halving.rounds
    best = ranked[0]
    values = runs.t95(best, count)
    mean, ci = mean_ci95(values)
    runner = ranked[1] if len(ranked) > 1 else None
    diff = diff_ci = None
    if runner is not None and risk is None:
        paired = runs.t95(runner, count) - values
        diff, diff_ci = mean_ci95(paired)
    elif runner is not None:
        diff, diff_ci = transit.paired_gap(runs.risk(best, count), runs.risk(runner, count), risk[1], censor)
    return TbhcOptimum(
        tbhc_s=best, mean_t95_min=mean, ci95_min=ci, p_reached=float(runs.reached(best, count).mean()),
        replications=count, runner_up=runner, difference_min=diff, difference_ci95_min=diff_ci,
        rounds=rounds, replications_run=runs.replications_run, objective=objective,
        t_risk=None if risk is None else transit.band_of(runs.risk(best, count), risk[1], censor),
    )


def _risk_objective(scenario: Scenario, objective: str) -> tuple[float, float] | None:
    """(actuation_p, goal) for the objective "t_risk", None for "t95"; a ValueError for another
    objective or "t_risk" without ``[risk]``."""
    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {', '.join(OBJECTIVES)}, not {objective!r}")
    if objective == "t95":
        return None
    spec = transit.spec_of(scenario)
    if spec is None:
        raise ValueError("objective t_risk needs a [risk] section (risk.corridor or risk.corridor_m, risk.width_m): "
                         "the craft's corridor whose transit risk it minimises")
    return spec


@dataclass
class FleetSize:
    """The result of :func:`smallest_fleet`: ``vehicles`` is None when even ``hi`` falls short."""

    vehicles: int | None
    probability: float | None
    ci95: tuple[float, float] | None
    replications: int
    evaluated: dict[int, float] = field(default_factory=dict)
    replications_run: int = 0


def smallest_fleet(
    scenario: Scenario | str,
    lo: int = 1,
    hi: int = 200,
    replications: int = 200,
    probability: float = 0.9,
    seed: int = 1,
    threads: int = 0,
    log: Callable[[str], None] | None = None,
    evaluate: Callable[[int], float] | None = None,
) -> FleetSize:
    """The smallest fleet in [lo, hi] whose P(95% of threats identified within the mission) >= probability.

    Bisection on ``fleet.vehicles`` (P is taken to grow with the fleet); every size is
    estimated from replications 0 .. replications - 1 of ``seed``. ``evaluate(vehicles) -> P``
    replaces the simulation (for tests).
    """
    if isinstance(scenario, str):
        scenario = load_scenario(scenario)
    check_optimizable(scenario)
    if not (isinstance(lo, int) and isinstance(hi, int) and 1 <= lo <= hi):
        raise ValueError(f"need 1 <= lo <= hi vehicles, not lo={lo!r}, hi={hi!r}")
    if not 0 < probability <= 1:
        raise ValueError(f"probability must be in (0, 1], not {probability}")
    if isinstance(replications, bool) or not isinstance(replications, int) or replications < 1:
        raise ValueError(f"replications must be a whole number >= 1, not {replications!r}")
    runs = _Runs(scenario, seed, threads)
    seen: dict[int, float] = {}

    def p_of(vehicles: int) -> float:
        if vehicles not in seen:
            if evaluate is not None:
                seen[vehicles] = float(evaluate(vehicles))
            else:
                runs.extend(vehicles, runs.variant("fleet.vehicles", vehicles).validate(), replications)
                seen[vehicles] = float(runs.reached(vehicles, replications).mean())
            if log:
                log(f"{vehicles_text(vehicles)}: P(95% identified within the mission) = {seen[vehicles]:.3f}")
        return seen[vehicles]

    def result(vehicles: int | None) -> FleetSize:
        if vehicles is None:
            return FleetSize(None, None, None, replications, dict(sorted(seen.items())), runs.replications_run)
        p = seen[vehicles]
        ci = wilson_ci95(round(p * replications), replications)
        return FleetSize(vehicles, p, ci, replications, dict(sorted(seen.items())), runs.replications_run)

    if p_of(hi) < probability:
        return result(None)
    if p_of(lo) >= probability:
        return result(lo)
    low, high = lo, hi  # p(low) < probability <= p(high)
    while high - low > 1:
        mid = (low + high) // 2
        if p_of(mid) >= probability:
            high = mid
        else:
            low = mid
    return result(high)
