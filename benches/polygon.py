#!/usr/bin/env python3
"""Polygon lanes (issue #16): 1000 replications of the bundled L-shaped lane against the default
rectangle and the same rectangle given as a polygon, in one run (same machine, same load).

    python benches/polygon.py              # 1000 replications each, all threads
    python benches/polygon.py -n 200 -t 1  # fewer, one thread

Full 4-hour missions as bundled (a run ends early once every threat is identified). Wall and
process CPU seconds; the ratios are what to read (absolute times depend on the machine's load).
"""
from __future__ import annotations

import argparse
import resource
import sys
import time

import swarmsearch as ss

RECT = [[0.0, 0.0], [45.72, 0.0], [45.72, 384.048], [0.0, 384.048]]


def timed(scenario: ss.Scenario, n: int, threads: int) -> tuple[float, float, int]:
    cpu = resource.getrusage(resource.RUSAGE_SELF).ru_utime
    wall = time.perf_counter()
    r = ss.run(scenario, replications=n, seed=7, threads=threads)
    return time.perf_counter() - wall, resource.getrusage(resource.RUSAGE_SELF).ru_utime - cpu, r.stats()["vehicle_steps"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-n", type=int, default=1000)
    ap.add_argument("-t", "--threads", type=int, default=0)
    a = ap.parse_args(argv)
    rect = ss.scenarios.load("surf-zone-thesis")
    cases = [("surf-zone-thesis (rectangle)", rect),
             ("the rectangle as lane.polygon_m", rect.set("lane", {"polygon_m": RECT, "zones": 5})),
             ("surf-zone-l-shaped", ss.scenarios.load("surf-zone-l-shaped"))]
    timed(rect.set("mission.duration_s", 600), 4, a.threads)  # warm up
    print(f"| case ({a.n} replications) | wall s | cpu s | vehicle-steps | cpu ns / step | cpu vs rectangle |\n|---|---|---|---|---|---|")
    base = None
    for label, sc in cases:
        wall, cpu, steps = timed(sc, a.n, a.threads)
        base = base or cpu
        print(f"| {label} | {wall:.1f} | {cpu:.1f} | {steps:.3e} | {1e9 * cpu / steps:.1f} | {cpu / base:.2f}x |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
