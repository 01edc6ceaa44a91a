"""Replays: keep the full trace of one replication and watch it in a browser or a notebook.

``save_trace`` runs one replication again through the engine's ``trace`` (a replication's
random stream depends only on the seed and its index, so it is the same mission as replication
K of ``run``) and writes ``trace_<K>.npz``. ``write_page`` / ``swarmsearch view DIR`` turn a
trace into one self-contained HTML page (its data and script inside, nothing fetched), and
``replay(result_or_dir, k)`` returns an object that a notebook shows inline.

The page's data: frames decimated to one every ``every_s`` seconds (and the last); positions
quantised to centimetres (coarser only for a field over 650 m) as uint16 deltas along each
vehicle's time series, summed modulo 2**16; headings as 1/256 turn, also delta-coded; modes as
uint8 codes; all vehicle-major, gzip-compressed (unpacked in the browser by
``DecompressionStream``) and base64-encoded. See docs/replay.md.
"""

from __future__ import annotations

import argparse
import base64
import gzip
import html
import json
import math
import os
import re
import sys
import zipfile
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

FORMAT = "swarmsearch-trace"
FORMAT_VERSION = 1
TRACE_GLOB = "trace_*.npz"
_TRACE_NAME = re.compile(r"^trace_(\d+)\.npz$")
PAGE_EVERY_S = 2
QUANTUM_M = 0.01
_U16_SPAN = 65000  # quantised extent kept under 2**16
TARGET_KEYS = ("x_m", "y_m", "first_encounter_s", "identified_s")
ROCK_KEYS = ("x_m", "y_m", "diameter_m", "mapped_s", "est_x_m", "est_y_m", "est_diameter_m")
FRAME_KEYS = ("t", "x", "y", "heading", "mode", "identified")
OPTIONAL_FRAME_KEYS = ("mapped",)  # obstacles mapped at each frame, from engines with obstacles


class TraceError(ValueError):
    """No usable trace: a missing or unreadable file, a folder without one, a bad argument."""


# -- traces ------------------------------------------------------------------------------------
def _whole(name: str, value: Any, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TraceError(f"{name} must be a whole number, not {value!r}")
    if value < low:
        raise TraceError(f"{name} must be >= {low}, not {value}")
    return int(value)


def trace(scenario: Any, seed: int, replication: int, every_s: int = 1) -> dict[str, Any]:
    """The trace of replication ``replication`` of ``seed``, a frame every ``every_s`` seconds.

    ``scenario`` is anything ``swarmsearch.run`` takes. The dict has the engine's keys
    (``t``, ``x``, ``y``, ``heading``, ``mode``, ``mode_names``, ``identified``, ``end_s``,
    ``threats``, ``targets``, ``lane``; ``mapped`` and ``rocks`` when the engine gives them) plus ``seed``,
    ``replication``, ``every_s``, ``name``.
    """
    from ._native import core
    from .simulate import MAX_SEED, as_scenario

    seed = _whole("seed", seed, 0)
    if seed > MAX_SEED:
        raise TraceError(f"seed must be at most {MAX_SEED}, not {seed}")
    replication = _whole("replication", replication, 0)
    every_s = _whole("every_s", every_s, 1)
    scenario = as_scenario(scenario)
    resolved = scenario.resolved()  # ScenarioError lists every problem
    raw = core().trace(scenario.to_json(), str(scenario.base_dir), seed, replication, every_s)
    out = _normalise(raw)
    out.update(seed=seed, replication=replication, every_s=every_s, name=resolved.name or "",
               scenario_json=resolved.to_json())
    return out


def _normalise(raw: Mapping[str, Any]) -> dict[str, Any]:
    """The engine's trace dict with numpy arrays of fixed dtypes (and ``rocks`` only if given)."""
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
            raw: dict[str, Any] = {key: npz[key] for key in FRAME_KEYS}
            raw.update({key: npz[key] for key in OPTIONAL_FRAME_KEYS if key in npz})
            raw["targets"] = {key: npz[f"target_{key}"] for key in TARGET_KEYS}
            raw["targets"]["kind"] = meta["target_kind"]
            if meta.get("rocks"):
                raw["rocks"] = {key: npz[f"rock_{key}"] for key in ROCK_KEYS if f"rock_{key}" in npz}
    except TraceError:
        raise
    except (OSError, ValueError, KeyError, TypeError, zipfile.BadZipFile) as err:
        raise TraceError(f"{path} is not a readable swarmsearch trace ({type(err).__name__}: {err})") from None
    for key in ("vehicles", "mode_names", "end_s", "threats", "lane"):
        raw[key] = meta[key]
    out = _normalise(raw)
    for key in ("seed", "replication", "every_s", "name", "scenario_json"):
        out[key] = meta.get(key)
    return out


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


# -- the page ----------------------------------------------------------------------------------
def _decimate(t: np.ndarray, every_s: int) -> np.ndarray:
    """Indices of the frames kept: the first, then each at least ``every_s`` after the last kept, and the last."""
    keep = [0]
    for i in range(1, len(t)):
        if int(t[i]) - int(t[keep[-1]]) >= every_s:
            keep.append(i)
    if keep[-1] != len(t) - 1:
        keep.append(len(t) - 1)
    return np.asarray(keep, dtype=np.int64)


def _quantise(values: np.ndarray) -> tuple[np.ndarray, float, float]:
    """Positions [frames, vehicles] as uint16 steps of a quantum from an origin, and (origin, quantum)."""
    values = np.nan_to_num(values.astype(np.float64))
    low, high = (float(values.min()), float(values.max())) if values.size else (0.0, 0.0)
    quantum = max(QUANTUM_M, (high - low) / _U16_SPAN)
    origin = math.floor(low / quantum) * quantum
    steps = np.round((values - origin) / quantum).astype(np.int64)
    return steps, origin, quantum


def _deltas(steps: np.ndarray, modulus: int, dtype: str) -> bytes:
    """Vehicle-major deltas along time of [frames, vehicles] integers, modulo ``modulus``."""
    d = np.diff(steps, axis=0, prepend=np.zeros((1, steps.shape[1]), dtype=steps.dtype))
    return np.ascontiguousarray((d % modulus).astype(dtype).T).tobytes()


def encode(data: Mapping[str, Any], every_s: int = PAGE_EVERY_S, compress: bool = True) -> dict[str, Any]:
    """The page's data: JSON-ready metadata and the packed frames (see the module's docstring)."""
    every_s = _whole("every_s", every_s, 1)
    keep = _decimate(data["t"], every_s)
    t = np.asarray(data["t"], dtype=np.int64)[keep]
    x, y = data["x"][keep], data["y"][keep]
    heading, mode = data["heading"][keep], data["mode"][keep]
    frames, vehicles = x.shape
    # one quantum for both axes, so that the map's scale is the same across and along the lane
    both, origin, quantum = _quantise(np.concatenate([x, y], axis=1))
    sx, sy = both[:, :vehicles], both[:, vehicles:]
    ox = oy = origin
    turns = np.round(np.nan_to_num(heading.astype(np.float64)) / (2 * math.pi) * 256).astype(np.int64) % 256
    blob = b"".join([
        (np.diff(t, prepend=0) % 2**32).astype("<u4").tobytes(),
        _deltas(sx, 2**16, "<u2"),
        _deltas(sy, 2**16, "<u2"),
        _deltas(turns, 2**8, "u1"),
        np.ascontiguousarray(mode.T).astype("u1").tobytes(),
    ])
    layout = [
        {"name": "t", "type": "u32", "count": frames},
        {"name": "x", "type": "u16", "count": frames * vehicles},
        {"name": "y", "type": "u16", "count": frames * vehicles},
        {"name": "heading", "type": "u8", "count": frames * vehicles},
        {"name": "mode", "type": "u8", "count": frames * vehicles},
    ]
    packed = gzip.compress(blob, compresslevel=9, mtime=0) if compress else blob
    tg = data["targets"]
    page: dict[str, Any] = {
        "format": "swarmsearch-replay",
        "version": 1,
        "title": data.get("name") or "scenario",
        "seed": data.get("seed"),
        "replication": data.get("replication"),
        "every_s": every_s if data.get("every_s") is None else max(every_s, int(data["every_s"])),
        "frames": int(frames),
        "vehicles": int(vehicles),
        "end_s": int(data["end_s"]),
        "threats": int(data["threats"]),
        "mode_names": list(data["mode_names"]),
        "lane": data["lane"],
        "targets": {
            "x_m": [round(float(v), 3) for v in tg["x_m"]],
            "y_m": [round(float(v), 3) for v in tg["y_m"]],
            "threat": [k == "threat" for k in tg["kind"]],
            "first_encounter_s": [int(v) for v in tg["first_encounter_s"]],
            "identified_s": [int(v) for v in tg["identified_s"]],
        },
        "origin_x_m": ox,
        "origin_y_m": oy,
        "quantum_m": quantum,
        "layout": layout,
        "compression": "gzip" if compress else "none",
        "blob": base64.b64encode(packed).decode("ascii"),
    }
    rocks = data.get("rocks")
    if rocks is not None and len(rocks.get("x_m", ())) > 0:
        page["rocks"] = {  # an estimate the engine has not made (NaN) becomes null
            key: [int(v) for v in value] if key == "mapped_s"
            else [round(float(v), 3) if math.isfinite(v) else None for v in value]
            for key, value in rocks.items()
        }
    return page


def _template() -> str:
    return resources.files("swarmsearch").joinpath("replay_template.html").read_text(encoding="utf-8")


def render(data: Mapping[str, Any], every_s: int = PAGE_EVERY_S, compress: bool = True) -> str:
    """The self-contained HTML page of a trace."""
    page = encode(data, every_s=every_s, compress=compress)
    payload = json.dumps(page, separators=(",", ":"), allow_nan=False).replace("<", "\\u003c")
    title = f"swarmsearch replay: {page['title']}, seed {page['seed']}, replication {page['replication']}"
    text = _template()
    return text.replace("__REPLAY_TITLE__", html.escape(title)).replace("__REPLAY_DATA__", payload)


def write_page(data: Mapping[str, Any], path: str | os.PathLike, every_s: int = PAGE_EVERY_S,
               compress: bool = True) -> Path:
    """Write the replay page of a trace to ``path`` (folders made as needed)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(render(data, every_s=every_s, compress=compress), encoding="utf-8")
    return path


class Replay:
    """A replay page; a notebook shows it inline (an iframe with the page in ``srcdoc``)."""

    def __init__(self, page: str, data: Mapping[str, Any]):
        self.html = page
        self.replication = data.get("replication")
        self.seed = data.get("seed")
        self.end_s = int(data["end_s"])
        lane = data["lane"]
        across = lane["length_m"] > 1.6 * lane["width_m"]
        self.height = 560 if across else 900

    def _repr_html_(self) -> str:
        return (
            f'<iframe srcdoc="{html.escape(self.html, quote=True)}" '
            f'style="width:100%;height:{self.height}px;border:1px solid #ddd" '
            'title="swarmsearch replay"></iframe>'
        )

    def save(self, path: str | os.PathLike) -> Path:
        """Write the page to ``path``."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(self.html, encoding="utf-8")
        return path

    def __repr__(self) -> str:
        return (f"<Replay: seed {self.seed}, replication {self.replication}, "
                f"{self.end_s} s, {len(self.html) / 1e6:.2f} MB page>")


def replay(result_or_dir: Any, replication: int = 0, every_s: int = PAGE_EVERY_S,
           compress: bool = True) -> Replay:
    """A replay of replication ``replication``, shown inline by a notebook.

    ``result_or_dir`` is a ``Result`` (the replication is traced again, from the result's
    scenario and seed), a folder holding ``trace_<K>.npz`` files, a trace file, or a trace dict.
    """
    from .result import Result

    replication = _whole("replication", replication, 0)
    if isinstance(result_or_dir, Result):
        if replication >= result_or_dir.replications:
            raise TraceError(
                f"replication must be in [0, {result_or_dir.replications - 1}], not {replication}"
            )
        data = trace(result_or_dir.scenario, result_or_dir.seed, replication, every_s)
    elif isinstance(result_or_dir, Mapping):
        data = dict(result_or_dir)
    else:
        location = Path(result_or_dir)
        data = load_trace(trace_path(location, replication if location.is_dir() else None))
    return Replay(render(data, every_s=every_s, compress=compress), data)


# -- the `swarmsearch view` command -------------------------------------------------------------
def _at_least(low: int):
    """An argparse type: a whole number >= low."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a whole number, not {text!r}") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"must be at least {low}, not {value}")
        return value

    return parse


_positive = _at_least(1)
_index = _at_least(0)


def register(commands: Any) -> None:
    """Add ``swarmsearch view`` to the CLI's sub-parsers."""
    view = commands.add_parser(
        "view",
        help="write a self-contained HTML replay of a traced replication",
        description="Write one HTML page (its data and script inside; it opens offline) that replays "
                    "a replication traced by `swarmsearch run --trace K --out DIR`.",
    )
    view.add_argument("location", metavar="DIR", help="a folder holding trace_<K>.npz, or a trace file")
    view.add_argument("-o", "--output", metavar="FILE",
                      help="the page to write (default: DIR/replay_<K>.html)")
    view.add_argument("-r", "--replication", type=_index, metavar="K",
                      help="which trace in DIR (default: the only, else the lowest-numbered)")
    view.add_argument("--every", type=_positive, default=PAGE_EVERY_S, metavar="S",
                      help=f"keep a frame every S seconds of mission time (default: {PAGE_EVERY_S})")
    view.add_argument("--no-compress", action="store_true",
                      help="do not gzip the data (a larger page, for browsers without DecompressionStream)")
    view.set_defaults(func=_view)


def _view(args: argparse.Namespace) -> int:
    try:
        path = trace_path(args.location, args.replication)
        data = load_trace(path)
        if args.output:
            out = Path(args.output)
        else:
            folder = path.parent if Path(args.location).is_file() else Path(args.location)
            out = folder / f"replay_{data.get('replication', 0)}.html"
        if out.is_dir():
            raise TraceError(f"{out} is a folder; give the page's file name with -o")
        try:
            write_page(data, out, every_s=args.every, compress=not args.no_compress)
        except OSError as err:
            raise TraceError(f"cannot write {out}: {err.strerror or err}") from None
    except TraceError as err:
        print(f"swarmsearch view: error: {err}", file=sys.stderr)
        return 2
    size = out.stat().st_size
    print(f"replay of replication {data.get('replication')} written to {out} ({size / 1e6:.2f} MB)",
          file=sys.stderr)
    return 0
