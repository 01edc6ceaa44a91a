"""A result's clearance figure: the mean found by each minute with its 95% band."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ..result import Result


def clearance_axes(result: Result, ax: Axes | None, noun: str) -> Axes:
    """The mean clearance curve of ``result.clearance()`` (the mean found by each minute) with its 95%
    band, on `ax` (or a new one), scaled to the result's ``to_find`` (``noun``: what they are)."""
    verb, total = result.FOUND, result.to_find
    column = f"mean_{verb}"
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7, 4.5))
    curve = result.clearance()
    ax.plot(curve["minute"], curve[column], color="C0", label=f"mean {verb}")
    ax.fill_between(
        curve["minute"], curve["ci95_low"], curve["ci95_high"], color="C0", alpha=0.25,
        label="95% CI of the mean",
    )
    ax.set_xlim(0, max(result.minutes, 1))
    ax.set_ylim(0, max(total, 1) * 1.05)
    ax.set_xlabel("mission time (min)")
    ax.set_ylabel(f"{noun} {verb}")
    ax.set_title(f"{result.scenario.name or 'scenario'}: clearance ({result.replications} replications)")
    return ax
