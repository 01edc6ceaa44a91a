#!/usr/bin/env python3
"""How well wall following maps beach obstacles (issue #15): per kind, the percent mapped, the
estimate's IoU with the true footprint's convex hull, the fraction of the outline sensed
(covered), the partly mapped share and, for wire, the length error; each mean with its 95% CI
half-width (1.96 s / √n over the obstacles mapped).

    python examples/beach_accuracy.py                 # 200 replications, seed 1
    python examples/beach_accuracy.py -n 1000 --set obstacles.mapping=wall-follow --set obstacles.count=50
"""
from __future__ import annotations

import argparse
import math

import swarmsearch as ss


def ci(s) -> str:
    s = s.dropna()
    return f"{s.mean():.3f} ± {1.96 * s.std(ddof=1) / math.sqrt(len(s)):.3f}" if len(s) > 1 else "n/a"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("-n", "--replications", type=int, default=200)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--set", action="append", default=["obstacles.hedgehogs=10", "obstacles.wires=2"])
    a = p.parse_args()
    sc = ss.scenarios.load("surf-zone-thesis").with_overrides(a.set)
    res = ss.run(sc, replications=a.replications, seed=a.seed, progress=False)
    df = res.obstacles
    print(f"{a.replications} replications, {' '.join(a.set)}")
    for kind, rows in df.groupby("kind"):
        m = rows[rows.mapped]
        line = (f"{kind:9s} n={len(rows):5d} mapped {100 * rows.mapped.mean():5.1f} %  partial {100 * m.partial.mean():4.1f} %  "
                f"IoU {ci(m.iou)}  covered {ci(m.covered)}")
        if kind == "wire":
            line += f"  length error {ci((m.est_length_m - m.diameter_m) / m.diameter_m)} (relative)"
        print(line)


if __name__ == "__main__":
    main()
