"""Running an atlas: at every grid point, successive halving over the candidate settings
(:class:`swarmsearch.study.optimize.Halving`, the optimiser's own), with common random numbers
(every candidate runs replications 0, 1, 2... of the same seed).

The grid points run in lockstep: each round, the replications every point's surviving
candidates still lack are computed together (locally, or as Dask tasks like a study's chunks),
written to the atlas folder as study chunks (:class:`swarmsearch.study.store.StudyStore`), then
every point ranks its candidates. A stopped atlas is resumed by running it again: the chunks
in the folder are read back and only the missing replications are computed; since a round's
ranking depends only on replications 0 .. count - 1, the resumed atlas is the same.
"""

from __future__ import annotations

import os
import sys
import time
import uuid
from collections.abc import Callable
from contextlib import nullcontext
from typing import Any

import numpy as np
import pyarrow.parquet as pq

from .. import provenance
from .. import risk as transit
from .._native import core_version
from ..simulate import progress_bar, run_replications
from ..stats import mean_ci95, time_to_goal, wilson_ci95
from ..study.optimize import Halving, goal_times
from ..study.run import DASK_TIMEOUT_S, chunk_task, dask_client, gather, import_distributed
from ..study.spec import MAX_CHUNK
from ..study.store import StudyStore, chunk_name, missing_ranges, split_range
from .report import write_outputs
from .spec import CONFIRM_REPLICATIONS, Atlas, AtlasError, load_atlas
from .summary import AtlasSummary, PointResult

__all__ = ["run_atlas", "AtlasSummary", "PointResult", "MANIFEST_KIND"]

MANIFEST_KIND = "swarmsearch-atlas"
OUTPUTS = ("atlas.parquet", "atlas.html")


class _Values:
    """Per cell, the chunks of (time to 95%, reached) known so far, by first replication."""

    def __init__(self) -> None:
        self.chunks: dict[int, dict[int, tuple[np.ndarray, np.ndarray]]] = {}
        self.risk: dict[int, dict[int, np.ndarray]] = {}  # objective t_risk: per replication and minute

    def put(self, cell: int, first: int, t95: np.ndarray, reached: np.ndarray, risk: np.ndarray | None = None) -> None:
        self.chunks.setdefault(cell, {})[first] = (t95, reached)
        if risk is not None:
            self.risk.setdefault(cell, {})[first] = risk

    def get_risk(self, cell: int, count: int) -> np.ndarray:
        """The transit risk of replications 0 .. count - 1 of one cell (objective t_risk)."""
        self.get(cell, count)  # (the same checks that they are all there)
        return np.concatenate([v for _, v in sorted(self.risk[cell].items())], axis=0)[:count]

    def spans(self, cell: int) -> list[tuple[int, int]]:
        return [(first, len(v[0])) for first, v in self.chunks.get(cell, {}).items()]

    def get(self, cell: int, count: int) -> tuple[np.ndarray, np.ndarray]:
        """Replications 0 .. count - 1 of one cell."""
        parts, have = [], 0
        for first, values in sorted(self.chunks[cell].items()):
            if have >= count:
                break
            assert first == have, f"cell {cell}: replications {have}..{first - 1} missing"
            parts.append(values)
            have += len(values[0])
        assert have >= count, f"cell {cell}: replications {have}..{count - 1} missing"
        return (np.concatenate([v[0] for v in parts])[:count], np.concatenate([v[1] for v in parts])[:count])

    def load(self, store: StudyStore, chunks: list[tuple[int, int, int]], actuation=None) -> None:
        """The chunks already in the folder: t95_min (NaN: never) censored at the curves' last minute;
        with ``actuation(cell)`` (objective t_risk) the transit risk from the curves' corridor column."""
        censor: dict[int, int] = {}
        for cell, first, count in chunks:
            name = chunk_name(cell, first, count)
            if cell not in censor:
                censor[cell] = pq.read_metadata(store.table_dir("curves") / name).num_rows // count - 1
            table = pq.read_table(store.table_dir("replications") / name, columns=["t95_min"])
            minute = table.column("t95_min").to_numpy()
            risk = None
            if actuation is not None:
                left = pq.read_table(store.table_dir("curves") / name, columns=[transit.LEFT]).column(0).to_numpy()
                risk = transit.risk_rows({"corridor_curves": left.reshape(count, -1)}, actuation(cell))
            self.put(cell, first, time_to_goal(minute, censor[cell]), ~np.isnan(minute), risk)


def _prepare(store: StudyStore, atlas: Atlas, force: bool) -> tuple[dict[str, Any], bool]:
    """The folder's manifest (this atlas: resumed) or a new one; a different atlas or a study is
    refused unless ``force``, which starts again."""
    assert atlas.study is not None and atlas.study.base is not None
    existing = store.read_manifest()
    same = existing is not None and existing.get("kind") == MANIFEST_KIND and existing.get("hash") == atlas.hash
    if existing is not None and not same and not force:
        what = "a different atlas" if existing.get("kind") == MANIFEST_KIND else "a study"
        was = existing.get("source") or existing.get("name") or "?"
        raise AtlasError([
            f"{store.root} holds {what} (from {was}, hash {str(existing.get('hash'))[:12]}); this atlas hashes "
            f"{atlas.hash[:12]}: its scenario, grid, optimize keys or seed differ.",
            "Use --force to discard the old results and start again, or choose another --out."], head="")
    if existing is None and store.has_data() and not force:
        raise AtlasError([f"{store.root} has data but no manifest; use --force to start again"], head="")
    settings = {"objective": atlas.objective, "replications": atlas.replications, "first_round": atlas.first_round}
    if same and existing is not None:
        if existing.get("engine") != core_version():
            print(f"swarmsearch: warning: {store.root} was started with engine {existing.get('engine')}, "
                  f"this is {core_version()}; resuming anyway", file=sys.stderr)
        existing.update(name=atlas.name, description=atlas.description, source=atlas.source, settings=settings)
        store.write_manifest(existing)
        return existing, True
    store.reset()
    for name in OUTPUTS:
        try:
            (store.root / name).unlink()
        except FileNotFoundError:
            pass
    content = atlas.study.content()
    manifest = {
        "format": 1, "kind": MANIFEST_KIND, "name": atlas.name, "description": atlas.description,
        "source": atlas.source, "hash": atlas.hash, "content": content, "settings": settings,
        "grid": [[p, list(v)] for p, v in atlas.grid], "optimize": [[p, list(v)] for p, v in atlas.optimize],
        "cells": len(atlas.points) * len(atlas.candidates), "engine": core_version(), "created": provenance.now("seconds"), "runs": [],
    }
    store.write_manifest(manifest)
    store.write_text("scenario.toml", atlas.study.base.resolved().to_toml())
    return manifest, False


def _score(objective: str, t95: np.ndarray, reached: np.ndarray) -> float:
    return float(reached.mean()) if objective == "p95" else float(t95.mean())


def _risk_scores(atlas: Atlas, values: _Values, point: int, candidates: list[int], count: int,
                 goals: dict[int, float]) -> dict[int, tuple[float, float]]:
    """Objective t_risk: each candidate's (t_risk, mean risk over the minutes) on ``count`` replications."""
    out = {}
    for c in candidates:
        cell = atlas.cell(point, c)
        rows = values.get_risk(cell, count)
        out[c] = transit.score(rows, goals[cell], rows.shape[1] - 1)
    return out


def _point_result(atlas: Atlas, values: _Values, point: int, halving: Halving,
                  goals: dict[int, float] | None = None) -> PointResult:
    candidates = atlas.candidates
    count = halving.rounds[-1]["replications"]
    best, runner = halving.ranked[0], (halving.ranked[1] if len(halving.ranked) > 1 else None)
    t95, reached = values.get(atlas.cell(point, best), count)
    mean, ci = mean_ci95(t95)
    p = float(reached.mean())
    if atlas.objective == "p95":
        value = p
        low, high = wilson_ci95(int(reached.sum()), count)
    elif atlas.objective == "t_risk":
        assert goals is not None
        cell = atlas.cell(point, best)
        rows = values.get_risk(cell, count)
        band = transit.band_of(rows, goals[cell], rows.shape[1] - 1)
        value, low, high = float(band["minute"]), float(band["low"]), float(band["high"])
    else:
        value, low, high = mean, mean - ci, mean + ci
    runner_value = gap = gap_ci = None
    if runner is not None and atlas.objective == "t_risk":
        assert goals is not None
        cell, r_cell = atlas.cell(point, best), atlas.cell(point, runner)
        rows, r_rows = values.get_risk(cell, count), values.get_risk(r_cell, count)
        runner_value = transit.score(r_rows, goals[r_cell], r_rows.shape[1] - 1)[0]
        gap, gap_ci = transit.paired_gap(rows, r_rows, goals[cell], rows.shape[1] - 1)
    elif runner is not None:
        r_t95, r_reached = values.get(atlas.cell(point, runner), count)
        runner_value = _score(atlas.objective, r_t95, r_reached)
        # how much worse the runner-up is, paired over the same replications (common random numbers)
        paired = reached.astype(np.float64) - r_reached if atlas.objective == "p95" else r_t95 - t95
        gap, gap_ci = mean_ci95(paired)
    rounds = [{"replications": r["replications"], "candidates": [candidates[c] for c in r["candidates"]],
               "scores": [r["means"][c] for c in r["candidates"]]} for r in halving.rounds]
    return PointResult(
        point=point, params=atlas.points[point].params, best=candidates[best], value=value, ci_low=low,
        ci_high=high, mean_t95_min=mean, t95_ci95_min=ci, p95=p, replications=count,
        runner_up=candidates[runner] if runner is not None else None, runner_up_value=runner_value,
        gap=gap, gap_ci95=gap_ci, rounds=rounds,
    )


def run_atlas(
    atlas: Atlas | str | os.PathLike[str],
    out: str | os.PathLike[str],
    *,
    dask: Any = None,
    threads: int = 0,
    yes: bool = False,
    force: bool = False,
    progress: bool = False,
    on_chunk: Callable[[int, int, int], None] | None = None,
    dask_timeout: float = DASK_TIMEOUT_S,
    confirm: int = CONFIRM_REPLICATIONS,
) -> AtlasSummary:
    """Run (or resume) ``atlas`` into the folder ``out``, write ``atlas.parquet`` and
    ``atlas.html`` there, and return the atlas.

    ``dask`` is None (local: the engine on ``threads`` cores, 0 = all), a ``distributed.Client``,
    ``"local:N"`` or a scheduler address. An atlas of more than ``confirm`` replications is
    refused (AtlasError) unless ``yes``. A folder holding another atlas or a study is refused
    unless ``force``, which discards it.
    """
    if not isinstance(atlas, Atlas):
        atlas = load_atlas(atlas)
    atlas.validate()
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 0:
        raise AtlasError([f"--threads = {threads!r}: expected a whole number >= 0"], head="")
    planned = atlas.cost()
    if planned > confirm and not yes:
        per = planned // max(1, len(atlas.points))
        raise AtlasError([
            f"this atlas runs {planned:,} replications ({len(atlas.points)} grid points x {per:,}: "
            f"{len(atlas.candidates)} candidates by successive halving from {atlas.first_round} to "
            f"{atlas.replications} replications), more than {confirm:,}.",
            "Add --yes to run it, or make it smaller (fewer grid or optimize values, replications, first_round)."],
            head="")
    if isinstance(dask, str):
        import_distributed()  # a missing dask, or a bad local:N, is reported before the folder is touched
        tail = dask.partition(":")[2]
        if (dask == "local" or dask.startswith("local:")) and tail and (not tail.isdigit() or int(tail) < 1):
            raise AtlasError([f"--dask {dask}: expected local:N with N >= 1 workers"], head="")
    assert atlas.study is not None and atlas.seed is not None
    store = StudyStore(out)
    started = time.perf_counter()
    seed, model, cells = atlas.seed, atlas.study.model, atlas.study.cells
    with store.lock():
        manifest, resumed = _prepare(store, atlas, force)
        done, broken = store.check_chunks()
        for problem in sorted(broken.values()):
            print(f"swarmsearch: warning: {store.root}: {problem}; that chunk is recomputed", file=sys.stderr)
        store.clean(broken)
        values = _Values()
        specs = {i: transit.spec_of(c.scenario) for i, c in enumerate(cells)} if atlas.objective == "t_risk" else {}
        goals = {i: s[1] for i, s in specs.items()}
        values.load(store, done, (lambda cell: specs[cell][0]) if specs else None)
        size = min(atlas.first_round, MAX_CHUNK)
        run_log: dict[str, Any] = {"started": provenance.now("seconds"), "mode": "local" if dask is None else "dask",
                                   "chunks_before": len(done), "chunks_computed": 0, "replications_computed": 0}
        workers = threads or os.cpu_count() or 1
        computed = [0, 0]  # chunks, replications

        def accept(cell: int, first: int, count: int, raw: dict[str, Any]) -> None:
            store.write_chunk(cell, first, count, raw, model)
            values.put(cell, first, *goal_times(raw), transit.risk_rows(raw, specs[cell][0]) if specs else None)
            computed[0] += 1
            computed[1] += count
            if on_chunk is not None:
                on_chunk(cell, first, count)

        halvings = [Halving(list(range(len(atlas.candidates))), atlas.first_round, atlas.replications)
                    for _ in atlas.points]
        complete = False
        try:
            with (dask_client(dask) if dask is not None else nullcontext()) as client:
                if client is not None:
                    workers = len(client.scheduler_info().get("workers", {})) or 1
                while not all(h.done for h in halvings):
                    todo = []
                    for point, halving in enumerate(halvings):
                        for candidate in halving.candidates:
                            cell = atlas.cell(point, candidate)
                            for start, stop in missing_ranges(values.spans(cell), halving.count):
                                todo += [(cell, first, count) for first, count in split_range(start, stop, size)]
                    label = f"{atlas.name} round {len(halvings[0].rounds) + 1}"
                    with progress_bar(len(todo), label, progress, "chunks") as advance:
                        if client is None:
                            for cell, first, count in todo:
                                accept(cell, first, count, run_replications(cells[cell].scenario, seed, first, count,
                                                                            threads)[0])
                                advance(1)
                        else:
                            _on_dask(client, atlas, todo, accept, advance, dask_timeout, dask)
                    for point, halving in enumerate(halvings):
                        scores = {}
                        mean_t95 = {}
                        for candidate in halving.candidates:
                            t95, reached = values.get(atlas.cell(point, candidate), halving.count)
                            scores[candidate] = _score(atlas.objective, t95, reached)
                            mean_t95[candidate] = float(t95.mean())
                        if atlas.objective == "t_risk":
                            both = _risk_scores(atlas, values, point, halving.candidates, halving.count, goals)
                            halving.rank(lambda c: (*both[c], c), {c: both[c][0] for c in both})
                        elif atlas.objective == "p95":
                            halving.rank(lambda c: (-scores[c], mean_t95[c], c), scores)
                        else:
                            halving.rank(lambda c: (scores[c], c), scores)
            complete = True
        finally:
            wall = time.perf_counter() - started
            run_log.update(chunks_computed=computed[0], replications_computed=computed[1], wall_s=round(wall, 3),
                           workers=workers, ended=provenance.now("seconds"), complete=complete)
            manifest.setdefault("runs", []).append(run_log)
            store.write_manifest(manifest)
        results = [_point_result(atlas, values, point, h, goals) for point, h in enumerate(halvings)]
        summary = AtlasSummary(
            out=store.root, name=atlas.name, objective=atlas.objective, points=len(atlas.points),
            candidates=len(atlas.candidates), replications=atlas.replications, replications_planned=planned,
            replications_computed=computed[1], chunks_before=len(done), chunks_computed=computed[0],
            wall_s=time.perf_counter() - started, mode=run_log["mode"], workers=workers, results=results,
        )
        write_outputs(store.root, atlas, summary, manifest)
    return summary


def _on_dask(client: Any, atlas: Atlas, todo: list[tuple[int, int, int]], accept, advance, timeout: float,
             where: Any) -> None:
    """One round's chunks as Dask tasks (the engine single-threaded on the workers)."""
    assert atlas.study is not None
    distributed = import_distributed()
    cells = atlas.study.cells
    token = uuid.uuid4().hex[:8]
    futures = {}
    for cell, first, count in todo:
        scenario = cells[cell].scenario
        key = f"swarmsearch-atlas-{token}-c{cell}-r{first}-n{count}"
        fut = client.submit(chunk_task, scenario.to_json(), str(scenario.base_dir), atlas.seed, first, count,
                            key=key, retries=2)
        futures[fut] = (cell, first, count)
    gather(distributed, client, futures, timeout, where, "atlas cell", accept, advance)
