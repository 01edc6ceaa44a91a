"""``swarmsearch atlas``: run (or resume) a design atlas into a folder, then print its table."""

from __future__ import annotations

import argparse
import sys

from ..atlas.spec import CONFIRM_REPLICATIONS, AtlasError, atlas_names, load_atlas
from ..limits import threads_arg
from ..labels import axis_label, format_value
from ..study.errors import EXIT_FAILED, EXIT_OK, EXIT_USAGE, ChunkFailedError, DaskMissingError, StudyError
from ..study.store import StudyStoreError
from .study import add_dask_options, listed_or_refused


def _print_table(summary, atlas) -> None:
    from rich.console import Console
    from rich.table import Table

    keys = [p for p, _ in atlas.optimize]
    table = Table(title=f"{summary.name}: the best {', '.join(axis_label(k) for k in keys)} at {summary.points} "
                        f"grid points ({summary.objective})")
    for path, _ in atlas.grid:
        table.add_column(axis_label(path))
    for key in keys:
        table.add_column(f"best {axis_label(key)}", justify="right")
    table.add_column(summary.objective + (" (min)" if summary.objective == "t95" else ""), justify="right")
    table.add_column("runner-up", justify="right")
    for r in summary.results:
        low, high = r.ci_low, r.ci_high
        runner = ", ".join(format_value(k, r.runner_up[k]) for k in keys) if r.runner_up else "-"
        if r.gap is not None:
            runner += f" (+{r.gap:.3g} ± {r.gap_ci95:.2g})"
        table.add_row(*[format_value(p, v) for p, v in r.params.items()],
                      *[format_value(k, r.best[k]) for k in keys], f"{r.value:.3g} ({low:.3g}-{high:.3g})", runner)
    Console().print(table)


def _atlas_command(args: argparse.Namespace) -> int:
    from ..atlas.run import run_atlas

    early = listed_or_refused("atlas", args.atlas, args.out, args.list, atlas_names, load_atlas)
    if early is not None:
        return early
    try:
        atlas = load_atlas(args.atlas, replications=args.replications, seed=args.seed)
        atlas.validate()
        progress = not args.no_progress and sys.stderr.isatty()
        summary = run_atlas(atlas, args.out, dask=args.dask, threads=args.threads, yes=args.yes, force=args.force,
                            progress=progress, dask_timeout=args.dask_timeout)
    except (AtlasError, StudyError, StudyStoreError, DaskMissingError) as err:
        print(f"swarmsearch atlas: {err}", file=sys.stderr)
        return EXIT_USAGE
    except ChunkFailedError as err:
        print(f"swarmsearch atlas: {err}", file=sys.stderr)
        return EXIT_FAILED
    where = "locally" if summary.mode == "local" else f"on Dask ({summary.workers} workers)"
    print(f"{summary.name}: {summary.points} grid points x {summary.candidates} candidates; "
          f"{summary.replications_computed:,} of {summary.replications_planned:,} replications computed {where} "
          f"({summary.chunks_before} chunks already done) in {summary.wall_s:.1f} s; "
          f"atlas.parquet and atlas.html in {summary.out}", file=sys.stderr)
    if not args.quiet:
        _print_table(summary, atlas)
    return EXIT_OK


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``swarmsearch atlas`` to the command's sub-parsers."""
    cmd = commands.add_parser(
        "atlas",
        help="a design atlas: the best settings (TBHC, sensor radius...) at every point of a grid of geometries",
        description="For every grid point of an atlas file, find the best settings of its [optimize] table by "
        "successive halving with common random numbers; write atlas.parquet and atlas.html into --out. "
        "Running the same command again resumes: only missing replications are computed (docs/atlas.md).",
    )
    cmd.add_argument("atlas", nargs="?", metavar="ATLAS", help="an atlas .toml file or a bundled atlas name (--list)")
    cmd.add_argument("--out", "-o", metavar="DIR", help="the atlas folder to write (and resume)")
    add_dask_options(cmd)
    cmd.add_argument("-n", "--replications", type=int, metavar="N",
                     help="replications per candidate at the end of the halving (overrides the file)")
    cmd.add_argument("--seed", type=int, metavar="S", help="random seed (overrides the file)")
    cmd.add_argument("--threads", type=threads_arg, default=0, metavar="T",
                     help="local engine threads, 0 = all cores (default: 0; at most 4 x the cores)")
    cmd.add_argument("--yes", action="store_true",
                     help=f"run an atlas of more than {CONFIRM_REPLICATIONS:,} replications")
    cmd.add_argument("--force", action="store_true", help="discard the results of another atlas or study in DIR")
    cmd.add_argument("--no-progress", action="store_true", help="never draw the progress bar")
    cmd.add_argument("--quiet", "-q", action="store_true", help="do not print the table at the end")
    cmd.add_argument("--list", action="store_true", help="list the bundled atlases and exit")
    cmd.set_defaults(func=_atlas_command)
