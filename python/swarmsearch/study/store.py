"""A study's output folder: one Parquet dataset written chunk by chunk and a manifest (the writer;
:mod:`swarmsearch.study.data` reads it back; each model's adapter makes its chunk tables).

Layout of a study folder::

    manifest.json             what the study is (its hash, cells, replications, seed) and its runs
    scenario.toml             the resolved base scenario
    cells.parquet             one row per cell: axis values and summary statistics (when complete)
    data/replications/*.parquet   one row per (cell, replication)
    data/curves/*.parquet         (cell, replication, minute, identified)
    data/targets/*.parquet        per chunk and target: summed encounters, TO / NTO, identified
    data/obstacles/*.parquet      per (cell, replication, obstacle): truth, estimate, when mapped
    data/coverage/*.parquet       with [coverage]: per chunk, map time and grid cell: swept, threats, identified

A land study (``kind = "land-puca"`` base scenario; the manifest's ``scenario_kind``) has the
same layout and chunk files with the land engine's columns (see :mod:`swarmsearch.models.land`)::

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

A chunk counts as done only when it is whole (:meth:`StudyStore.check_chunks`): each of its
files present with a readable Parquet footer, ``replications`` with one row per replication,
``curves`` with the same whole number of rows per replication as the cell's other chunks. A
chunk damaged afterwards (a truncated or deleted file) is refused by the reader, with its file
named, and removed and recomputed by the next run.
"""

from __future__ import annotations

import errno
import json
import os
import re
import shutil
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from ..models.base import Model

MANIFEST = "manifest.json"
FORMAT = 1
TABLES = ("curves", "targets", "obstacles", "coverage", "replications")  # replications last: it marks the chunk done
OPTIONAL = ("obstacles", "coverage")  # written only by the cells that have them
_CHUNK_NAME = re.compile(r"^c(\d+)_r(\d+)_n(\d+)\.parquet$")


class StudyStoreError(ValueError):
    """A study folder that cannot be used as asked (no manifest, locked, a different study)."""


def chunk_name(cell: int, first: int, count: int) -> str:
    return f"c{cell:05d}_r{first:07d}_n{count:06d}.parquet"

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


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file renamed over it (never half a file)."""
    tmp = path.with_name(f".tmp-{path.name}-{os.getpid()}")
    with open(tmp, "wb") as handle:
        handle.write(data)
        handle.flush()
        os.fsync(handle.fileno())
    os.replace(tmp, path)


def atomic_write_table(table: pa.Table, path: Path) -> None:
    """Write a Parquet ``table`` to ``path`` through a temporary file renamed over it."""
    tmp = path.with_name(f".tmp-{path.name}-{os.getpid()}")
    with open(tmp, "wb") as handle:
        pq.write_table(table, handle, compression="zstd")
        handle.flush()
        os.fsync(handle.fileno())
    os.replace(tmp, path)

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
        except (OSError, UnicodeDecodeError) as err:  # binary garbage, a folder of that name...
            raise StudyStoreError(f"{self.manifest_path}: not a readable study manifest ({err})") from err
        try:
            manifest = json.loads(text)
        except (json.JSONDecodeError, RecursionError) as err:
            raise StudyStoreError(f"{self.manifest_path}: not a readable study manifest ({err})") from err
        if not isinstance(manifest, dict) or "hash" not in manifest:
            raise StudyStoreError(f"{self.manifest_path}: not a study manifest")
        return manifest

    def write_manifest(self, manifest: Mapping[str, Any]) -> None:
        self.root.mkdir(parents=True, exist_ok=True)
        text = json.dumps(manifest, indent=1, sort_keys=False, allow_nan=False) + "\n"
        atomic_write_bytes(self.manifest_path, text.encode("utf-8"))

    def write_text(self, name: str, text: str) -> None:
        atomic_write_bytes(self.root / name, text.encode("utf-8"))

    def write_cells(self, frame: pd.DataFrame) -> None:
        table = pa.Table.from_pandas(frame, preserve_index=False)
        atomic_write_table(table, self.root / "cells.parquet")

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

    def marked(self) -> list[tuple[int, int, int]]:
        """The chunks whose ``replications`` file is in place, as (cell, first, count), sorted
        (whether their files are whole is :meth:`check_chunks`'s to say)."""
        out = []
        for name in self._names("replications"):
            m = _CHUNK_NAME.match(name)
            assert m is not None
            out.append((int(m.group(1)), int(m.group(2)), int(m.group(3))))
        return sorted(out)

    def check_chunks(self) -> tuple[list[tuple[int, int, int]], dict[tuple[int, int, int], str]]:
        """The chunks that are whole, sorted, and the broken ones with what is wrong.

        A chunk is whole when each of its files (``curves``, ``targets``, ``replications`` and,
        where the cell writes them, ``obstacles`` and ``coverage``) is there with a readable Parquet footer, its
        ``replications`` file has one row per replication of the chunk, and its ``curves`` file
        a whole number of rows per replication, the same number as the cell's other chunks."""
        whole: list[tuple[int, int, int]] = []
        broken: dict[tuple[int, int, int], str] = {}
        names = {table: set(self._names(table)) for table in TABLES}
        marked = self.marked()
        having = {t: {c[0] for c in marked if chunk_name(*c) in names[t]} for t in OPTIONAL}
        per_rep: dict[tuple[int, int, int], int] = {}
        for chunk in marked:
            cell, _, count = chunk
            name = chunk_name(*chunk)
            problem = None
            rows: dict[str, int] = {}
            for table in TABLES:
                if table not in names or (table in OPTIONAL and cell not in having[table]):
                    continue
                if name not in names[table]:
                    problem = f"data/{table}/{name} is missing"
                    break
                try:
                    rows[table] = pq.read_metadata(self.table_dir(table) / name).num_rows
                except (OSError, pa.ArrowException) as err:
                    problem = f"data/{table}/{name} is not a readable Parquet file ({type(err).__name__})"
                    break
            if problem is None and rows["replications"] != count:
                problem = f"data/replications/{name} has {rows['replications']} rows, not {count}"
            if problem is None and (count == 0 or rows["curves"] % count or rows["curves"] == 0):
                problem = f"data/curves/{name} has {rows['curves']} rows, not a whole number per replication"
            if problem is None:
                per_rep[chunk] = rows["curves"] // count
                whole.append(chunk)
            else:
                broken[chunk] = problem
        # the curves of one cell have the same number of minutes in every chunk: the most common wins
        by_cell: dict[int, list[int]] = {}
        for chunk, minutes in per_rep.items():
            by_cell.setdefault(chunk[0], []).append(minutes)
        for chunk in list(whole):
            values = by_cell[chunk[0]]
            usual = max(set(values), key=values.count)
            if per_rep[chunk] != usual:
                broken[chunk] = (f"data/curves/{chunk_name(*chunk)} has {per_rep[chunk]} rows per replication, "
                                 f"the cell's other chunks {usual}")
                whole.remove(chunk)
        return whole, broken

    def committed(self) -> list[tuple[int, int, int]]:
        """The chunks that are done and whole (see :meth:`check_chunks`), as (cell, first, count), sorted."""
        return self.check_chunks()[0]

    def remove_chunk(self, chunk: tuple[int, int, int]) -> None:
        """Remove every file of one chunk (a broken one, to be recomputed); replications first."""
        name = chunk_name(*chunk)
        for table in ("replications", "curves", "targets", "obstacles", "coverage"):
            try:
                os.unlink(self.table_dir(table) / name)
            except FileNotFoundError:
                pass

    def clean(self, broken: Mapping[tuple[int, int, int], str] | None = None) -> int:
        """Remove temporary files, the curves / targets files of chunks that never finished, and every
        file of a chunk that is not whole (``broken``, by default :meth:`check_chunks`'s): the next
        run recomputes it."""
        removed = 0
        for chunk in self.check_chunks()[1] if broken is None else broken:
            self.remove_chunk(chunk)
            removed += 1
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

    def write_chunk(self, cell: int, first: int, count: int, raw: Mapping[str, Any], model: Model) -> None:
        """Write one chunk's files; the replications file last (it marks the chunk done).
        ``model`` is the adapter of the study's scenario kind (it makes the tables)."""
        reps = np.asarray(raw["summary"]["replication"])
        if reps.size != count or (count and (int(reps[0]) != first or int(reps[-1]) != first + count - 1)):
            raise RuntimeError(
                f"engine returned replications {reps[:1]}..{reps[-1:]} for chunk {first}+{count} of cell {cell}"
            )
        self.write_tables(cell, first, count, model.chunk_tables(cell, raw))

    def write_tables(self, cell: int, first: int, count: int, tables: Mapping[str, pa.Table]) -> None:
        """Write one chunk's tables (a model's ``chunk_tables``); the replications file last."""
        name = chunk_name(cell, first, count)
        for table in TABLES:
            if table not in tables:  # an engine without obstacles
                continue
            folder = self.table_dir(table)
            folder.mkdir(parents=True, exist_ok=True)
            atomic_write_table(tables[table], folder / name)
        _fsync_dir(self.table_dir("replications"))

    def files(self, table: str, chunks: list[tuple[int, int, int]] | None = None) -> list[Path]:
        chunks = self.committed() if chunks is None else chunks
        folder = self.table_dir(table)
        paths = [folder / chunk_name(*c) for c in chunks]
        return [p for p in paths if p.exists()] if table in OPTIONAL else paths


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
