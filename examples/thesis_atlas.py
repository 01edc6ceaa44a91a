#!/usr/bin/env python3
"""The bundled design atlas (docs/atlas.md): run or resume it, write its figures into docs/img
and print the tables docs/atlas.md shows.

    python examples/thesis_atlas.py --out atlas/                 # 124,000 replications
    python examples/thesis_atlas.py --out atlas/ -n 100          # a quicker, noisier atlas
    python examples/thesis_atlas.py --atlas examples/atlas-long-tbhc.toml --out atlas-long/   # its curves only

Running it again on the same folder computes nothing more (it resumes) and prints the same tables.
"""
from __future__ import annotations

import argparse
import base64
from pathlib import Path

import numpy as np

from swarmsearch.atlas import load_atlas, run_atlas
from swarmsearch.atlas.report import _heatmaps, atlas_frame

FT = 0.3048


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True, help="the atlas folder (resumed if it exists)")
    parser.add_argument("-n", "--replications", type=int, help="replications at the end of the halving (400)")
    parser.add_argument("--img", default=str(Path(__file__).resolve().parents[1] / "docs" / "img"),
                        help="where the figures go (default: docs/img)")
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--atlas", default="thesis-atlas",
                        help="another atlas: only the first round's curves are printed")
    args = parser.parse_args()
    atlas = load_atlas(args.atlas, replications=args.replications)
    summary = run_atlas(atlas, args.out, yes=True, threads=args.threads)
    if args.atlas != "thesis-atlas":
        for result in summary.results:
            print(f"{result.params}: best {result.best}, t95 {result.value:.1f} min, P(95%) {result.p95:.2f}")
        no_less_than(atlas, summary)
        return
    frame = atlas_frame(atlas, summary)
    img = Path(args.img)
    img.mkdir(parents=True, exist_ok=True)
    for column, name, title, fmt in [("best_search.tbhc_s", "atlas_tbhc.png", "best TBHC (s)", "g"),
                                     ("best_sensor.target_radius_ft", "atlas_radius.png", "best sensor radius (ft)", "g"),
                                     ("value", "atlas_t95.png", "mean time to 95% identified at the best (min)", ".0f")]:
        png = _heatmaps(atlas, frame, column, title, fmt)
        assert png is not None
        (img / name).write_bytes(base64.b64decode(png))
    print(f"{summary.points} grid points x {summary.candidates} candidates, {summary.replications_planned:,} "
          f"replications ({summary.replications_computed:,} computed now, {summary.wall_s:.0f} s)\n")
    print("| width (ft) | length (ft) | speed (ft/s) | best TBHC (s) | best radius (ft) | t95 (min, 95% CI) "
          "| P(95%) | runner-up | worse by (min) |")
    print("|---:|---:|---:|---:|---:|---|---:|---|---|")
    for _, row in frame.iterrows():
        speed = row["fleet.search_speed_mps"] / FT
        runner = f"{row['runner_up_search.tbhc_s']} s, {row['runner_up_sensor.target_radius_ft']} ft"
        gap = f"{row['runner_up_gap']:.1f} ± {row['runner_up_gap_ci95']:.1f}"
        print(f"| {row['lane.width_ft']} | {row['lane.length_ft']} | {speed:g} | {row['best_search.tbhc_s']} "
              f"| {row['best_sensor.target_radius_ft']} | {row['value']:.1f} ({row['ci_low']:.1f}–{row['ci_high']:.1f}) "
              f"| {row['p95']:.2f} | {runner} | {gap} |")
    print()
    tbhc = frame["best_search.tbhc_s"].to_numpy()
    print(f"best TBHC >= 17 s at {np.mean(tbhc >= 17):.0%} of the grid points; median {np.median(tbhc):g} s")
    for key in ("lane.width_ft", "lane.length_ft", "fleet.search_speed_mps"):
        means = frame.groupby(key)["best_search.tbhc_s"].mean()
        print(f"mean best TBHC by {key}: " + ", ".join(f"{k:g}: {v:.1f} s" for k, v in means.items()))
    radius = frame.groupby("best_sensor.target_radius_ft").size()
    print("best radius counts: " + ", ".join(f"{k:g} ft: {v}" for k, v in radius.items()))
    print(f"runner-up separated from the best (95%) at {frame['separated'].mean():.0%} of the grid points")
    print()
    no_less_than(atlas, summary)


def no_less_than(atlas, summary) -> None:
    """The thesis's "no-less-than" reading, from the first round (every candidate, 25 replications,
    common random numbers): the mean time to 95% against one setting, the other held at the grid
    point's best (or at a given value), as the excess over the best value of that setting, averaged
    over the grid points of one speed. Tables: TBHC at the best radius, TBHC at the thesis's 2 ft
    sensor, and the sensor radius at the best TBHC."""
    keys = [p for p, _ in atlas.optimize]
    cases = [(keys[0], None, None)] if len(keys) == 1 else [
        ("search.tbhc_s", "sensor.target_radius_ft", None), ("search.tbhc_s", "sensor.target_radius_ft", 2),
        ("sensor.target_radius_ft", "search.tbhc_s", None)]
    for vary, hold, held in cases:
        values = dict(atlas.optimize)[vary]
        excess: dict[float, list[list[float]]] = {}
        for result in summary.results:
            first = result.rounds[0]
            at = None if hold is None else result.best[hold] if held is None else held
            curve = {c[vary]: score for c, score in zip(first["candidates"], first["scores"])
                     if hold is None or c[hold] == at}
            low = min(curve.values())
            speed = result.params["fleet.search_speed_mps"] / FT
            excess.setdefault(speed, []).append([100 * (curve[v] / low - 1) for v in values])
        where = "the best" if held is None else f"{held:g}"
        print(f"\n{vary} with {hold} at {where}: first-round t95 over the best {vary} (%), mean over the grid")
        print(f"| {vary} | " + " | ".join(f"{v}" for v in values) + " |")
        print("|---|" + "---:|" * len(values))
        for speed, rows in sorted(excess.items()):
            means = np.mean(rows, axis=0)
            print(f"| {speed:g} ft/s | " + " | ".join(f"{m:.1f}" for m in means) + " |")


if __name__ == "__main__":
    main()
