"""Reading a study folder back (see :mod:`swarmsearch.study.store` for its layout): the cells,
per-replication rows, curves and per-target tables, each cell as the result ``ss.run`` gives,
and the per-cell statistics of ``cells.parquet`` and the report."""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
import pyarrow as pa

from .. import models
from ..precision import Precision
from ..scenario import Scenario
from ..stats import Z95, clipped_band
from .design import design_cells
from .store import MANIFEST, StudyStore, StudyStoreError

if TYPE_CHECKING:  # pragma: no cover
    from ..models.base import Model
    from ..result import Result


def _read(files: list[Path]) -> pd.DataFrame | None:
    if not files:
        return None
    import pyarrow.dataset as ds

    try:
        # cells may differ in their optional columns (vehicles_failed where failures are on): the
        # union of the chunks' schemas, a column missing from a chunk read as nulls
        import pyarrow.parquet as pq

        schemas = {tuple(s.names): s for s in (pq.read_schema(f) for f in files)}
        schema = None if len(schemas) == 1 else pa.unify_schemas(list(schemas.values()))
        return ds.dataset([str(f) for f in files], schema=schema, format="parquet").to_table().to_pandas()
    except (OSError, pa.ArrowException) as err:  # a truncated or foreign file in data/
        folder = files[0].parent
        raise StudyStoreError(
            f"{folder}: cannot read the study's chunk files ({type(err).__name__}: {err}); the folder is "
            "damaged: remove the broken chunk files and run the same `swarmsearch study` command again (it "
            "recomputes them), or rerun with --force"
        ) from err


def _column_values(values: list[Any]) -> list[Any]:
    """Axis values as one Parquet-friendly column: scalars of one kind as they are, else JSON text."""
    kinds = {type(v) for v in values}
    if kinds <= {int} or kinds <= {float} or kinds <= {int, float} or kinds <= {str} or kinds <= {bool}:
        return list(values)
    return [json.dumps(v) for v in values]

def check_manifest(root: Path, manifest: Mapping[str, Any]) -> None:
    """Refuse a manifest that lacks what reading the folder needs (a clear error, not a KeyError)."""
    where = root / MANIFEST
    if manifest.get("kind") == "swarmsearch-atlas":  # (atlas.run.MANIFEST_KIND)
        raise StudyStoreError(f"{root}: an atlas folder, not a study: its report is {root / 'atlas.html'} "
                              "(`swarmsearch atlas` writes it again)")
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
    kind = models.manifest_kind(manifest)
    if kind not in models.KINDS:
        raise StudyStoreError(
            f"{where}: unknown scenario kind {kind!r} (this swarmsearch reads {', '.join(models.KINDS)})")


def _check_cells(root: Path, manifest: Mapping[str, Any], chunks: list[tuple[int, int, int]]) -> None:
    """Refuse a manifest whose cells disagree with its axes or with the chunk files in data/."""
    where = root / MANIFEST
    axes = manifest["content"]["axes"]
    try:
        expected = 1
        for _, values in axes:
            expected *= len(values)
        if isinstance(manifest["content"].get("design"), Mapping):  # a sampled design: one cell per point
            expected = design_cells(manifest["content"]["design"])
    except (TypeError, ValueError) as err:
        raise StudyStoreError(f"{where}: not a usable study manifest (malformed: content.axes)") from err
    cells = len(manifest["cells"])
    if cells != expected or [c.get("cell", i) for i, c in enumerate(manifest["cells"])] != list(range(cells)):
        raise StudyStoreError(
            f"{where}: the manifest lists {cells} cells but its axes make {expected}; the manifest is damaged "
            "(rerun the study with --force to start again)")
    beyond = sorted({c[0] for c in chunks if c[0] >= cells})
    if beyond:
        raise StudyStoreError(
            f"{where}: the manifest lists {cells} cells but data/ holds chunks of cell {beyond[0]}; the manifest "
            "is damaged (rerun the study with --force to start again)")
    replications = manifest["content"]["replications"]
    by_precision = isinstance(manifest["content"].get("precision"), Mapping)  # max may be below what is done
    over = [] if by_precision else [c for c in chunks if c[1] + c[2] > replications]
    if over:
        raise StudyStoreError(
            f"{where}: the manifest says {replications} replications per cell but data/ holds replications up to "
            f"{max(c[1] + c[2] for c in over) - 1}; the manifest is damaged (rerun the study with --force)")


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
        check_manifest(self.root, manifest)
        self.manifest = manifest
        self.chunks, broken = self.store.check_chunks()
        if broken:
            listed = "; ".join(problem for _, problem in sorted(broken.items())[:5])
            more = f" (and {len(broken) - 5} more)" if len(broken) > 5 else ""
            raise StudyStoreError(
                f"{self.root}: cannot read the study's chunk files: {len(broken)} chunk(s) are damaged: {listed}{more}; "
                "run the same "
                "`swarmsearch study STUDY --out DIR` command again to recompute them (or --force to start again)")
        _check_cells(self.root, manifest, self.store.marked())
        self._cell_scenarios: dict[int, Scenario] = {}

    def _frame(self, table: str) -> pd.DataFrame | None:
        """One of the dataset's tables (``replications``, ``curves``...): its whole chunks, read
        (None if there are none). An in-memory sweep (:mod:`swarmsearch.sweep`) has its own."""
        return _read(self.store.files(table, self.chunks))

    @property
    def kind(self) -> str:
        """The scenario kind of the study: ``"lane"`` or ``"land-puca"`` (land)."""
        return models.manifest_kind(self.manifest)

    @property
    def model(self) -> Model:
        """The adapter of the study's scenario kind (:mod:`swarmsearch.models`)."""
        return models.adapter(self.kind)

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
        """Each axis and its values (a sampled design's: the distinct values of its points, sorted)."""
        axes = self.manifest["content"]["axes"]
        if self.design is not None:
            return [(path, sorted(set(values))) for path, values in axes]
        return [(path, list(values)) for path, values in axes]

    @property
    def axis_paths(self) -> list[str]:
        return [path for path, _ in self.axes]

    @property
    def group_by(self) -> list[str]:
        return list(self.manifest.get("group_by", []))

    @property
    def range_band(self) -> bool:
        """Whether the report shades each group's range across its cells (``[report] range_band``)."""
        return bool(self.manifest.get("range_band", False))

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
        """Every cell has its replications (by precision: meets the rule, or has ``max``)."""
        if self.precision is not None:
            from .auto import cells_met

            durations = [float(self.cell_scenario(c).get("mission.duration_s")) / 60.0 for c in range(len(self.params))]
            return cells_met(self.precision, self.replication_rows, durations)
        return bool(np.all(self.done >= self.replications))

    @property
    def precision(self) -> Precision | None:
        """A study by precision (``replications = "auto"``): its rule, else None."""
        rule = self.manifest["content"].get("precision")
        return Precision(**rule) if isinstance(rule, Mapping) else None

    @property
    def design(self) -> dict[str, Any] | None:
        """A sampled design's method, points and ranges (``[sample]``), else None."""
        design = self.manifest["content"].get("design")
        return dict(design) if isinstance(design, Mapping) else None

    # -- tables -----------------------------------------------------------------------------
    @cached_property
    def replication_rows(self) -> pd.DataFrame:
        """One row per (cell, replication), sorted, with the engine's per-replication results."""
        frame = self._frame("replications")
        if frame is None:
            return pd.DataFrame(columns=self.model.empty_rows_columns())
        frame = frame.sort_values(["cell", "replication"], kind="stable")
        frame = frame.drop_duplicates(["cell", "replication"]).reset_index(drop=True)
        return frame

    @cached_property
    def curves(self) -> pd.DataFrame:
        """Long table (cell, replication, minute, identified), sorted."""
        frame = self._frame("curves")
        if frame is None:
            return pd.DataFrame(columns=["cell", "replication", "minute", self.done_column])
        frame = frame.sort_values(["cell", "replication", "minute"], kind="stable")
        return frame.drop_duplicates(["cell", "replication", "minute"]).reset_index(drop=True)

    @cached_property
    def obstacle_rows(self) -> pd.DataFrame:
        """Per (cell, replication, obstacle): true and estimated position and size, when mapped."""
        frame = self._frame("obstacles")
        if frame is None or frame.empty:
            return pd.DataFrame(columns=["cell", "replication", "obstacle"])
        frame = frame.sort_values(["cell", "replication", "obstacle"], kind="stable")
        return frame.drop_duplicates(["cell", "replication", "obstacle"]).reset_index(drop=True)

    @cached_property
    def coverage_rows(self) -> pd.DataFrame:
        """With ``[coverage]``: per (cell, chunk, map time, grid cell) the summed counts (empty otherwise)."""
        frame = self._frame("coverage")
        return pd.DataFrame(columns=["cell", "first", "count", "time_s", "x_m", "y_m", "swept"]) \
            if frame is None else frame

    @property
    def has_coverage(self) -> bool:
        """Whether the study records coverage maps (``[coverage]`` in its file)."""
        return isinstance(self.manifest["content"].get("coverage"), Mapping)

    def coverage_maps(self, cell: int, curves: pd.DataFrame | None = None) -> Any:
        """One cell's coverage maps (:class:`swarmsearch.coverage.Coverage`): the sums of its chunks."""
        from ..coverage import from_study

        if curves is None:
            curves = self.curves[self.curves["cell"] == cell]
        rows = self.coverage_rows[self.coverage_rows["cell"] == cell]
        n = curves["replication"].nunique()
        swept = curves["swept"].to_numpy(dtype=np.uint32).reshape(n, -1)
        return from_study(rows, float(self.manifest["content"]["coverage"]["cell_m"]), swept)

    @property
    def has_obstacles(self) -> bool:
        rows = self.replication_rows
        return "obstacles" in rows.columns and bool((rows["obstacles"] > 0).any())

    @property
    def done_column(self) -> str:
        """The curves' count column: ``cleared`` (land) or ``identified`` (lane)."""
        return self.model.found

    @cached_property
    def target_rows(self) -> pd.DataFrame:
        """Land: one row per (cell, replication, target): where it lay, when it was picked up and
        cleared (-1 = never), by which vehicle. Sorted."""
        if not self.model.targets_per_replication:
            raise StudyStoreError(f"{self.root}: target_rows is for land studies; a lane study has target_sums")
        frame = self._frame("targets")
        if frame is None:
            return pd.DataFrame(columns=["cell", "replication", "target", "x_m", "y_m", "picked_s", "cleared_s",
                                         "by_vehicle"])
        frame = frame.sort_values(["cell", "replication", "target"], kind="stable")
        return frame.drop_duplicates(["cell", "replication", "target"]).reset_index(drop=True)

    @cached_property
    def target_sums(self) -> pd.DataFrame:
        """Per (cell, target): position, kind and the summed counts over the cell's replications."""
        frame = self._frame("targets")
        if frame is None:
            return pd.DataFrame(columns=["cell", "target", "x_m", "y_m", "kind", "encounters", "to", "nto", "identified"])
        frame = frame.drop_duplicates(["cell", "first", "target"])
        keys = ["cell", "target", "x_m", "y_m", "kind"]
        sums = frame.groupby(keys, sort=True)[["encounters", "to", "nto", "identified", "count"]].sum()
        return sums.reset_index()

    def result(self, cell: int) -> Result:
        """The replications done of one cell as a :class:`~swarmsearch.Result` (as ``ss.run`` gives;
        a land study's is a :class:`~swarmsearch.LandResult`)."""
        rows = self.replication_rows[self.replication_rows["cell"] == cell]
        if rows.empty:
            raise StudyStoreError(f"{self.root}: cell {cell} has no replications yet")
        return self.model.cell_result(self, cell, rows)

    # -- statistics -------------------------------------------------------------------------
    def cell_stats(self) -> pd.DataFrame:
        """Per cell: axis values, replications done (``n``) and the model's measures, each mean with
        its 95% CI half-width. The lane: ``threats``, each of Result's measures, P(all threats
        identified), P(95% of threats identified within the mission) and the mean time to 95%
        identified (minutes; a replication that never gets there counts as the mission's last minute column).
        The land: ``targets``; ``end_min`` (time to clear all, or the mission end), ``cleared``,
        ``picked``, ``contacts``, ``pct_50`` (percent of the targets at the pile at minute 50, or the
        mission's last minute if shorter; ``pct_minute`` says which) and ``t95_min`` (time to 95%
        cleared, censored likewise); ``p_all_cleared`` and ``p_95_cleared``."""
        rows = self.replication_rows
        groups = {int(cell): frame for cell, frame in rows.groupby("cell")} if len(rows) else {}
        records = []
        for cell in range(len(self.params)):
            frame = groups.get(cell)
            has = frame is not None and len(frame) > 0
            record: dict[str, Any] = {"cell": cell, "n": len(frame) if has else 0}
            if has:
                self.model.cell_record(self, cell, frame, record)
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
        rows = self.replication_rows
        to_find = rows.groupby("cell")[self.model.total].max() if self.model.total in rows.columns else None
        return _band_by_cell_minute(curves, column, f"mean_{column}", to_find)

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
        return _band_by_cell_minute(merged, "pct", "mean_mapped_pct", 100.0)


def _band_by_cell_minute(frame: pd.DataFrame, column: str, mean_name: str, high: Any = None) -> pd.DataFrame:
    """Per (cell, minute) of a long table: replications (``n``), the mean of ``column`` (named
    ``mean_name``) and its 95% confidence band (sd 0 for a single replication), clipped to [0,
    ``high``] (one bound, or a Series by cell: the most there is to find; None: no upper bound)."""
    out = frame.groupby(["cell", "minute"], sort=True)[column].agg(["mean", "std", "count"]).reset_index()
    half = Z95 * out["std"].fillna(0.0).to_numpy() / np.sqrt(out["count"].to_numpy(np.float64))
    mean = out["mean"].to_numpy()
    if isinstance(high, pd.Series):
        high = out["cell"].map(high).to_numpy(np.float64)
    low, high = clipped_band(mean, half, 0.0, np.inf if high is None else high)
    return pd.DataFrame({
        "cell": out["cell"].to_numpy(), "minute": out["minute"].to_numpy(), "n": out["count"].to_numpy(),
        mean_name: mean, "ci95_low": low, "ci95_high": high,
    })


def open_study(root: str | os.PathLike[str]) -> StudyData:
    """Read a study folder written by ``swarmsearch study`` (complete or not)."""
    return StudyData(root)
