#!/usr/bin/env python3
"""End-to-end benchmark: vehicle-steps per second of swarmsearch on the thesis lane, and the
same case run by the thesis's own program (../shared/baseline/bench.sh) in the same run, with
the ratio. Both run fixed 4-hour missions (no early end), TBHC 9 s, 2 ft sensor, PCC 0.6.

    python benches/lane.py                    # 25, 50, 100 vehicles, 100 replications each
    python benches/lane.py --vehicles 25 --replications 200 --threads 1
    python benches/lane.py --no-baseline      # swarmsearch only
    python benches/lane.py --vehicles 25 --rocks 0 50 500   # with rocks (both sensors 2 ft, as bench.sh)

The baseline is single-threaded; compare it with --threads 1 (the default here).
"""
from __future__ import annotations

import argparse
import re
import subprocess
import sys
import time
from pathlib import Path

import swarmsearch as ss

BASELINE = Path(__file__).resolve().parents[1].parent / "shared" / "baseline" / "bench.sh"


def ours(vehicles: int, reps: int, threads: int, rocks: int = 0, seed: int = 1, kinematics: str = "ideal") -> tuple[float, int, float]:
    sc = (ss.scenarios.load("surf-zone-thesis").set("fleet.vehicles", vehicles)
          .set("mission.end_when_all_identified", False).set("obstacles.count", rocks)
          .set("sensor.obstacle_radius_m", 0.6096).set("kinematics.model", kinematics))
    t0 = time.perf_counter()
    res = ss.run(sc, replications=reps, seed=seed, threads=threads)
    wall = time.perf_counter() - t0
    steps = int(res.summary["vehicle_steps"].sum())
    return steps / wall, steps, wall


def baseline(vehicles: int, reps: int, rocks: int = 0) -> float | None:
    if not BASELINE.exists():
        return None
    # args: no_veh iterations rocks no_step(14400: fixed length) deg90 seed tbhc sensor_ft pcc
    out = subprocess.run(
        ["bash", str(BASELINE), str(vehicles), str(reps), str(rocks), "14400", "y", "1", "9", "2", "0.6"],
        capture_output=True, text=True, check=True,
    ).stdout
    m = re.search(r"([0-9.]+) vehicle-steps/s", out)
    return float(m.group(1)) if m else None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vehicles", type=int, nargs="*", default=[25, 50, 100])
    ap.add_argument("--replications", type=int, default=100)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--rocks", type=int, nargs="*", default=[0])
    ap.add_argument("--no-baseline", action="store_true")
    a = ap.parse_args(argv)
    print(f"{'vehicles':>8} {'rocks':>6} {'swarmsearch steps/s':>20} {'baseline steps/s':>17} {'ratio':>7}")
    for n in a.vehicles:
        for rocks in a.rocks:
            rate, _, _ = ours(n, a.replications, a.threads, rocks)
            base = None if a.no_baseline else baseline(n, a.replications, rocks)
            ratio = f"{rate / base:7.1f}" if base else "    n/a"
            base_s = f"{base:17.3e}" if base else f"{'n/a':>17}"
            print(f"{n:8d} {rocks:6d} {rate:20.3e} {base_s} {ratio}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
