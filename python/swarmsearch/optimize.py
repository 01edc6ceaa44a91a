"""Beyond the thesis: the best time between heading changes, and the smallest sufficient fleet.

``optimize_tbhc`` looks for the TBHC (whole seconds) that minimises the mean time until 95% of
the lane's threats are identified. It evaluates a grid of TBHC values by successive halving:
every candidate runs a few replications, the better half goes on with twice as many, and so
on until one is left. All candidates run replications 0, 1, 2... of the same seed (common
random numbers), and a round only adds replications to those already run, so the comparison
is paired and nothing is computed twice. A replication that never reaches 95% counts as the
mission's length (the time is censored there); P(95% reached) is reported beside it.

``smallest_fleet`` finds the smallest ``fleet.vehicles`` with P(95% of threats identified
within the mission) >= a probability (0.9 by default), by bisection on the fleet size
(assuming that more vehicles never do worse), each size estimated from the same replications.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import scenarios
from ._native import core
from .result import Z95, mean_ci95
from .scenario import Scenario, ScenarioError
from .study_store import GOAL_FRACTION, goal

__all__ = ["optimize_tbhc", "smallest_fleet", "TbhcOptimum", "FleetSize", "wilson_ci95"]


def _lane_only(scenario: Scenario) -> None:
    """Refuse a land scenario: both searches measure the lane's threats identified."""
    if scenario.get("kind", "lane") != "lane":
        raise ValueError(
            f"swarmsearch optimize works on the surf-zone lane only; {scenario.name or 'this scenario'} is "
            f"kind = {scenario.get('kind')!r} (the land field). Compare land settings with a study instead: "
            "`swarmsearch study thesis-land --out DIR` (a parameter matrix, docs/studies.md)")


class _Runs:
    """Replications of variants of one scenario, extended on demand (same seed: common random numbers)."""

    def __init__(self, scenario: Scenario, seed: int, threads: int):
        self.scenario = scenario
        self.seed = seed
        self.threads = threads
        self.engine = core()
        self._t95: dict[Any, np.ndarray] = {}
        self._reached: dict[Any, np.ndarray] = {}
        self.replications_run = 0

    def variant(self, path: str, value: Any) -> Scenario:
        return self.scenario.set(path, value)

    def extend(self, key: Any, scenario: Scenario, count: int) -> None:
        """Make sure ``key`` has replications 0 .. count - 1."""
        have = self._t95.get(key, np.empty(0))
        if have.size >= count:
            return
        raw = self.engine.run_chunk(scenario.to_json(), str(scenario.base_dir), self.seed, have.size,
                                    count - have.size, self.threads)
        curves = np.asarray(raw["curves"])
        threats = int(raw["threats"])
        duration_min = curves.shape[1] - 1
        hit = curves >= goal(threats)
        reached = hit.any(axis=1)
        t95 = np.where(reached, hit.argmax(axis=1), duration_min).astype(np.float64)
        self._t95[key] = np.concatenate([have, t95])
        self._reached[key] = np.concatenate([self._reached.get(key, np.empty(0, dtype=bool)), reached])
        self.replications_run += count - have.size

    def t95(self, key: Any, count: int) -> np.ndarray:
        return self._t95[key][:count]

    def reached(self, key: Any, count: int) -> np.ndarray:
        return self._reached[key][:count]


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


def optimize_tbhc(
    scenario: Scenario | str,
    lo: int = 1,
    hi: int = 20,
    first_round: int = 25,
    replications: int = 400,
    seed: int = 1,
    threads: int = 0,
    log: Callable[[str], None] | None = None,
) -> TbhcOptimum:
    """The TBHC in [lo, hi] (whole seconds) with the least mean time to 95% identified.

    Successive halving: ``first_round`` replications for every candidate, then the better
    half (rounded up, at least two) with twice as many, ... up to ``replications``; at that
    size the candidates left are ranked once more and the best wins, with the runner-up's
    paired difference.
    """
    if isinstance(scenario, str):
        scenario = scenarios.load(scenario)
    _lane_only(scenario)
    scenario.validate()
    if not (isinstance(lo, int) and isinstance(hi, int) and 1 <= lo <= hi):
        raise ValueError(f"need whole seconds 1 <= lo <= hi, not lo={lo!r}, hi={hi!r}")
    if not (1 <= first_round <= replications):
        raise ValueError(f"need 1 <= first_round <= replications, not {first_round}, {replications}")
    runs = _Runs(scenario, seed, threads)
    candidates = list(range(lo, hi + 1))
    count = first_round
    rounds = []
    while True:
        for tbhc in candidates:
            runs.extend(tbhc, runs.variant("search.tbhc_s", tbhc), count)
        means = {t: float(runs.t95(t, count).mean()) for t in candidates}
        ranked = sorted(candidates, key=lambda t: (means[t], t))
        rounds.append({"replications": count, "candidates": list(candidates), "means": means})
        if log:
            shown = ", ".join(f"{t} s: {means[t]:.1f}" for t in ranked[:6])
            log(f"round {len(rounds)}: {len(candidates)} candidates x {count} replications; best {shown}")
        if len(candidates) == 1 or count >= replications:
            break
        # the better half goes on; the last two both reach the full count, for a paired comparison
        candidates = ranked[: max(2, math.ceil(len(candidates) / 2))]
        count = min(replications, count * 2)
    best = ranked[0]
    values = runs.t95(best, count)
    mean, ci = mean_ci95(values)
    runner = ranked[1] if len(ranked) > 1 else None
    diff = diff_ci = None
    if runner is not None:
        paired = runs.t95(runner, count) - values
        diff, diff_ci = mean_ci95(paired)
    return TbhcOptimum(
        tbhc_s=best, mean_t95_min=mean, ci95_min=ci, p_reached=float(runs.reached(best, count).mean()),
        replications=count, runner_up=runner, difference_min=diff, difference_ci95_min=diff_ci,
        rounds=rounds, replications_run=runs.replications_run,
    )


def wilson_ci95(successes: int, n: int) -> tuple[float, float]:
    """The Wilson score 95% interval of a proportion."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    z2 = Z95 * Z95
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = Z95 * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    return max(0.0, centre - half), min(1.0, centre + half)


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
        scenario = scenarios.load(scenario)
    _lane_only(scenario)
    if not (isinstance(lo, int) and isinstance(hi, int) and 1 <= lo <= hi):
        raise ValueError(f"need 1 <= lo <= hi vehicles, not lo={lo!r}, hi={hi!r}")
    if not 0 < probability <= 1:
        raise ValueError(f"probability must be in (0, 1], not {probability}")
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
                log(f"{vehicles} vehicles: P(95% identified within the mission) = {seen[vehicles]:.3f}")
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


# -- the command ------------------------------------------------------------------------------
def _scenario(args: argparse.Namespace) -> Scenario:
    return scenarios.load(args.scenario).with_overrides(args.overrides)


def _optimize_command(args: argparse.Namespace) -> int:
    log = (lambda line: print(line, file=sys.stderr)) if not args.quiet else None
    try:
        scenario = _scenario(args)
        _lane_only(scenario)
        scenario.validate()
        if args.what == "tbhc":
            lo, hi = args.range or (1, 20)
            opt = optimize_tbhc(scenario, lo, hi, first_round=args.first_round,
                                replications=args.replications or 400, seed=args.seed, threads=args.threads,
                                log=log)
            print(f"best TBHC: {opt.tbhc_s} s: mean time to {GOAL_FRACTION:.0%} identified "
                  f"{opt.mean_t95_min:.1f} ± {opt.ci95_min:.1f} min (95% CI, {opt.replications} replications; "
                  f"P(reached within the mission) {opt.p_reached:.3f})")
            if opt.runner_up is not None:
                print(f"runner-up: {opt.runner_up} s, {opt.difference_min:+.2f} ± {opt.difference_ci95_min:.2f} min "
                      "later (paired over the same replications: common random numbers)")
            print(f"{opt.replications_run} replications run in {len(opt.rounds)} rounds of successive halving")
        else:
            lo, hi = args.range or (1, 200)
            size = smallest_fleet(scenario, lo, hi, replications=args.replications or 200,
                                  probability=args.probability, seed=args.seed, threads=args.threads, log=log)
            if size.vehicles is None:
                print(f"no fleet of up to {hi} vehicles reaches {GOAL_FRACTION:.0%} identified within the mission "
                      f"with probability >= {args.probability} (P = {size.evaluated[hi]:.3f} at {hi})")
                return 1
            low, high = size.ci95 or (0.0, 1.0)
            print(f"smallest fleet: {size.vehicles} vehicles: P({GOAL_FRACTION:.0%} identified within the mission) "
                  f"= {size.probability:.3f} (95% CI {low:.3f}-{high:.3f}, {size.replications} replications)")
            if size.vehicles - 1 in size.evaluated:
                print(f"{size.vehicles - 1} vehicles: P = {size.evaluated[size.vehicles - 1]:.3f}")
    except ValueError as err:
        if isinstance(err, ScenarioError):
            raise
        print(f"swarmsearch optimize: error: {err}", file=sys.stderr)
        return 2
    return 0


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``swarmsearch optimize`` (tbhc | fleet) to the command's sub-parsers."""
    cmd = commands.add_parser(
        "optimize",
        help="find the best TBHC (tbhc) or the smallest sufficient fleet (fleet) for a scenario",
        description="tbhc: the time between heading changes (whole seconds) with the least mean time to 95%% "
        "identified, by successive halving with common random numbers. fleet: the smallest fleet.vehicles "
        "with P(95%% identified within the mission) >= --probability, by bisection.",
    )
    cmd.add_argument("what", choices=("tbhc", "fleet"))
    cmd.add_argument("scenario", nargs="?", default=scenarios.DEFAULT, metavar="SCENARIO",
                     help=f"a bundled scenario name or a .toml path (default: {scenarios.DEFAULT})")
    cmd.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                     help="override a setting (VALUE read as TOML; repeatable)")
    cmd.add_argument("--range", nargs=2, type=int, metavar=("LO", "HI"),
                     help="the values searched (default: tbhc 1 20, fleet 1 200)")
    cmd.add_argument("-n", "--replications", type=int, metavar="N",
                     help="replications at the end (tbhc, default 400) or per fleet size (fleet, default 200)")
    cmd.add_argument("--first-round", type=int, default=25, metavar="N",
                     help="tbhc: replications per candidate in the first round (default: 25)")
    cmd.add_argument("--probability", type=float, default=0.9, metavar="P",
                     help="fleet: the probability to reach (default: 0.9)")
    cmd.add_argument("--seed", type=int, default=1, metavar="S", help="random seed (default: 1)")
    cmd.add_argument("--threads", type=int, default=0, metavar="T", help="engine threads, 0 = all cores")
    cmd.add_argument("--quiet", "-q", action="store_true", help="do not print the rounds / evaluations")
    cmd.set_defaults(func=_optimize_command)
