#!/usr/bin/env python3
"""The thesis's four conclusions about the lane with obstacles (V.C.1, Figs 5.30–5.47), each
as a difference with its standard error.

    python examples/obstacle_conclusions.py            # 200 replications per case, seed 1
    python examples/obstacle_conclusions.py -n 1000 --only 3 4 --at 60 120
    python examples/obstacle_conclusions.py --set obstacles.mapped_counts=points   # a reading

Every case: 25 vehicles, 4-hour mission, 50 rocks of 1–10 ft (re-drawn per replication from their
own random stream, so cases share rock fields), shared obstacle map, TBHC 9 s, +-90 deg, 2 ft
target sensor, 4 ft obstacle sensor, unless the comparison varies it; ``--set`` changes every
case (a reading of the thesis, docs/obstacles.md). "Identified" and "mapped" are the mean counts
at ``--at`` minutes (120: the thesis compares the rising part of its curves); the standard error
of a difference is sqrt(se_a^2 + se_b^2).
"""
from __future__ import annotations

import argparse
import math
import sys


import swarmsearch as ss


def case(a: argparse.Namespace, **settings) -> dict[str, tuple[float, float]]:
    sc = ss.scenarios.load("surf-zone-thesis").set("obstacles.count", 50).with_overrides(a.set)
    for path, value in settings.items():
        sc = sc.set(path.replace("__", "."), value)
    n = a.replications
    res = ss.run(sc, replications=n, seed=a.seed, threads=a.threads)
    curves = res.curves.pivot(index="replication", columns="minute", values="identified")
    pct = res.mapped_pct()
    out = {}
    for m in a.at:
        ident = curves[m].to_numpy(float)
        out[f"identified at {m} min"] = (ident.mean(), ident.std(ddof=1) / math.sqrt(n))
        if pct is not None:
            per_rep = pct[:, m]
            out[f"mapped % at {m} min"] = (per_rep.mean(), per_rep.std(ddof=1) / math.sqrt(n))
    return out


def compare(title: str, a_label: str, a: dict, b_label: str, b: dict) -> None:
    for key in a:
        if key not in b:
            continue
        (ma, sa), (mb, sb) = a[key], b[key]
        d, se = mb - ma, math.hypot(sa, sb)
        z = d / se if se > 0 else float("inf")
        print(f"| {title} | {key} | {a_label}: {ma:.2f} | {b_label}: {mb:.2f} | {d:+.2f} | {se:.2f} | {z:+.1f} |",
              flush=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-n", "--replications", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=0, help="worker threads (0: all cores)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a setting for every case")
    ap.add_argument("--at", type=int, nargs="+", default=[120], metavar="MIN", help="minutes to compare at")
    ap.add_argument("--only", type=int, nargs="+", default=[1, 2, 3, 4], choices=[1, 2, 3, 4],
                    help="the comparisons to run")
    a = ap.parse_args(argv)
    print(f"{a.replications} replications per case, seed {a.seed}" + "".join(f", {s}" for s in a.set) + "\n")
    print("| comparison | measure | A | B | B - A | se | z |")
    print("|---|---|---|---|---|---|---|")
    with_rocks: dict[int, dict] = {}

    def rocks(t: int) -> dict:
        if t not in with_rocks:
            with_rocks[t] = case(a, search__tbhc_s=t)
        return with_rocks[t]

    if 1 in a.only:
        compare("1. TBHC 9 -> 17 s", "9 s", rocks(9), "17 s", rocks(17))
        compare("1. TBHC 17 -> 25 s", "17 s", rocks(17), "25 s", rocks(25))
    if 2 in a.only:
        for t in (9, 13, 17):
            wide = case(a, search__tbhc_s=t, search__turn_range_deg=120)
            compare(f"2. +-120 -> +-90 deg, TBHC {t}", "+-120", wide, "+-90", rocks(t))
    if 3 in a.only:
        for t in (9, 13, 17):
            bare = case(a, search__tbhc_s=t, obstacles__count=0)
            compare(f"3. no rocks -> 50 rocks, TBHC {t}", "none", bare, "50 rocks", rocks(t))
    if 4 in a.only:
        sensor = {ft: case(a, sensor__target_radius_m=ft * 0.3048, sensor__obstacle_radius_m=ft * 0.3048)
                  for ft in (2, 4, 5)}
        compare("4. sensors 2 -> 4 ft", "2 ft", sensor[2], "4 ft", sensor[4])
        compare("4. sensors 4 -> 5 ft", "4 ft", sensor[4], "5 ft", sensor[5])
    return 0


if __name__ == "__main__":
    sys.exit(main())
