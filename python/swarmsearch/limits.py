"""Bounds on what one command may ask of the machine (issue #18), checked before any work.

- ``--threads T`` (run, study, optimize): 0 (all cores) up to :data:`THREADS_PER_CORE` x the
  machine's cores (``os.cpu_count()``); more threads than that only slow the run down (10000
  threads did not finish in 120 s).
- the in-memory result of ``swarmsearch run`` without ``--out``: at most :data:`MAX_RESULT_BYTES`
  (2 GiB), as :func:`result_bytes` estimates it from ``-n`` and ``mission.duration_s`` before the
  run (the curves alone are n x (minutes + 1) x 4 bytes). With ``--out`` the chunks stream to
  the folder's Parquet files (:mod:`swarmsearch.stored`) and memory stays flat in ``-n``; the
  files must fit the disk (:func:`disk_problem`).
"""

from __future__ import annotations

import os
from typing import Any, Mapping

from . import kinds

THREADS_PER_CORE = 4
MAX_RESULT_BYTES = 2 * 1024**3
GIB = 1024**3


def max_threads() -> int:
    """The largest ``--threads`` accepted: THREADS_PER_CORE x the machine's cores."""
    return THREADS_PER_CORE * (os.cpu_count() or 1)


def threads_problem(value: Any) -> str | None:
    """Why ``--threads value`` is refused (None if it is fine)."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        return f"expected a whole number >= 0 (0 = all cores), not {value!r}"
    if value > max_threads():
        return (f"{value} threads is more than {THREADS_PER_CORE} x the {os.cpu_count() or 1} cores of this "
                f"machine (at most {max_threads()}); 0 uses all cores")
    return None


def _number(table: Mapping[str, Any], key: str) -> float:
    value = table.get(key, 0) if isinstance(table, Mapping) else 0
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else 0.0


def _per_replication(resolved: Mapping[str, Any]) -> tuple[int, int, int, int]:
    """(minutes, curve tables, obstacle rows, target rows) of one replication of the scenario."""
    duration = _number(resolved.get("mission", {}), "duration_s")
    minutes = int(duration // 60) + 1
    obstacles = _number(resolved.get("obstacles", {}), "count")
    targets = _number(resolved.get("targets", {}), "count")
    kind = kinds.lookup(kinds.kind_of(resolved))
    table = resolved.get("obstacles", {})
    from_file = isinstance(table, Mapping) and table.get("layout") == "file"
    mapped = 2 if (obstacles or from_file) and kind.maps_obstacles else 1  # mapped obstacles: their curves too
    mapped += 1 if isinstance(resolved.get("risk"), Mapping) else 0  # [risk]: the corridor curves too
    return (minutes, mapped, int(obstacles) if kind.maps_obstacles else 0,
            int(targets) if kind.targets_per_replication else 0)


def result_bytes(resolved: Mapping[str, Any], replications: int) -> tuple[int, int]:
    """(bytes, minutes): an upper estimate of the memory a run's result takes, from the resolved
    scenario and the replication count: per replication, the curves ((minutes + 1) x 4 bytes, once
    more with obstacles, the mapped curves, and with [risk], the corridor curves), the summary row (~128 bytes), the obstacle rows (lane) or
    the per-target rows (land)."""
    minutes, mapped, obstacles, targets = _per_replication(resolved)
    per_rep = minutes * 4 * mapped + 128 + targets * 48 + obstacles * 64
    return int(per_rep * max(0, replications)), minutes


def result_problem(resolved: Mapping[str, Any], replications: int, coverage: bool = False) -> str | None:
    """Why a run of ``replications`` of this scenario, held in memory, is refused for its size
    (None if it fits); with ``coverage``, the swept-cell curves count too (as many as the
    clearance curves)."""
    size, minutes = result_bytes(resolved, replications)
    if coverage:
        size += int(minutes * 4 * max(0, replications))
    if size <= MAX_RESULT_BYTES:
        return None
    return (f"-n {replications} replications of a mission.duration_s = {minutes * 60 - 60:g} s mission "
            f"({minutes} minutes of curves each) would hold about {size / GIB:.1f} GiB of results in memory; "
            f"at most {MAX_RESULT_BYTES / GIB:g} GiB: lower -n or mission.duration_s, or give --out DIR "
            "(the results stream to disk chunk by chunk)")


#: bytes on disk per curve entry (replication x minute) of a run's Parquet files: an upper
#: bound of what was measured (0.47 B for the default scenario, 2000 replications)
DISK_BYTES_PER_MINUTE = 1
#: bytes on disk per summary row, obstacle row (lane) and target row (land), likewise
DISK_BYTES_PER_ROW = 64


def disk_bytes(resolved: Mapping[str, Any], replications: int, coverage: bool = False) -> int:
    """An estimate of the bytes ``run --out`` writes: the curves (and mapped curves; with
    ``coverage`` the swept curves), the summary rows, and the obstacle (lane) or target (land)
    rows of every replication."""
    minutes, mapped, obstacles, targets = _per_replication(resolved)
    curves = mapped + (1 if coverage else 0)
    per_rep = minutes * curves * DISK_BYTES_PER_MINUTE + DISK_BYTES_PER_ROW * (1 + obstacles + targets)
    return int(per_rep * max(0, replications))


def disk_problem(resolved: Mapping[str, Any], replications: int, free_bytes: int,
                 coverage: bool = False) -> str | None:
    """Why ``run -n replications --out DIR`` is refused: its files would not fit the ``free_bytes``
    left on DIR's disk (None if they fit)."""
    size = disk_bytes(resolved, replications, coverage)
    if size <= free_bytes:
        return None
    minutes = _per_replication(resolved)[0]
    return (f"-n {replications} replications of a mission.duration_s = {minutes * 60 - 60:g} s mission "
            f"would write about {size / GIB:.1f} GiB to --out, and its disk has {free_bytes / GIB:.1f} GiB free: "
            "lower -n or mission.duration_s, or choose a folder on a bigger disk")


def threads_arg(text: str) -> int:
    """argparse type of ``--threads`` (run, study, optimize): the one validator."""
    import argparse

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 0 (0 = all cores), not {text!r}") from None
    problem = threads_problem(value)
    if problem:
        raise argparse.ArgumentTypeError(problem)
    return value


def at_least(low: int):
    """An argparse type: a whole number >= ``low`` (``optimize -n 0`` once ran 400 replications)."""
    import argparse

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number >= {low}, not {text!r}") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"expected a whole number >= {low}, not {value}")
        return value

    return parse
