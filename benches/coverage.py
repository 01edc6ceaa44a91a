#!/usr/bin/env python3
"""The cost of coverage maps (issue #16): the same run with and without ``coverage=CELL_M``,
alternately, best of ``--repeat`` each, single-threaded; the ratio of their CPU times (the
process's, less sensitive than wall time to other work on the machine) and of their wall times.

    python benches/coverage.py                       # the thesis lane, 100 replications
    python benches/coverage.py -n 40 --cells 1,5     # quicker

Ratios are measured in this run; absolute times depend on the machine and on what else it runs.
"""
from __future__ import annotations

import argparse
import time

import swarmsearch as ss


def timed(scenario, n: int, seed: int, **kw) -> tuple[float, float]:
    """(CPU s, wall s) of one run."""
    cpu, wall = time.process_time(), time.perf_counter()
    ss.run(scenario, replications=n, seed=seed, threads=1, **kw)
    return time.process_time() - cpu, time.perf_counter() - wall


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default="surf-zone-thesis")
    parser.add_argument("-n", type=int, default=100, help="replications per run (default 100)")
    parser.add_argument("--cells", default="0.5,1,2,5", help="cell sizes in m (default 0.5,1,2,5)")
    parser.add_argument("--repeat", type=int, default=3, help="runs of each, best taken (default 3)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args(argv)
    scenario = ss.scenarios.load(args.scenario).with_overrides(args.overrides)
    print(f"| {scenario.name}, {args.n} replications, 1 thread | CPU s | ratio | wall s | ratio |")
    print("|---|---|---|---|---|")
    for cell in [float(c) for c in args.cells.split(",")]:
        plain, covered = (float("inf"), float("inf")), (float("inf"), float("inf"))
        for _ in range(args.repeat):
            plain = tuple(map(min, plain, timed(scenario, args.n, 1)))
            covered = tuple(map(min, covered, timed(scenario, args.n, 1, coverage=cell)))
        print(f"| without coverage | {plain[0]:.2f} | | {plain[1]:.2f} | |")
        print(f"| --coverage {cell:g} | {covered[0]:.2f} | {covered[0] / plain[0]:.2f}x | {covered[1]:.2f} | "
              f"{covered[1] / plain[1]:.2f}x |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
