"""The ``swarmsearch`` command: run, validate and list scenarios.

Exit codes: 0 success, 1 the engine is not built or stdout was closed early, 2 a bad
scenario or bad arguments, 130 interrupted (Ctrl-C).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence
from typing import TYPE_CHECKING

from . import scenarios
from ._native import EngineMissingError, core_version
from .scenario import Scenario, ScenarioError
from .simulate import RunArgumentError, run

if TYPE_CHECKING:  # pragma: no cover
    from .result import Result

EXIT_ENGINE_MISSING = 1
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130
EXIT_BROKEN_PIPE = 1


class _VersionAction(argparse.Action):
    """``--version``: the package's and the engine's versions (the engine is imported only here)."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, help="show the versions and exit")

    def __call__(self, parser, namespace, values, option_string=None):
        from . import __version__

        print(f"swarmsearch {__version__} (engine {core_version()})")
        parser.exit()


def _add_overrides(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a setting, e.g. --set fleet.vehicles=50 (VALUE is read as TOML; repeatable)",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="swarmsearch",
        description="Monte Carlo simulation of fleets of small autonomous search vehicles.",
    )
    parser.add_argument("--version", action=_VersionAction)
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    run_cmd = commands.add_parser("run", help="run Monte Carlo replications of a scenario")
    run_cmd.add_argument(
        "scenario",
        nargs="?",
        default=scenarios.DEFAULT,
        metavar="SCENARIO",
        help=f"a bundled scenario name or a path to a .toml file (default: {scenarios.DEFAULT})",
    )
    run_cmd.add_argument("-n", "--replications", type=int, default=1000, metavar="N",
                         help="number of replications (default: 1000)")
    run_cmd.add_argument("--seed", type=int, default=1, metavar="S", help="random seed (default: 1)")
    run_cmd.add_argument("--threads", type=int, default=0, metavar="T",
                         help="worker threads, 0 = all cores (default: 0)")
    _add_overrides(run_cmd)
    run_cmd.add_argument("--out", metavar="DIR",
                         help="write summary.parquet, curves.parquet, targets.csv, scenario.toml, clearance.png")
    run_cmd.add_argument("--json", action="store_true",
                         help="print one JSON object with the results to stdout, nothing else")
    run_cmd.add_argument("--no-progress", action="store_true", help="never draw the progress bar")
    run_cmd.add_argument("--trace", type=int, metavar="K",
                         help="also write DIR/trace_K.npz, the full trace of replication K (needs --out; "
                              "see `swarmsearch view`)")

    validate_cmd = commands.add_parser("validate", help="check a scenario and list every problem")
    validate_cmd.add_argument("scenario", metavar="SCENARIO", help="a bundled scenario name or a .toml path")
    _add_overrides(validate_cmd)

    commands.add_parser("scenarios", help="list the bundled scenarios")
    # Further commands live in their own modules: each has register(commands), which adds its
    # sub-parser with set_defaults(func=handler); handler(args) returns the exit code.
    from . import replay
    replay.register(commands)
    from . import study_run
    study_run.register(commands)
    return parser


def _load(name: str, overrides: Sequence[str]) -> Scenario:
    return scenarios.load(name).with_overrides(overrides)


def _print_table(result: Result) -> None:
    from rich.console import Console
    from rich.table import Table

    stats = result.stats()
    table = Table(title=f"{result.scenario.name or 'scenario'}: {result.replications} replications, "
                        f"seed {result.seed}")
    table.add_column("measure")
    table.add_column("mean", justify="right")
    table.add_column("95% CI", justify="right")

    def row(label: str, key: str, digits: int = 2) -> None:
        m = stats[key]
        table.add_row(label, f"{m['mean']:.{digits}f}", f"± {m['ci95']:.{digits}f}")

    row("mission end time (min)", "end_min", 1)
    row(f"threats identified (of {result.threats})", "identified")
    row("encounters", "encounters", 1)
    row("classifications (TO + NTO)", "classifications", 1)
    row("  threat-object (TO)", "to_classifications", 1)
    row("  non-threat-object (NTO)", "nto_classifications", 1)
    row("false alarms", "false_alarms")
    table.add_row("P(all threats identified)", f"{stats['p_all_identified']:.3f}", "")

    console = Console()
    console.print(table)
    console.print(
        f"{stats['vehicle_steps']:,} vehicle-steps in {result.wall_s:.2f} s "
        f"({result.vehicle_steps_per_s:,.0f} vehicle-steps/s)"
    )


def _run(args: argparse.Namespace) -> int:
    scenario = _load(args.scenario, args.overrides)
    if args.trace is not None and (args.out is None or not 0 <= args.trace < args.replications):
        raise RunArgumentError(f"--trace K needs --out DIR and 0 <= K < {args.replications} (got {args.trace})")
    progress = not args.no_progress and sys.stderr.isatty()
    from .land import is_land, print_table as print_land_table

    if is_land(scenario) and args.trace is not None:
        raise RunArgumentError("--trace is for the lane; for a land scenario use Result.plot_trace(K)")
    result = run(scenario, replications=args.replications, seed=args.seed, threads=args.threads,
                 progress=progress)
    if args.out:
        result.save(args.out)
        if args.trace is not None:
            from .replay import save_trace

            save_trace(result.scenario, args.seed, args.trace, args.out)
    if args.json:
        json.dump(result.to_json_dict(), sys.stdout, allow_nan=False)
        sys.stdout.write("\n")
    elif is_land(scenario):
        print_land_table(result)
    else:
        _print_table(result)
    if args.out:
        print(f"results written to {args.out}", file=sys.stderr)
    return 0


def _validate(args: argparse.Namespace) -> int:
    _load(args.scenario, args.overrides).validate()
    print("ok")
    return 0


def _list() -> int:
    for name in scenarios.names():
        description = scenarios.load(name).get("description", "")
        print(f"{name}\t{description}" if description else name)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``swarmsearch`` command; returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if getattr(args, "func", None) is not None:
            return args.func(args)
        if args.command == "run":
            return _run(args)
        if args.command == "validate":
            return _validate(args)
        return _list()
    except ScenarioError as err:
        print(f"swarmsearch: {err}", file=sys.stderr)
        return EXIT_USAGE
    except RunArgumentError as err:  # bad -n / --seed / --threads values
        print(f"swarmsearch: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except EngineMissingError as err:
        print(f"swarmsearch: {err}", file=sys.stderr)
        return EXIT_ENGINE_MISSING
    except KeyboardInterrupt:
        print("swarmsearch: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # e.g. `swarmsearch run --json | head`: the reader left
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so that the flush at exit does not fail again
        return EXIT_BROKEN_PIPE
