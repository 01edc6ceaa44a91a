"""A result's transit-risk figure (``[risk]``, :mod:`swarmsearch.risk`): the mean risk to the
landing craft against the minute it transits, with its 95% band, the goal's line and the
minute the mean first falls below it. Several results can share one axes, as the clearance
figure's curves do."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .clearance import band_axes, has_gid, legend, title

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes


def plot_risk(result: Any, ax: Axes | None = None, label: str | None = None, color: str | None = None) -> Axes:
    """``result.risk()`` on ``ax`` (or a new one); ``result`` has ``[risk]``."""
    frame = result.risk()
    t = result.stats()["t_risk_min"]
    ax, color = band_axes(ax, result, frame, "risk", label, color, "mean transit risk")
    gid = f"swarmsearch-risk-goal-{t['goal']!r}"
    if not has_gid(ax, gid):
        ax.axhline(t["goal"], color="0.3", linestyle="--", linewidth=1, gid=gid, label=f"goal ({t['goal']:g})")
    if not t["censored"]:
        ax.axvline(t["minute"], color=color, linestyle=":", linewidth=1,
                   label=f"below the goal from minute {t['minute']}")
    ax.set_ylim(0, 1.02)
    ax.set_ylabel("P(the craft meets an actuating threat)")
    title(ax, result, "transit risk")
    legend(ax, loc="upper right")
    return ax
