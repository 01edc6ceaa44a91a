"""A run's tables kept on disk: ``swarmsearch run --out`` (``ss.run(..., out=DIR)``) writes each
chunk's rows to the folder's Parquet files as it goes, as a study does, and its result reads them
back a column or a block of rows at a time. So a run's memory is flat in ``-n``: it holds one
chunk, the per-target sums and one column at a time, never the replication x minute curves.

:class:`RunFolder` writes, :class:`StoredColumns` and :class:`StoredMatrix` read. The figures
from a stored result are bit for bit those of the same run held in memory
(:func:`swarmsearch.stats.column_moments` adds rows in numpy's order)."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

BLOCK_ROWS = 256  # replications per block read back (a chunk's worth)
ROW_GROUP_BYTES = 2 << 20  # rows are written in row groups of about this many bytes (in memory)


@contextmanager
def system_pool() -> Iterator[None]:
    """Arrow's allocations on the system allocator for a while: its default pool (mimalloc) keeps
    a little of every chunk written or read, and a stored run's memory grew with ``-n``
    (220 MB at 20 000 replications, 314 MB at 200 000); the system's gives it back."""
    before = pa.default_memory_pool()
    pa.set_memory_pool(pa.system_memory_pool())
    try:
        yield
    finally:
        pa.set_memory_pool(before)


def _libc_trim() -> Any:
    """glibc's ``malloc_trim`` (None elsewhere)."""
    try:
        import ctypes

        return ctypes.CDLL("libc.so.6").malloc_trim
    except (OSError, AttributeError):
        return None


_TRIM = _libc_trim()


def give_back() -> None:
    """Return the memory freed since the last chunk to the system: glibc keeps it in its heap
    (a chunk's arrays of a few MB are freed and made again, and its mmap threshold rises with
    them), and a stored run's peak memory grew by about 300 bytes a replication."""
    if _TRIM is not None:
        _TRIM(0)


class RunFolder:
    """The per-replication tables of a run, appended chunk by chunk: ``NAME.parquet`` (and
    ``NAME.csv`` where asked) in ``folder``. Rows are written in row groups of about
    :data:`ROW_GROUP_BYTES` (a row group per chunk made reading a column back cost some 60 MB
    at 100 000 replications). Close it (or use it as a context manager)."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        self._parquet: dict[str, tuple[pq.ParquetWriter, pa.Schema]] = {}
        self._pending: dict[str, list[pa.Table]] = {}
        self._csv: set[str] = set()

    def append(self, name: str, frame: pd.DataFrame, csv: bool = False) -> None:
        """Add ``frame``'s rows to ``NAME.parquet`` (the schema of its first rows; pandas reads
        the file back as the one frame ``to_parquet`` would have written)."""
        with system_pool():
            table = pa.Table.from_pandas(frame, preserve_index=False)
            if name not in self._parquet:  # (the writer keeps the pool it was made with)
                self._parquet[name] = (pq.ParquetWriter(self.folder / f"{name}.parquet", table.schema), table.schema)
            pending = self._pending.setdefault(name, [])
            pending.append(table.cast(self._parquet[name][1]))
            if sum(t.nbytes for t in pending) >= ROW_GROUP_BYTES:
                self._flush(name)
        if csv:
            frame.to_csv(self.folder / f"{name}.csv", index=False, mode="a" if name in self._csv else "w",
                         header=name not in self._csv)
            self._csv.add(name)

    def _flush(self, name: str) -> None:
        pending = self._pending.get(name)
        if pending:
            with system_pool():
                self._parquet[name][0].write_table(pa.concat_tables(pending), row_group_size=1 << 30)
            pending.clear()

    def close(self) -> None:
        for name, (writer, _) in self._parquet.items():
            self._flush(name)
            writer.close()

    def __enter__(self) -> RunFolder:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


class StoredColumns(Mapping):
    """A Parquet file's columns as a read-only mapping of name to array, each read on demand
    (nothing kept): a stored result's ``_summary``, ``_targets`` or ``_obstacles``."""

    def __init__(self, path: str | Path, leave_out: tuple[str, ...] = ()):
        self.path = Path(path)
        names = pq.read_schema(self.path).names
        self._names = [name for name in names if name not in leave_out]

    def __getitem__(self, key: str) -> np.ndarray:
        if key not in self._names:
            raise KeyError(key)
        with system_pool():
            # (one thread: the dataset reader's thread pools cost several MB more, growing with the file)
            column = pq.ParquetFile(self.path).read(columns=[key], use_threads=False).column(0).to_numpy()
        give_back()
        return column

    def __iter__(self) -> Iterator[str]:
        return iter(self._names)

    def __len__(self) -> int:
        return len(self._names)


class StoredMatrix:
    """A long Parquet table (replication, minute, ``column``) seen as the replication x minute
    matrix of ``column``, read back in blocks of whole replications (:meth:`blocks`);
    ``np.asarray`` of it reads it whole."""

    def __init__(self, path: str | Path, column: str, replications: int, minutes: int):
        self.path = Path(path)
        self.column = column
        self.shape = (int(replications), int(minutes))

    def blocks(self) -> Iterator[np.ndarray]:
        rows, width = self.shape
        with system_pool():
            source = pq.ParquetFile(self.path)
        carry = None  # rows of a replication cut by a row group's end (a file not written by RunFolder)
        for group in range(source.num_row_groups):
            # one row group at a time: a batch reader over the file held the column's whole data
            # (some 40 MB at 200 000 replications)
            with system_pool():
                values = source.read_row_group(group, columns=[self.column], use_threads=False).column(0).to_numpy()
            if carry is not None:
                values = np.concatenate([carry, values])
            whole = len(values) // width * width
            carry = values[whole:] if whole < len(values) else None
            for start in range(0, whole, BLOCK_ROWS * width):
                yield values[start:min(start + BLOCK_ROWS * width, whole)].reshape(-1, width)
        give_back()  # what reading the file took

    def column_at(self, minute: int) -> np.ndarray:
        """One minute's column, every replication."""
        return np.concatenate([block[:, minute] for block in self.blocks()])

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        whole = np.concatenate(list(self.blocks())) if self.shape[0] else np.zeros(self.shape, np.uint32)
        return whole if dtype is None else whole.astype(dtype)


def column_at(matrix: Any, minute: int) -> np.ndarray:
    """Column ``minute`` of a (replication x minute) matrix, in memory or stored."""
    if isinstance(matrix, StoredMatrix):
        return matrix.column_at(minute)
    return np.asarray(matrix)[:, minute]


def shape_of(matrix: Any) -> tuple[int, int]:
    return matrix.shape if isinstance(matrix, StoredMatrix) else np.asarray(matrix).shape
