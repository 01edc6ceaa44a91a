#!/usr/bin/env python3
"""The thesis's VI.B question answered from the bundled beach studies (issue #15): which TBHC
and target sensor radius are best among hedgehogs and concertina wire, and how that differs
from rocks. Run the two studies first, then this:

    swarmsearch study beach-obstacles --out study/beach
    swarmsearch study beach-rocks --out study/rocks
    python examples/beach_answer.py study/beach study/rocks

Prints, per environment, the mean threats identified at the mission end (± 95% CI, 1.96 s/√n)
and the mean end time (min) on the TBHC × sensor radius grid, the best TBHC per radius (most
identified; ties within the CI are listed), and the difference beach − rocks per cell.
"""
from __future__ import annotations

import sys

import pandas as pd

import swarmsearch as ss

TBHC, RADIUS = "search.tbhc_s", "sensor.target_radius_m"


def grid(folder: str) -> pd.DataFrame:
    cells = ss.open_study(folder).cells
    return cells.set_index([RADIUS, TBHC])


def show(name: str, g: pd.DataFrame) -> None:
    fmt = g.apply(lambda r: f"{r.mean_identified:5.2f}±{r.ci95_identified:4.2f} {r.mean_end_min:5.1f}", axis=1)
    print(f"\n{name}: identified ± CI, end (min); rows sensor radius (m), columns TBHC (s)")
    print(fmt.unstack(TBHC).to_string())
    for radius, rows in g.groupby(level=0):
        best = rows["mean_identified"].idxmax()
        top = rows.loc[best]
        ties = [t for (_, t), r in rows.iterrows() if r.mean_identified + r.ci95_identified >= top.mean_identified - top.ci95_identified]
        print(f"  radius {radius:.4f} m: best TBHC {best[1]} s ({top.mean_identified:.2f}, end {top.mean_end_min:.1f} min); "
              f"within the CI: {ties}")


def main(beach: str, rocks: str) -> None:
    b, r = grid(beach), grid(rocks)
    show("hedgehogs + wire (beach-obstacles)", b)
    show("50 rocks (beach-rocks)", r)
    diff = (b["mean_identified"] - r["mean_identified"]).unstack(TBHC)
    print("\nidentified, beach - rocks:")
    print(diff.round(2).to_string())


if __name__ == "__main__":
    main(*sys.argv[1:3])
