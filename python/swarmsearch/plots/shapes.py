"""Shaped obstacles on a trace figure (issue #15): hedgehogs, wire and polygons as their true
footprints (the engine's WKT widened by the beam's or coil's half-width, with shapely) and,
once mapped, the wall follower's estimated hull."""

from __future__ import annotations

from typing import Any, Mapping

COLOURS = {"hedgehog": "#8c3b12", "wire": "#6b6b00", "polygon": "0.35"}
ESTIMATE = "#1f6fd1"


def _rings(geom) -> list:
    polys = getattr(geom, "geoms", [geom])
    return [list(p.exterior.coords) for p in polys if not p.is_empty]


def draw_shapes(ax, shapes: Mapping[str, Any], end: float) -> list:
    """Draw the trace's ``shapes`` table on ``ax``; returns legend handles (one per kind drawn)."""
    import shapely.wkt
    from matplotlib.patches import Patch, Polygon

    kinds = [str(k) for k in shapes.get("kind", [])]
    for i, kind in enumerate(kinds):
        geom = shapely.wkt.loads(str(shapes["wkt"][i]))
        hw = float(shapes["half_width_m"][i])
        if hw > 0:
            geom = geom.buffer(hw)
        for ring in _rings(geom):
            ax.add_patch(Polygon(ring, closed=True, color=COLOURS.get(kind, "0.45"), zorder=2))
        hull = str(shapes["est_hull_wkt"][i])
        if hull and 0 <= shapes["mapped_s"][i] <= end:
            for ring in _rings(shapely.wkt.loads(hull)):
                ax.add_patch(Polygon(ring, closed=True, fill=False, color=ESTIMATE, linewidth=0.8, linestyle="--", zorder=3))
    handles = [Patch(color=COLOURS.get(k, "0.45"), label=k) for k in dict.fromkeys(kinds)]
    if kinds:
        handles.append(Patch(fill=False, edgecolor=ESTIMATE, linestyle="--", label="shape, as mapped (hull)"))
    return handles
