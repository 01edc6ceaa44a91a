"""A study's output folder: one Parquet dataset written chunk by chunk, a manifest, and reading it back.

Layout of a study folder::

    manifest.json             what the study is (its hash, cells, replications, seed) and its runs
    scenario.toml             the resolved base scenario
    cells.parquet             one row per cell: axis values and summary statistics (when complete)
    data/replications/*.parquet   one row per (cell, replication)
    data/curves/*.parquet         (cell, replication, minute, identified)
    data/targets/*.parquet        per chunk and target: summed encounters, TO / NTO, identified
    data/obstacles/*.parquet      per (cell, replication, obstacle): truth, estimate, when mapped

A land study (``kind = "land-puca"`` base scenario; the manifest's ``scenario_kind``) has the
same layout and chunk files with the land engine's columns (see :func:`land_chunk_tables`)::

    data/replications/*.parquet   (cell, replication, end_s, end_min, cleared, targets, all_cleared,
                                  picked, contacts, vehicle_steps, t95_min)
    data/curves/*.parquet         (cell, replication, minute, cleared)
    data/targets/*.parquet        per (cell, replication, target): x_m, y_m, picked_s, cleared_s, by_vehicle

and no obstacles table (land obstacles are points drawn anew per replication). A manifest
without ``scenario_kind`` (every study folder written before land studies) is a lane study.

Every chunk (replications ``first .. first + count`` of one cell) is one file named
``c{cell}_r{first}_n{count}.parquet`` in each of the tables. Each is written to a
hidden temporary name and moved into place with ``os.replace``; the ``replications`` file is
written last and is what marks a chunk as done. A run that is killed therefore leaves only
whole chunks (plus, at worst, a hidden temporary file or an orphan curves / targets file, which
the next run removes), and the next run computes exactly the replications that are missing.
"""

from __future__ import annotations

import errno
import inspect
import json
import math
import os
import re
import shutil
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from .result import MEASURES, Result, mean_ci95
from .scenario import Scenario

MANIFEST = "manifest.json"
FORMAT = 1
TABLES = ("curves", "targets", "obstacles", "replications")  # replications last: it marks the chunk done
_CHUNK_NAME = re.compile(r"^c(\d+)_r(\d+)_n(\d+)\.parquet$")
GOAL_FRACTION = 0.95  # "identify all threat objects ... to a 95-percent completion rate" (V.C)
LANE = "lane"
LAND = "land-puca"
KINDS = (LANE, LAND)
LAND_PCT_MINUTE = 50  # V.B: "72 percent of the targets cleared within 50 minutes"


class StudyStoreError(ValueError):
    """A study folder that cannot be used as asked (no manifest, locked, a different study)."""


def chunk_name(cell: int, first: int, count: int) -> str:
    return f"c{cell:05d}_r{first:07d}_n{count:06d}.parquet"


def goal(threats: int) -> int:
    """Threats that make 95% of the lane's threats identified (at least one)."""
    return max(1, math.ceil(GOAL_FRACTION * threats - 1e-9))


def _fsync_dir(path: Path) -> None:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:  # pragma: no cover - platforms without directory handles
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(fd)


def _atomic_write_bytes(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".tmp-{path.name}-{os.getpid()}")
    with open(tmp, "wb") as handle:
        handle.write(data)
        handle.flush()
        os.fsync(handle.fileno())
    os.replace(tmp, path)


def _atomic_write_table(table: pa.Table, path: Path) -> None:
    tmp = path.with_name(f".tmp-{path.name}-{os.getpid()}")
    with open(tmp, "wb") as handle:
        pq.write_table(table, handle, compression="zstd")
        handle.flush()
        os.fsync(handle.fileno())
    os.replace(tmp, path)


def _replication_columns(cell: int, summary: Mapping[str, Any], reps: np.ndarray, reached: np.ndarray) -> dict[str, Any]:
    """One row per replication: the engine's summary, end_min, and t95_min — the first minute
    at which `reached` (replication x minute: the 95 % goal met) holds, NaN if never."""
    cols: dict[str, Any] = {"cell": np.full(reps.size, cell, dtype=np.uint32), "replication": reps}
    for key, values in summary.items():
        if key == "replication":
            continue
        cols[key] = np.asarray(values)
        if key == "end_s":
            cols["end_min"] = np.asarray(values, dtype=np.float64) / 60.0
    cols["t95_min"] = np.where(reached.any(axis=1), reached.argmax(axis=1).astype(np.float64), np.nan)
    return cols


def chunk_tables(cell: int, raw: Mapping[str, Any]) -> dict[str, pa.Table]:
    """The engine's output for one chunk of one cell as the three tables of the dataset."""
    summary = raw["summary"]
    reps = np.asarray(summary["replication"], dtype=np.uint64)
    n = reps.size
    curves = np.asarray(raw["curves"], dtype=np.uint32).reshape(n, -1)
    columns = curves.shape[1]
    threats = int(raw["threats"])
    replications = pa.table(_replication_columns(cell, summary, reps, curves >= goal(threats)))

    curve_cols = {
        "cell": np.full(n * columns, cell, dtype=np.uint32),
        "replication": np.repeat(reps, columns),
        "minute": np.tile(np.arange(columns, dtype=np.uint32), n),
        "identified": curves.reshape(-1),
    }
    if raw.get("mapped_curves") is not None:  # obstacles mapped by each minute
        curve_cols["mapped"] = np.asarray(raw["mapped_curves"], dtype=np.uint32).reshape(-1)
    curve_table = pa.table(curve_cols)

    t = raw["targets"]
    count = len(t["kind"])
    first = int(reps[0]) if n else 0
    targets = pa.table(
        {
            "cell": np.full(count, cell, dtype=np.uint32),
            "first": np.full(count, first, dtype=np.uint64),
            "count": np.full(count, n, dtype=np.uint64),
            "target": np.arange(count, dtype=np.uint32),
            "x_m": np.asarray(t["x_m"], dtype=np.float64),
            "y_m": np.asarray(t["y_m"], dtype=np.float64),
            "kind": pa.array(list(t["kind"]), type=pa.string()),
            "encounters": np.asarray(t["encounters"], dtype=np.uint64),
            "to": np.asarray(t["to"], dtype=np.uint64),
            "nto": np.asarray(t["nto"], dtype=np.uint64),
            "identified": np.asarray(t["identified"], dtype=np.uint64),
        }
    )
    out = {"replications": replications, "curves": curve_table, "targets": targets}
    obstacles = raw.get("obstacles")
    if obstacles is not None:
        cols = {key: np.asarray(values) for key, values in obstacles.items()}
        rows = len(next(iter(cols.values()))) if cols else 0
        out["obstacles"] = pa.table({"cell": np.full(rows, cell, dtype=np.uint32), **cols})
    return out


def land_chunk_tables(cell: int, raw: Mapping[str, Any]) -> dict[str, pa.Table]:
    """The land engine's output (``_core.run_chunk``) for one chunk of one cell as the
    replications, curves and targets tables. ``t95_min`` is the first minute with at least 95%
    of the targets at the pile (NaN if never)."""
    summary = raw["summary"]
    reps = np.asarray(summary["replication"], dtype=np.uint64)
    n = reps.size
    curves = np.asarray(raw["curves"], dtype=np.uint32).reshape(n, -1)
    columns = curves.shape[1]
    counts = np.asarray(summary["targets"], dtype=np.int64)
    need = np.array([goal(int(c)) for c in counts], dtype=np.int64).reshape(n, 1)
    rep_cols = _replication_columns(cell, summary, reps, curves >= need)
    curve_table = pa.table({
        "cell": np.full(n * columns, cell, dtype=np.uint32),
        "replication": np.repeat(reps, columns),
        "minute": np.tile(np.arange(columns, dtype=np.uint32), n),
        "cleared": curves.reshape(-1),
    })
    t = raw["targets"]
    cols = {key: np.asarray(values) for key, values in t.items()}
    rows = len(next(iter(cols.values()))) if cols else 0
    targets = pa.table({"cell": np.full(rows, cell, dtype=np.uint32), **cols})
    return {"replications": pa.table(rep_cols), "curves": curve_table, "targets": targets}


class StudyStore:
    """The files of one study folder (see the module's docstring)."""

    def __init__(self, root: str | os.PathLike[str]):
        self.root = Path(root)
        self.data = self.root / "data"

    def table_dir(self, table: str) -> Path:
        return self.data / table

    # -- manifest ---------------------------------------------------------------------------
    @property
    def manifest_path(self) -> Path:
        return self.root / MANIFEST

    def read_manifest(self) -> dict[str, Any] | None:
        try:
            text = self.manifest_path.read_text(encoding="utf-8")
        except FileNotFoundError:
            return None
        try:
            manifest = json.loads(text)
        except json.JSONDecodeError as err:
            raise StudyStoreError(f"{self.manifest_path}: not a readable study manifest ({err})") from err
        if not isinstance(manifest, dict) or "hash" not in manifest:
            raise StudyStoreError(f"{self.manifest_path}: not a study manifest")
        return manifest

    def write_manifest(self, manifest: Mapping[str, Any]) -> None:
        self.root.mkdir(parents=True, exist_ok=True)
        text = json.dumps(manifest, indent=1, sort_keys=False, allow_nan=False) + "\n"
        _atomic_write_bytes(self.manifest_path, text.encode("utf-8"))

    def write_text(self, name: str, text: str) -> None:
        _atomic_write_bytes(self.root / name, text.encode("utf-8"))

    def write_cells(self, frame: pd.DataFrame) -> None:
        table = pa.Table.from_pandas(frame, preserve_index=False)
        _atomic_write_table(table, self.root / "cells.parquet")

    def has_data(self) -> bool:
        return self.data.exists() and any(self.data.rglob("*.parquet"))

    def reset(self) -> None:
        """Remove this study's own files (for ``--force``); anything else in the folder stays."""
        if self.data.exists():
            shutil.rmtree(self.data)
        for name in (MANIFEST, "scenario.toml", "cells.parquet"):
            try:
                (self.root / name).unlink()
            except FileNotFoundError:
                pass

    # -- the lock ---------------------------------------------------------------------------
    @contextmanager
    def lock(self) -> Iterator[None]:
        """Hold an exclusive lock on the folder; another run on it at the same time is refused.

        The lock is an ``flock`` on ``.lock``: the kernel drops it when the holder dies,
        even by ``kill -9``.
        """
        self.root.mkdir(parents=True, exist_ok=True)
        path = self.root / ".lock"
        handle = open(path, "a+")
        try:
            try:
                import fcntl

                fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            except ImportError:  # pragma: no cover - not POSIX: no lock
                pass
            except OSError as err:
                if err.errno in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
                    raise StudyStoreError(
                        f"{self.root}: another swarmsearch study is writing to this folder right now"
                    ) from err
                raise
            yield
        finally:
            handle.close()

    # -- chunks -----------------------------------------------------------------------------
    def _names(self, table: str) -> list[str]:
        folder = self.table_dir(table)
        if not folder.is_dir():
            return []
        return sorted(entry.name for entry in os.scandir(folder) if _CHUNK_NAME.match(entry.name))

    def committed(self) -> list[tuple[int, int, int]]:
        """The chunks that are done, as (cell, first, count), sorted."""
        out = []
        for name in self._names("replications"):
            m = _CHUNK_NAME.match(name)
            assert m is not None
            out.append((int(m.group(1)), int(m.group(2)), int(m.group(3))))
        return sorted(out)

    def clean(self) -> int:
        """Remove temporary files and the curves / targets files of chunks that never finished."""
        removed = 0
        done = set(self._names("replications"))
        for table in TABLES:
            folder = self.table_dir(table)
            if not folder.is_dir():
                continue
            for entry in os.scandir(folder):
                stale = entry.name.startswith(".tmp-") or (
                    table != "replications" and _CHUNK_NAME.match(entry.name) and entry.name not in done
                )
                if stale:
                    os.unlink(entry.path)
                    removed += 1
        return removed

    def write_chunk(self, cell: int, first: int, count: int, raw: Mapping[str, Any], kind: str = LANE) -> None:
        """Write one chunk's three files; the replications file last (it marks the chunk done).
        ``kind`` is the study's scenario kind (the land engine's output has its own tables)."""
        reps = np.asarray(raw["summary"]["replication"])
        if reps.size != count or (count and (int(reps[0]) != first or int(reps[-1]) != first + count - 1)):
            raise RuntimeError(
                f"engine returned replications {reps[:1]}..{reps[-1:]} for chunk {first}+{count} of cell {cell}"
            )
        tables = land_chunk_tables(cell, raw) if kind == LAND else chunk_tables(cell, raw)
        name = chunk_name(cell, first, count)
        for table in TABLES:
            if table not in tables:  # an engine without obstacles
                continue
            folder = self.table_dir(table)
            folder.mkdir(parents=True, exist_ok=True)
            _atomic_write_table(tables[table], folder / name)
        _fsync_dir(self.table_dir("replications"))

    def files(self, table: str, chunks: list[tuple[int, int, int]] | None = None) -> list[Path]:
        chunks = self.committed() if chunks is None else chunks
        folder = self.table_dir(table)
        paths = [folder / chunk_name(*c) for c in chunks]
        return [p for p in paths if p.exists()] if table == "obstacles" else paths


def missing_ranges(done: list[tuple[int, int]], replications: int) -> list[tuple[int, int]]:
    """The half-open ranges of [0, replications) that no (first, count) in ``done`` covers."""
    covered = np.zeros(replications, dtype=bool)
    for first, count in done:
        covered[first : min(first + count, replications)] = True
    out = []
    start = None
    for index, hit in enumerate(covered):
        if not hit and start is None:
            start = index
        elif hit and start is not None:
            out.append((start, index))
            start = None
    if start is not None:
        out.append((start, replications))
    return out


def split_range(start: int, stop: int, size: int) -> list[tuple[int, int]]:
    """(first, count) pieces of [start, stop), cut at multiples of ``size``."""
    out = []
    first = start
    while first < stop:
        end = min(stop, (first // size + 1) * size)
        out.append((first, end - first))
        first = end
    return out


def _read(files: list[Path]) -> pd.DataFrame | None:
    if not files:
        return None
    import pyarrow.dataset as ds

    try:
        return ds.dataset([str(f) for f in files], format="parquet").to_table().to_pandas()
    except (OSError, pa.ArrowException) as err:  # a truncated or foreign file in data/
        folder = files[0].parent
        raise StudyStoreError(
            f"{folder}: cannot read the study's chunk files ({type(err).__name__}: {err}); the folder is "
            "damaged: remove the broken chunk files (they are recomputed) or rerun with --force"
        ) from err


def _column_values(values: list[Any]) -> list[Any]:
    """Axis values as one Parquet-friendly column: scalars of one kind as they are, else JSON text."""
    kinds = {type(v) for v in values}
    if kinds <= {int} or kinds <= {float} or kinds <= {int, float} or kinds <= {str} or kinds <= {bool}:
        return list(values)
    return [json.dumps(v) for v in values]


def study_kind(manifest: Mapping[str, Any]) -> str:
    """A manifest's scenario kind; folders from before land studies have none (lane)."""
    kind = manifest.get("scenario_kind")
    if kind is None:
        scenario = manifest.get("content", {}).get("scenario", {})
        kind = scenario.get("kind", LANE) if isinstance(scenario, Mapping) else LANE
    return str(kind)


def _check_manifest(root: Path, manifest: Mapping[str, Any]) -> None:
    """Refuse a manifest that lacks what reading the folder needs (a clear error, not a KeyError)."""
    where = root / MANIFEST
    content = manifest.get("content")
    problems = []
    if not isinstance(content, Mapping):
        problems.append("content")
    else:
        for key, kind in (("scenario", Mapping), ("axes", list), ("replications", int), ("seed", int)):
            if not isinstance(content.get(key), kind) or isinstance(content.get(key), bool):
                problems.append(f"content.{key}")
    cells = manifest.get("cells")
    if not isinstance(cells, list) or not all(isinstance(c, Mapping) and isinstance(c.get("params"), Mapping)
                                              for c in cells):
        problems.append("cells")
    if problems:
        raise StudyStoreError(f"{where}: not a usable study manifest (missing or malformed: {', '.join(problems)})")
    kind = study_kind(manifest)
    if kind not in KINDS:
        raise StudyStoreError(f"{where}: unknown scenario kind {kind!r} (this swarmsearch reads {', '.join(KINDS)})")


class StudyData:
    """A study folder read back: cells, per-replication rows, curves and per-target counts.

    Only whole chunks are read, in (cell, replication) order, so the tables are the same
    however the study was split and run (locally or on Dask, in one go or resumed).
    """

    def __init__(self, root: str | os.PathLike[str]):
        self.store = StudyStore(root)
        self.root = self.store.root
        manifest = self.store.read_manifest()
        if manifest is None:
            raise StudyStoreError(f"{self.root}: not a study folder (no {MANIFEST}; run `swarmsearch study` first)")
        _check_manifest(self.root, manifest)
        self.manifest = manifest
        self.chunks = self.store.committed()
        self._cell_scenarios: dict[int, Scenario] = {}

    @property
    def kind(self) -> str:
        """The scenario kind of the study: ``"lane"`` or ``"land-puca"`` (land)."""
        return study_kind(self.manifest)

    @property
    def is_land(self) -> bool:
        return self.kind == LAND

    # -- what the study is ------------------------------------------------------------------
    @property
    def name(self) -> str:
        return str(self.manifest.get("name", "")) or self.root.name

    @property
    def description(self) -> str:
        return str(self.manifest.get("description", ""))

    @property
    def hash(self) -> str:
        return str(self.manifest["hash"])

    @property
    def replications(self) -> int:
        return int(self.manifest["content"]["replications"])

    @property
    def seed(self) -> int:
        return int(self.manifest["content"]["seed"])

    @property
    def axes(self) -> list[tuple[str, list[Any]]]:
        return [(path, list(values)) for path, values in self.manifest["content"]["axes"]]

    @property
    def axis_paths(self) -> list[str]:
        return [path for path, _ in self.axes]

    @property
    def group_by(self) -> list[str]:
        return list(self.manifest.get("group_by", []))

    @property
    def params(self) -> list[dict[str, Any]]:
        return [dict(c["params"]) for c in self.manifest["cells"]]

    @property
    def scenario(self) -> Scenario:
        """The resolved base scenario (every default filled in)."""
        return Scenario(self.manifest["content"]["scenario"], self.manifest.get("base_dir", "."))

    def cell_scenario(self, cell: int) -> Scenario:
        """One cell's resolved scenario: the base as written, its axis values, every default."""
        cached = self._cell_scenarios.get(cell)
        if cached is None:
            base = self.manifest.get("base", self.manifest["content"]["scenario"])
            scenario = Scenario(base, self.manifest.get("base_dir", "."))
            for path, value in self.params[cell].items():
                scenario = scenario.set(path, value)
            cached = self._cell_scenarios[cell] = scenario.resolved()
        return cached

    @cached_property
    def cells(self) -> pd.DataFrame:
        """One row per cell: ``cell``, ``label`` and one column per axis (named by its path)."""
        params = self.params
        frame = pd.DataFrame({"cell": np.arange(len(params), dtype=np.uint32)})
        frame["label"] = [c.get("label", "") for c in self.manifest["cells"]]
        for path in self.axis_paths:
            frame[path] = _column_values([p[path] for p in params])
        return frame

    # -- completeness -----------------------------------------------------------------------
    @cached_property
    def done(self) -> np.ndarray:
        """Replications done per cell."""
        out = np.zeros(len(self.params), dtype=np.int64)
        for cell, _, count in self.chunks:
            if cell < out.size:
                out[cell] += count
        return out

    @property
    def complete(self) -> bool:
        return bool(np.all(self.done >= self.replications))

    # -- tables -----------------------------------------------------------------------------
    @cached_property
    def replication_rows(self) -> pd.DataFrame:
        """One row per (cell, replication), sorted, with the engine's per-replication results."""
        frame = _read(self.store.files("replications", self.chunks))
        if frame is None:
            done = "cleared" if self.is_land else "identified"
            total = "targets" if self.is_land else "threats"
            return pd.DataFrame(columns=["cell", "replication", "end_s", "end_min", done, total])
        frame = frame.sort_values(["cell", "replication"], kind="stable")
        frame = frame.drop_duplicates(["cell", "replication"]).reset_index(drop=True)
        return frame

    @cached_property
    def curves(self) -> pd.DataFrame:
        """Long table (cell, replication, minute, identified), sorted."""
        frame = _read(self.store.files("curves", self.chunks))
        if frame is None:
            return pd.DataFrame(columns=["cell", "replication", "minute", self.done_column])
        frame = frame.sort_values(["cell", "replication", "minute"], kind="stable")
        return frame.drop_duplicates(["cell", "replication", "minute"]).reset_index(drop=True)

    @cached_property
    def obstacle_rows(self) -> pd.DataFrame:
        """Per (cell, replication, obstacle): true and estimated position and size, when mapped."""
        frame = _read(self.store.files("obstacles", self.chunks))
        if frame is None or frame.empty:
            return pd.DataFrame(columns=["cell", "replication", "obstacle"])
        frame = frame.sort_values(["cell", "replication", "obstacle"], kind="stable")
        return frame.drop_duplicates(["cell", "replication", "obstacle"]).reset_index(drop=True)

    @property
    def has_obstacles(self) -> bool:
        rows = self.replication_rows
        return "obstacles" in rows.columns and bool((rows["obstacles"] > 0).any())

    @property
    def done_column(self) -> str:
        """The curves' count column: ``cleared`` (land) or ``identified`` (lane)."""
        return "cleared" if self.is_land else "identified"

    @cached_property
    def target_rows(self) -> pd.DataFrame:
        """Land: one row per (cell, replication, target): where it lay, when it was picked up and
        cleared (-1 = never), by which vehicle. Sorted."""
        if not self.is_land:
            raise StudyStoreError(f"{self.root}: target_rows is for land studies; a lane study has target_sums")
        frame = _read(self.store.files("targets", self.chunks))
        if frame is None:
            return pd.DataFrame(columns=["cell", "replication", "target", "x_m", "y_m", "picked_s", "cleared_s",
                                         "by_vehicle"])
        frame = frame.sort_values(["cell", "replication", "target"], kind="stable")
        return frame.drop_duplicates(["cell", "replication", "target"]).reset_index(drop=True)

    @cached_property
    def target_sums(self) -> pd.DataFrame:
        """Per (cell, target): position, kind and the summed counts over the cell's replications."""
        frame = _read(self.store.files("targets", self.chunks))
        if frame is None:
            return pd.DataFrame(columns=["cell", "target", "x_m", "y_m", "kind", "encounters", "to", "nto", "identified"])
        frame = frame.drop_duplicates(["cell", "first", "target"])
        keys = ["cell", "target", "x_m", "y_m", "kind"]
        sums = frame.groupby(keys, sort=True)[["encounters", "to", "nto", "identified", "count"]].sum()
        return sums.reset_index()

    def result(self, cell: int) -> Result:
        """The replications done of one cell as a :class:`~swarmsearch.Result` (as ``ss.run`` gives)."""
        rows = self.replication_rows[self.replication_rows["cell"] == cell]
        if rows.empty:
            raise StudyStoreError(f"{self.root}: cell {cell} has no replications yet")
        if self.is_land:
            return self._land_result(cell, rows)
        summary = {
            key: rows[key].to_numpy()
            for key in rows.columns
            if key not in ("cell", "end_min", "t95_min")
        }
        curves = self.curves[self.curves["cell"] == cell]
        n = len(rows)
        matrix = curves["identified"].to_numpy(dtype=np.uint32).reshape(n, -1)
        targets = self.target_sums[self.target_sums["cell"] == cell]
        target_dict = {
            "x_m": targets["x_m"].to_numpy(),
            "y_m": targets["y_m"].to_numpy(),
            "kind": list(targets["kind"]),
            **{k: targets[k].to_numpy(dtype=np.uint64) for k in ("encounters", "to", "nto", "identified")},
        }
        extra: dict[str, Any] = {}
        if "mapped" in curves.columns and "mapped_curves" in inspect.signature(Result).parameters:
            extra["mapped_curves"] = curves["mapped"].to_numpy(dtype=np.uint32).reshape(n, -1)
            obstacles = self.obstacle_rows
            obstacles = obstacles[obstacles["cell"] == cell] if len(obstacles) else obstacles
            extra["obstacles"] = {k: obstacles[k].to_numpy() for k in obstacles.columns if k != "cell"}
        return Result(
            scenario=self.cell_scenario(cell),
            seed=self.seed,
            replications=n,
            wall_s=0.0,
            summary=summary,
            curves=matrix,
            targets=target_dict,
            minutes=matrix.shape[1] - 1,
            threats=int(rows["threats"].iloc[0]),
            **extra,
        )

    def _land_result(self, cell: int, rows: pd.DataFrame):
        """One land cell as a :class:`~swarmsearch.land.LandResult` (as ``ss.run`` gives)."""
        from .land import LandResult

        summary = {key: rows[key].to_numpy() for key in rows.columns if key not in ("cell", "end_min", "t95_min")}
        curves = self.curves[self.curves["cell"] == cell]
        n = len(rows)
        matrix = curves["cleared"].to_numpy(dtype=np.uint32).reshape(n, -1)
        targets = self.target_rows[self.target_rows["cell"] == cell]
        target_dict = {k: targets[k].to_numpy() for k in targets.columns if k != "cell"}
        return LandResult(self.cell_scenario(cell), self.seed, n, 0.0, summary, matrix, target_dict,
                          matrix.shape[1] - 1)

    # -- statistics -------------------------------------------------------------------------
    def _put_t95(self, record: dict[str, Any], cell: int, frame: pd.DataFrame) -> None:
        """Mean and 95% CI of the time to 95% done; a replication that never gets there counts as
        the mission's length."""
        duration_min = float(self.cell_scenario(cell).get("mission.duration_s")) / 60.0
        t95 = frame["t95_min"].to_numpy(np.float64)
        mean, ci = mean_ci95(np.where(np.isnan(t95), duration_min, t95))
        record["mean_t95_min"] = mean
        record["ci95_t95_min"] = ci

    def _cells_with_rows(self):
        """Each cell with its record so far ({"cell", "n"}) and its replication rows (None if none)."""
        rows = self.replication_rows
        groups = {int(cell): frame for cell, frame in rows.groupby("cell")} if len(rows) else {}
        for cell in range(len(self.params)):
            frame = groups.get(cell)
            has = frame is not None and len(frame) > 0
            yield cell, {"cell": cell, "n": len(frame) if has else 0}, (frame if has else None)

    def cell_stats(self) -> pd.DataFrame:
        """Per cell: axis values, replications done, mean and 95% CI half-width of each measure,
        P(all threats identified), P(95% of threats identified within the mission) and the mean
        time to 95% identified (minutes; a replication that never gets there counts as the
        mission's length). A land study has its own measures (:meth:`land_cell_stats`)."""
        if self.is_land:
            return self.land_cell_stats()
        records = []
        for cell, record, frame in self._cells_with_rows():
            if frame is not None:
                threats = int(frame["threats"].iloc[0])
                record["threats"] = threats
                for name in MEASURES:
                    if name == "classifications":
                        values = frame["to_classifications"].to_numpy(np.float64) + frame[
                            "nto_classifications"
                        ].to_numpy(np.float64)
                    else:
                        values = frame[name].to_numpy(np.float64)
                    mean, ci = mean_ci95(values)
                    record[f"mean_{name}"] = mean
                    record[f"ci95_{name}"] = ci
                record["p_all_identified"] = float(frame["all_identified"].astype(bool).mean())
                reached = frame["identified"].to_numpy() >= goal(threats)
                record["p_95_identified"] = float(reached.mean())
                self._put_t95(record, cell, frame)
                if "obstacles" in frame.columns and (frame["obstacles"] > 0).any():
                    count = frame["obstacles"].to_numpy(np.float64)
                    pct = 100.0 * frame["mapped"].to_numpy(np.float64) / np.where(count > 0, count, 1)
                    mean, ci = mean_ci95(pct[count > 0])
                    record["mean_mapped_pct"] = mean
                    record["ci95_mapped_pct"] = ci
            records.append(record)
        stats = pd.DataFrame.from_records(records)
        return self.cells.merge(stats, on="cell", how="left")

    def land_cell_stats(self) -> pd.DataFrame:
        """Land, per cell: axis values, replications done, ``targets``; mean and 95% CI half-width
        of ``end_min`` (time to clear all, or the mission end), ``cleared``, ``picked``,
        ``contacts``, of ``pct_50`` (percent of the targets at the pile at minute 50, or the
        mission's last minute if shorter; ``pct_minute`` says which) and of ``t95_min`` (time to
        95% cleared; a replication that never gets there counts as the mission's length);
        ``p_all_cleared`` and ``p_95_cleared`` (95% cleared within the mission)."""
        curves = self.curves
        records = []
        for cell, record, frame in self._cells_with_rows():
            if frame is not None:
                targets = int(frame["targets"].iloc[0])
                record["targets"] = targets
                for name in ("end_min", "cleared", "picked", "contacts"):
                    mean, ci = mean_ci95(frame[name].to_numpy(np.float64))
                    record[f"mean_{name}"] = mean
                    record[f"ci95_{name}"] = ci
                record["p_all_cleared"] = float(frame["all_cleared"].astype(bool).mean())
                record["p_95_cleared"] = float((frame["cleared"].to_numpy() >= goal(targets)).mean())
                mine = curves[curves["cell"] == cell]
                minute = min(LAND_PCT_MINUTE, int(mine["minute"].max()))
                at = mine[mine["minute"] == minute]["cleared"].to_numpy(np.float64)
                mean, ci = mean_ci95(100.0 * at / max(targets, 1))
                record["pct_minute"] = minute
                record["mean_pct_50"] = mean
                record["ci95_pct_50"] = ci
                self._put_t95(record, cell, frame)
            records.append(record)
        stats = pd.DataFrame.from_records(records)
        return self.cells.merge(stats, on="cell", how="left")

    def clearance(self) -> pd.DataFrame:
        """Per (cell, minute): replications, mean threats identified (land: ``mean_cleared``,
        targets at the pile) and its 95% confidence band."""
        curves = self.curves
        column = self.done_column
        if curves.empty:
            return pd.DataFrame(columns=["cell", "minute", "n", f"mean_{column}", "ci95_low", "ci95_high"])
        grouped = curves.groupby(["cell", "minute"], sort=True)[column]
        out = grouped.agg(["mean", "std", "count"]).reset_index()
        sd = out["std"].fillna(0.0).to_numpy()
        half = 1.96 * sd / np.sqrt(out["count"].to_numpy(np.float64))
        return pd.DataFrame(
            {
                "cell": out["cell"].to_numpy(),
                "minute": out["minute"].to_numpy(),
                "n": out["count"].to_numpy(),
                f"mean_{column}": out["mean"].to_numpy(),
                "ci95_low": out["mean"].to_numpy() - half,
                "ci95_high": out["mean"].to_numpy() + half,
            }
        )


    def mapping(self) -> pd.DataFrame:
        """Per (cell, minute): mean percent of the obstacles mapped and its 95% band (cells with obstacles)."""
        curves = self.curves
        rows = self.replication_rows
        empty = pd.DataFrame(columns=["cell", "minute", "n", "mean_mapped_pct", "ci95_low", "ci95_high"])
        if "mapped" not in curves.columns or "obstacles" not in rows.columns or curves.empty:
            return empty
        counts = rows[["cell", "replication", "obstacles"]]
        merged = curves.merge(counts, on=["cell", "replication"], how="inner")
        merged = merged[merged["obstacles"] > 0]
        if merged.empty:
            return empty
        merged = merged.assign(pct=100.0 * merged["mapped"].to_numpy(np.float64) / merged["obstacles"].to_numpy(np.float64))
        out = merged.groupby(["cell", "minute"], sort=True)["pct"].agg(["mean", "std", "count"]).reset_index()
        half = 1.96 * out["std"].fillna(0.0).to_numpy() / np.sqrt(out["count"].to_numpy(np.float64))
        return pd.DataFrame({
            "cell": out["cell"].to_numpy(), "minute": out["minute"].to_numpy(), "n": out["count"].to_numpy(),
            "mean_mapped_pct": out["mean"].to_numpy(), "ci95_low": out["mean"].to_numpy() - half,
            "ci95_high": out["mean"].to_numpy() + half,
        })


def open_study(root: str | os.PathLike[str]) -> StudyData:
    """Read a study folder written by ``swarmsearch study`` (complete or not)."""
    return StudyData(root)
