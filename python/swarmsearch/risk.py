"""The transit risk to the landing craft (issue #26, ``[risk]``): MCM evaluation turns percentage
clearance into the risk to the vessels that transit afterwards (NATO's MCM EXPERT and DARE); the
planner's number is the risk along the craft's route, not the lane's clearance.

The engine counts, per replication and minute, the threats in the craft's corridor (within
``risk.width_m`` / 2 of ``risk.corridor_m``) not yet identified, L (lane/risk.rs). A craft that
transits at minute m meets at least one actuating threat with probability 1 − (1 − a)^L, a =
``risk.actuation_p`` (each unidentified threat in its corridor actuates independently);
``risk_by_minute`` is its mean over the replications, with the 95% half-width 1.96 s / √n.

**Time to the goal.** ``t_risk_min`` is the first minute column at which the mean risk is below
``risk.goal``, read off the mean curve (not a mean of per-replication times). Its 95% range is
where the band crosses the goal: ``low`` the first minute the band's lower edge is below it,
``high`` the first minute its upper edge is. Censoring is t95's convention (:mod:`swarmsearch.stats`):
a risk that never falls below the goal counts as the curves' last minute column, and
``censored`` says so (shown "≥").

:class:`RiskMeasures` is what :class:`~swarmsearch.Result` takes on: given its corridor curves,
it adds these to ``stats()``, ``--json`` and the figures.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from .stats import Z95, clipped_band, column_moments, mean_ci95, row_blocks

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

#: the curves' column of the corridor's threats left (curves.parquet, a study's curves table)
LEFT = "corridor_left"


def risk_blocks(left: Any, actuation_p: float) -> Iterator[np.ndarray]:
    """1 − (1 − a)^L of a (replication x minute) matrix of corridor threats left, a block of rows
    at a time (a stored matrix gives its chunks)."""
    for block in row_blocks(left):
        yield 1.0 - (1.0 - float(actuation_p)) ** np.asarray(block, dtype=np.float64)


def by_minute(left: Any, actuation_p: float) -> tuple[np.ndarray, np.ndarray]:
    """Per minute: the mean transit risk over the replications and its 95% half-width."""
    mean, sd, n = column_moments(lambda: risk_blocks(left, actuation_p))
    return mean, Z95 * sd / np.sqrt(n)


def first_below(values: np.ndarray, goal: float, censor_min: int) -> tuple[int, bool]:
    """The first minute column where ``values`` < ``goal``, and whether it never was (then ``censor_min``)."""
    below = np.flatnonzero(np.asarray(values) < goal)
    return (int(below[0]), False) if below.size else (int(censor_min), True)


def t_risk(mean: np.ndarray, half: np.ndarray, goal: float, censor_min: int) -> dict[str, Any]:
    """``minute`` (the first minute the mean risk is below ``goal``), its 95% range ``low`` ..
    ``high`` (where the band's edges cross it) and ``censored`` (never below: ``minute`` is
    ``censor_min``, the curves' last column). See the module's docstring."""
    minute, censored = first_below(mean, goal, censor_min)
    low, _ = first_below(np.asarray(mean) - np.asarray(half), goal, censor_min)
    high, high_censored = first_below(np.asarray(mean) + np.asarray(half), goal, censor_min)
    return {"minute": minute, "low": low, "high": high, "censored": censored, "high_censored": high_censored,
            "goal": float(goal)}


def t_risk_text(t: dict[str, Any]) -> str:
    """``t_risk_min`` in words: "≥ 61" where censored, else "23 (20 to 27)"."""
    if t["censored"]:
        return f"≥ {t['minute']}"
    high = f"≥ {t['high']}" if t["high_censored"] else f"{t['high']}"
    return f"{t['minute']} ({t['low']} to {high})"


def t_risk_cells(t: dict[str, Any]) -> tuple[str, str, str]:
    """A table's row of ``t_risk_min``: what it is, the minute ("≥" where censored), its 95% range."""
    minute = f"≥ {t['minute']}" if t["censored"] else f"{t['minute']}"
    high = f"≥ {t['high']}" if t["high_censored"] else f"{t['high']}"
    return f"transit risk < {t['goal']:g} from (min)", minute, f"{t['low']} to {high}"


class RiskMeasures:
    """The transit risk of a result with ``[risk]`` (its ``_corridor``: the corridor threats
    left, replication x minute, or None; its ``scenario``'s resolved ``risk`` section)."""

    _corridor: Any = None

    def has_risk(self) -> bool:
        """Whether the run had a corridor (``[risk]``)."""
        return self._corridor is not None

    def _risk_spec(self) -> dict[str, Any]:
        return dict(self.scenario.get("risk"))  # type: ignore[attr-defined]

    def risk(self) -> pd.DataFrame:
        """Per minute: the mean transit risk and its 95% band, clipped to [0, 1]. Raises
        ValueError for a run without ``[risk]``."""
        if not self.has_risk():
            raise ValueError("this run has no [risk] section: no corridor, no transit risk")
        mean, half = by_minute(self._corridor, self._risk_spec()["actuation_p"])
        low, high = clipped_band(mean, half, 0.0, 1.0)
        return pd.DataFrame({"minute": np.arange(mean.size), "risk": mean, "ci95_half": half,
                             "ci95_low": low, "ci95_high": high})

    def _risk_stats(self) -> dict[str, Any]:
        """``risk_by_minute`` (mean and ci95 per minute), ``t_risk_min`` and the corridor's
        threats (mean and ci95): for ``stats()``; empty without ``[risk]``."""
        if not self.has_risk():
            return {}
        spec, frame = self._risk_spec(), self.risk()
        mean, half = frame["risk"].to_numpy(), frame["ci95_half"].to_numpy()
        threats = mean_ci95(np.asarray(self._summary["corridor_threats"], dtype=np.float64))  # type: ignore[attr-defined]
        return {
            "risk_by_minute": {"mean": [float(v) for v in mean], "ci95": [float(v) for v in half]},
            "t_risk_min": t_risk(mean, half, float(spec["goal"]), self.minutes),  # type: ignore[attr-defined]
            "corridor_threats": {"mean": threats[0], "ci95": threats[1]},
        }

    def _risk_json(self, stats: dict[str, Any]) -> dict[str, Any]:
        """The JSON summary's risk keys (none without ``[risk]``)."""
        if "t_risk_min" not in stats:
            return {}
        t, spec = stats["t_risk_min"], self._risk_spec()
        return {
            "risk_goal": float(spec["goal"]),
            "risk_actuation_p": float(spec["actuation_p"]),
            "mean_corridor_threats": stats["corridor_threats"]["mean"],
            "risk_by_minute": stats["risk_by_minute"]["mean"],
            "ci95_risk_by_minute": stats["risk_by_minute"]["ci95"],
            "t_risk_min": t["minute"], "t_risk_low_min": t["low"], "t_risk_high_min": t["high"],
            "t_risk_censored": t["censored"],
        }

    def plot_risk(self, ax: Axes | None = None, label: str | None = None, color: str | None = None) -> Axes:
        """The mean transit risk against mission time with its 95% band, the goal's line and
        ``t_risk_min`` marked (:mod:`swarmsearch.plots.risk`)."""
        from .plots.risk import plot_risk

        return plot_risk(self, ax, label=label, color=color)


# -- the objective "t_risk" (swarmsearch optimize, the atlas) ---------------------------------
def spec_of(scenario: Any) -> tuple[float, float] | None:
    """(actuation_p, goal) of a scenario's resolved ``[risk]``, None without one."""
    risk = scenario.resolved().get("risk", None)
    return None if risk is None else (float(risk["actuation_p"]), float(risk["goal"]))


def risk_rows(raw: dict[str, Any], actuation_p: float) -> np.ndarray:
    """Per replication and minute of one engine chunk, the transit risk 1 − (1 − a)^L."""
    return np.concatenate(list(risk_blocks(np.asarray(raw["corridor_curves"]), actuation_p)))


def score(rows: np.ndarray, goal: float, censor_min: int) -> tuple[float, float]:
    """The objective ``t_risk`` of per-replication risk rows: the first minute the mean risk is below
    ``goal`` (censored at ``censor_min``), and, to break its ties (whole minutes), the mean risk
    summed over the minutes (the less, the sooner the lane is safe)."""
    mean = column_moments(lambda: [np.asarray(rows, dtype=np.float64)])[0]  # (as a run's risk_by_minute)
    return float(first_below(mean, goal, censor_min)[0]), float(mean.sum())


def band_of(rows: np.ndarray, goal: float, censor_min: int) -> dict[str, Any]:
    """:func:`t_risk` of per-replication risk rows (its minute, 95% range, censoring)."""
    mean, sd, n = column_moments(lambda: [np.asarray(rows, dtype=np.float64)])
    return t_risk(mean, Z95 * sd / np.sqrt(n), goal, censor_min)


def paired_gap(best: np.ndarray, other: np.ndarray, goal: float, censor_min: int, draws: int = 400,
               seed: int = 0) -> tuple[float, float]:
    """How much later ``other``'s t_risk is than ``best``'s (minutes), and the 95% half-width of that
    difference by a paired bootstrap over the replications (the same resampled replications for
    both: common random numbers; a fixed ``seed``, so the same numbers every time)."""
    gap = score(other, goal, censor_min)[0] - score(best, goal, censor_min)[0]
    rng = np.random.default_rng(seed)
    n = best.shape[0]
    diffs = np.empty(draws)
    for k in range(draws):
        pick = rng.integers(0, n, n)
        diffs[k] = score(other[pick], goal, censor_min)[0] - score(best[pick], goal, censor_min)[0]
    return gap, float(Z95 * diffs.std(ddof=1)) if draws > 1 else 0.0
