"""Sweeps in Python: a parameter matrix over a scenario, run in memory, as tidy tables.

``ss.sweep(scenario, {"fleet.vehicles": [10, 25, 50], "search.tbhc_s": [5, 9]}, replications=200)``
runs every cell of the product of the axes (the first axis varies slowest) with the same seed
and the same per-(seed, replication) random streams as ``swarmsearch study`` and ``ss.run``: a
sweep's cell is exactly ``ss.run`` of that cell's scenario, and a sweep is exactly the study of
the same scenario, axes, replications and seed (a study file is not needed, nor a folder).

A :class:`Sweep` (also what ``ss.open_study(DIR)`` gives for a study folder) has
``.table`` (one row per replication, an axis column per key), ``.cells`` (per-cell statistics
with 95% CIs), ``.clearance()``, ``.plot(measure, x=, hue=)``, ``.to_xarray()``,
``.result(cell)``, ``.save(DIR)`` (a study folder: ``swarmsearch report DIR`` reads it) and
``Sweep.load(DIR)``. Its ``.data`` is the underlying :class:`~swarmsearch.study.StudyData`.
"""

from __future__ import annotations

import numbers
import os
import time
from collections.abc import Mapping
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    import pyarrow as pa
    from matplotlib.axes import Axes

    from .result import Result
    from .study.data import StudyData

__all__ = ["sweep", "Sweep", "open_study", "XarrayMissingError"]


class XarrayMissingError(ImportError):
    """``Sweep.to_xarray()`` without xarray installed."""


def _plain(value: Any) -> Any:
    """NumPy scalars and arrays as plain Python values (a scenario is JSON: ``np.int64`` is not)."""
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        return value.tolist()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _axes_table(axes: Any) -> dict[str, Any]:
    """``axes`` as a study's ``[axes]`` table: each value a list (from a list, tuple, range or
    array) or ``{start, stop, step}``; anything else a ValueError naming the key."""
    from .study.errors import StudyError

    if not isinstance(axes, Mapping):
        raise StudyError([f"axes = {axes!r}: expected a dict of dotted setting paths to lists of values, "
                          "e.g. {'fleet.vehicles': [10, 25, 50]}"], head="invalid sweep:")
    out: dict[str, Any] = {}
    problems = []
    for key, values in axes.items():
        if not isinstance(key, str):
            problems.append(f"axes key {key!r}: expected a dotted setting path such as 'fleet.vehicles'")
        elif isinstance(values, Mapping):
            out[key] = dict(values)  # {start, stop, step}, or a nested table of axes
        elif isinstance(values, (list, tuple, range)) or (hasattr(values, "tolist") and getattr(values, "ndim", 0) == 1):
            out[key] = [_plain(v) for v in (values.tolist() if hasattr(values, "tolist") else values)]
        else:
            problems.append(f"axis {key}: expected a list of values (or {{start, stop, step}}), not {values!r}")
    if problems:
        raise StudyError(problems, head=f"invalid sweep ({len(problems)} problem{'s' if len(problems) > 1 else ''}):")
    return out


def sweep(scenario: Any, axes: Mapping[str, Any], replications: int | str = 1000, seed: int = 1, threads: int = 0,
          dask: Any = None, chunk: int | None = None, progress: bool = True, name: str | None = None,
          sample: Mapping[str, Any] | None = None, precision: Mapping[str, Any] | None = None) -> Sweep:
    """Run every cell of ``axes`` (dotted setting paths to lists of values; their product is swept)
    over ``scenario`` (a Scenario, a bundled name, a path or a dict), ``replications`` per cell, in
    memory, with a progress bar over the cells (``progress=False`` for none).

    ``dask`` is None (local: the engine on ``threads`` cores, 0 = all), a ``distributed.Client``,
    ``"local:N"`` or a scheduler address; ``chunk`` the replications per engine call (by default a
    study's). An invalid scenario raises ScenarioError; a bad axis, count or seed a StudyError
    (a ValueError) listing every problem, each naming its key.

    ``sample={"method": "lhs", "points": 20}`` samples the axes, each given as ``{"low": .., "high": ..}``
    (a study's ``[sample]``: :mod:`swarmsearch.study.design`); ``replications="auto"`` with
    ``precision={"measure": "t95_min", "half_width": 1.0, ...}`` adds replications to each cell
    until the measure's 95% half-width is reached (:mod:`swarmsearch.precision`).
    """
    from .scenario import as_scenario
    from .study.errors import StudyError
    from .study.spec import Study

    base = as_scenario(scenario)
    base.validate()
    label = name or base.name or "sweep"
    table = {"name": label, "replications": replications, "seed": seed, "axes": _axes_table(axes)}
    table.update({key: dict(value) for key, value in (("sample", sample), ("precision", precision))
                  if value is not None})
    study = Study(table, base.base_dir, base=base)
    problems = study.check()
    if problems:
        raise StudyError(problems, head=f"invalid sweep ({len(problems)} problem{'s' if len(problems) > 1 else ''}):")
    if chunk is not None and study.precision is not None:
        raise StudyError(["chunk: a sweep by precision adds precision['chunk'] replications at a time"],
                         head="invalid sweep:")
    for what, value in (("threads", threads), ("chunk", chunk)):
        low = 0 if what == "threads" else 1
        if (value is not None or what == "threads") and (
                isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < low):
            raise StudyError([f"{what} = {value!r}: expected a whole number >= {low}"], head="invalid sweep:")
    if study.precision is not None:
        from .study.rounds import run_by_precision

        return Sweep(_memory_data(*run_by_precision(study, threads, dask, progress)))
    return Sweep(_run_in_memory(study, threads, dask, chunk, progress))


def _run_in_memory(study: Any, threads: int, dask: Any, chunk: int | None, progress: bool) -> StudyData:
    """Every chunk of ``study`` run (locally or on Dask) into the tables a study folder would hold."""
    from .simulate import progress_bar, run_replications, scenario_problem
    from . import provenance
    from .study.run import chunk_task, dask_client, default_chunk, import_distributed, plan_chunks, study_manifest

    cells, model, seed = study.cells, study.model, study.seed
    size = chunk or default_chunk(study.replications, threads if dask is None else 1)
    todo = plan_chunks(study, [], size)
    left = {c.index: sum(1 for cell, _, _ in todo if cell == c.index) for c in cells}
    tables: dict[tuple[int, int, int], dict[str, pa.Table]] = {}
    started, clock = provenance.now("seconds"), time.perf_counter()
    with progress_bar(len(cells), study.name, progress, "cells") as advance:
        if dask is None:
            for cell, first, count in todo:
                raw = run_replications(cells[cell].scenario, seed, first, count, threads)[0]
                tables[(cell, first, count)] = model.chunk_tables(cell, raw)
                left[cell] -= 1
                if not left[cell]:
                    advance(1)
        else:
            if isinstance(dask, str):
                import_distributed()
            with dask_client(dask) as client:
                distributed = import_distributed()
                texts = [(c.scenario.to_json(), str(c.scenario.base_dir)) for c in cells]
                futures = {client.submit(chunk_task, *texts[cell], seed, first, count, retries=2): (cell, first, count)
                           for cell, first, count in todo}
                try:
                    for fut in distributed.as_completed(list(futures)):
                        cell, first, count = futures.pop(fut)
                        try:
                            raw = fut.result()
                        except RuntimeError as err:  # a scenario the engine refused, as a ScenarioError
                            raise scenario_problem(err, f"cell {cell}") or err from None
                        tables[(cell, first, count)] = model.chunk_tables(cell, raw)
                        left[cell] -= 1
                        if not left[cell]:
                            advance(1)
                finally:
                    if futures:
                        client.cancel(list(futures))
    manifest = study_manifest(study, study.content(), study.hash)
    manifest["source"] = None
    manifest["runs"].append({"started": started, "mode": "local" if dask is None else "dask", "chunk": size,
                             "replications": study.replications, "chunks_before": 0, "chunks_planned": len(todo),
                             "chunks_computed": len(todo), "wall_s": round(time.perf_counter() - clock, 3),
                             "ended": provenance.now("seconds"), "complete": True, "sweep": True})
    return _memory_data(manifest, tables)


def _memory_data(manifest: dict[str, Any], tables: dict[tuple[int, int, int], dict[str, pa.Table]]) -> StudyData:
    """A :class:`StudyData` over chunk tables held in memory (the same reading code as a folder's)."""
    from .study.data import StudyData, check_manifest

    class MemoryData(StudyData):
        def __init__(self) -> None:
            self.store = None
            self.root = Path(f"<sweep {manifest['name']!r}, in memory>")
            check_manifest(self.root, manifest)
            self.manifest = manifest
            self.chunks = sorted(tables)
            self._cell_scenarios = {}
            self.chunk_tables = tables

        def _frame(self, table: str) -> pd.DataFrame | None:
            import pyarrow as pa

            parts = [tables[c][table] for c in self.chunks if table in tables[c]]
            # cells may differ in their optional columns (vehicles_failed where failures are on)
            return pa.concat_tables(parts, promote_options="default").to_pandas() if parts else None

    return MemoryData()


def _chunk_tables(data: StudyData):
    """(chunk, {table: pyarrow table}) of every whole chunk of ``data`` (in memory or in a folder)."""
    held = getattr(data, "chunk_tables", None)
    if held is not None:
        yield from ((c, held[c]) for c in data.chunks)
        return
    import pyarrow.parquet as pq

    from .study.store import TABLES, chunk_name

    for c in data.chunks:
        paths = {t: data.store.table_dir(t) / chunk_name(*c) for t in TABLES}
        yield c, {t: pq.read_table(p) for t, p in paths.items() if p.exists()}


_MEASURE_WORDS = {"t95_min": "time to 95% {found} (min)", "end_min": "mission end time (min)",
                  "identified": "threats identified", "cleared": "targets cleared",
                  "p_all_identified": "P(all threats identified)", "p_95_identified": "P(≥95% identified)",
                  "p_all_cleared": "P(all cleared)", "p_95_cleared": "P(≥95% cleared)"}


class Sweep:
    """Cells of a parameter matrix and their replications, as tidy tables (see the module's docstring).

    Built by :func:`sweep` (in memory), :meth:`load` or :func:`open_study` (a study folder); the
    same tables either way. ``.data`` is the :class:`~swarmsearch.study.StudyData` underneath.
    """

    def __init__(self, data: StudyData):
        self.data = data

    # -- what it is ---------------------------------------------------------------------------
    name = property(lambda self: self.data.name)
    seed = property(lambda self: self.data.seed)
    replications = property(lambda self: self.data.replications)
    kind = property(lambda self: self.data.kind)
    hash = property(lambda self: self.data.hash)
    complete = property(lambda self: self.data.complete)
    axis_paths = property(lambda self: self.data.axis_paths)

    @property
    def axes(self) -> dict[str, list[Any]]:
        """Each axis's dotted path and its values, in order."""
        return dict(self.data.axes)

    def result(self, cell: int) -> Result:
        """One cell as the Result (or LandResult) ``ss.run`` gives for its scenario."""
        return self.data.result(cell)

    def cell_scenario(self, cell: int):
        """One cell's resolved scenario."""
        return self.data.cell_scenario(cell)

    # -- tables -------------------------------------------------------------------------------
    def _with_axes(self, frame: pd.DataFrame) -> pd.DataFrame:
        paths = self.axis_paths
        merged = frame.merge(self.data.cells[["cell", *paths]], on="cell", how="left", sort=False)
        return merged[[*paths, *[c for c in merged.columns if c not in paths]]]

    @cached_property
    def table(self) -> pd.DataFrame:
        """One row per replication, sorted by (cell, replication): an axis column per key (named by
        its dotted path), then the study's replication columns (``end_min``, the found count,
        ``t95_min``: the first minute with 95% found, NaN if never...)."""
        return self._with_axes(self.data.replication_rows)

    @cached_property
    def cells(self) -> pd.DataFrame:
        """Per cell: axis values, replications (``n``) and each measure's mean with its 95% CI
        half-width (``mean_end_min``, ``ci95_end_min``, ``mean_t95_min``...), P(all), P(≥95%)."""
        return self.data.cell_stats()

    def clearance(self) -> pd.DataFrame:
        """Per (cell, minute), long form with the axis columns: replications, the mean found
        (``mean_identified`` / ``mean_cleared``) and its 95% band."""
        return self._with_axes(self.data.clearance())

    # -- pictures and cubes ---------------------------------------------------------------------
    def sensitivity(self, measure: str = "t95_min") -> pd.DataFrame:
        """Main effects of each axis on ``measure`` (a cells' measure: ``t95_min``, ``end_min``,
        ``identified``, ``p_all_identified``...) and, for numeric axes, standardised regression
        coefficients (:mod:`swarmsearch.study.sensitivity`); for a ``saltelli`` design also the
        first-order and total Sobol indices; one row per axis, largest effect first."""
        from .study.sensitivity import sensitivity

        design = self.data.design
        return sensitivity(self.cells, self.axis_paths, measure, sampled=design is not None, design=design)

    def plot_sensitivity(self, measure: str = "t95_min", ax: Axes | None = None) -> Axes:
        """The tornado plot of :meth:`sensitivity`: a bar per axis from its lowest to its highest main effect."""
        from .plots.tornado import tornado

        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(figsize=(8, 1.5 + 0.6 * len(self.axis_paths)))
        found = "cleared" if self.data.done_column == "cleared" else "identified"
        return tornado(self.sensitivity(measure), ax, _MEASURE_WORDS.get(measure, measure).format(found=found),
                       f"{self.name}: main effects on {measure}")

    def plot(self, measure: str = "t95_min", x: str | None = None, hue: str | None = None,
             where: Mapping[str, Any] | None = None, ax: Axes | None = None) -> Axes:
        """A measure of :attr:`cells` (``t95_min``, ``end_min``, ``identified``, ``p_all_identified``...)
        against the axis ``x`` (default: the first), one line per value of ``hue`` (default: the
        other axis, with two), with 95% error bars (a proportion's: Wilson). Axes that are neither
        must be fixed by ``where={path: value}``."""
        return _measure_plot(self, measure, x, hue, where, ax)

    def to_xarray(self):
        """A cell × minute ``xarray.Dataset`` of the clearance (mean found, its 95% band, ``n``), the
        axis values as coordinates along ``cell`` and each cell's measures as variables; needs
        xarray (``pip install 'swarmsearch[xarray]'``). ``ds.set_index(cell=[...axes]).unstack('cell')``
        gives one dimension per axis."""
        try:
            import xarray as xr
        except ImportError as err:
            raise XarrayMissingError(
                f"Sweep.to_xarray() needs xarray ({err}); install it with `pip install 'swarmsearch[xarray]'` "
                "(or `pip install xarray`)") from err
        cells = self.cells
        index = cells["cell"].to_numpy()
        curve = self.data.clearance()
        minutes = sorted(int(m) for m in curve["minute"].unique())
        found = f"mean_{self.data.done_column}"
        variables: dict[str, Any] = {}
        for column in (found, "ci95_low", "ci95_high", "n"):
            cube = curve.pivot(index="cell", columns="minute", values=column).reindex(index=index, columns=minutes)
            variables[column] = (("cell", "minute"), cube.to_numpy())
        for column in cells.columns:
            if column.startswith(("mean_", "ci95_", "p_")) and column not in variables:
                variables[column] = (("cell",), cells[column].to_numpy())
        coords = {"cell": index, "minute": minutes, "label": ("cell", cells["label"].to_numpy())}
        coords.update({path: ("cell", cells[path].to_numpy()) for path in self.axis_paths})
        return xr.Dataset(variables, coords=coords, attrs={"name": self.name, "seed": self.seed,
                                                           "replications": self.replications, "hash": self.hash})

    # -- files --------------------------------------------------------------------------------
    def save(self, out_dir: str | os.PathLike[str], overwrite: bool = False) -> Path:
        """Write the sweep as a study folder (manifest, scenario.toml, data/, cells.parquet): what
        ``swarmsearch study`` writes for the same study; ``Sweep.load``, ``ss.open_study`` and
        ``swarmsearch report`` read it. A folder holding a study is refused unless ``overwrite``."""
        import copy

        from .scenario import Scenario
        from .study.store import StudyStore, StudyStoreError

        store = StudyStore(out_dir)
        with store.lock():
            if (store.read_manifest() is not None or store.has_data()) and not overwrite:
                raise StudyStoreError(f"{store.root} already holds a study; pass overwrite=True to replace it, "
                                      "or choose another folder")
            store.reset()
            manifest = copy.deepcopy(self.data.manifest)
            store.write_manifest(manifest)
            store.write_text("scenario.toml", Scenario(manifest["content"]["scenario"]).to_toml())
            for (cell, first, count), tables in _chunk_tables(self.data):
                store.write_tables(cell, first, count, tables)
            if self.complete:
                store.write_cells(self.cells)
        return store.root

    @classmethod
    def load(cls, folder: str | os.PathLike[str]) -> Sweep:
        """A saved sweep or any study folder (``swarmsearch study --out``), complete or not."""
        from .study.data import StudyData

        return cls(StudyData(folder))

    def __repr__(self) -> str:
        axes = " x ".join(f"{p}[{len(v)}]" for p, v in self.data.axes) or "no axes"
        design = self.data.design
        if design is not None:
            axes = f"{design['method']} points over {' x '.join(self.axis_paths)}"
        rule = self.data.precision
        reps = f"replications by precision ({rule.measure} ± {rule.half_width:g})" if rule else \
            f"{self.replications} replications per cell"
        return (f"<Sweep {self.name!r}: {axes} = {len(self.data.params)} cells, {reps}, "
                f"seed {self.seed}{'' if self.complete else ' (incomplete)'}>")


def _measure_plot(sw: Sweep, measure: str, x: str | None, hue: str | None, where: Mapping[str, Any] | None,
                  ax: Axes | None) -> Axes:
    """:meth:`Sweep.plot`."""
    import numpy as np

    from .stats import wilson_ci95
    from .labels import axis_label, describe

    paths = sw.axis_paths
    stats = sw.cells[sw.cells["n"] > 0]
    for key, value in (where or {}).items():
        if key not in paths:
            raise ValueError(f"plot: where={{{key!r}: ...}}: not an axis of this sweep ({', '.join(paths) or 'none'})")
        stats = stats[stats[key] == _plain(value)]
    x = x or (paths[0] if paths else None)
    if hue is None and len(paths) == 2:
        hue = paths[1] if x == paths[0] else paths[0]
    for key, what in ((x, "x"), (hue, "hue")):
        if key is not None and key not in paths:
            raise ValueError(f"plot: {what}={key!r} is not an axis of this sweep ({', '.join(paths) or 'none'})")
    if x is None:
        raise ValueError("plot: a sweep without axes has nothing to plot against")
    for other in (p for p in paths if p not in (x, hue)):
        if stats[other].nunique() > 1:
            raise ValueError(f"plot: the axis {other} has several values; fix one with where={{{other!r}: value}}")
    if f"mean_{measure}" in stats.columns:
        y = stats[f"mean_{measure}"].to_numpy(np.float64)
        err = np.vstack([stats[f"ci95_{measure}"].to_numpy(np.float64)] * 2)
        bars = "mean, 95% CI"
    elif measure.startswith("p_") and measure in stats.columns:
        y = stats[measure].to_numpy(np.float64)
        bounds = [wilson_ci95(int(round(p * n)), int(n)) for p, n in zip(y, stats["n"])]
        err = np.array([[p - lo for p, (lo, _) in zip(y, bounds)], [hi - p for p, (_, hi) in zip(y, bounds)]])
        bars = "proportion, Wilson 95% interval"
    else:
        known = sorted({c[5:] for c in stats.columns if c.startswith("mean_")} | {c for c in stats.columns
                                                                                if c.startswith("p_")})
        raise ValueError(f"plot: no measure {measure!r} in the cells (one of {', '.join(known)})")
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7, 4.5))
    stats = stats.assign(_y=y, _lo=err[0], _hi=err[1])
    groups = [(None, stats)] if hue is None else [(v, stats[stats[hue] == v]) for v in sw.axes[hue]]
    censored = False
    for k, (value, part) in enumerate(g for g in groups if len(g[1])):
        part = part.sort_values(x)
        label = None if hue is None else describe(hue, value)
        ax.errorbar(part[x].to_numpy(), part["_y"].to_numpy(), yerr=[part["_lo"].to_numpy(), part["_hi"].to_numpy()],
                    marker="o", capsize=3,
                    color=f"C{k}", label=label)
        if measure == "t95_min" and "t95_censored_frac" in part.columns:  # a lower bound where some never got there
            cut = part[part["t95_censored_frac"].fillna(0) > 0]
            if len(cut):
                ax.plot(cut[x].to_numpy(), cut["_y"].to_numpy(), linestyle="none", marker="o", markersize=9,
                        markerfacecolor="white", markeredgecolor=f"C{k}", gid="swarmsearch-censored",
                        label="≥: censored (some replications never reach 95%; counted at the mission's end)"
                        if not censored else None)
                censored = True
    found = "cleared" if sw.data.done_column == "cleared" else "identified"
    ax.set_xlabel(axis_label(x))
    ax.set_ylabel(_MEASURE_WORDS.get(measure, measure).format(found=found))
    ax.set_title(f"{sw.name}: {sw.replications} replications per cell ({bars})")
    if hue is not None or censored:
        ax.legend(fontsize=8)
    return ax


def open_study(folder: str | os.PathLike[str]) -> Sweep:
    """A study folder (``swarmsearch study --out DIR``, or a saved sweep) as a :class:`Sweep`."""
    return Sweep.load(folder)
