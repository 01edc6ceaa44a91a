"""A result's folder: what :meth:`Result.save <swarmsearch.Result.save>` writes and
:meth:`Result.load <swarmsearch.Result.load>` reads back.

The folder holds the per-replication tables (summary, curves; the lane's mapped curves and
obstacle rows; the land's target rows), the totals (the lane's per-target counts),
scenario.toml, run.json (:mod:`swarmsearch.provenance`), clearance.png and, for a run with
coverage maps, their tables and figure (:mod:`swarmsearch.coverage`). This module acts on a
result it is given: the result's class front it (``result.save(DIR)``, ``ss.Result.load(DIR)``),
and :func:`load` is handed the result class of each kind.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from . import coverage, folder_swap, geo_out, kinds
from . import saved_checks as checks
from .provenance import read_run_json, write_run_json
from .risk import LEFT

if TYPE_CHECKING:  # pragma: no cover
    from .result import Result


def save(result: Result, out_dir: str | Path, overwrite: bool = False) -> Path:
    """Write ``result``'s folder (see :meth:`swarmsearch.Result.save`); a result stored in
    ``out_dir`` already has its per-replication tables there: the rest is written. Any other
    result is written beside ``out_dir`` and swapped in whole once complete
    (:mod:`swarmsearch.folder_swap`); an ``out_dir`` holding files is refused unless ``overwrite``."""
    out = Path(out_dir)
    if result._folder is not None and result._folder == folder_swap.target(out):
        _write(result, out)
        return out
    with folder_swap.ReplacedFolder(out, overwrite) as folder:
        _write(result, folder.partial)
        folder.complete()
    return out


def _write(result: Result, out: Path) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    out.mkdir(parents=True, exist_ok=True)
    if result._folder != out.resolve():
        for name, frame in result._replication_tables().items():
            if name == "mapped" and not result.has_mapping():
                continue
            if name == "obstacles" and not len(frame):
                continue
            frame.to_parquet(out / f"{name}.parquet", index=False)
            if name in result.CSV_TABLES:
                frame.to_csv(out / f"{name}.csv", index=False)
    result._save_totals(out)
    (out / "scenario.toml").write_text(result.scenario.to_toml(), encoding="utf-8")
    figure = Figure(figsize=(7, 4.5), layout="constrained")
    FigureCanvasAgg(figure)
    result.plot_clearance(ax=figure.add_subplot())
    figure.savefig(out / "clearance.png", dpi=120)
    if result.has_risk():  # [risk]: the transit risk by minute
        figure = Figure(figsize=(7, 4.5), layout="constrained")
        FigureCanvasAgg(figure)
        result.plot_risk(ax=figure.add_subplot())
        figure.savefig(out / "risk.png", dpi=120)
    if result.coverage_maps is not None:  # coverage.parquet, swept.parquet, coverage.png
        coverage.save(result, out)
    geo_out.save(result, out)  # a GeoJSON lane's targets, obstacles and coverage in lon/lat
    result.provenance = write_run_json(result, out)


def load(folder: str | Path, classes: Mapping[str, type[Result]]) -> Result:
    """The result saved in ``folder``, as ``classes[kind]`` of its scenario's kind (a scenario of
    a kind without a class: its ScenarioError, listing every problem). Every table is checked
    against run.json first (:mod:`swarmsearch.saved_checks`): RunFolderError naming the file."""
    folder = Path(folder)
    record = read_run_json(folder)
    scenario = checks.read_scenario(folder, record)
    kind = kinds.kind_of(scenario)
    if kind not in classes:
        scenario.validate()
    result_class = classes[kind]
    found, width = result_class.FOUND, record["minutes"] + 1
    summary = checks.read_table(folder / "summary.parquet", (*checks.SUMMARY_COLUMNS, found, f"all_{found}"))
    checks.check_summary(folder / "summary.parquet", summary, record)
    reps = summary["replication"].to_numpy()
    risk = scenario.get("risk", None) is not None  # [risk]: the corridor's threats left, beside the curves
    curves = checks.read_table(folder / "curves.parquet", (found, LEFT) if risk else (found,))
    checks.check_curves(folder / "curves.parquet", curves, reps, width)
    targets = checks.read_table(folder / "targets.parquet")
    checks.check_targets(folder / "targets.parquet", targets, record, kinds.lookup(kind).targets_per_replication)
    tables = {}
    if (folder / "mapped.parquet").exists():
        tables["mapped"] = checks.read_table(folder / "mapped.parquet", ("mapped",))
        checks.check_curves(folder / "mapped.parquet", tables["mapped"], reps, width)
    if (folder / "obstacles.parquet").exists():
        tables["obstacles"] = checks.read_table(folder / "obstacles.parquet")
        checks.check_obstacles(folder / "obstacles.parquet", tables["obstacles"], summary)
    parts = {
        "summary": {k: summary[k].to_numpy() for k in summary.columns if k != "end_min"},
        "curves": curves[found].to_numpy().reshape(len(summary), -1),
        **({"corridor": curves[LEFT].to_numpy().reshape(len(summary), -1)} if risk else {}),
        "targets": targets,
        **tables,
    }
    result = result_class._loaded(scenario, record, parts, folder)
    result.provenance = record
    if (folder / "coverage.parquet").exists():
        coverage.load(result, folder, record)
    return result
