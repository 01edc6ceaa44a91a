"""Polygon lanes (issue #16): the lane's shape as the core reads it.

A lane given as ``lane.polygon_m`` (a simple polygon in metres, in the lane's frame: x across,
y from the sea to the beach) or as ``lane.geojson`` (a file holding one GeoJSON Polygon in
longitude/latitude, projected with pyproj to a local transverse Mercator at its centroid and
turned so that ``lane.approach_deg``, the compass bearing from the sea to the beach, is +y) is
handed to the core as plain polygons: ``lane.polygon_m`` and, with several zones,
``lane.zone_polygons_m`` (the strips across the approach axis, z L / n <= y <= (z + 1) L / n,
clipped to the polygon with shapely; a strip of a non-convex lane may be several pieces).

:func:`for_core` is what every call into the core sees; :func:`problems` what it refused.
A document without a polygon is passed through untouched (the rectangle). :func:`lane_outline`
and :func:`cell_areas` are the searched area's outline and its grid cells' areas (the coverage maps).
"""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

    from .scenario import Scenario

Problem = dict[str, str]

# The core's default lane.zones (lane/spec/sections.rs read_lane), for a polygon without one.
DEFAULT_ZONES = 5


def _problem(path: str, value: Any, allowed: str) -> Problem:
    value = str(value)
    return {"path": path, "value": value, "allowed": allowed, "message": f"{path} = {value}: expected {allowed}"}


def shaped(data: Any) -> bool:
    """Whether the document's lane is given as a polygon or a GeoJSON file (or its release points
    in lon/lat)."""
    lane = data.get("lane") if isinstance(data, dict) else None
    fleet = data.get("fleet") if isinstance(data, dict) else None
    risk = data.get("risk") if isinstance(data, dict) else None
    return (isinstance(lane, dict) and any(k in lane for k in ("polygon_m", "geojson", "approach_deg", "zone_polygons_m"))) \
        or (isinstance(fleet, dict) and "release_points_lonlat" in fleet) \
        or (isinstance(risk, dict) and "corridor_lonlat" in risk)


def read_geojson(value: Any, approach_deg: Any, base_dir: Path) -> tuple[list[list[float]] | None, list[Problem]]:
    """The polygon of a GeoJSON file in the lane frame (metres, lowest x and y 0), or problems."""
    lonlat, problems = _lonlat(value, approach_deg, base_dir)
    if lonlat is None:
        return None, problems
    from shapely.geometry import Polygon

    ring = project(lonlat, float(approach_deg))
    if len(ring) < 3 or not Polygon(ring).is_valid or Polygon(ring).area <= 0:
        return None, [_problem("lane.geojson", json.dumps(value), "a simple Polygon with an area (this one is self-intersecting or degenerate)")]
    return ring, []


def _lonlat(value: Any, approach_deg: Any, base_dir: Path) -> tuple[list[tuple[float, float]] | None, list[Problem]]:
    """The positions of a GeoJSON file's one Polygon (longitude, latitude), or problems."""
    if not isinstance(value, str) or not value:
        return None, [_problem("lane.geojson", json.dumps(value), "a path to a GeoJSON file (a string)")]
    if isinstance(approach_deg, bool) or not isinstance(approach_deg, (int, float)) or not math.isfinite(approach_deg) \
            or not 0 <= approach_deg < 360:
        shown = "(absent)" if approach_deg is None else json.dumps(approach_deg)
        return None, [_problem("lane.approach_deg", shown,
                               "the compass bearing from the sea to the beach in [0, 360) degrees, required with lane.geojson")]
    path = Path(value) if Path(value).is_absolute() else base_dir / value
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as err:
        return None, [_problem("lane.geojson", json.dumps(value), f"a readable GeoJSON file ({err})")]
    geometry = doc
    if isinstance(doc, dict) and doc.get("type") == "FeatureCollection":
        features = doc.get("features")
        geometry = features[0] if isinstance(features, list) and len(features) == 1 else None
    if isinstance(geometry, dict) and geometry.get("type") == "Feature":
        geometry = geometry.get("geometry")
    kind = geometry.get("type") if isinstance(geometry, dict) else None
    rings = geometry.get("coordinates") if kind == "Polygon" else None
    if not (isinstance(rings, list) and len(rings) == 1 and isinstance(rings[0], list) and len(rings[0]) >= 4):
        what = f"a {kind}" if kind else "no single geometry"
        if kind == "Polygon" and isinstance(rings, list) and len(rings) > 1:
            what = "a Polygon with holes"
        return None, [_problem("lane.geojson", json.dumps(value),
                               f"a GeoJSON file of exactly one Polygon without holes (a Polygon, a Feature or a "
                               f"FeatureCollection of one Feature), in longitude/latitude; this one holds {what}")]
    try:
        lonlat = [(float(p[0]), float(p[1])) for p in rings[0]]
    except (TypeError, ValueError, IndexError):
        return None, [_problem("lane.geojson", json.dumps(value), "a Polygon whose positions are [longitude, latitude] numbers")]
    if not all(-180 <= lon <= 180 and -90 <= lat <= 90 for lon, lat in lonlat):
        return None, [_problem("lane.geojson", json.dumps(value), "positions in longitude/latitude degrees (WGS 84)")]
    return lonlat, []


class LaneFrame:
    """A lane's frame on the ground: a transverse Mercator centred on (``lon_0``, ``lat_0``)
    (pyproj), turned so that the bearing ``approach_deg`` is +y (x to its right), then shifted by
    (``x0``, ``y0``). A GeoJSON lane's frame (:meth:`of_polygon`) is centred on the polygon's
    centroid and shifted so that the polygon's lowest x and y are 0. ``to_lane`` and
    ``to_lonlat`` go each way; ``to_dict`` is what run.json keeps of it."""

    def __init__(self, lon_0: float, lat_0: float, approach_deg: float, x0: float = 0.0, y0: float = 0.0):
        from pyproj import Transformer

        self.lon_0, self.lat_0, self.approach_deg = float(lon_0), float(lat_0), float(approach_deg)
        tm = f"+proj=tmerc +lat_0={self.lat_0!r} +lon_0={self.lon_0!r} +k=1 +x_0=0 +y_0=0 +ellps=WGS84 +units=m +no_defs"
        self._to_tm = Transformer.from_crs("EPSG:4326", tm, always_xy=True)
        self._from_tm = Transformer.from_crs(tm, "EPSG:4326", always_xy=True)
        a = math.radians(self.approach_deg)
        self._s, self._k = math.sin(a), math.cos(a)
        self.x0, self.y0 = float(x0), float(y0)

    @classmethod
    def of_polygon(cls, lonlat: list[tuple[float, float]], approach_deg: float) -> LaneFrame:
        """The frame of a GeoJSON lane; its ``ring`` is the polygon in lane metres (the closing
        vertex dropped)."""
        from shapely.geometry import Polygon

        c = Polygon(lonlat).centroid
        frame = cls(c.x, c.y, approach_deg)
        pts = frame._turned([p[0] for p in lonlat], [p[1] for p in lonlat])
        if len(pts) > 1 and pts[0] == pts[-1]:
            pts.pop()
        frame.x0, frame.y0 = min(p[0] for p in pts), min(p[1] for p in pts)
        frame.ring = [[x - frame.x0, y - frame.y0] for x, y in pts]
        return frame

    def to_dict(self) -> dict[str, float]:
        return {"lon_0": self.lon_0, "lat_0": self.lat_0, "approach_deg": self.approach_deg, "x0": self.x0, "y0": self.y0}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> LaneFrame:
        return cls(d["lon_0"], d["lat_0"], d["approach_deg"], d.get("x0", 0.0), d.get("y0", 0.0))

    def _turned(self, lon: Any, lat: Any) -> list[tuple[float, float]]:
        east, north = self._to_tm.transform(lon, lat)
        s, k = self._s, self._k
        # +y along the bearing (sin a, cos a) in (east, north); +x along the bearing a + 90 deg
        return [(e * k - n * s, e * s + n * k) for e, n in zip(east, north)]

    def to_lane(self, lon: Any, lat: Any) -> tuple[list[float], list[float]]:
        """Longitudes and latitudes to lane metres (x across, y from the sea to the beach)."""
        pts = self._turned(list(lon), list(lat))
        return [x - self.x0 for x, _ in pts], [y - self.y0 for _, y in pts]

    def to_lonlat(self, x: Any, y: Any) -> tuple[list[float], list[float]]:
        """Lane metres to longitudes and latitudes (WGS 84 degrees)."""
        s, k = self._s, self._k
        xs, ys = [float(v) + self.x0 for v in x], [float(v) + self.y0 for v in y]
        east = [X * k + Y * s for X, Y in zip(xs, ys)]
        north = [Y * k - X * s for X, Y in zip(xs, ys)]
        lon, lat = self._from_tm.transform(east, north)
        return list(lon), list(lat)


def project(lonlat: list[tuple[float, float]], approach_deg: float) -> list[list[float]]:
    """Longitude/latitude points to the lane frame (:class:`LaneFrame`)."""
    return LaneFrame.of_polygon(lonlat, approach_deg).ring


def frame_of(scenario: Scenario) -> LaneFrame | None:
    """The lane frame of a scenario whose lane is a GeoJSON file (``lane.geojson``), None for a lane
    given in metres (or a GeoJSON the core would refuse: the scenario's check says why)."""
    lane = scenario.get("lane", {})
    if not isinstance(lane, dict) or "geojson" not in lane:
        return None
    lonlat, problems = _lonlat(lane.get("geojson"), lane.get("approach_deg"), Path(scenario.base_dir))
    return None if problems or lonlat is None else LaneFrame.of_polygon(lonlat, float(lane["approach_deg"]))


def zone_polygons(points: list[list[float]], zones: int) -> list[list[list[list[float]]]] | None:
    """Each zone's pieces: the strip [z L / n, (z + 1) L / n] (L the polygon's length, n zones,
    the core's zone bounds) clipped to the polygon; None if the polygon is not valid (the core
    then says why)."""
    from shapely.geometry import Polygon, box

    try:
        poly = Polygon([(float(p[0]), float(p[1])) for p in points])
    except Exception:  # noqa: BLE001 - not a list of [x, y] numbers: the core says why
        return None
    if not poly.is_valid or poly.area <= 0:
        return None
    x0, y0, x1, length = poly.bounds
    dz = length / zones
    bounds = [j * dz for j in range(zones)] + [length]  # as lane/lane.rs: j * (L / n)
    out = []
    for lo, hi in zip(bounds, bounds[1:]):
        piece = poly.intersection(box(x0 - 1.0, lo, x1 + 1.0, hi))
        parts = [g for g in getattr(piece, "geoms", [piece]) if g.geom_type == "Polygon" and g.area > 0]
        out.append([[[float(x), float(y)] for x, y in g.exterior.coords[:-1]] for g in parts])
    return out


def _close(a: Any, b: Any) -> bool:
    """Nested lists equal in shape with numbers equal to 1e-9 relative (a resolved scenario's
    numbers have been through the core's text form)."""
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_close(x, y) for x, y in zip(a, b))
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9)
    return False


def _release_lonlat(fleet: dict[str, Any], frame: LaneFrame | None, section: str = "fleet",
                    key: str = "release_points", what: str = "release points") -> list[Problem]:
    """``fleet.release_points_lonlat`` ([lon, lat] pairs) turned into ``fleet.release_points_m``
    in the lane's frame (the core then checks them as any release points); problems if refused.
    The same for ``risk.corridor_lonlat`` into ``risk.corridor_m`` (``section``, ``key``, ``what``)."""
    path, value = f"{section}.{key}_lonlat", fleet.pop(f"{key}_lonlat")
    if frame is None:
        return [_problem(path, json.dumps(value), f"{what} in lon/lat only with a lane given in lon/lat (lane.geojson)")]
    if f"{key}_m" in fleet:
        return [_problem(path, json.dumps(value), f"only one of {section}.{key}_lonlat, {section}.{key}_m")]
    ok = isinstance(value, list) and value and all(
        isinstance(p, list) and len(p) == 2 and all(isinstance(c, (int, float)) and not isinstance(c, bool) and math.isfinite(c)
                                                     for c in p) and -180 <= p[0] <= 180 and -90 <= p[1] <= 90 for p in value)
    if not ok:
        return [_problem(path, json.dumps(value), "a list of [longitude, latitude] pairs in degrees (WGS 84)")]
    x, y = frame.to_lane([p[0] for p in value], [p[1] for p in value])
    fleet[f"{key}_m"] = [[a, b] for a, b in zip(x, y)]
    return []


def _prepare(data: dict[str, Any], base_dir: Path) -> tuple[dict[str, Any], list[Problem]]:
    data = copy.deepcopy(data)
    lane = data["lane"] if isinstance(data.get("lane"), dict) else {}
    found: list[Problem] = []
    fleet = data.get("fleet")
    lonlat_points = isinstance(fleet, dict) and "release_points_lonlat" in fleet
    risk = data.get("risk")
    lonlat_corridor = isinstance(risk, dict) and "corridor_lonlat" in risk  # [risk] (issue #26)
    if "geojson" in lane:
        if "polygon_m" in lane:
            return data, [_problem("lane.geojson", json.dumps(lane["geojson"]), "only one of lane.geojson, lane.polygon_m")]
        value, approach = lane.pop("geojson"), lane.pop("approach_deg", None)
        ring, found = read_geojson(value, approach, base_dir)
        if ring is None:
            return data, found
        lane["polygon_m"] = ring
        frame = LaneFrame.of_polygon(_lonlat(value, approach, base_dir)[0], float(approach)) \
            if lonlat_points or lonlat_corridor else None  # the lane's own frame (the same projection as its ring)
        if lonlat_points:
            found += _release_lonlat(fleet, frame)
        if lonlat_corridor:
            found += _release_lonlat(risk, frame, "risk", "corridor", "a corridor")
    else:
        if lonlat_points:
            found += _release_lonlat(fleet, None)
        if lonlat_corridor:
            found += _release_lonlat(risk, None, "risk", "corridor", "a corridor")
    if "approach_deg" in lane:  # said once here, so taken away from the core (which would call it unknown)
        return data, [_problem("lane.approach_deg", json.dumps(lane.pop("approach_deg")), "no approach bearing without lane.geojson")]
    zones = lane.get("zones", DEFAULT_ZONES)
    if isinstance(zones, float) and zones.is_integer():
        zones = int(zones)  # as the core reads a whole number
    if "polygon_m" not in lane or isinstance(zones, bool) or not isinstance(zones, int) or not 1 <= zones <= 1000:
        return data, found  # the core reports a bad count
    computed = zone_polygons(lane["polygon_m"], zones)
    given = lane.get("zone_polygons_m")
    # given zones must be the computed ones for every count (one zone: the polygon itself, or
    # its one strip as computed), else refused: they are derived, never an input (issue #27)
    agrees = given is None or computed is None or _close(given, computed) \
        or (zones == 1 and _close(given, [[lane["polygon_m"]]]))
    if not agrees:
        found.append(_problem("lane.zone_polygons_m", "(given)",
                              "no zone polygons, or the ones computed from lane.polygon_m (they are derived from it)"))
    elif zones == 1:
        lane.pop("zone_polygons_m", None)  # one zone is the polygon itself (as without them)
    elif computed is not None:
        lane["zone_polygons_m"] = computed
    return data, found


def prepare(data: Any, base_dir: str | Path) -> tuple[Any, list[Problem]]:
    """The document as the core reads it, and the problems found on the way (the GeoJSON file,
    the approach bearing). An unshaped document is returned as it is."""
    if not shaped(data):
        return data, []
    return _prepare(data, Path(base_dir))


def for_core(data: Any, base_dir: str | Path) -> Any:
    """The document as the core reads it (problems are the core's, or :func:`prepare`'s)."""
    return prepare(data, base_dir)[0]


# -- the searched area's outline, for the coverage maps ---------------------------------------
def lane_outline(scenario: Scenario) -> Any:
    """The searched area's outline as a shapely polygon in the lane's frame (m): x across, y
    from the sea towards the beach: the lane's polygon (``lane.polygon_m``, or its GeoJSON
    projected), else the rectangle width x length."""
    import shapely

    lane = json.loads(scenario.to_json()).get("lane", {})  # (what the core gets: a GeoJSON projected)
    if "polygon_m" in lane:
        return shapely.Polygon(lane["polygon_m"])
    return shapely.box(0.0, 0.0, float(lane["width_m"]), float(lane["length_m"]))


def cell_areas(outline: Any, x: np.ndarray, y: np.ndarray, cell_m: float) -> np.ndarray:
    """Area (m²) inside the lane ``outline`` (a shapely polygon) of each cell of the grid, the
    cells given by their centres (cells are clipped to the lane's bounding box)."""
    import numpy as np
    import shapely

    x0 = np.floor(x / cell_m) * cell_m
    y0 = np.floor(y / cell_m) * cell_m
    boxes = shapely.box(x0, y0, x0 + cell_m, y0 + cell_m)
    return np.asarray(shapely.area(shapely.intersection(boxes, outline)), dtype=np.float64)
