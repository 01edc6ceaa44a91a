"""Fit the readings of Table 5.2 (+-90 deg) and V.B's 72 % cleared at 50 minutes, and print Table
5.2 against swarmsearch under one reading.

Table 5.2 reports average times to clear above its 180-min mission (181.6 and 194.7 min for 30
and 40 targets) and average cleared counts below the target counts, so a run capped at 180 min
(the time to clear is then at most 180) cannot be what it measured. Each *reading* below is a set
of scenario options; its own parameter and ``fleet.speed_mps`` (not in the thesis) are fitted on
a grid, with common random numbers (one seed for every grid point).

Loss (each term scaled by its tolerance, so 1 means "at the tolerance on average"):
    mean over the six rows of (time error / 5 % of the thesis's time)^2
  + mean over the six rows of (cleared error / 0.5 target)^2
  + (percent cleared at 50 min, pooled over the rows, - 72) / 3.6 points)^2, all divided by 3.
Table 5.1 (+-120 deg) is not used (withheld for independent validation).

    python examples/land_calibration.py --fit-replications 200 --replications 1000   # every reading
    python examples/land_calibration.py --no-fit --reading long-run --speed 0.165     # one table
"""

from __future__ import annotations

import argparse
import itertools
import math
import time
from typing import Any

import numpy as np

import swarmsearch as ss

# Thesis Table 5.2: targets -> (average time to clear, min; average cleared)
TABLE_5_2 = {10: (125.8, 9.9), 15: (142.6, 14.8), 20: (158.2, 19.8), 25: (175.1, 24.7), 30: (181.6, 29.6), 40: (194.7, 39.5)}
PCT_AT_50 = 72.0
MISSION_S = 10_800  # V.B: "The mission time was chosen at 3 hours"
# Every reading states its options in full (the bundled scenario's own values do not leak in)
PLAIN = {"mission.duration_s": MISSION_S, "mission.count_cleared_at_s": 0, "fleet.pickup_s": 0, "fleet.drop_s": 0,
         "fleet.carry_speed_ratio": 1.0, "boundary.bias_reset": "inward", "field.fence_range_m": 1.0}
LONG = {**PLAIN, "mission.duration_s": 14_400, "mission.count_cleared_at_s": MISSION_S}  # V.B's 4-hour runs

# name -> (what it reads, fixed options, {own parameter: values} or {}, speeds, time measure)
READINGS: dict[str, tuple[str, dict[str, Any], dict[str, list[Any]], list[float], str]] = {
    "capped": ("180-min runs; time to clear capped at the mission end (the former default)",
               PLAIN, {}, [0.14, 0.15, 0.16, 0.17], "all"),
    "long-run": ("runs go on to 4 h (V.B's BRSB runs); cleared counted at 180 min",
                 LONG, {}, [0.15, 0.16, 0.165, 0.17, 0.18], "all"),
    "until-cleared": ("runs go on until cleared (12-h cap); cleared counted at 180 min",
                      {**PLAIN, "mission.duration_s": 43_200, "mission.count_cleared_at_s": MISSION_S}, {},
                      [0.17, 0.18, 0.19, 0.20], "all"),
    "cleared-runs": ("4-h runs; time to clear averaged over the runs that clear only; cleared at 180 min",
                     LONG, {}, [0.14, 0.15, 0.16, 0.17], "cleared-runs"),
    "handling": ("long-run + standing still at pick-up and drop-off (s each)",
                 LONG, {"handling": [5, 10, 20]}, [0.16, 0.17, 0.18, 0.19], "all"),
    "carry-speed": ("long-run + carrying speed a multiple of the search speed (IV.B)",
                    LONG, {"fleet.carry_speed_ratio": [0.75, 1.5, 2.0]}, [0.15, 0.16, 0.17], "all"),
    "mirror-bias": ("long-run + the fence mirrors the bias instead of setting it perpendicular",
                    {**LONG, "boundary.bias_reset": "mirror"}, {}, [0.12, 0.13, 0.14, 0.15, 0.16], "all"),
    "fence-range": ("long-run + the fence's range (II.B: 1 m; targets are placed inside it too)",
                    LONG, {"field.fence_range_m": [0.5, 1.5]}, [0.15, 0.16, 0.17], "all"),
}


def options(fixed: dict[str, Any], own: dict[str, Any], speed: float) -> dict[str, Any]:
    out = {**fixed, "fleet.speed_mps": speed}
    for key, value in own.items():
        if key == "handling":  # one parameter: the same standing time at pick-up and at drop-off
            out["fleet.pickup_s"] = value
            out["fleet.drop_s"] = value
        else:
            out[key] = value
    return out


def row(opts: dict[str, Any], targets: int, replications: int, seed: int, measure: str, threads: int) -> dict[str, float]:
    sc = ss.Scenario("land-puca-thesis").set("targets.count", targets)
    for key, value in opts.items():
        sc = sc.set(key, value)
    r = ss.run(sc, replications=replications, seed=seed, threads=threads)
    end = r.summary["end_min"].to_numpy()
    if measure == "cleared-runs":
        end = end[r.summary["all_cleared"].to_numpy().astype(bool)]
    cleared = r.summary["cleared"].to_numpy()
    c50 = r._curves[:, 50].astype(float)
    se = lambda x: float(x.std(ddof=1) / math.sqrt(x.size)) if x.size > 1 else float("nan")  # noqa: E731
    return {"end": float(end.mean()) if end.size else float("nan"), "end_se": se(end),
            "cleared": float(cleared.mean()), "cleared_se": se(cleared),
            "c50": float(c50.sum()), "n50": float(targets * c50.size),
            "p_all": float(r.summary["all_cleared"].mean())}


def table(opts: dict[str, Any], measure: str, replications: int, seed: int, threads: int):
    rows = {n: row(opts, n, replications, seed, measure, threads) for n in TABLE_5_2}
    pct = 100.0 * sum(r["c50"] for r in rows.values()) / sum(r["n50"] for r in rows.values())
    t_term = np.mean([((rows[n]["end"] - t) / (0.05 * t)) ** 2 for n, (t, _) in TABLE_5_2.items()])
    c_term = np.mean([((rows[n]["cleared"] - c) / 0.5) ** 2 for n, (_, c) in TABLE_5_2.items()])
    loss = float(t_term + c_term + ((pct - PCT_AT_50) / (0.05 * PCT_AT_50)) ** 2) / 3.0
    return rows, pct, loss


def fmt_own(own: dict[str, Any]) -> str:
    return ", ".join(f"{k.split('.')[-1]}={v}" for k, v in own.items()) or "-"


def fit(names: list[str], replications: int, seed: int, threads: int) -> dict[str, tuple]:
    best: dict[str, tuple] = {}
    print(f"fit: {replications} replications per row, seed {seed}; loss 1 = at the tolerances (5 %, 0.5, 3.6 points)")
    print(f"{'reading':14s} {'own parameter':22s} speed  loss    pct50  " + " ".join(f"t{n:<5d}" for n in TABLE_5_2)
          + "  " + " ".join(f"c{n:<5d}" for n in TABLE_5_2))
    for name in names:
        _, fixed, params, speeds, measure = READINGS[name]
        grids = [dict(zip(params, values)) for values in itertools.product(*params.values())] or [{}]
        for own, speed in itertools.product(grids, speeds):
            rows, pct, loss = table(options(fixed, own, speed), measure, replications, seed, threads)
            print(f"{name:14s} {fmt_own(own):22s} {speed:.3f}  {loss:6.2f}  {pct:5.1f}  "
                  + " ".join(f"{rows[n]['end']:6.1f}" for n in TABLE_5_2) + "  "
                  + " ".join(f"{rows[n]['cleared']:6.2f}" for n in TABLE_5_2), flush=True)
            if name not in best or loss < best[name][0]:
                best[name] = (loss, own, speed, pct)
    print("\nbest of each reading:")
    for name, (loss, own, speed, pct) in sorted(best.items(), key=lambda kv: kv[1][0]):
        print(f"  {name:14s} loss {loss:6.2f}  speed {speed:.3f}  {fmt_own(own):22s} pct50 {pct:.1f}  ({READINGS[name][0]})")
    return best


def report(name: str, own: dict[str, Any], speed: float, replications: int, seed: int, threads: int) -> None:
    _, fixed, _, _, measure = READINGS[name]
    opts = options(fixed, own, speed)
    rows, pct, loss = table(opts, measure, replications, seed, threads)
    sets = " ".join(f"--set {k}={v}" for k, v in opts.items())
    print(f"\nTable 5.2 (+-90 deg, 5 vehicles, 20 obstacles) vs swarmsearch, reading {name!r} ({sets}), "
          f"{replications} replications per row, seed {seed} (± one standard error)")
    print("| targets | thesis time to clear (min) | swarmsearch | thesis cleared | swarmsearch | P(all cleared) |")
    print("|---:|---:|---:|---:|---:|---:|")
    for n, (t_end, t_cl) in TABLE_5_2.items():
        r = rows[n]
        print(f"| {n} | {t_end:.1f} | {r['end']:.1f} ± {r['end_se']:.1f} ({100 * (r['end'] / t_end - 1):+.1f} %) "
              f"| {t_cl:.1f} | {r['cleared']:.2f} ± {r['cleared_se']:.2f} ({r['cleared'] - t_cl:+.2f}) | {r['p_all']:.3f} |")
    print(f"\npercent cleared at 50 min, pooled over the rows: thesis 72 %, swarmsearch {pct:.1f} %; loss {loss:.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fit-replications", type=int, default=200)
    ap.add_argument("--replications", type=int, default=1000)
    ap.add_argument("--readings", default=",".join(READINGS), help="comma-separated: " + ", ".join(READINGS))
    ap.add_argument("--seed", type=int, default=1, help="the report's seed; the fit uses seed + 1")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--no-fit", action="store_true", help="skip the grid; report --reading at --speed")
    ap.add_argument("--reading", default=None, help="the reading to report (default: the best fit; with --no-fit: the bundled scenario)")
    ap.add_argument("--speed", type=float, default=None)
    ap.add_argument("--own", default="", help="the reading's own parameter for --no-fit, e.g. handling=10")
    args = ap.parse_args()
    started = time.perf_counter()
    if args.no_fit:
        name = args.reading or "bundled"
        speed = args.speed if args.speed is not None else float(ss.Scenario("land-puca-thesis").resolved().get("fleet.speed_mps"))
        own = dict(kv.split("=", 1) for kv in args.own.split(",") if kv)
        own = {k: (float(v) if "." in v else int(v)) if v.replace(".", "").isdigit() else v for k, v in own.items()}
        if name == "bundled":
            READINGS["bundled"] = ("the bundled scenario as it is", {}, {}, [speed], "all")
    else:
        best = fit(args.readings.split(","), args.fit_replications, args.seed + 1, args.threads)
        name = args.reading or min(best, key=lambda k: best[k][0])
        _, own, speed, _ = best[name]
    report(name, own, speed, args.replications, args.seed, args.threads)
    print(f"({time.perf_counter() - started:.0f} s)")


if __name__ == "__main__":
    main()
