"""Running replications of a scenario on the Rust engine, in chunks, with optional progress.

:func:`run_replications` is the one chunk loop over the engine's ``run_chunk`` (either model
kind): :func:`run` (``ss.run``), ``swarmsearch optimize`` and studies go through it. What the
chunks become is the model's adapter's business (:mod:`swarmsearch.models`). The engine's trace
is :func:`swarmsearch._native.trace` (``trace`` here too).

Each replication's random stream depends only on (seed, replication index), so how the
replications are split into chunks, and how many threads run them, never changes results.
Chunking keeps the progress bar moving and lets Ctrl-C stop a long run between chunks.
"""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Callable

import numpy as np

from . import _native, area, folder_swap, models
from ._native import MAX_SEED, trace  # noqa: F401 - the engine's trace, as `swarmsearch.simulate.trace`
from .errors import RunArgumentError, whole_number
from .result import Result
from .scenario import Scenario, ScenarioError, ScenarioLike, as_scenario

__all__ = ["RunArgumentError", "ScenarioLike", "as_scenario", "chunk_size", "coverage_request", "iter_replications",
           "progress_bar", "run", "run_replications", "trace"]

TARGET_CHUNKS = 20
MAX_CHUNK = 256
#: an engine error that is a scenario problem (the core's lane/replication.rs PROBLEM), then its JSON
PLACEMENT_PROBLEM = "scenario problem: "
MAX_COVERAGE_CELLS = 1_000_000  # the engine's lane/coverage.rs MAX_CELLS
MAX_COVERAGE_VALUES = 20_000_000  # and MAX_VALUES (times x cells)


def chunk_size(replications: int, threads: int) -> int:
    """Replications per engine call: about TARGET_CHUNKS calls, whole rounds of threads.

    At least one replication and at most MAX_CHUNK; rounded up to a multiple of the
    number of worker threads so that no call ends with most threads idle.
    """
    workers = threads or os.cpu_count() or 1
    size = max(1, math.ceil(replications / TARGET_CHUNKS))
    if workers > 1 and size > 1:
        size = math.ceil(size / workers) * workers
    return max(1, min(size, MAX_CHUNK, replications))


@contextmanager
def progress_bar(total: int, label: str, enabled: bool, unit: str = "replications") -> Iterator[Callable[[int], None]]:
    """Yield ``advance(n)``; draws a rich progress bar of ``total`` ``unit`` on stderr when enabled
    (and there is something to do)."""
    if not enabled or total == 0:
        yield lambda n: None
        return
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    columns = (
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn(unit),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
    )
    with Progress(*columns, console=Console(stderr=True), transient=False) as bar:
        task = bar.add_task(label, total=total)
        yield lambda n: bar.advance(task, n)


def run_replications(
    scenario: Scenario,
    seed: int,
    first: int,
    count: int,
    threads: int = 0,
    size: int | None = None,
    advance: Callable[[int], None] | None = None,
    coverage: tuple[float, list[int]] | None = None,
) -> list[dict[str, Any]]:
    """The engine's results for replications ``first .. first + count - 1`` of ``scenario``, one
    dict per engine call of at most ``size`` replications (default: all in one call), in order.

    The one chunk loop of the package: :func:`run`, ``swarmsearch optimize`` and (per chunk)
    studies all call the engine's ``run_chunk`` through here or with the same arguments.
    ``advance(n)`` is called after each chunk (a progress bar). ``coverage`` = (cell size in m,
    times in s) also records the coverage maps (a lane; :mod:`swarmsearch.coverage`).
    """
    return list(iter_replications(scenario, seed, first, count, threads, size, advance, coverage))


def scenario_problem(err: BaseException, source: str | None) -> ScenarioError | None:
    """The ScenarioError that an engine error stands for (a scenario the engine refuses as it
    runs: a random shape that found no place, issue #27), named after ``source``; else None."""
    text = str(err)
    if not isinstance(err, RuntimeError) or not text.startswith(PLACEMENT_PROBLEM):
        return None
    try:
        problem = json.loads(text[len(PLACEMENT_PROBLEM):])
    except ValueError:
        return None
    return ScenarioError([problem], source) if isinstance(problem, dict) else None


def iter_replications(
    scenario: Scenario,
    seed: int,
    first: int,
    count: int,
    threads: int = 0,
    size: int | None = None,
    advance: Callable[[int], None] | None = None,
    coverage: tuple[float, list[int]] | None = None,
) -> Iterator[dict[str, Any]]:
    """:func:`run_replications` one engine call at a time (a run streamed to disk holds one)."""
    text, base_dir = scenario.to_json(), str(scenario.base_dir)
    size = count if size is None else size
    for start in range(first, first + count, size):
        n = min(size, first + count - start)
        try:
            chunk = _native.run_chunk(text, base_dir, seed, start, n, threads, coverage)
        except RuntimeError as err:  # a replication's random shapes found no place (issue #27)
            problem = scenario_problem(err, scenario.name)
            if problem is not None:
                raise problem from None
            raise
        if advance is not None:
            advance(n)
        yield chunk


def _run_stored(model: Any, scenario: Scenario, resolved: Scenario, seed: int, replications: int, threads: int,
                size: int, advance: Callable[[int], None], out: Path, started: float,
                maps: tuple[float, list[int]] | None = None) -> Result:
    """Run chunk by chunk, appending each chunk's per-replication tables to ``out``; the lane's
    per-target counts (and with ``maps`` the coverage counts) are summed as they come, and the
    coverage run's swept curves appended to swept.parquet. The result reads its tables from ``out``."""
    from .coverage import CoverageSums, swept_frame
    from .stored import RunFolder, StoredMatrix, give_back

    out.mkdir(parents=True, exist_ok=True)
    sums: dict[str, Any] | None = None
    covered = CoverageSums()
    with RunFolder(out) as folder:
        for raw in iter_replications(scenario, seed, 0, replications, threads, size, advance, maps):
            part = model.result(resolved, seed, len(raw["summary"]["replication"]), 0.0, [raw])
            for name, frame in part._replication_tables().items():
                if len(frame):
                    folder.append(name, frame, csv=name in part.CSV_TABLES)
            if maps is not None:
                covered.add(raw["coverage"])
                curves = np.asarray(raw["coverage"]["swept_curves"], dtype=np.uint32)
                folder.append("swept", swept_frame(np.asarray(raw["summary"]["replication"]), curves))
                swept_width = curves.shape[1]
                del curves
            sums = model.summed_targets(sums, part)
            minutes, to_find, width = part.minutes, part.to_find, part._curves.shape[1]
            del part, raw
            give_back()
    result = model.result_class._stored(resolved, seed, replications, time.perf_counter() - started, out, minutes,
                                        to_find, width, sums)
    if maps is not None:
        result.coverage_maps = covered.maps(replications, StoredMatrix(out / "swept.parquet", "swept", replications,
                                                                       swept_width))
    if (out / "mapped.parquet").exists() and not result.has_mapping():
        (out / "mapped.parquet").unlink()  # no obstacles in any replication: as save() writes it
        result._mapped_curves = None
    return result


def coverage_request(model: Any, resolved: Scenario, cell_m: Any, times_min: Sequence[float] | None,
                     density: Any) -> tuple[float, list[int]]:
    """(cell size, times in s) for the engine, checked; a CoverageArgumentError naming the argument."""
    from .coverage import CoverageArgumentError, cell_problem, density_problem, times_s

    if cell_m is None:
        raise CoverageArgumentError("coverage_times and threat_density need coverage=CELL_M")
    if not model.coverage:
        raise CoverageArgumentError(f"coverage: a {model.kind} scenario has no coverage maps (a lane has)")
    problem = cell_problem(cell_m)
    if problem:
        raise CoverageArgumentError(f"coverage: {problem}")
    if density is not None and density_problem(density):
        raise CoverageArgumentError(f"threat density: {density_problem(density)}")
    lane = resolved.get("lane", {})
    cells = math.ceil(float(lane["width_m"]) / cell_m) * math.ceil(float(lane["length_m"]) / cell_m)
    if cells > MAX_COVERAGE_CELLS:
        raise CoverageArgumentError(f"coverage: {cell_m:g} m cells give {cells:,} cells over the lane, more than "
                                    f"{MAX_COVERAGE_CELLS:,}; use larger cells")
    times = times_s(times_min, int(resolved.get("mission", {})["duration_s"]))
    if len(times) * cells > MAX_COVERAGE_VALUES:
        raise CoverageArgumentError(f"coverage times: {len(times)} times x {cells:,} cells is more than "
                                    f"{MAX_COVERAGE_VALUES:,} map values; ask for fewer times or larger cells")
    return float(cell_m), times


def run(
    scenario: ScenarioLike,
    replications: int | str = 1000,
    seed: int = 1,
    threads: int = 0,
    progress: bool = False,
    chunk: int | None = None,
    out: str | os.PathLike | None = None,
    coverage: float | None = None,
    coverage_times: Sequence[float] | None = None,
    threat_density: float | None = None,
    precision: Mapping[str, Any] | None = None,
) -> Result:
    """Run ``replications`` independent missions of ``scenario`` and collect the results.

    ``scenario`` is a Scenario, a bundled scenario name, a path to a TOML file, or a dict.
    ``threads=0`` uses every core. ``chunk`` sets the replications per engine call (by
    default about 1/20 of the run, at most 256). Raises ScenarioError if the scenario
    is invalid and ValueError for a bad ``replications``, ``seed``, ``threads`` or ``chunk``.

    With ``out``, each chunk's per-replication rows go to that folder's Parquet files as they
    come (as a study's do) and the result reads them from there: memory stays flat in
    ``replications``, and every figure is the same, bit for bit. ``result.save(out)`` then
    writes the rest (targets, scenario.toml, run.json, clearance.png); :mod:`swarmsearch.stored`.
    A run with coverage maps streams its per-replication swept curves too (swept.parquet) and
    sums its maps' counts as they come. A streamed run's ``out`` must be new or empty (FolderInUseError, before
    the run: the old files would mix with the new; ``Result.save(DIR, overwrite=True)`` replaces
    a saved result whole).

    ``coverage=CELL_M`` (a lane) also records the coverage maps on a grid of CELL_M-metre cells,
    at ``coverage_times`` (minutes; default every 30 min and the mission's end), with the residual
    map at ``threat_density`` threats per m² (default the scenario's threats ÷ the lane's area):
    ``Result.coverage()``. Off by default: a run without it does no coverage work.

    ``precision={"measure": "t95_min", "half_width": 1.0, "max": 20000, "chunk": 100}`` (with
    ``replications="auto"``, or any count: it is then ignored) runs chunks of replications until
    the measure's 95% half-width is at most ``half_width`` (:mod:`swarmsearch.precision`); the
    result's ``provenance["precision"]`` gives the rule, the replications and the half-width reached.
    """
    if precision is not None:
        return _run_by_precision(scenario, precision, seed, threads, progress)
    replications = whole_number("replications", replications, 1)
    seed = whole_number("seed", seed, 0, MAX_SEED)
    threads = whole_number("threads", threads, 0)
    size = chunk_size(replications, threads) if chunk is None else whole_number("chunk", chunk, 1)

    scenario = as_scenario(scenario)
    resolved = scenario.resolved()  # validates: ScenarioError lists every problem
    model = models.of(resolved)
    label = resolved.name or model.label
    from .provenance import now, scenario_hash

    maps = None
    if coverage is not None or coverage_times is not None or threat_density is not None:
        maps = coverage_request(model, resolved, coverage, coverage_times, threat_density)
    if out is not None and folder_swap.holds_files(out):
        raise folder_swap.FolderInUseError(f"run(out={os.fspath(out)!r}): the folder already holds files; a "
                                           "streamed run writes into a new or empty folder")
    started_at = now()
    started = time.perf_counter()
    with progress_bar(replications, label, progress) as advance:
        if out is None:
            chunks = run_replications(scenario, seed, 0, replications, threads, size, advance, maps)
            result = model.result(resolved, seed, replications, time.perf_counter() - started, chunks)
            if maps is not None:
                from .coverage import Coverage

                result.coverage_maps = Coverage.from_chunks(chunks, replications)
        else:
            result = _run_stored(model, scenario, resolved, seed, replications, threads, size, advance, Path(out),
                                 started, maps)
    if maps is not None:
        result.threat_density = threat_density
    # for run.json: a result's scenario is the resolved one
    result.provenance.update(started=started_at, threads=threads, chunk=size,
                             scenario_hash=scenario_hash(resolved, resolved=True))
    return _with_frame(result, scenario)


def _with_frame(result: Result, scenario: Scenario) -> Result:
    """``result`` with its lane's frame on the ground recorded (a GeoJSON lane: its results in
    lon/lat too, :mod:`swarmsearch.geo_out`)."""
    frame = area.frame_of(scenario)
    if frame is not None:
        result.provenance["lane_frame"] = frame.to_dict()
    return result


def _run_by_precision(scenario: ScenarioLike, precision: Mapping[str, Any], seed: int, threads: int,
                      progress: bool) -> Result:
    """:func:`run` with ``precision``: whole chunks until the rule is met (held in memory)."""
    from .precision import as_precision, half_width, measure_values, next_chunk, satisfied
    from .provenance import now, scenario_hash

    seed = whole_number("seed", seed, 0, MAX_SEED)
    threads = whole_number("threads", threads, 0)
    resolved = as_scenario(scenario).resolved()
    model = models.of(resolved)
    try:
        rule = as_precision(precision, (*model.result_class.MEASURES, "t95_min"))
    except ValueError as err:
        raise RunArgumentError(str(err)) from err
    duration_min = float(resolved.get("mission.duration_s")) / 60.0
    started_at, started = now(), time.perf_counter()
    chunks: list[dict[str, Any]] = []
    parts: list[np.ndarray] = []
    done = 0
    with progress_bar(rule.max, resolved.name or model.label, progress) as advance:
        while not satisfied(rule, np.concatenate(parts) if parts else np.zeros(0)):
            first, count = next_chunk(rule, done)
            chunk = run_replications(resolved, seed, first, count, threads)[0]
            chunks.append(chunk)
            parts.append(measure_values(model.chunk_tables(0, chunk)["replications"].to_pandas(), rule.measure,
                                        duration_min))
            done += count
            advance(count)
    result = model.result(resolved, seed, done, time.perf_counter() - started, chunks)
    reached = half_width(np.concatenate(parts))
    result.provenance.update(started=started_at, threads=threads, chunk=rule.chunk,
                             scenario_hash=scenario_hash(resolved, resolved=True),
                             precision={**rule.as_dict(), "replications": done, "half_width_reached": reached})
    return _with_frame(result, as_scenario(scenario))
