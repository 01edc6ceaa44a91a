"""Statistical check of a change meant to alter results: headline means before and after.

A result-changing commit (portable math, a corrected rule, a new default) is verified by statistics,
not by digest. This script runs the eight lane-digest scenarios (``../shared/tools/lane-digests.sh``'s
cases, at N replications each) and the land default through the installed CLI, records each headline
mean with its standard error, and compares two such records: every mean must differ by less than
3 standard errors of the difference, sqrt(se_before**2 + se_after**2).

    python benches/stat_compare.py --record before.json [-n 2000] [--land-n 1000] [--seed-offset 0]
    python benches/stat_compare.py before.json after.json      # prints the table; exit 1 if any |z| >= 3

Record "before" and "after" with different ``--seed-offset`` so that the two samples are independent
and the standard error of the difference is exactly the one above. The standard error of a mean is
its 95 % half-width / 1.96 (the CLI's ``ci95_*`` fields are 1.96 sd / sqrt(n)); a proportion's is
sqrt(p (1 - p) / n).
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time

Z95 = 1.96

LANE_CASES = {
    "default": [],
    "rocks50": ["--set", "obstacles.count=50"],
    "steered": ["--set", "kinematics.model=steered"],
    "tracked-nav": ["--set", "kinematics.model=tracked", "--set", "navigation.compass_bias_deg=3"],
    "lawnmower": ["--set", "search.policy=lawnmower"],
    "big-fleet": ["--set", "fleet.vehicles=100", "--set", "search.turn_range_deg=120",
                  "--set", "search.tbhc_s=5"],
    "options": ["--set", "targets.memory=fleet", "--set", "sensor.detection_p=0.7",
                "--set", "boundary.edge_band_stop=always", "--set", "sensor.nto_pass=clear"],
    "own-maps": ["--set", "obstacles.count=100", "--set", "obstacles.shared_map=false",
                 "--set", "sensor.target_radius_m=1.2"],
    # beyond the digests' eight: the position fix read by the lawnmower and by mapping
    "gps-lawnmower": ["--set", "search.policy=lawnmower", "--set", "navigation.gps=gauss-markov",
                      "--set", "navigation.gps_sigma_m=1", "--set", "navigation.compass_noise_deg=2"],
    "gps-rocks": ["--set", "obstacles.count=50", "--set", "navigation.gps=bounded",
                  "--set", "navigation.gps_sigma_m=0.5", "--set", "navigation.gps_bound_m=1"],
}
LANE_MEANS = ["end_min", "identified", "encounters", "to_classifications", "nto_classifications",
              "false_alarms", "mapped_pct"]
LAND_MEANS = ["end_min", "cleared", "picked", "contacts"]
LAND_SE = ["picked_min", "cleared_min", "carry_s"]


def run(args: list[str]) -> dict:
    out = subprocess.run(["swarmsearch", "run", *args, "--json", "--no-progress"],
                         check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def headline(d: dict, means: list[str], se_keys: list[str], p_key: str) -> dict:
    n = d["replications"]
    rows = {}
    for k in means:
        if d.get(f"mean_{k}") is not None:
            rows[k] = (d[f"mean_{k}"], d[f"ci95_{k}"] / Z95)
    for k in se_keys:
        rows[k] = (d[f"mean_{k}"], d[f"se_{k}"])
    p = d[p_key]
    rows[p_key] = (p, math.sqrt(p * (1 - p) / n))
    return rows


def record(path: str, n: int, land_n: int, offset: int, only: list[str] | None = None) -> None:
    rec = {}
    for i, (name, extra) in enumerate(LANE_CASES.items()):
        if only and name not in only:
            continue
        t = time.perf_counter()
        d = run(["-n", str(n), "--seed", str(1000 + 10 * i + offset), *extra])
        rec[name] = {"n": n, "means": headline(d, LANE_MEANS, [], "p_all_identified")}
        print(f"{name:12s} {n} replications in {time.perf_counter() - t:6.1f} s", file=sys.stderr)
    if not only or "land" in only:
        d = run(["land-puca-thesis", "-n", str(land_n), "--seed", str(2000 + offset)])
        rec["land"] = {"n": land_n, "means": headline(d, LAND_MEANS, LAND_SE, "p_all_cleared")}
    with open(path, "w") as f:
        json.dump(rec, f, indent=1)
    print(f"recorded {path}", file=sys.stderr)


def compare(before: str, after: str) -> int:
    a, b = json.load(open(before)), json.load(open(after))
    worst = 0.0
    print(f"| case | measure | before | after | difference | SE of difference | z |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for case in (c for c in a if c in b):
        for k, (m0, s0) in a[case]["means"].items():
            m1, s1 = b[case]["means"][k]
            se = math.hypot(s0, s1)
            z = 0.0 if se == 0 and m0 == m1 else (m1 - m0) / se if se else math.inf
            worst = max(worst, abs(z))
            print(f"| {case} (n={a[case]['n']}/{b[case]['n']}) | {k} | {m0:.4g} | {m1:.4g} "
                  f"| {m1 - m0:+.3g} | {se:.3g} | {z:+.2f} |")
    print(f"\nlargest |z| = {worst:.2f} ({'within' if worst < 3 else 'NOT within'} 3 standard errors)")
    return 0 if worst < 3 else 1


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*", help="BEFORE AFTER to compare")
    ap.add_argument("--record", metavar="FILE")
    ap.add_argument("-n", type=int, default=2000, help="lane replications per case (default 2000)")
    ap.add_argument("--land-n", type=int, default=1000, help="land replications (default 1000)")
    ap.add_argument("--seed-offset", type=int, default=0,
                    help="added to every seed; use another value for 'after' (default 0)")
    ap.add_argument("--only", nargs="+", metavar="CASE", help="record only these cases (and 'land')")
    a = ap.parse_args()
    if a.record:
        record(a.record, a.n, a.land_n, a.seed_offset, a.only)
        return 0
    if len(a.files) != 2:
        ap.error("give BEFORE and AFTER, or --record FILE")
    return compare(*a.files)


if __name__ == "__main__":
    sys.exit(main())
