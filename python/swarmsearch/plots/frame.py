"""What every map figure (a lane or land trace) ends with: a title that names the scenario's
overrides, and the legend outside the map."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ..scenario import Scenario


def finish_map(ax: Axes, scenario: Scenario, head: str, handles: list[Any]) -> Axes:
    """Title ``head`` (with the overrides on a second line) and the legend right of the map."""
    extra = scenario.overrides_text()
    ax.set_title(f"{head}\n{extra}" if extra else head, fontsize=9)
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False)
    return ax
