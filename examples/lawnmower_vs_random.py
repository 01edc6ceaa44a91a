#!/usr/bin/env python3
"""Lawnmower against random search as the compass gets worse (II.A: Healey and Kim's "even a
seven-degree error in heading data produces loss of area coverage to the point where a random
search could have been cheaper and equal in performance").

    python examples/lawnmower_vs_random.py                       # 200 replications per cell
    python examples/lawnmower_vs_random.py --replications 200 --errors 0 2 4 6 8 10

Every cell: the bundled thesis lane (25 vehicles, 5 zones, 57 threats, 2 ft sensor, 1 ft/s,
4-hour mission), with p = 1 (pcc 1, detection 1) so that one lawnmower pass can identify every
threat (eq. 2.1: t = A / (U 2 r p N)). The compass error of s.d. E degrees is split evenly, in
variance, between a per-vehicle constant bias (s.d. E / sqrt 2, drawn at the start) and a slowly
varying first-order Gauss-Markov error (s.d. E / sqrt 2, tau 100 s), so that lawnmower legs are
neither parallel to the beach nor to each other. Position fixes are exact (the lawnmower's leg
ends and step-overs use them; the random search does not need them).

The time to 95 % identification is, per replication, the first minute of its clearance curve at
or above 95 % of the threats (55 of 57); the table gives its mean and standard error over the
replications. A replication that never gets there counts as the mission time (a lower bound;
the count of such is shown). The crossing is where the lawnmower's mean minus the random
search's changes sign, interpolated linearly between the swept errors.
"""
from __future__ import annotations

import argparse
import math
import sys
import time

import numpy as np

import swarmsearch as ss

GOAL = 0.95
# Coverage is also compared at this minute: the perfect-navigation lawnmower's 95 % time (39 min:
# eq. 2.1's A / (U 2 r N) = 31.5 min plus the transit to the strips and the classification stops).
AT_MIN = 40
POLICIES = ("lawnmower", "random")


def scenario(policy: str, error_deg: float, pcc: float = 1.0, tau_s: float = 100.0) -> ss.Scenario:
    part = error_deg / math.sqrt(2.0)
    return (
        ss.scenarios.load("surf-zone-thesis")
        .set("search.policy", policy)
        .set("sensor.pcc", pcc)
        .set("sensor.detection_p", 1.0)
        .set("navigation.compass_bias_deg", part)
        .set("navigation.compass_noise_deg", part)
        .set("navigation.compass_tau_s", tau_s)
    )


def time_to_goal(res: ss.Result) -> tuple[np.ndarray, int]:
    """Per replication: minutes to GOAL of the threats (the mission's end if never), and how many never."""
    table = res.curves.pivot(index="replication", columns="minute", values="identified").to_numpy()
    need = math.ceil(GOAL * res.threats)
    reached = table >= need
    last = table.shape[1] - 1
    minutes = np.where(reached.any(axis=1), reached.argmax(axis=1), last).astype(float)
    return minutes, int((~reached.any(axis=1)).sum())


def identified_at(res: ss.Result, minute: int) -> np.ndarray:
    """Per replication: the fraction of the threats identified by `minute`."""
    table = res.curves.pivot(index="replication", columns="minute", values="identified").to_numpy()
    return table[:, min(minute, table.shape[1] - 1)] / res.threats


def sweep(errors, replications: int, seed: int = 1, threads: int = 0, pcc: float = 1.0, at_min: int = AT_MIN) -> list[dict]:
    """One row per (policy, error): mean and SE of the minutes to 95 % identification, and of
    the fraction identified at `at_min`."""
    rows = []
    for e in errors:
        for policy in POLICIES:
            res = ss.run(scenario(policy, e, pcc), replications=replications, seed=seed, threads=threads)
            t, never = time_to_goal(res)
            se = t.std(ddof=1) / math.sqrt(len(t)) if len(t) > 1 else float("nan")
            f = identified_at(res, at_min)
            f_se = f.std(ddof=1) / math.sqrt(len(f)) if len(f) > 1 else float("nan")
            rows.append({"policy": policy, "error_deg": float(e), "mean_min": float(t.mean()), "se_min": float(se),
                         "never": never, "frac_at": float(f.mean()), "frac_se": float(f_se), "wall_s": res.wall_s})
    return rows


def crossing(rows: list[dict], key: str = "mean_min", sign: float = 1.0) -> float | None:
    """The compass error at which the lawnmower first does no better than the random search on
    `key` (time: lower is better, sign +1; coverage: higher is better, sign -1), interpolating
    the difference linearly between swept errors; None if it never does."""
    lawn = {r["error_deg"]: sign * r[key] for r in rows if r["policy"] == "lawnmower"}
    rand = {r["error_deg"]: sign * r[key] for r in rows if r["policy"] == "random"}
    es = sorted(set(lawn) & set(rand))
    diff = [lawn[e] - rand[e] for e in es]
    if diff and diff[0] >= 0:
        return es[0]
    for (e0, d0), (e1, d1) in zip(zip(es, diff), zip(es[1:], diff[1:])):
        if d0 < 0 <= d1:
            return e0 + (e1 - e0) * (-d0) / (d1 - d0)
    return None


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-n", "--replications", type=int, default=200)
    ap.add_argument("--errors", type=float, nargs="+", default=[0, 2, 4, 6, 8, 10], help="compass error s.d., degrees")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--pcc", type=float, default=1.0, help="probability of correct classification (default 1)")
    ap.add_argument("--at-min", type=int, default=AT_MIN, help="minute at which coverage is compared")
    args = ap.parse_args(argv)
    started = time.perf_counter()
    rows = sweep(args.errors, args.replications, args.seed, args.threads, args.pcc, args.at_min)
    print(f"Minutes to {GOAL:.0%} identification, mean +- SE over {args.replications} replications "
          f"(pcc {args.pcc}; compass bias and Gauss-Markov noise, each E/sqrt2; seed {args.seed})")
    print(f"{'error deg':>9}  {'lawnmower':>16}  {'random':>16}  {'lawn - random':>14}")
    by = {(r["policy"], r["error_deg"]): r for r in rows}
    for e in args.errors:
        a, b = by[("lawnmower", float(e))], by[("random", float(e))]
        flag = lambda r: f" ({r['never']} never)" if r["never"] else ""
        print(f"{e:9.1f}  {a['mean_min']:7.1f} +- {a['se_min']:5.1f}{flag(a)}  {b['mean_min']:7.1f} +- {b['se_min']:5.1f}{flag(b)}"
              f"  {a['mean_min'] - b['mean_min']:+14.1f}")
    x = crossing(rows)
    if x is None:
        print("Time to 95 %: no crossing in the swept range, the lawnmower (then random search) stays faster.")
    else:
        print(f"Time to 95 %: crossing (lawnmower no faster than random search) at about {x:.1f} deg of compass error.")
    print()
    print(f"Fraction of threats identified at {args.at_min} min, mean +- SE")
    print(f"{'error deg':>9}  {'lawnmower':>15}  {'random':>15}")
    for e in args.errors:
        a, b = by[("lawnmower", float(e))], by[("random", float(e))]
        print(f"{e:9.1f}  {a['frac_at']:6.3f} +- {a['frac_se']:5.3f}  {b['frac_at']:6.3f} +- {b['frac_se']:5.3f}")
    y = crossing(rows, "frac_at", -1.0)
    if y is None:
        print(f"Coverage at {args.at_min} min: no crossing in the swept range.")
    else:
        print(f"Coverage at {args.at_min} min: crossing at about {y:.1f} deg of compass error (the thesis, after Healey and Kim, cites ~7).")
    print(f"({time.perf_counter() - started:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
