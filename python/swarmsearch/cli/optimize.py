"""``swarmsearch optimize``: the best TBHC (tbhc) or the smallest sufficient fleet (fleet)."""

from __future__ import annotations

import argparse
import sys

from ..kinds import DEFAULT_SCENARIO
from ..limits import at_least, threads_arg
from ..scenario import ScenarioError
from ..stats import GOAL_FRACTION
from ..study.optimize import check_optimizable, optimize_tbhc, smallest_fleet, vehicles_text
from .run import add_overrides, load_scenario


def _optimize_command(args: argparse.Namespace) -> int:
    log = (lambda line: print(line, file=sys.stderr)) if not args.quiet else None
    try:
        scenario = load_scenario(args.scenario, args.overrides)
        check_optimizable(scenario)
        scenario.validate()
        if args.what == "tbhc":
            lo, hi = args.range or (1, 20)
            opt = optimize_tbhc(scenario, lo, hi, first_round=args.first_round,
                                replications=400 if args.replications is None else args.replications, seed=args.seed, threads=args.threads,
                                log=log, objective=args.objective)
            if opt.t_risk is not None:  # objective t_risk: the transit risk to the landing craft
                _print_t_risk(opt)
                return 0
            print(f"best TBHC: {opt.tbhc_s} s: mean time to {GOAL_FRACTION:.0%} identified "
                  f"{opt.mean_t95_min:.1f} ± {opt.ci95_min:.1f} min (95% CI, {opt.replications} replications; "
                  f"P(reached within the mission) {opt.p_reached:.3f})")
            if opt.runner_up is not None:
                print(f"runner-up: {opt.runner_up} s, {opt.difference_min:+.2f} ± {opt.difference_ci95_min:.2f} min "
                      "later (paired over the same replications: common random numbers)")
            print(f"{opt.replications_run} replications run in {len(opt.rounds)} rounds of successive halving")
        else:
            lo, hi = args.range or (1, 200)
            size = smallest_fleet(scenario, lo, hi, replications=200 if args.replications is None else args.replications,
                                  probability=args.probability, seed=args.seed, threads=args.threads, log=log)
            if size.vehicles is None:
                print(f"no fleet of up to {vehicles_text(hi)} reaches {GOAL_FRACTION:.0%} identified within the mission "
                      f"with probability >= {args.probability} (P = {size.evaluated[hi]:.3f} at {hi})")
                return 1
            low, high = size.ci95 or (0.0, 1.0)
            print(f"smallest fleet: {vehicles_text(size.vehicles)}: P({GOAL_FRACTION:.0%} identified within the mission) "
                  f"= {size.probability:.3f} (95% CI {low:.3f}-{high:.3f}, {size.replications} replications)")
            if size.vehicles - 1 in size.evaluated:
                print(f"{vehicles_text(size.vehicles - 1)}: P = {size.evaluated[size.vehicles - 1]:.3f}")
    except ValueError as err:
        if isinstance(err, ScenarioError):
            raise
        print(f"swarmsearch optimize: error: {err}", file=sys.stderr)
        return 2
    return 0


def _print_t_risk(opt) -> None:
    from ..risk import t_risk_cells

    words, minute, span = t_risk_cells(opt.t_risk)
    print(f"best TBHC: {opt.tbhc_s} s: {words} {minute} (95% range {span}; {opt.replications} replications; "
          f"mean time to {GOAL_FRACTION:.0%} identified {opt.mean_t95_min:.1f} ± {opt.ci95_min:.1f} min)")
    if opt.runner_up is not None:
        print(f"runner-up: {opt.runner_up} s, {opt.difference_min:+.0f} ± {opt.difference_ci95_min:.1f} min later "
              "(paired bootstrap over the same replications: common random numbers)")
    print(f"{opt.replications_run} replications run in {len(opt.rounds)} rounds of successive halving")


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``swarmsearch optimize`` (tbhc | fleet) to the command's sub-parsers."""
    cmd = commands.add_parser(
        "optimize",
        help="find the best TBHC (tbhc) or the smallest sufficient fleet (fleet) for a scenario",
        description="tbhc: the time between heading changes (whole seconds) with the least mean time to 95% "
        "identified, by successive halving with common random numbers. fleet: the smallest fleet.vehicles "
        "with P(95% identified within the mission) >= --probability, by bisection.",
    )
    cmd.add_argument("what", choices=("tbhc", "fleet"))
    cmd.add_argument("scenario", nargs="?", default=DEFAULT_SCENARIO, metavar="SCENARIO",
                     help=f"a bundled scenario name or a .toml path (default: {DEFAULT_SCENARIO})")
    add_overrides(cmd, help_text="override a setting (VALUE read as TOML; repeatable)")
    cmd.add_argument("--range", nargs=2, type=int, metavar=("LO", "HI"),
                     help="the values searched (default: tbhc 1 20, fleet 1 200)")
    cmd.add_argument("-n", "--replications", type=at_least(1), metavar="N",
                     help="replications at the end (tbhc, default 400) or per fleet size (fleet, default 200)")
    cmd.add_argument("--first-round", type=at_least(1), default=25, metavar="N",
                     help="tbhc: replications per candidate in the first round (default: 25)")
    cmd.add_argument("--objective", choices=("t95", "t_risk"), default="t95",
                     help="tbhc: minimise the mean time to 95%% identified (t95, the default) or the first minute "
                     "the mean transit risk to the landing craft is below risk.goal (t_risk; needs [risk])")
    cmd.add_argument("--probability", type=float, default=0.9, metavar="P",
                     help="fleet: the probability to reach (default: 0.9)")
    cmd.add_argument("--seed", type=int, default=1, metavar="S", help="random seed (default: 1)")
    cmd.add_argument("--threads", type=threads_arg, default=0, metavar="T", help="engine threads, 0 = all cores (at most 4 x the cores)")
    cmd.add_argument("--quiet", "-q", action="store_true", help="do not print the rounds / evaluations")
    cmd.set_defaults(func=_optimize_command)
