"""The ``swarmsearch`` command: run, validate and list scenarios (:mod:`.run`), studies and their
reports (:mod:`.study`, :mod:`.report`), ``optimize`` (:mod:`.optimize`), replays (:mod:`.view`)
and the design atlas (:mod:`.atlas`).

Exit codes: 0 success, 1 the engine is not built or stdout was closed early (``study``: a
chunk failed), 2 a bad scenario, bad arguments or a missing optional dependency (``--dask``
without dask), 130 interrupted (Ctrl-C).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from .._native import EngineMissingError, core_version
from .._version import __version__
from ..errors import RunArgumentError
from ..scenario import ScenarioError
from . import atlas, optimize, report, run, study, view

EXIT_ENGINE_MISSING = 1
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130
EXIT_BROKEN_PIPE = 1


class _VersionAction(argparse.Action):
    """``--version``: the package's and the engine's versions (the engine is imported only here)."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, help="show the versions and exit")

    def __call__(self, parser, namespace, values, option_string=None):
        print(f"swarmsearch {__version__} (engine {core_version()})")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="swarmsearch",
        description="Monte Carlo simulation of fleets of small autonomous search vehicles.",
    )
    parser.add_argument("--version", action=_VersionAction)
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    # Each command lives in its own module: register(commands) adds its sub-parser with
    # set_defaults(func=handler); handler(args) returns the exit code.
    run.register(commands)
    view.register(commands)
    study.register(commands)
    report.register(commands)
    optimize.register(commands)
    atlas.register(commands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``swarmsearch`` command; returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        return args.func(args)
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
