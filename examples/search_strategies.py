"""The figures of docs/strategies.md (issue #26): the time to 95% of the threats identified and the
threats identified in the mission by search strategy, one line per fleet size, one column per
longshore current; and the clearance
curves (threats identified by minute) of each strategy, one panel per current and fleet size.
The table printed gives every cell's means and 95% CIs.

    swarmsearch study search-strategies --out runs/search-strategies
    python examples/search_strategies.py runs/search-strategies docs/img
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from swarmsearch.study import open_study  # noqa: E402

CURRENT, FLEET, SEARCH = "current.longshore_mps", "fleet.vehicles", "search"


def strategy(search: dict) -> str:
    """A strategy's short name: random, Lévy μ 2, CRW σ 30°, spiral, lawnmower."""
    policy = search["policy"]
    if policy == "levy":
        return f"Lévy μ {search['levy_mu']:g}"
    if policy == "crw":
        return f"CRW σ {search['turn_sd_deg']:g}°"
    return policy


def main(folder: str, out: str) -> None:
    study = open_study(folder)
    stats = study.cell_stats()
    stats["strategy"] = [strategy(study.params[c][SEARCH]) for c in stats["cell"]]
    order = list(dict.fromkeys(stats["strategy"]))
    currents, fleets = sorted(stats[CURRENT].unique()), sorted(stats[FLEET].unique())
    title = f"{study.name}: {study.replications} replications per cell, 95% CIs"

    fig, axes = plt.subplots(2, len(currents), figsize=(6.5 * len(currents), 8), sharex=True, squeeze=False)
    for col, current in enumerate(currents):
        for fleet in fleets:
            cells = stats[(stats[CURRENT] == current) & (stats[FLEET] == fleet)].set_index("strategy").loc[order]
            for row, measure in enumerate(["t95_min", "identified"]):
                axes[row][col].errorbar(range(len(order)), cells[f"mean_{measure}"], yerr=cells[f"ci95_{measure}"],
                                        marker="o", capsize=3, label=f"{fleet} vehicles")
        axes[0][col].set_title(f"longshore current {current:g} m/s")
        axes[0][col].set_ylabel("time to 95% identified, min\n(never: the 240 min mission)")
        axes[1][col].set_ylabel(f"threats identified in 4 h (of {int(stats['threats'].iloc[0])})")
        axes[1][col].set_xticks(range(len(order)), order, rotation=35, ha="right")
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
        axes[1][col].legend()
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(Path(out) / "strategies_t95.png", dpi=90)

    curves = study.clearance()
    fig, axes = plt.subplots(len(currents), len(fleets), figsize=(5 * len(fleets), 4 * len(currents)), sharex=True,
                             sharey=True, squeeze=False)
    for r, current in enumerate(currents):
        for c, fleet in enumerate(fleets):
            ax = axes[r][c]
            cells = stats[(stats[CURRENT] == current) & (stats[FLEET] == fleet)]
            for _, row in cells.iterrows():
                line = curves[curves["cell"] == row["cell"]]
                style = "--" if row["strategy"].startswith("Lévy") else "-"
                ax.plot(line["minute"], line["mean_identified"], style, label=row["strategy"])
            ax.set_title(f"{fleet} vehicles, current {current:g} m/s")
            ax.grid(alpha=0.3)
            if c == 0:
                ax.set_ylabel(f"threats identified (mean, of {int(stats['threats'].iloc[0])})")
            if r == len(currents) - 1:
                ax.set_xlabel("minute")
    axes[0][0].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(Path(out) / "strategies_clearance.png", dpi=80)

    cols = ["cell", CURRENT, FLEET, "strategy", "n", "mean_t95_min", "ci95_t95_min", "p_95_identified",
            "mean_identified", "ci95_identified", "swept_out"]
    rows = study.replication_rows
    if "swept_out" in rows:
        stats["swept_out"] = stats["cell"].map(rows.groupby("cell")["swept_out"].mean()).fillna(0.0)
    print(stats[[c for c in cols if c in stats]].to_string(index=False))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
