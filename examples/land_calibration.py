"""Calibrate the land vehicles' speed on the thesis's Table 5.2 (+-90 deg) and the 72 % cleared at
50 minutes, then print Table 5.2 against swarmsearch at the chosen speed.

The thesis gives no vehicle speed. The fit is a 1-D grid search over ``fleet.speed_mps``; its loss
is the mean squared relative error of the average time to clear for the rows whose thesis value is
inside the 180-min mission (10, 15, 20, 25 targets: 30 and 40 targets report 181.6 and 194.7 min,
beyond the mission end, which a capped mean cannot reach), plus the squared relative error of the
percent cleared at 50 min pooled over all six rows (the 72 % of V.B). Table 5.1 (+-120 deg) is not
used (withheld for independent validation).

    python examples/land_calibration.py --fit-replications 200 --replications 1000
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

import swarmsearch as ss

# Thesis Table 5.2: targets -> (average time to clear, min; average cleared)
TABLE_5_2 = {10: (125.8, 9.9), 15: (142.6, 14.8), 20: (158.2, 19.8), 25: (175.1, 24.7), 30: (181.6, 29.6), 40: (194.7, 39.5)}
PCT_AT_50 = 72.0
FIT_ROWS = (10, 15, 20, 25)


def row(speed: float, targets: int, replications: int, seed: int) -> dict[str, float]:
    sc = ss.Scenario("land-puca-thesis").set("fleet.speed_mps", speed).set("targets.count", targets)
    r = ss.run(sc, replications=replications, seed=seed)
    end = r.summary["end_min"].to_numpy()
    cleared = r.summary["cleared"].to_numpy()
    c50 = r._curves[:, 50].astype(float)
    return {
        "end": float(end.mean()), "end_se": float(end.std(ddof=1) / math.sqrt(end.size)),
        "cleared": float(cleared.mean()), "cleared_se": float(cleared.std(ddof=1) / math.sqrt(cleared.size)),
        "c50": float(c50.sum()), "n50": float(targets * c50.size), "wall": r.wall_s,
    }


def table(speed: float, replications: int, seed: int) -> tuple[dict[int, dict[str, float]], float, float]:
    rows = {n: row(speed, n, replications, seed) for n in TABLE_5_2}
    pct = 100.0 * sum(r["c50"] for r in rows.values()) / sum(r["n50"] for r in rows.values())
    loss = float(np.mean([((rows[n]["end"] - TABLE_5_2[n][0]) / TABLE_5_2[n][0]) ** 2 for n in FIT_ROWS]))
    loss += ((pct - PCT_AT_50) / PCT_AT_50) ** 2
    return rows, pct, loss


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fit-replications", type=int, default=200)
    ap.add_argument("--replications", type=int, default=1000)
    ap.add_argument("--speeds", default="0.12,0.13,0.14,0.15,0.16,0.17,0.18")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-fit", action="store_true", help="skip the grid; use the bundled speed")
    args = ap.parse_args()
    started = time.perf_counter()
    speed = float(ss.Scenario("land-puca-thesis").resolved().get("fleet.speed_mps"))
    if not args.no_fit:
        print(f"fit: {args.fit_replications} replications per row, seed {args.seed + 1}")
        print("speed_mps  loss     pct@50  " + "  ".join(f"end{n:>3}" for n in TABLE_5_2))
        best = None
        for s in (float(x) for x in args.speeds.split(",")):
            rows, pct, loss = table(s, args.fit_replications, args.seed + 1)
            print(f"{s:9.3f}  {loss:.5f}  {pct:6.1f}  " + "  ".join(f"{rows[n]['end']:6.1f}" for n in TABLE_5_2))
            if best is None or loss < best[1]:
                best = (s, loss)
        speed = best[0]
        print(f"best speed: {speed} m/s (loss {best[1]:.5f})\n")
    rows, pct, loss = table(speed, args.replications, args.seed)
    print(f"Table 5.2 (+-90 deg, 5 vehicles, 20 obstacles, 180 min) vs swarmsearch at {speed} m/s, "
          f"{args.replications} replications per row, seed {args.seed}")
    print("| targets | thesis time to clear (min) | swarmsearch (± SE) | thesis cleared | swarmsearch (± SE) |")
    print("|---:|---:|---:|---:|---:|")
    for n, (t_end, t_cl) in TABLE_5_2.items():
        r = rows[n]
        print(f"| {n} | {t_end:.1f} | {r['end']:.1f} ± {r['end_se']:.1f} | {t_cl:.1f} | {r['cleared']:.2f} ± {r['cleared_se']:.2f} |")
    print(f"\npercent cleared at 50 min, pooled over the rows: thesis 72 %, swarmsearch {pct:.1f} %; loss {loss:.5f}")
    print(f"({time.perf_counter() - started:.0f} s)")


if __name__ == "__main__":
    main()
