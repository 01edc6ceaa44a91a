#!/usr/bin/env python3
"""A sweep in a notebook: fleet size x TBHC on the thesis lane, the time to 95% identified
against the fleet size, one line per TBHC, and the results saved and read back.

    python examples/notebook_sweep.py                          # 200 replications per cell
    python examples/notebook_sweep.py -n 50 --figure /tmp/sweep.png --out /tmp/sweep
    python examples/notebook_sweep.py --docs                   # regenerate docs/img/notebook_sweep.png

The figure goes to ``notebook_sweep.png`` in a temporary folder unless ``--figure PATH`` says
where; ``--docs`` writes it to the repository's ``docs/img/notebook_sweep.png`` (the README's
figure), for regenerating the docs only.

Each ``# %%`` block is a notebook cell (VS Code, Jupyter's jupytext, Spyder run them one by
one). Every cell of the sweep is the bundled thesis lane (57 threats, 4-hour mission) with its
fleet size and time between heading changes (TBHC); all cells use the same seed, so replication
i of every cell reads the same random stream (common random numbers), and each cell is exactly
``ss.run`` of its scenario. The time to 95% is the first minute at which 55 of the 57 threats
are identified; a replication that never gets there counts as the mission's 240 minutes (so a
small fleet's mean is a lower bound: see ``p_95_identified``).
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

import swarmsearch as ss

FLEETS = [10, 20, 30, 40, 50, 60]
TBHC_S = [5, 9, 13, 17]

# %% [arguments: in a notebook, set these by hand]
parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
parser.add_argument("-n", "--replications", type=int, default=200, help="replications per cell (200)")
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--figure", help="where to write the figure (default: notebook_sweep.png in a temporary folder)")
parser.add_argument("--docs", action="store_true",
                    help="write the figure to the repository's docs/img/notebook_sweep.png (regenerating the docs)")
parser.add_argument("--out", help="where to save the sweep (default: a temporary folder)")
args, _ = parser.parse_known_args()
if args.docs and args.figure:
    parser.error("--docs and --figure: give one")
if args.docs:  # the repository's docs, wherever the script is run from (a notebook: from the repository)
    repo = Path(__file__).resolve().parents[1] if "__file__" in globals() else Path.cwd()
    args.figure = str(repo / "docs" / "img" / "notebook_sweep.png")
elif not args.figure:
    args.figure = str(Path(tempfile.mkdtemp(prefix="sweep-figure-")) / "notebook_sweep.png")

# %% [the sweep: 6 fleet sizes x 4 TBHC = 24 cells, in memory, with a progress bar over the cells]
started = time.perf_counter()
sweep = ss.sweep(
    "surf-zone-thesis",
    {"fleet.vehicles": FLEETS, "search.tbhc_s": TBHC_S},
    replications=args.replications,
    seed=args.seed,
)
wall_s = time.perf_counter() - started
print(f"{sweep!r}: {wall_s:.1f} s")

# %% [one row per replication, an axis column per key: ready for groupby or seaborn]
table = sweep.table
print(table[["fleet.vehicles", "search.tbhc_s", "replication", "end_min", "identified", "t95_min"]].head())
print(table.groupby(["fleet.vehicles", "search.tbhc_s"])["identified"].mean().unstack().round(2))

# %% [per-cell statistics with 95% confidence half-widths]
cells = sweep.cells
columns = ["fleet.vehicles", "search.tbhc_s", "mean_t95_min", "ci95_t95_min", "p_95_identified"]
print(cells[columns].round(2).to_string(index=False))

# %% [the figure: time to 95% identified against the fleet size, one line per TBHC, 95% error bars]
import matplotlib  # noqa: E402

if "ipykernel" not in sys.modules:  # a script: draw into the file only (a notebook shows it inline)
    matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
sweep.plot("t95_min", x="fleet.vehicles", hue="search.tbhc_s", ax=ax)
ax.axhline(240, color="0.5", linestyle=":", linewidth=1, label="mission end (4 h)")
ax.legend(title="time between heading changes")
Path(args.figure).parent.mkdir(parents=True, exist_ok=True)
fig.savefig(args.figure, dpi=120)
print(f"figure written to {args.figure}")

# %% [the clearance curves, long form with the axis columns; an xarray cube if xarray is installed]
curves = sweep.clearance()
print(curves[curves["minute"] == 120].pivot(index="fleet.vehicles", columns="search.tbhc_s",
                                            values="mean_identified").round(1))
try:
    cube = sweep.to_xarray().set_index(cell=["fleet.vehicles", "search.tbhc_s"]).unstack("cell")
    print(cube["mean_identified"].sel(minute=120).round(1).values)
except ImportError as err:  # xarray is an optional extra: pip install 'swarmsearch[xarray]'
    print(err)

# %% [saved and read back: a study folder (swarmsearch report reads it too), the same tables]
out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="sweep-")) / "fleet-tbhc"
sweep.save(out, overwrite=True)
again = ss.Sweep.load(out)  # or ss.open_study(out)
pd.testing.assert_frame_equal(again.table, sweep.table)
pd.testing.assert_frame_equal(again.cells, sweep.cells)
print(f"saved to {out} and read back: {len(again.table)} replication rows, {len(again.cells)} cells, equal")

# %% [one cell is exactly ss.run of its scenario]
best = cells.sort_values("mean_t95_min").iloc[0]
cell = int(best["cell"])
scenario = ss.scenarios.load("surf-zone-thesis")
for path, value in sweep.data.params[cell].items():
    scenario = scenario.set(path, value)
direct = ss.run(scenario, replications=args.replications, seed=args.seed)
assert sweep.result(cell).stats() == direct.stats()
print(f"fastest cell: {best['label']}: time to 95% {best['mean_t95_min']:.1f} ± {best['ci95_t95_min']:.1f} min "
      f"(= ss.run of that cell)")
