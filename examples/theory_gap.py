#!/usr/bin/env python3
"""How far the lane is from random-search theory, and why: the mean identified at t = 1/alpha,
2/alpha, 3/alpha for the idealised scenario (tests/test_theory_validation.py) at several TBHC,
then with the thesis's rules put back one at a time, as a Markdown table for docs/theory.md.

    python examples/theory_gap.py            # 400 replications per row, seed 1
    python examples/theory_gap.py -n 100

Each row gives simulated / theory at the three times (theory from the row's own U, r, p, N, A).
"""
from __future__ import annotations

import argparse
import sys

import numpy as np

import swarmsearch as ss
from swarmsearch import theory

IDEAL = {
    "lane.width_m": 200.0, "lane.length_m": 200.0, "lane.zones": 1, "fleet.vehicles": 20,
    "fleet.start": "uniform", "search.position_check_s": 0, "search.tbhc_s": 60,
    "sensor.on_detection": "count", "sensor.pcc": 1.0, "targets.layout": "uniform",
    "targets.count": 200, "avoidance.vehicle_distance_m": 0.0, "mission.duration_s": 16_500,
    "mission.end_when_all_identified": False,
}

# (label, changes from IDEAL)
ROWS = [
    ("idealised, TBHC 60 s", {}),
    ("idealised, TBHC 300 s", {"search.tbhc_s": 300}),
    ("idealised, TBHC 9 s (the thesis's)", {"search.tbhc_s": 9}),
    ("idealised, TBHC 3 s", {"search.tbhc_s": 3}),
    ("+ the lane's shape (45.7 m x 384 m), 5 zones, 25 vehicles",
     {"lane.width_m": 45.72, "lane.length_m": 384.048, "lane.zones": 5, "fleet.vehicles": 25,
      "targets.count": 57, "search.tbhc_s": 9, "mission.duration_s": 14_400}),
    ("+ stop to classify (TC 10 s, TD 10 s, back-up on TO), PCC 1",
     {"lane.width_m": 45.72, "lane.length_m": 384.048, "lane.zones": 5, "fleet.vehicles": 25,
      "targets.count": 57, "search.tbhc_s": 9, "mission.duration_s": 14_400,
      "sensor.on_detection": "stop", "search.position_check_s": 1}),
    ("+ PCC 0.6", {"lane.width_m": 45.72, "lane.length_m": 384.048, "lane.zones": 5,
                   "fleet.vehicles": 25, "targets.count": 57, "search.tbhc_s": 9,
                   "mission.duration_s": 14_400, "sensor.on_detection": "stop",
                   "search.position_check_s": 1, "sensor.pcc": 0.6}),
    ("+ release from the corners and transit", {"__base__": "thesis-uniform"}),
    ("the thesis's lane (+ targets in 3 bands)", {"__base__": "thesis"}),
]


def scenario(changes: dict) -> ss.Scenario:
    sc = ss.scenarios.load("surf-zone-thesis")
    base = changes.get("__base__")
    if base == "thesis":
        return sc.set("mission.end_when_all_identified", False)
    if base == "thesis-uniform":
        return sc.set("targets.layout", "uniform").set("mission.end_when_all_identified", False)
    for key, value in {**IDEAL, **changes}.items():
        sc = sc.set(key, value)
    return sc


def row(sc: ss.Scenario, n: int, seed: int) -> list[str]:
    result = ss.run(sc, replications=n, seed=seed)
    alpha = theory.figures(sc).alpha_per_s
    q = theory.random_search_curve(sc)["random_search"].to_numpy()
    ident = result.curves.pivot(index="replication", columns="minute", values="identified").to_numpy()
    cells = []
    for k in (1, 2, 3):
        m = int(round(k / alpha / 60))
        if m >= ident.shape[1]:
            cells.append("—")
            continue
        col = ident[:, m]
        se = col.std(ddof=1) / np.sqrt(len(col))
        cells.append(f"{col.mean():.1f} ± {se:.1f} / {q[m]:.1f} ({100 * (col.mean() / q[m] - 1):+.1f} %)")
    return [f"{1 / alpha / 60:.1f}", *cells]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-n", "--replications", type=int, default=400)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args(argv)
    print("| scenario | 1/alpha min | at 1/alpha: sim ± se / theory | at 2/alpha | at 3/alpha |")
    print("|---|---|---|---|---|")
    for label, changes in ROWS:
        print(f"| {label} | " + " | ".join(row(scenario(changes), a.replications, a.seed)) + " |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
