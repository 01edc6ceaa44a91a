"""Coverage and residual-risk maps (issue #16): the lane's outline, and heatmaps of a run's
per-cell swept fraction (and identified fraction, residual threats) over it."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..result import Result
    from ..scenario import Scenario


def lane_outline(scenario: Scenario) -> Any:
    """The searched area's outline as a shapely polygon in the lane's frame (m): x across, y
    from the sea towards the beach. Today the lane is the rectangle width x length; the one
    place to hook another area shape (a polygon lane) up to the maps."""
    import shapely

    lane = scenario.get("lane", {})
    return shapely.box(0.0, 0.0, float(lane["width_m"]), float(lane["length_m"]))


def _grid(x: np.ndarray, y: np.ndarray, values: np.ndarray, cell: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cell edges and a (rows x cols) array of ``values`` at the cell centres (NaN: no cell)."""
    i = np.floor(x / cell).astype(int)
    j = np.floor(y / cell).astype(int)
    nx, ny = int(i.max()) + 1, int(j.max()) + 1
    grid = np.full((ny, nx), np.nan)
    grid[j, i] = values
    return np.arange(nx + 1) * cell, np.arange(ny + 1) * cell, grid


def draw_map(ax: Axes, result: Result, column: str, time_min: float | None = None, cmap: str = "viridis",
             vmax: float | None = 1.0, label: str | None = None) -> Any:
    """One heatmap of ``result.coverage()[column]`` at ``time_min`` (default: the last time),
    drawn over the lane's outline; returns the mesh (for a colour bar)."""
    frame = result.coverage()
    times = sorted(frame["time_min"].unique())
    time_min = times[-1] if time_min is None else time_min
    rows = frame[np.isclose(frame["time_min"], time_min)]
    cell = result.coverage_maps.cell_m
    outline = lane_outline(result.scenario)
    xe, ye, grid = _grid(rows["x_m"].to_numpy(), rows["y_m"].to_numpy(), rows[column].to_numpy(), cell)
    x0, y0, x1, y1 = outline.bounds
    xe, ye = np.minimum(xe, x1), np.minimum(ye, y1)
    mesh = ax.pcolormesh(xe, ye, grid, cmap=cmap, vmin=0.0, vmax=vmax, shading="flat")
    ox, oy = outline.exterior.xy
    ax.plot(ox, oy, color="black", linewidth=1.0)
    ax.set_aspect("equal")
    ax.set_xlabel("across the lane (m)")
    ax.set_ylabel("from the sea (m)")
    ax.set_title(f"{label or column} at {time_min:g} min", fontsize=9)
    return mesh


def coverage_figure(result: Result, time_min: float | None = None) -> Figure:
    """P(swept) at ``time_min`` (default the end); with uniform targets also P(identified) and
    the residual threats per cell, side by side."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    frame = result.coverage()
    panels = [("p_swept", "P(swept)", "viridis", 1.0)]
    if frame["p_identified"].notna().any():
        top = float(np.nanmax(frame["residual"])) if frame["residual"].notna().any() else 1.0
        panels += [("p_identified", "P(identified)", "viridis", 1.0),
                   ("residual", "residual threats per cell", "magma_r", top or 1.0)]
    lane = result.scenario.get("lane", {})
    aspect = float(lane["length_m"]) / max(float(lane["width_m"]), 1e-9)
    height = 6.5 if aspect > 2 else 4.5
    figure = Figure(figsize=(2.6 * len(panels) + 1.5, height), layout="constrained")
    FigureCanvasAgg(figure)
    for k, (column, label, cmap, vmax) in enumerate(panels):
        ax = figure.add_subplot(1, len(panels), k + 1)
        mesh = draw_map(ax, result, column, time_min, cmap, vmax, label)
        figure.colorbar(mesh, ax=ax, shrink=0.8)
    name = result.scenario.name or "scenario"
    figure.suptitle(f"{name}: coverage, {result.replications} replications, "
                    f"{result.coverage_maps.cell_m:g} m cells", fontsize=10)
    return figure


def save_coverage(result: Result, path: str) -> None:
    """Write ``result``'s coverage heatmap (the last time) to ``path`` (``run --out --coverage``)."""
    coverage_figure(result).savefig(path, dpi=120)
