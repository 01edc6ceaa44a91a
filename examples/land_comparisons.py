"""The thesis's three land comparisons, each with its difference, standard error and z:

1. +-90 deg random headings clear faster than +-120 deg (V.B, Figs 5.1-5.6);
2. BRSB (boundary reflection) clears faster than SBSB (state-based boundary) over 4 h (V.B, Figs 5.7-5.10);
3. behaviour-based obstacle avoidance beats state-based on obstacle-rich fields (III.A, Figs 3.4-3.5).

Both arms of a comparison use the same seed, so replication k has the same layout (obstacles,
targets, starts: their own stream) in both; differences of per-replication measures are paired
and their SE is sd(differences)/sqrt(n). Per-target carry times are unpaired (SE from both arms).
``advantage`` is signed so that a positive value means the thesis's claim holds.

    python examples/land_comparisons.py --replications 1000 [--full]
"""

from __future__ import annotations

import argparse
import math
import time
from typing import Any

import numpy as np

import swarmsearch as ss

BASE = "land-puca-thesis"
RICH = 100  # obstacles on an "obstacle-rich" field (5x the thesis's 20)


def _run(settings: dict[str, Any], replications: int, seed: int):
    sc = ss.Scenario(BASE)
    for k, v in settings.items():
        sc = sc.set(k, v)
    return ss.run(sc, replications=replications, seed=seed)


def _measures(r) -> dict[str, np.ndarray]:
    return {
        "end_min": r.summary["end_min"].to_numpy(float),
        "cleared": r.summary["cleared"].to_numpy(float),
        "pct_at_50": r._curves[:, 50].astype(float) * 100.0 / r.target_count,
    }


def compare(claim: str, better: dict[str, Any], other: dict[str, Any], replications: int, seed: int,
            measures=("end_min", "pct_at_50")) -> list[dict[str, Any]]:
    """One row per measure: the claimed-better arm vs the other, paired by replication."""
    a, b = _run(better, replications, seed), _run(other, replications, seed)
    ma, mb = _measures(a), _measures(b)
    rows = []
    for m in measures:
        if m == "carry_s":
            ca = a.targets.loc[a.targets["cleared_s"] >= 0, "carry_s"].to_numpy(float)
            cb = b.targets.loc[b.targets["cleared_s"] >= 0, "carry_s"].to_numpy(float)
            mean_a, mean_b = ca.mean(), cb.mean()
            se = math.sqrt(ca.var(ddof=1) / ca.size + cb.var(ddof=1) / cb.size)
            adv = mean_b - mean_a  # shorter homing is better
        else:
            d = ma[m] - mb[m]
            mean_a, mean_b = ma[m].mean(), mb[m].mean()
            se = float(d.std(ddof=1) / math.sqrt(d.size))
            adv = -d.mean() if m == "end_min" else d.mean()  # earlier end / more cleared is better
        z = adv / se if se > 0 else (math.inf if adv > 0 else (-math.inf if adv < 0 else 0.0))
        rows.append({"claim": claim, "measure": m, "better": float(mean_a), "other": float(mean_b),
                     "advantage": float(adv), "se": float(se), "z": float(z), "n": replications})
    return rows


def comparisons(replications: int = 200, seed: int = 1, full: bool = False) -> list[dict[str, Any]]:
    """The three comparisons; ``full`` runs every target count of the thesis's figures."""
    rows: list[dict[str, Any]] = []
    counts = (10, 15, 20, 25, 30, 40) if full else (20,)
    for n in counts:
        rows += compare(f"+-90 beats +-120, {n} targets, Table 5.2's runs", {"targets.count": n},
                        {"targets.count": n, "search.turn_range_deg": 120}, replications, seed)
    for n in ((10, 20, 30, 40) if full else (20,)):
        four_h = {"targets.count": n, "mission.duration_s": 14400, "mission.count_cleared_at_s": 0}
        rows += compare(f"BRSB beats SBSB, {n} targets, 4 h", four_h, {**four_h, "boundary.policy": "state-based"},
                        replications, seed, measures=("end_min", "cleared"))
    if full:
        four_h = {"targets.count": 20, "mission.duration_s": 14400, "mission.count_cleared_at_s": 0}
        rows += compare("BRSB beats SBSB with the fence resetting the bias, 20 targets, 4 h", four_h,
                        {**four_h, "boundary.policy": "state-based", "boundary.reset_bias": True},
                        replications, seed, measures=("end_min", "cleared"))
    rich = {"obstacles.count": RICH}
    iiia = {**rich, "avoidance.back_up_m": 0.3, "avoidance.turn_deg": 100.0}
    rows += compare(f"behaviour-based beats III.A state-based, {RICH} obstacles",
                    {**rich, "avoidance.policy": "behavior-based"}, iiia, replications, seed,
                    measures=("end_min", "pct_at_50", "carry_s"))
    rows += compare(f"behaviour-based beats Fig. 3.6 state-based, {RICH} obstacles",
                    {**rich, "avoidance.policy": "behavior-based"}, rich, replications, seed,
                    measures=("end_min", "pct_at_50", "carry_s"))
    return rows


def print_rows(rows: list[dict[str, Any]]) -> None:
    print("| claim | measure | claimed better | other | advantage | SE | z |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for r in rows:
        print(f"| {r['claim']} | {r['measure']} | {r['better']:.2f} | {r['other']:.2f} | "
              f"{r['advantage']:+.2f} | {r['se']:.2f} | {r['z']:+.1f} |")


def main() -> None:
    ap = argparse.ArgumentParser(description="the thesis's land comparisons, with difference, SE and z")
    ap.add_argument("--replications", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--full", action="store_true", help="every target count of the thesis's figures")
    args = ap.parse_args()
    started = time.perf_counter()
    rows = comparisons(args.replications, args.seed, args.full)
    print(f"{args.replications} replications per arm, seed {args.seed}; advantage > 0: the thesis's claim holds")
    print("(end_min: minutes earlier; pct_at_50 / cleared: more; carry_s: seconds shorter homing per target)")
    print_rows(rows)
    print(f"({time.perf_counter() - started:.0f} s)")


if __name__ == "__main__":
    main()
