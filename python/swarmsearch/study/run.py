"""Running a study: chunks of replications locally (rayon) or as Dask tasks, written atomically
to the study folder, resumed after any interruption. The study file itself (parsing, axes,
cells, hash) is in :mod:`swarmsearch.study.spec`; the command in :mod:`swarmsearch.cli.study`."""

from __future__ import annotations

import math
import os
import sys
import time
import uuid
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from .. import provenance
from .._native import core_version, run_chunk
from ..scenario import Scenario
from ..simulate import progress_bar, run_replications, scenario_problem
from .auto import CellValues, plan_auto
from .data import open_study
from .errors import ChunkFailedError, DaskMissingError, StudyError
from .spec import HASH_FORMAT, MAX_CHUNK, Study, load_study
from .store import StudyStore, missing_ranges, split_range


# -- running ----------------------------------------------------------------------------------
@dataclass
class RunSummary:
    """What :func:`run_study` did."""

    out: Path
    name: str
    cells: int
    replications: int
    chunks_total: int
    chunks_before: int
    chunks_computed: int
    wall_s: float
    mode: str
    workers: int
    complete: bool
    hash: str
    extra: dict[str, Any] = field(default_factory=dict)


def default_chunk(replications: int, threads: int = 0) -> int:
    """About ten chunks per cell, at most MAX_CHUNK replications, whole rounds of threads."""
    workers = threads or os.cpu_count() or 1
    size = max(1, math.ceil(replications / 10))
    if workers > 1 and size > workers:
        size = math.ceil(size / workers) * workers
    return max(1, min(size, MAX_CHUNK, replications))


def plan_chunks(study: Study, done: list[tuple[int, int, int]], chunk: int) -> list[tuple[int, int, int]]:
    """The (cell, first, count) chunks still to run, given the chunks already done."""
    per_cell: dict[int, list[tuple[int, int]]] = {}
    for cell, first, count in done:
        per_cell.setdefault(cell, []).append((first, count))
    todo = []
    assert study.replications is not None
    for cell in range(len(study.cells)):
        for start, stop in missing_ranges(per_cell.get(cell, []), study.replications):
            todo += [(cell, first, count) for first, count in split_range(start, stop, chunk)]
    return todo


def study_manifest(study: Study, content: dict[str, Any], digest: str) -> dict[str, Any]:
    """A new study folder's manifest: the study, its content and hash, its cells, the engine."""
    assert study.base is not None
    return {
        "format": HASH_FORMAT,
        "kind": "swarmsearch-study",
        "name": study.name,
        "description": study.description,
        "source": study.source,
        "hash": digest,
        "content": content,
        "base": study.base.to_dict(),
        "base_dir": str(study.base.base_dir),
        "scenario_kind": study.kind,
        "group_by": study.group_by,
        "range_band": study.range_band,
        "cells": [{"cell": c.index, "params": c.params, "label": c.label} for c in study.cells],
        "engine": core_version(),
        "created": provenance.now("seconds"),
        "runs": [],
    }


def _same_study(existing: dict[str, Any], study: Study, digest: str) -> bool:
    """Whether a folder's manifest is of this study, whatever the replication count: its hash is
    this study's (format 2), or, in a folder from before top-ups (format 1, whose hash had the
    count), this study's hash at the folder's count."""
    if existing.get("hash") == digest:
        return True
    if existing.get("format", 1) != 1:
        return False
    count = existing.get("content", {}).get("replications")
    return isinstance(count, int) and existing.get("hash") == study.legacy_hash(count)


def _prepare(store: StudyStore, study: Study, force: bool) -> tuple[dict[str, Any], bool]:
    """The manifest to use: the folder's (same study; a larger replication count tops it up), or a
    new one. Refuses a different study, or a smaller count, unless ``force`` (which starts again)."""
    content = study.content()
    digest = study.hash
    existing = store.read_manifest()
    same = existing is not None and _same_study(existing, study, digest)
    if existing is not None and not same and not force:
        was = existing.get("source") or existing.get("name") or "?"
        raise StudyError(
            [
                f"{store.root} holds the results of a different study (from {was}, created "
                f"{existing.get('created', '?')}, hash {str(existing.get('hash'))[:12]}); this study "
                f"hashes {digest[:12]}: its scenario, axes or seed changed.",
                "Use --force to discard the old results and start again, or choose another --out.",
            ],
            head="",
        )
    if existing is None and store.has_data() and not force:
        raise StudyError([f"{store.root} has study data but no manifest; use --force to start again"], head="")
    had = existing.get("content", {}).get("replications") if same and existing is not None else None
    assert study.replications is not None
    shrinks = study.precision is None and isinstance(had, int) and study.replications < had  # (by precision: grows)
    if same and shrinks and not force:
        raise StudyError(
            [
                f"{store.root} holds this study at {had} replications per cell; {study.replications} is fewer.",
                "A study folder only grows (a larger count computes just the new replications); use --force "
                "to discard the results and start again at the smaller count, or choose another --out.",
            ],
            head="",
        )
    if same and existing is not None:
        listed = existing.get("cells")
        if not isinstance(listed, list) or len(listed) != len(study.cells):
            raise StudyError(
                [f"{store.root}/manifest.json lists {len(listed) if isinstance(listed, list) else 'no'} cells but "
                 f"the study file makes {len(study.cells)}; the manifest is damaged: use --force to start again"],
                head="",
            )
    if same and existing is not None and not shrinks:
        if existing.get("engine") != core_version():
            print(
                f"swarmsearch: warning: {store.root} was started with engine {existing.get('engine')}, "
                f"this is {core_version()}; resuming anyway",
                file=sys.stderr,
            )
        if had != study.replications or existing.get("hash") != digest or \
                existing.get("content", {}).get("precision") != content.get("precision"):
            # a top-up (or a folder from before top-ups): cells.parquet goes first (it is rewritten when
            # the study is complete again), then the manifest takes the new count and hash
            try:
                (store.root / "cells.parquet").unlink()
            except FileNotFoundError:
                pass
            if had != study.replications:
                existing.setdefault("topups", []).append({"from": had, "to": study.replications, "at": provenance.now("seconds")})
            existing.update(format=HASH_FORMAT, hash=digest, content=content)
        # what is not part of the hash (titles, report grouping) follows the study file
        existing.update(name=study.name, description=study.description, source=study.source,
                        group_by=study.group_by, range_band=study.range_band)
        existing.setdefault("scenario_kind", study.kind)  # folders from before land studies
        for entry, cell in zip(existing.get("cells", []), study.cells):
            entry["label"] = cell.label
        store.write_manifest(existing)
        return existing, True
    store.reset()
    manifest = study_manifest(study, content, digest)
    store.write_manifest(manifest)
    assert study.base is not None
    store.write_text("scenario.toml", Scenario(content["scenario"]).to_toml())
    return manifest, False


def store_topups(store: StudyStore) -> list[dict[str, Any]]:
    """The top-ups a folder's manifest records (none for a new folder)."""
    try:
        manifest = store.read_manifest()
    except Exception:  # an unreadable manifest is _prepare's to report
        return []
    return list((manifest or {}).get("topups", []))


def chunk_task(scenario_json: str, base_dir: str, seed: int, first: int, count: int,
               coverage: tuple[float, list[int]] | None = None) -> dict[str, Any]:
    """One chunk on a Dask worker: the engine, single-threaded (with ``coverage``: its maps too)."""
    return run_chunk(scenario_json, base_dir, seed, first, count, 1, coverage)


def import_distributed():
    """The ``distributed`` module; DaskMissingError saying how to install it."""
    try:
        import dask  # noqa: F401
        import distributed
    except ImportError as err:
        raise DaskMissingError(
            f"--dask needs dask and distributed ({err}); install them with "
            "`pip install 'swarmsearch[dask]'` (or `pip install dask distributed`)"
        ) from err
    return distributed


@contextmanager
def dask_client(spec: Any) -> Iterator[Any]:
    """A ``distributed.Client`` for ``spec``: an existing Client (left open), ``local`` /
    ``local:N`` (a LocalCluster of N single-threaded worker processes) or a scheduler address."""
    if not isinstance(spec, str):
        yield spec
        return
    distributed = import_distributed()
    import logging

    if spec == "local" or spec.startswith("local:"):
        tail = spec.partition(":")[2]
        if tail and (not tail.isdigit() or int(tail) < 1):
            raise StudyError([f"--dask {spec}: expected local:N with N >= 1 workers"], head="")
        workers = int(tail) if tail else (os.cpu_count() or 1)
        cluster = distributed.LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
            silence_logs=logging.ERROR,
        )
        try:
            with distributed.Client(cluster) as client:
                yield client
        finally:
            cluster.close()
        return
    try:
        client = distributed.Client(spec, timeout="20s")
    except (OSError, TimeoutError, ValueError) as err:
        raise StudyError([f"--dask {spec}: cannot reach the Dask scheduler ({err})"], head="") from err
    try:
        yield client
    finally:
        client.close()


DASK_TIMEOUT_S = 600.0  # how long a study waits on a Dask scheduler with no worker (--dask-timeout)
_POLL_S = 1.0


def _worker_count(client: Any) -> int | None:
    try:
        return len(client.scheduler_info().get("workers", {}))
    except Exception:  # a scheduler that went away: the futures' own errors say so
        return None


def _finished(distributed: Any, client: Any, futures: dict[Any, Any], timeout: float, where: Any) -> Iterator[Any]:
    """The futures as they finish. While the scheduler has no worker, say so on stderr (once per
    spell) and, after ``timeout`` seconds of that, give up with a StudyError (exit 2); the chunks
    written so far stay."""
    finished = distributed.as_completed(list(futures))
    idle_since: float | None = None
    checked = time.monotonic()
    while not finished.is_empty():
        if finished.has_ready():
            idle_since = None
            yield from finished.next_batch(block=False)
            continue
        time.sleep(0.02)
        now = time.monotonic()
        if now - checked < _POLL_S:
            continue
        checked = now
        if _worker_count(client) == 0:
            if idle_since is None:
                idle_since = now
                print(f"swarmsearch: waiting for a Dask worker: the scheduler {where} has none; "
                      f"{finished.count()} chunk(s) to go (giving up after {timeout:g} s without a worker, "
                      "--dask-timeout)", file=sys.stderr, flush=True)
            elif now - idle_since >= timeout:
                raise StudyError(
                    [f"--dask {where}: no Dask worker for {timeout:g} s (--dask-timeout); {finished.count()} "
                     "chunk(s) were not computed. The chunks done so far are kept: run the same command again "
                     "(with workers) to resume."], head="")
        else:
            idle_since = None


def gather(distributed: Any, client: Any, futures: dict[Any, tuple[int, int, int]], timeout: float, where: Any,
           what: str, handle: Callable[[int, int, int, Any], None], advance: Callable[[int], None]) -> None:
    """Each chunk's result, as its future (keyed to its (cell, first, count)) finishes, to
    ``handle(cell, first, count, raw)``; a task's own error becomes a ChunkFailedError naming the
    chunk of ``what`` (e.g. "cell"), and the futures left are cancelled on any way out."""
    try:
        for fut in _finished(distributed, client, futures, timeout, where):
            cell, first, count = futures.pop(fut)
            try:
                raw = fut.result()
            except Exception as err:  # a task's own error, re-raised here by Dask (a scenario refused: its own)
                raise scenario_problem(err, f"{what} {cell}") or ChunkFailedError(
                    f"chunk {first}..{first + count - 1} of {what} {cell} failed on Dask: {type(err).__name__}: {err}") from err
            handle(cell, first, count, raw)
            fut.release()
            advance(1)
    finally:
        if futures:
            client.cancel(list(futures))


def run_study(
    study: Study | str | os.PathLike[str],
    out: str | os.PathLike[str],
    *,
    dask: Any = None,
    chunk: int | None = None,
    threads: int = 0,
    progress: bool = False,
    force: bool = False,
    on_chunk: Callable[[int, int, int], None] | None = None,
    dask_timeout: float = DASK_TIMEOUT_S,
) -> RunSummary:
    """Run (or resume) ``study`` into the folder ``out``; return what was done.

    ``dask`` is None (local: the engine on ``threads`` cores, 0 = all), a ``distributed.Client``,
    ``"local:N"`` or a scheduler address. ``chunk`` sets the replications per engine call.
    ``dask_timeout``: seconds to wait on a scheduler with no worker before giving up (StudyError).
    Only chunks that are not already in ``out`` are computed. A folder holding a different
    study is refused unless ``force`` (which discards it).
    """
    if not isinstance(study, Study):
        study = load_study(study)
    study.validate()
    assert study.replications is not None and study.seed is not None
    if chunk is not None and (isinstance(chunk, bool) or not isinstance(chunk, int) or chunk < 1):
        raise StudyError([f"--chunk = {chunk!r}: expected a whole number >= 1"], head="")
    if chunk is not None and study.precision is not None:
        raise StudyError(["--chunk: a study by precision (replications = \"auto\") adds [precision] chunk "
                          "replications at a time; set the chunk there"], head="")
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 0:
        raise StudyError([f"--threads = {threads!r}: expected a whole number >= 0"], head="")
    if isinstance(dask_timeout, bool) or not isinstance(dask_timeout, (int, float)) or not dask_timeout > 0 \
            or dask_timeout == float("inf"):
        raise StudyError([f"--dask-timeout = {dask_timeout!r}: expected a number of seconds > 0"], head="")
    if isinstance(dask, str):
        import_distributed()  # a missing dask is reported before the folder is touched
        tail = dask.partition(":")[2]
        if (dask == "local" or dask.startswith("local:")) and tail and (not tail.isdigit() or int(tail) < 1):
            raise StudyError([f"--dask {dask}: expected local:N with N >= 1 workers"], head="")
    store = StudyStore(out)
    started = time.perf_counter()
    with store.lock():
        topups = len(store_topups(store))
        manifest, resumed = _prepare(store, study, force)
        topped = manifest.get("topups", [])[topups:] if resumed else []
        done, broken = store.check_chunks()  # once: a folder of many chunks takes a while to check
        for problem in sorted(broken.values()):
            print(f"swarmsearch: warning: {store.root}: {problem}; that chunk is recomputed", file=sys.stderr)
        store.clean(broken)
        size = chunk or default_chunk(study.replications, threads if dask is None else 1)
        auto = CellValues.of(study) if study.precision is not None else None  # replications = "auto"
        if auto is not None:
            size = auto.precision.chunk
            if done:
                auto.add_frame(open_study(store.root).replication_rows)
        todo = plan_auto(study, done, auto) if auto is not None else plan_chunks(study, done, size)
        cells = study.cells
        model = study.model
        texts = [c.scenario.to_json() for c in cells]
        dirs = [str(c.scenario.base_dir) for c in cells]
        seed = study.seed
        maps = [study.coverage_request(c.scenario) for c in cells]  # [coverage]: per cell, else None

        def local_chunk(cell: int, first: int, count: int) -> dict[str, Any]:
            return run_replications(cells[cell].scenario, seed, first, count, threads, coverage=maps[cell])[0]

        def submit(client: Any, cell: int, first: int, count: int, key: str) -> Any:
            return client.submit(chunk_task, texts[cell], dirs[cell], seed, first, count, maps[cell], key=key,
                                 retries=2)
        run_log: dict[str, Any] = {
            "started": provenance.now("seconds"), "mode": "local" if dask is None else "dask", "chunk": size,
            "replications": study.replications,
            "chunks_before": len(done), "chunks_planned": len(todo), "chunks_computed": 0,
        }
        computed = 0
        written: list[tuple[int, int, int]] = []
        workers = 1
        label = study.name

        def write(cell: int, first: int, count: int, raw: dict[str, Any]) -> None:
            nonlocal computed
            store.write_chunk(cell, first, count, raw, model)
            if auto is not None:
                auto.add(cell, first, model.chunk_tables(cell, raw)["replications"].to_pandas())
            written.append((cell, first, count))
            computed += 1
            if on_chunk is not None:
                on_chunk(cell, first, count)

        try:
            # one bar: over the chunks (fixed replications: one round), or over the cells that met
            # the precision rule (by precision: rounds until every cell has)
            total, unit = (len(todo), "chunks") if auto is None else (len(cells), "cells")
            with progress_bar(total, label, progress, unit) as advance:
                each = advance if auto is None else (lambda n: None)
                met = 0

                def next_round() -> list[tuple[int, int, int]]:
                    nonlocal met
                    if auto is None:
                        return []
                    following = plan_auto(study, sorted(done + written), auto)
                    now = len(cells) - len({c for c, _, _ in following})
                    advance(now - met)
                    met = now
                    return following

                if dask is None:
                    workers = threads or os.cpu_count() or 1
                    while todo:
                        for cell, first, count in todo:
                            write(cell, first, count, local_chunk(cell, first, count))
                            each(1)
                        todo = next_round()
                else:
                    with dask_client(dask) as client:
                        distributed = import_distributed()
                        workers = len(client.scheduler_info().get("workers", {})) or 1
                        run_log["workers"] = workers
                        token = uuid.uuid4().hex[:8]
                        while todo:
                            futures = {}
                            for cell, first, count in todo:
                                key = f"swarmsearch-chunk-{token}-c{cell}-r{first}-n{count}"
                                futures[submit(client, cell, first, count, key)] = (cell, first, count)
                            gather(distributed, client, futures, dask_timeout, dask, "cell", write, each)
                            todo = next_round()
        finally:
            wall = time.perf_counter() - started
            run_log.update(chunks_computed=computed, wall_s=round(wall, 3), workers=workers, ended=provenance.now("seconds"))
            committed = sorted(done + written)  # the whole chunks found, and those written since
            complete = not (plan_auto(study, committed, auto) if auto is not None else plan_chunks(study, committed, size))
            run_log["complete"] = complete
            manifest.setdefault("runs", []).append(run_log)
            store.write_manifest(manifest)
        if complete:
            data = open_study(store.root)
            store.write_cells(data.cell_stats())
    return RunSummary(
        out=store.root, name=study.name, cells=len(cells), replications=study.replications,
        chunks_total=len(done) + computed + len(todo), chunks_before=len(done), chunks_computed=computed,
        wall_s=wall, mode=run_log["mode"], workers=workers, complete=complete, hash=manifest["hash"],
        extra={"resumed": resumed, "chunk": size, "topped_up_from": topped[0]["from"] if topped else None},
    )
