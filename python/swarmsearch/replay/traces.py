"""Traces: the full record of one replication (lane or land), kept in ``trace_<K>.npz`` files.

``save_trace`` runs one replication again through the engine's ``trace`` (a replication's
random stream depends only on the seed and its index, so it is the same mission as replication
K of ``run``) and writes ``trace_<K>.npz``; ``load_trace`` reads it back. The page is made in
:mod:`swarmsearch.replay.page`; see docs/replay.md.
"""

from __future__ import annotations

import json
import os
import re
import zipfile
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import kinds
from .._native import MAX_SEED, trace as engine_trace
from ..errors import whole_number
from ..scenario import as_scenario

FORMAT = "swarmsearch-trace"
FORMAT_VERSION = 1
TRACE_GLOB = "trace_*.npz"
_TRACE_NAME = re.compile(r"^trace_(\d+)\.npz$")
TARGET_KEYS = ("x_m", "y_m", "first_encounter_s", "identified_s")
ROCK_KEYS = ("x_m", "y_m", "diameter_m", "mapped_s", "est_x_m", "est_y_m", "est_diameter_m")
FRAME_KEYS = ("t", "x", "y", "heading", "mode", "identified")
OPTIONAL_FRAME_KEYS = ("mapped",)  # obstacles mapped at each frame, from engines with obstacles
LAND = kinds.LAND  # the kind a field trace names (the lane's name none)
LAND_FRAME_KEYS = ("t", "x", "y", "mode", "loaded", "cleared")
LAND_TARGET_KEYS = ("x_m", "y_m", "picked_s", "cleared_s")


class TraceError(ValueError):
    """No usable trace: a missing or unreadable file, a folder without one, a bad argument."""


# -- traces ------------------------------------------------------------------------------------
def whole_argument(name: str, value: Any, low: int) -> int:
    """``value`` as an int >= ``low``, else a TraceError naming the argument."""
    return whole_number(name, value, low, error=TraceError)


def trace(scenario: Any, seed: int, replication: int, every_s: int = 1) -> dict[str, Any]:
    """The trace of replication ``replication`` of ``seed``, a frame every ``every_s`` seconds.

    ``scenario`` is anything ``swarmsearch.run`` takes. The dict has the engine's keys
    (``t``, ``x``, ``y``, ``heading``, ``mode``, ``mode_names``, ``identified``, ``end_s``,
    ``threats``, ``targets``, ``lane``; ``mapped`` and ``rocks`` when the engine gives them) plus ``seed``,
    ``replication``, ``every_s``, ``name``. A land trace (``kind = "land-puca"``) has ``t``,
    ``x``, ``y``, ``mode``, ``loaded``, ``cleared``, ``field`` (side, fence range, pile),
    ``obstacles`` and ``targets`` (``picked_s``, ``cleared_s``) instead (see :func:`_normalise_land`).
    """
    seed = whole_argument("seed", seed, 0)
    if seed > MAX_SEED:
        raise TraceError(f"seed must be at most {MAX_SEED}, not {seed}")
    replication = whole_argument("replication", replication, 0)
    every_s = whole_argument("every_s", every_s, 1)
    scenario = as_scenario(scenario)
    resolved = scenario.resolved()  # ScenarioError lists every problem
    raw = {**engine_trace(scenario, seed, replication, every_s), "kind": kinds.kind_of(resolved)}
    shape = json.loads(resolved.to_json()).get("lane", {})  # what the core ran: a GeoJSON projected
    if shape.get("polygon_m"):
        raw["lane"] = {**raw["lane"], "polygon_m": shape["polygon_m"]}
    fleet = json.loads(resolved.to_json()).get("fleet", {})
    if raw.get("lane") is not None and (shape.get("polygon_m") or fleet.get("release_points_m")) and fleet.get("start") != "uniform":
        # where the vehicles wait at t = 0: the release points (a polygon's seaward ends, issue #27)
        first = zip(np.asarray(raw["x"]).reshape(-1)[: int(raw["vehicles"])], np.asarray(raw["y"]).reshape(-1)[: int(raw["vehicles"])])
        raw["lane"] = {**raw["lane"], "release_m": [list(p) for p in dict.fromkeys((float(x), float(y)) for x, y in first)]}
    risk = json.loads(resolved.to_json()).get("risk")
    if raw.get("lane") is not None and risk:  # [risk] (issue #26): the landing craft's corridor, drawn
        raw["lane"] = {**raw["lane"], "corridor": {"points_m": risk["corridor_m"], "width_m": risk["width_m"]}}
    out = _normalise(raw)
    out.update(seed=seed, replication=replication, every_s=every_s, name=resolved.name or "",
               scenario_json=resolved.to_json())
    return out


def trace_layout(data: Mapping[str, Any]) -> str:
    """The layout of a trace (its kind's, :attr:`swarmsearch.kinds.Kind.trace`): ``"lane"`` or ``"field"``."""
    return kinds.lookup(kinds.kind_of(data)).trace


def _normalise(raw: Mapping[str, Any]) -> dict[str, Any]:
    """A trace (the engine's, or read from a file) with numpy arrays of fixed dtypes."""
    return LAYOUTS[trace_layout(raw)].normalise(raw)


def _normalise_lane(raw: Mapping[str, Any]) -> dict[str, Any]:
    """A lane trace with fixed dtypes (and ``rocks`` and ``shapes`` only if given)."""
    frames = len(raw["t"])
    vehicles = int(raw["vehicles"])
    out: dict[str, Any] = {
        "vehicles": vehicles,
        "t": np.asarray(raw["t"], dtype=np.uint32),
        "x": np.asarray(raw["x"], dtype=np.float32).reshape(frames, vehicles),
        "y": np.asarray(raw["y"], dtype=np.float32).reshape(frames, vehicles),
        "heading": np.asarray(raw["heading"], dtype=np.float32).reshape(frames, vehicles),
        "mode": np.asarray(raw["mode"], dtype=np.uint8).reshape(frames, vehicles),
        "mode_names": [str(m) for m in raw["mode_names"]],
        "identified": np.asarray(raw["identified"], dtype=np.uint32),
        "end_s": int(raw["end_s"]),
        "threats": int(raw["threats"]),
        "lane": {
            "width_m": float(raw["lane"]["width_m"]),
            "length_m": float(raw["lane"]["length_m"]),
            "zone_bounds_m": [float(b) for b in raw["lane"]["zone_bounds_m"]],
        },
    }
    if raw["lane"].get("polygon_m"):  # a polygon lane's outline (issue #16), for the page
        out["lane"]["polygon_m"] = [[float(x), float(y)] for x, y in raw["lane"]["polygon_m"]]
    if raw["lane"].get("release_m"):  # where the fleet is released, when not the rectangle's corners
        out["lane"]["release_m"] = [[float(x), float(y)] for x, y in raw["lane"]["release_m"]]
    corridor = raw["lane"].get("corridor")
    if corridor:  # the landing craft's route and track width ([risk]), for the page
        out["lane"]["corridor"] = {"points_m": [[float(x), float(y)] for x, y in corridor["points_m"]],
                                   "width_m": float(corridor["width_m"])}
    current = raw["lane"].get("current")
    if current:  # a current's velocity per frame, its rips and band (issue #25), for the page's arrow
        out["lane"]["current"] = {key: ([float(v) for v in value] if np.ndim(value) else float(value))
                                  for key, value in current.items()}
    for key in OPTIONAL_FRAME_KEYS:
        if key in raw:
            out[key] = np.asarray(raw[key], dtype=np.uint32)
    tg = raw["targets"]
    out["targets"] = {
        "x_m": np.asarray(tg["x_m"], dtype=np.float64),
        "y_m": np.asarray(tg["y_m"], dtype=np.float64),
        "kind": [str(k) for k in tg["kind"]],
        "first_encounter_s": np.asarray(tg["first_encounter_s"], dtype=np.int64),
        "identified_s": np.asarray(tg["identified_s"], dtype=np.int64),
    }
    rocks = raw.get("rocks")
    if rocks is not None:
        out["rocks"] = {
            key: np.asarray(rocks[key], dtype=np.int64 if key == "mapped_s" else np.float64)
            for key in ROCK_KEYS
            if key in rocks
        }
    shapes = raw.get("shapes")
    if shapes is not None and len(shapes.get("kind", ())) > 0:
        out["shapes"] = shape_rings(shapes)
    if frames == 0 or out["t"][0] != 0:
        raise TraceError("a trace must start with a frame at t = 0")
    return out


def shape_rings(shapes: Mapping[str, Any]) -> dict[str, Any]:
    """The trace's shapes (issue #15) as plain rings for the page: each footprint (the engine's WKT
    widened by its half-width, with shapely) and its estimated hull; already plain: unchanged."""
    if "footprint" in shapes:
        return dict(shapes)
    import shapely.wkt

    def rings(text: str, hw: float = 0.0) -> list[list[list[float]]]:
        if not text:
            return []
        geom = shapely.wkt.loads(text)
        geom = geom.buffer(hw) if hw > 0 else geom
        return [[[round(x, 3), round(y, 3)] for x, y in p.exterior.coords] for p in getattr(geom, "geoms", [geom])]

    shape_kinds = [str(k) for k in shapes["kind"]]
    return {
        "kind": shape_kinds,
        "footprint": [rings(str(shapes["wkt"][i]), float(shapes["half_width_m"][i])) for i in range(len(shape_kinds))],
        "hull": [rings(str(shapes["est_hull_wkt"][i])) for i in range(len(shape_kinds))],
        "mapped_s": [int(v) for v in shapes["mapped_s"]],
    }


def _normalise_land(raw: Mapping[str, Any]) -> dict[str, Any]:
    """A land trace with fixed dtypes: frames of ``x``, ``y``, ``mode``, ``loaded`` (carrying a
    target) per vehicle and ``cleared`` (targets at the pile); the ``field`` (``side_m``,
    ``fence_range_m``, ``pile`` = [x, y, radius]); point ``obstacles``; ``targets`` with the second
    each was picked up and reached the pile (-1: never)."""
    frames, vehicles = len(raw["t"]), int(raw["vehicles"])
    shape = (frames, vehicles)
    field = raw.get("field") or {"side_m": raw["side_m"], "fence_range_m": raw["fence_range_m"], "pile": raw["pile"]}
    out: dict[str, Any] = {
        "kind": LAND,
        "vehicles": vehicles,
        "t": np.asarray(raw["t"], dtype=np.uint32),
        "x": np.asarray(raw["x"], dtype=np.float32).reshape(shape),
        "y": np.asarray(raw["y"], dtype=np.float32).reshape(shape),
        "mode": np.asarray(raw["mode"], dtype=np.uint8).reshape(shape),
        "loaded": np.asarray(raw["loaded"], dtype=bool).reshape(shape),
        "cleared": np.asarray(raw["cleared"], dtype=np.uint32),
        "mode_names": [str(m) for m in raw["mode_names"]],
        "end_s": int(raw["end_s"]),
        "field": {"side_m": float(field["side_m"]), "fence_range_m": float(field["fence_range_m"]),
                  "pile": [float(v) for v in field["pile"]]},
        "obstacles": {k: np.asarray(raw["obstacles"][k], dtype=np.float64) for k in ("x_m", "y_m")},
        "targets": {k: np.asarray(raw["targets"][k], dtype=np.float64 if k.endswith("_m") else np.int64)
                    for k in LAND_TARGET_KEYS},
    }
    if frames == 0 or out["t"][0] != 0:
        raise TraceError("a trace must start with a frame at t = 0")
    return out


def save_trace(scenario: Any, seed: int, replication: int, out_dir: str | os.PathLike,
               every_s: int = 1) -> Path:
    """Trace replication ``replication`` of ``seed`` and write ``out_dir/trace_<replication>.npz``.

    A frame every ``every_s`` seconds (1: the full trace). Returns the file's path.
    """
    data = trace(scenario, seed, replication, every_s)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"trace_{data['replication']}.npz"
    write_trace(data, path)
    return path


def write_trace(data: Mapping[str, Any], path: str | os.PathLike) -> Path:
    """Write a trace dict (as :func:`trace` returns) to ``path`` (compressed ``.npz``)."""
    return LAYOUTS[trace_layout(data)].write(data, path)


def _write_lane(data: Mapping[str, Any], path: str | os.PathLike) -> Path:
    meta = {
        "format": FORMAT,
        "version": FORMAT_VERSION,
        "vehicles": int(data["vehicles"]),
        "mode_names": list(data["mode_names"]),
        "end_s": int(data["end_s"]),
        "threats": int(data["threats"]),
        "lane": data["lane"],
        "target_kind": list(data["targets"]["kind"]),
        "seed": data.get("seed"),
        "replication": data.get("replication"),
        "every_s": data.get("every_s"),
        "name": data.get("name", ""),
        "scenario_json": data.get("scenario_json"),
        "rocks": "rocks" in data,
        "shapes": data.get("shapes"),
    }
    arrays = {key: np.asarray(data[key]) for key in FRAME_KEYS + OPTIONAL_FRAME_KEYS if key in data}
    for key in TARGET_KEYS:
        arrays[f"target_{key}"] = np.asarray(data["targets"][key])
    for key, value in data.get("rocks", {}).items():
        arrays[f"rock_{key}"] = np.asarray(value)
    arrays["meta"] = np.array(json.dumps(meta))
    path = Path(path)
    with open(path, "wb") as fh:
        np.savez_compressed(fh, **arrays)
    return path


def _meta_common(data: Mapping[str, Any]) -> dict[str, Any]:
    return {key: data.get(key) for key in ("seed", "replication", "every_s", "scenario_json")} | {
        "name": data.get("name", "")}


def _write_land(data: Mapping[str, Any], path: str | os.PathLike) -> Path:
    meta = {"format": FORMAT, "version": FORMAT_VERSION, "kind": LAND, "vehicles": int(data["vehicles"]),
            "mode_names": list(data["mode_names"]), "end_s": int(data["end_s"]), "field": data["field"],
            **_meta_common(data)}
    arrays = {key: np.asarray(data[key]) for key in LAND_FRAME_KEYS}
    arrays.update({f"target_{k}": np.asarray(data["targets"][k]) for k in LAND_TARGET_KEYS})
    arrays.update({f"obstacle_{k}": np.asarray(data["obstacles"][k]) for k in ("x_m", "y_m")})
    arrays["meta"] = np.array(json.dumps(meta))
    path = Path(path)
    with open(path, "wb") as fh:
        np.savez_compressed(fh, **arrays)
    return path


def _read_land(npz: Any, meta: Mapping[str, Any]) -> dict[str, Any]:
    raw: dict[str, Any] = {key: npz[key] for key in LAND_FRAME_KEYS}
    raw["targets"] = {k: npz[f"target_{k}"] for k in LAND_TARGET_KEYS}
    raw["obstacles"] = {k: npz[f"obstacle_{k}"] for k in ("x_m", "y_m")}
    raw.update(kind=LAND, **{key: meta[key] for key in ("vehicles", "mode_names", "end_s", "field")})
    return raw


def load_trace(path: str | os.PathLike) -> dict[str, Any]:
    """Read a trace written by :func:`save_trace`; TraceError if it is missing or not a trace."""
    path = Path(path)
    if not path.is_file():
        raise TraceError(f"no trace file {path}")
    if not zipfile.is_zipfile(path):
        raise TraceError(f"{path} is not a swarmsearch trace (not an .npz file)")
    try:
        with np.load(path, allow_pickle=False) as npz:
            meta = json.loads(str(npz["meta"]))
            if meta.get("format") != FORMAT:
                raise TraceError(f"{path} is not a swarmsearch trace")
            if int(meta.get("version", 0)) > FORMAT_VERSION:
                raise TraceError(f"{path} is a trace of format version {meta['version']}; "
                                 f"this swarmsearch reads up to version {FORMAT_VERSION}")
            raw = LAYOUTS[trace_layout(meta)].read(npz, meta)
    except TraceError:
        raise
    except (OSError, ValueError, KeyError, TypeError, zipfile.BadZipFile) as err:
        raise TraceError(f"{path} is not a readable swarmsearch trace ({type(err).__name__}: {err})") from None
    problem = _damage(raw)
    if problem is None:
        try:
            out = _normalise(raw)
        except TraceError as err:
            problem = str(err)
        except (ValueError, KeyError, TypeError, OverflowError) as err:
            problem = f"{type(err).__name__}: {err}"
    if problem is not None:
        raise TraceError(f"{path} is a damaged swarmsearch trace: {problem}")
    for key in ("seed", "replication", "every_s", "name", "scenario_json"):
        out[key] = meta.get(key)
    return out


def _damage(raw: Mapping[str, Any]) -> str | None:
    """What is wrong with a trace read from a file (None if nothing): its times ``t`` must be
    whole seconds from 0, increasing; each per-vehicle array one value per frame and vehicle,
    not all NaN."""
    try:
        t = np.asarray(raw["t"])
        vehicles = int(raw["vehicles"])
    except (KeyError, TypeError, ValueError) as err:
        return f"no usable t or vehicles ({type(err).__name__}: {err})"
    if t.ndim != 1 or t.size == 0:
        return f"t holds {t.size} frames (expected at least the frame at t = 0)"
    if not (np.issubdtype(t.dtype, np.integer) or np.issubdtype(t.dtype, np.floating)):
        return f"t is not numeric (dtype {t.dtype})"
    if not np.all(np.isfinite(t)) or np.any(t < 0) or np.any(t != np.floor(t)) or np.any(t > np.iinfo(np.uint32).max):
        return "t holds values that are not whole seconds >= 0"
    if t.size > 1 and np.any(np.diff(t.astype(np.float64)) <= 0):
        return "t is not increasing"
    if vehicles < 1:
        return f"vehicles = {vehicles}"
    for key in LAYOUTS[trace_layout(raw)].per_vehicle:
        try:
            values = np.asarray(raw[key])
        except KeyError:
            return f"no {key} array"
        if values.size != t.size * vehicles:
            return f"{key} holds {values.size} values, expected {t.size} frames x {vehicles} vehicles = {t.size * vehicles}"
        if not (np.issubdtype(values.dtype, np.number) or values.dtype == bool):
            return f"{key} is not numeric (dtype {values.dtype})"
        if key in ("x", "y") and np.issubdtype(values.dtype, np.floating) and np.all(np.isnan(values)):
            return f"{key} is all NaN"
    return None


def _read_lane(npz: Any, meta: Mapping[str, Any]) -> dict[str, Any]:
    raw: dict[str, Any] = {key: npz[key] for key in FRAME_KEYS}
    raw.update({key: npz[key] for key in OPTIONAL_FRAME_KEYS if key in npz})
    raw["targets"] = {key: npz[f"target_{key}"] for key in TARGET_KEYS}
    raw["targets"]["kind"] = meta["target_kind"]
    if meta.get("rocks"):
        raw["rocks"] = {key: npz[f"rock_{key}"] for key in ROCK_KEYS if f"rock_{key}" in npz}
    if meta.get("shapes"):
        raw["shapes"] = meta["shapes"]
    for key in ("vehicles", "mode_names", "end_s", "threats", "lane"):
        raw[key] = meta[key]
    return raw


@dataclass(frozen=True)
class Layout:
    """One layout of traces: how its dict is normalised, written to and read from a file, and
    the per-frame, per-vehicle arrays a file must hold (in the order they are checked)."""

    normalise: Callable[[Mapping[str, Any]], dict[str, Any]]
    write: Callable[[Mapping[str, Any], Any], Path]
    read: Callable[[Any, Mapping[str, Any]], dict[str, Any]]
    per_vehicle: tuple[str, ...]


LAYOUTS = {
    "lane": Layout(_normalise_lane, _write_lane, _read_lane, ("x", "y", "mode", "heading")),
    "field": Layout(_normalise_land, _write_land, _read_land, ("x", "y", "mode", "loaded")),
}


def find_traces(folder: str | os.PathLike) -> dict[int, Path]:
    """The traces in ``folder``, by replication index."""
    found = {}
    for path in Path(folder).glob(TRACE_GLOB):
        match = _TRACE_NAME.match(path.name)
        if match and path.is_file():
            found[int(match.group(1))] = path
    return dict(sorted(found.items()))


def trace_path(location: str | os.PathLike, replication: int | None = None) -> Path:
    """The trace file that ``location`` (a trace file, or a folder holding traces) names.

    In a folder: ``trace_<replication>.npz``, or the only (else the lowest-numbered) trace
    when ``replication`` is None. Raises TraceError with a message fit for a user.
    """
    location = Path(location)
    if not location.exists():
        raise TraceError(f"{location} does not exist")
    if location.is_file():
        return location
    if not location.is_dir():
        raise TraceError(f"{location} is neither a folder nor a trace file")
    found = find_traces(location)
    if not found:
        raise TraceError(
            f"no trace in {location} (expected {TRACE_GLOB}; write one with "
            "`swarmsearch run --trace K --out DIR`)"
        )
    if replication is None:
        return next(iter(found.values()))
    if replication not in found:
        have = ", ".join(str(k) for k in found)
        raise TraceError(f"no trace of replication {replication} in {location} (it has: {have})")
    return found[replication]
