"""The land UXO field (``kind = "land-puca"``): running it, its results and its trace plot.

Thesis chapters II.B, II.D, III.A, III.B and V.B (see docs/land.md). The engine is
``swarmsearch-core``'s ``land`` module, reached through ``_core.run_chunk`` and
``_core.trace``; :func:`swarmsearch.run` dispatches here on the scenario's ``kind``.
"""

from __future__ import annotations

import math
import time
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from ._native import core
from .result import Result, mean_ci95
from .scenario import Scenario

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

KIND = "land-puca"

# Per-replication measures reported with a mean and a 95% confidence half-width.
LAND_MEASURES = ("end_min", "cleared", "picked", "contacts")


def is_land(scenario: Scenario) -> bool:
    """Whether a scenario is a land PUCA scenario (its top-level ``kind``)."""
    return scenario.get("kind", "lane") == KIND


def run_land(scenario: Scenario, resolved: Scenario, replications: int, seed: int, threads: int,
             size: int, advance) -> LandResult:
    """Replications in chunks of ``size`` (the caller validated everything)."""
    text = resolved.to_json()
    engine = core()
    started = time.perf_counter()
    chunks = []
    for first in range(0, replications, size):
        count = min(size, replications - first)
        chunks.append(engine.run_chunk(text, str(resolved.base_dir), seed, first, count, threads))
        advance(count)
    wall_s = time.perf_counter() - started
    summary = {k: np.concatenate([np.asarray(c["summary"][k]) for c in chunks]) for k in chunks[0]["summary"]}
    curves = np.concatenate([np.asarray(c["curves"]) for c in chunks], axis=0)
    targets = {k: np.concatenate([np.asarray(c["targets"][k]) for c in chunks]) for k in chunks[0]["targets"]}
    if len(summary["replication"]) != replications:
        raise RuntimeError(f"engine returned {len(summary['replication'])} replications, expected {replications}")
    return LandResult(resolved, seed, replications, wall_s, summary, curves, targets, int(chunks[0]["minutes"]))


class LandResult(Result):
    """What ``swarmsearch.run`` returns for a land scenario.

    Tables: ``summary`` (one row per replication: ``end_s``/``end_min`` = when the last target
    reached the pile, or the mission end; ``cleared``, ``picked``, ``contacts``...),
    ``curves`` (replication, minute, cleared), ``targets`` (one row per replication and
    target: where it lay, when it was picked up and cleared, by which vehicle; -1 = never).
    """

    def __init__(self, scenario: Scenario, seed: int, replications: int, wall_s: float,
                 summary: dict[str, np.ndarray], curves: np.ndarray, targets: dict[str, np.ndarray], minutes: int):
        count = int(scenario.get("targets.count"))
        super().__init__(scenario=scenario, seed=seed, replications=replications, wall_s=wall_s, summary=summary,
                         curves=curves, targets=targets, minutes=minutes, threats=count)
        self.target_count = count

    @cached_property
    def curves(self) -> pd.DataFrame:
        """Long table (replication, minute, cleared): targets at the pile by each minute."""
        count, columns = self._curves.shape
        return pd.DataFrame({
            "replication": np.repeat(np.asarray(self._summary["replication"]), columns),
            "minute": np.tile(np.arange(columns, dtype=np.uint32), count),
            "cleared": self._curves.reshape(-1),
        })

    @cached_property
    def targets(self) -> pd.DataFrame:
        """One row per replication and target (targets are drawn anew every replication)."""
        frame = pd.DataFrame({k: np.asarray(v) for k, v in self._targets.items()})
        side = float(self.scenario.get("field.side_m"))
        frame["pile_distance_m"] = np.hypot(frame["x_m"] - side / 2, frame["y_m"] - side / 2)
        frame["carry_s"] = np.where(frame["cleared_s"] >= 0, frame["cleared_s"] - frame["picked_s"], -1)
        return frame

    def target_stats(self) -> dict[str, float]:
        """Per-target figures over all replications: P(cleared), mean pick-up and clear times,
        mean carry (homing) time of a cleared target, each with its standard error."""
        t = self.targets
        cleared = t["cleared_s"] >= 0
        out: dict[str, float] = {"p_cleared": float(cleared.mean())}
        for name, col in (("picked_min", t.loc[t["picked_s"] >= 0, "picked_s"] / 60.0),
                          ("cleared_min", t.loc[cleared, "cleared_s"] / 60.0),
                          ("carry_s", t.loc[cleared, "carry_s"].astype(float))):
            out[f"mean_{name}"] = float(col.mean()) if len(col) else float("nan")
            out[f"se_{name}"] = float(col.std(ddof=1) / math.sqrt(len(col))) if len(col) > 1 else float("nan")
        return out

    def clearance(self) -> pd.DataFrame:
        """Per minute: mean targets cleared, its sd and 95% band, and the mean percent cleared."""
        curves = self._curves.astype(np.float64)
        n = curves.shape[0]
        mean = curves.mean(axis=0)
        sd = curves.std(axis=0, ddof=1) if n > 1 else np.zeros_like(mean)
        half = 1.96 * sd / math.sqrt(n)
        return pd.DataFrame({
            "minute": np.arange(curves.shape[1]),
            "mean_cleared": mean,
            "sd_cleared": sd,
            "ci95_low": mean - half,
            "ci95_high": mean + half,
            "pct_cleared": 100.0 * mean / max(self.target_count, 1),
        })

    def cleared_pct_at(self, minute: int) -> tuple[float, float]:
        """Mean percent of targets cleared at ``minute`` and its standard error."""
        col = self._curves[:, min(minute, self._curves.shape[1] - 1)].astype(np.float64) * 100.0 / self.target_count
        se = float(col.std(ddof=1) / math.sqrt(col.size)) if col.size > 1 else 0.0
        return float(col.mean()), se

    def _measure(self, name: str) -> np.ndarray:
        if name == "end_min":
            return np.asarray(self._summary["end_s"], dtype=np.float64) / 60.0
        return np.asarray(self._summary[name], dtype=np.float64)

    def stats(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for name in LAND_MEASURES:
            mean, ci95 = mean_ci95(self._measure(name))
            out[name] = {"mean": mean, "ci95": ci95}
        out["p_all_cleared"] = float(np.mean(np.asarray(self._summary["all_cleared"], dtype=bool)))
        out["vehicle_steps"] = int(np.sum(np.asarray(self._summary["vehicle_steps"], dtype=np.uint64)))
        return out

    def to_json_dict(self) -> dict[str, Any]:
        """The headline numbers: mean_end_min, mean_cleared, cleared_by_minute and the lane's keys that apply."""
        stats = self.stats()
        out: dict[str, Any] = {
            "scenario": self.scenario.name,
            "kind": KIND,
            "replications": self.replications,
            "seed": self.seed,
            "targets": self.target_count,
            "minutes": self.minutes,
        }
        for name in LAND_MEASURES:
            out[f"mean_{name}"] = stats[name]["mean"]
            out[f"ci95_{name}"] = stats[name]["ci95"]
        out["p_all_cleared"] = stats["p_all_cleared"]
        out["cleared_by_minute"] = [float(v) for v in self.clearance()["mean_cleared"]]
        out.update({k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in self.target_stats().items()})
        out.update(self._throughput(stats))
        return out

    def plot_clearance(self, ax: Axes | None = None, theory: bool = False) -> Axes:
        """Mean targets cleared against mission time with its 95% band (like Figs 5.1, 5.3–5.10)."""
        ax = self._clearance_axes(ax, "mean_cleared", "cleared", self.target_count, "targets")
        ax.legend(loc="lower right")
        return ax

    @cached_property
    def obstacles(self) -> pd.DataFrame:
        """Land obstacles are points drawn per replication; see ``trace`` for one replication's."""
        return pd.DataFrame()

    def mapped_pct(self):
        return None

    def replay(self, replication: int = 0, **kwargs: Any):
        raise NotImplementedError("the HTML replay is lane-only; use plot_trace() for the land field")

    def plot_trace(self, replication: int = 0, ax: Axes | None = None, every_s: int = 2) -> Axes:
        """Fences, pile, obstacles, targets and every vehicle's path in one replication (Figs 3.4–3.5)."""
        return plot_trace(self.scenario, self.seed, replication, ax=ax, every_s=every_s)

    def __repr__(self) -> str:
        s = self.stats()
        end, cl = s["end_min"], s["cleared"]
        return (f"<LandResult {self.scenario.name or 'land'!r}: {self.replications} replications, seed {self.seed}; "
                f"end {end['mean']:.1f} ± {end['ci95']:.1f} min, cleared {cl['mean']:.2f} ± {cl['ci95']:.2f} "
                f"of {self.target_count}, P(all) {s['p_all_cleared']:.3f}; {self.wall_s:.2f} s>")


def trace(scenario: Scenario, seed: int = 1, replication: int = 0, every_s: int = 1) -> dict[str, Any]:
    """The engine's trace of one land replication (frames of poses, modes, loads; the layout)."""
    scenario.validate()
    return core().trace(scenario.to_json(), str(scenario.base_dir), seed, replication, every_s)


def plot_trace(scenario: Scenario, seed: int = 1, replication: int = 0, ax: Axes | None = None,
               every_s: int = 2, minutes: float | None = None) -> Axes:
    """Fences, the pile, obstacles, targets and vehicle paths of one replication, like Figs 3.4–3.5.
    ``minutes`` limits the drawn paths to the first minutes (the thesis's traces are short)."""
    from matplotlib.patches import Circle, Rectangle

    tr = trace(scenario, seed, replication, every_s)
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6.5, 6))
    side, band = float(tr["side_m"]), float(tr["fence_range_m"])
    ax.add_patch(Rectangle((0, 0), side, side, fill=False, color="k", linewidth=1.5, label="fences"))
    ax.add_patch(Rectangle((band, band), side - 2 * band, side - 2 * band, fill=False, color="0.6",
                           linewidth=0.7, linestyle="--", label="fence range"))
    px, py, pr = tr["pile"]
    ax.add_patch(Circle((px, py), pr, color="C1", alpha=0.35, label="pile (drop-off)"))
    t = np.asarray(tr["t"])
    keep = t <= minutes * 60 if minutes is not None else np.ones_like(t, dtype=bool)
    x, y, loaded = np.asarray(tr["x"])[keep], np.asarray(tr["y"])[keep], np.asarray(tr["loaded"])[keep]
    for v in range(tr["vehicles"]):
        ax.plot(x[:, v], y[:, v], linewidth=0.6, alpha=0.8, color=f"C{v % 10}")
        carry = np.where(loaded[:, v], y[:, v], np.nan)
        ax.plot(x[:, v], carry, linewidth=1.6, alpha=0.5, color=f"C{v % 10}")
        ax.plot(x[0, v], y[0, v], marker="o", markersize=3, color=f"C{v % 10}")
    ob = tr["obstacles"]
    ax.scatter(ob["x_m"], ob["y_m"], marker="s", s=14, color="k", label="obstacles", zorder=3)
    tg = tr["targets"]
    cleared = np.asarray(tg["cleared_s"]) >= 0
    if minutes is not None:
        cleared &= np.asarray(tg["cleared_s"]) <= minutes * 60
    tx, ty = np.asarray(tg["x_m"]), np.asarray(tg["y_m"])
    ax.scatter(tx[cleared], ty[cleared], marker="x", s=18, color="C2", label="target, cleared", zorder=3)
    ax.scatter(tx[~cleared], ty[~cleared], marker="x", s=18, color="C3", label="target, not cleared", zorder=3)
    ax.set_xlim(-0.5, side + 0.5)
    ax.set_ylim(-0.5, side + 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    policy = scenario.resolved().get("avoidance.policy")
    shown = f"first {minutes:g} min" if minutes is not None else f"{tr['end_s'] / 60:.0f} min"
    ax.set_title(f"{scenario.name}: replication {replication}, {policy} avoidance, {shown}", fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7)
    return ax


def print_table(result: LandResult) -> None:
    """The CLI's table for a land run."""
    from rich.console import Console
    from rich.table import Table

    s = result.stats()
    table = Table(title=f"{result.scenario.name or 'land'}: {result.replications} replications, seed {result.seed}")
    table.add_column("measure")
    table.add_column("mean", justify="right")
    table.add_column("95% CI", justify="right")
    table.add_row("time to clear all, or mission end (min)", f"{s['end_min']['mean']:.1f}", f"± {s['end_min']['ci95']:.1f}")
    table.add_row(f"targets cleared (of {result.target_count})", f"{s['cleared']['mean']:.2f}", f"± {s['cleared']['ci95']:.2f}")
    pct, se = result.cleared_pct_at(50)
    table.add_row("percent cleared at 50 min", f"{pct:.1f}", f"± {1.96 * se:.1f}")
    table.add_row("avoidance contacts", f"{s['contacts']['mean']:.0f}", f"± {s['contacts']['ci95']:.0f}")
    table.add_row("P(all cleared)", f"{s['p_all_cleared']:.3f}", "")
    console = Console()
    console.print(table)
    console.print(f"{s['vehicle_steps']:,} vehicle-steps in {result.wall_s:.2f} s ({result.vehicle_steps_per_s:,.0f} vehicle-steps/s)")
