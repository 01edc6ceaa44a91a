"""A sweep by precision run in memory (``ss.sweep(..., replications="auto")``): the rounds of
:mod:`swarmsearch.study.auto`, each chunk's tables kept (a study folder's run is :func:`run_study`)."""

from __future__ import annotations

import time
from contextlib import nullcontext
from typing import TYPE_CHECKING, Any

from .. import provenance
from ..simulate import progress_bar, run_replications, scenario_problem
from .auto import CellValues, plan_auto
from .run import chunk_task, dask_client, import_distributed, study_manifest

if TYPE_CHECKING:  # pragma: no cover
    import pyarrow as pa

    from .spec import Study


def run_by_precision(study: Study, threads: int, dask: Any, progress: bool
                     ) -> tuple[dict[str, Any], dict[tuple[int, int, int], dict[str, pa.Table]]]:
    """A sweep by precision in memory: rounds of one chunk per cell whose rule is not met
    (:func:`plan_auto`), locally or on Dask; the manifest and the chunks' tables."""

    cells, model, seed = study.cells, study.model, study.seed
    values = CellValues.of(study)
    tables: dict[tuple[int, int, int], dict[str, pa.Table]] = {}
    started, clock = provenance.now("seconds"), time.perf_counter()
    if isinstance(dask, str):
        import_distributed()
    with (nullcontext() if dask is None else dask_client(dask)) as client, \
            progress_bar(len(cells), study.name, progress, "cells") as advance:
        todo, met = plan_auto(study, [], values), 0
        while todo:
            if client is None:
                raws = [run_replications(cells[c].scenario, seed, f, n, threads)[0] for c, f, n in todo]
            else:
                try:
                    raws = client.gather([client.submit(chunk_task, cells[c].scenario.to_json(), str(cells[c].scenario.base_dir),
                                                        seed, f, n, retries=2) for c, f, n in todo])
                except RuntimeError as err:  # a scenario the engine refused, as a ScenarioError
                    raise scenario_problem(err, study.name) or err from None
            for (cell, first, count), raw in zip(todo, raws):
                tables[(cell, first, count)] = model.chunk_tables(cell, raw)
                values.add(cell, first, tables[(cell, first, count)]["replications"].to_pandas())
            todo = plan_auto(study, sorted(tables), values)
            advance(len(cells) - len({c for c, _, _ in todo}) - met)
            met = len(cells) - len({c for c, _, _ in todo})
    manifest = study_manifest(study, study.content(), study.hash)
    manifest["source"] = None
    manifest["runs"].append({"started": started, "mode": "local" if dask is None else "dask",
                             "chunk": study.precision.chunk, "replications": "auto", "chunks_before": 0,
                             "chunks_computed": len(tables), "wall_s": round(time.perf_counter() - clock, 3),
                             "ended": provenance.now("seconds"), "complete": True, "sweep": True})
    return manifest, tables
