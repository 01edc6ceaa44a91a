#!/usr/bin/env python3
"""Thesis vs swarmsearch for every row of Tables 5.3, 5.7 and 5.8 (no obstacles, 25 vehicles,
2 ft sensor), as a Markdown table for docs/calibration.md.

    python examples/calibration.py                  # 1000 replications per row, seed 1
    python examples/calibration.py -n 200 --set targets.bands=3

The thesis's times are "Avg Time" in minutes (its program reports steps + 1 s, +0.02 min;
we do not add it). Differences are given with the standard error of our mean.
"""
from __future__ import annotations

import argparse
import math
import sys

import swarmsearch as ss

# (table, turn range, TBHC, PCC, mission h, thesis avg time min, thesis avg identified)
ROWS = [
    ("5.3", 120, 5, 0.6, 4, 239.32, 50.47),
    ("5.3", 120, 7, 0.6, 4, 239.27, 53.24),
    ("5.3", 120, 9, 0.6, 4, 237.98, 54.28),
    ("5.3", 90, 5, 0.6, 4, 239.40, 53.21),
    ("5.3", 90, 7, 0.6, 4, 237.77, 54.58),
    ("5.3", 90, 9, 0.6, 4, 236.65, 55.01),
    ("5.7", 90, 9, 0.7, 4, 228.48, 56.97),
    ("5.7", 90, 9, 0.8, 4, 218.87, 56.99),
    ("5.8", 90, 9, 0.7, 6, 277.2, 56.79),
    ("5.8", 90, 9, 0.8, 6, 248.25, 56.90),
]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-n", "--replications", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--threads", type=int, default=0, help="worker threads (0: all cores)")
    a = ap.parse_args(argv)
    print("| table | turns | TBHC s | p (PCC) | mission h | thesis time min | ours min (se) | diff | "
          "thesis identified | ours (se) | diff |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for table, turn, tbhc, pcc, hours, t_time, t_idf in ROWS:
        sc = ss.scenarios.load("surf-zone-thesis").with_overrides(a.set)
        sc = (sc.set("search.turn_range_deg", turn).set("search.tbhc_s", tbhc)
              .set("sensor.pcc", pcc).set("mission.duration_s", hours * 3600))
        res = ss.run(sc, replications=a.replications, seed=a.seed, threads=a.threads)
        s = res.summary
        n = len(s)
        m_t, se_t = s["end_min"].mean(), s["end_min"].std() / math.sqrt(n)
        m_i, se_i = s["identified"].mean(), s["identified"].std() / math.sqrt(n)
        print(f"| {table} | ±{turn}° | {tbhc} | {pcc} | {hours} | {t_time:.2f} | {m_t:.2f} ({se_t:.2f}) | "
              f"{m_t - t_time:+.2f} | {t_idf:.2f} | {m_i:.2f} ({se_i:.2f}) | {m_i - t_idf:+.2f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
