"""The results of a Monte Carlo run: per-replication summary, clearance curves, per-target counts.

:class:`Result` is the lane's result and what every model's result shares (the land's,
:class:`~swarmsearch.LandResult`, derives from it): the tables, the measures with their 95%
confidence half-widths, the clearance curve and its figure. ``save`` and ``load`` front
:mod:`swarmsearch.results_io`; the figures and the replay front :mod:`swarmsearch.plots` and
:mod:`swarmsearch.replay`, which are given the result and never import it.

Each kind's result class names its ``KIND``; :data:`RESULT_CLASSES` holds them (a subclass joins
on definition), so that ``Result.load`` builds the class of a saved folder's kind."""

from __future__ import annotations

from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from . import kinds, results_io
from .mapping import OBSTACLE_COLUMNS, SHAPE_COLUMNS, ObstacleMeasures, final_pct, mapping_json
from .risk import LEFT, RiskMeasures
from .scenario import Scenario
from .stats import band95, clipped_band, mean_ci95, minute_goal_reached, row_blocks, t95_stats
from .stored import StoredColumns, StoredMatrix

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

# Per-replication measures reported with a mean and a 95% confidence half-width.
MEASURES = (
    "end_min",
    "identified",
    "encounters",
    "classifications",
    "to_classifications",
    "nto_classifications",
    "false_alarms",
)

# Measures only some runs report, each when its summary column is there (docs/environment.md,
# docs/model.md): limited communication, failures, a current, clutter (its TO calls, which
# false_alarms counts too).
OPTIONAL_MEASURES = ("identified_onboard", "vehicles_failed", "swept_out", "clutter_false_alarms")

SAVED_FILES = ("summary.parquet", "curves.parquet", "targets.csv", "targets.parquet", "scenario.toml", "run.json",
               "clearance.png")


#: the result class of each kind (``Result.load``): Result and each subclass that names its KIND
RESULT_CLASSES: dict[str, type[Result]] = {}


class Result(ObstacleMeasures, RiskMeasures):
    """What ``swarmsearch.run`` returns.

    Attributes: ``scenario`` (the resolved Scenario), ``seed``, ``replications``,
    ``wall_s`` (seconds the engine ran), ``threats`` (threat targets in the lane) and
    ``minutes`` (the last minute column of the clearance curves); ``to_find`` is the count of
    objects to find (the lane's threats; a land field's targets).
    """

    #: the scenario kind whose result this class is
    KIND = kinds.LANE
    #: what the clearance curves count (the summary's and the curves' column)
    FOUND = "identified"
    #: what is found, in a figure's words
    NOUN = "threats"
    #: whether ``plot_clearance(theory=True)`` has random-search theory curves to draw
    THEORY = True
    #: per-replication measures reported with a mean and a 95% confidence half-width
    MEASURES = MEASURES
    #: the coverage maps of a run with ``coverage=CELL_M`` (:mod:`swarmsearch.coverage`), else None
    coverage_maps = None
    #: the threat density (per m²) of the residual map; None: the scenario's threats ÷ the lane's area
    threat_density = None

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "KIND" in vars(cls):
            RESULT_CLASSES[cls.KIND] = cls

    def __init__(
        self,
        scenario: Scenario,
        seed: int,
        replications: int,
        wall_s: float,
        summary: dict[str, np.ndarray],
        curves: np.ndarray,
        targets: dict[str, Any],
        minutes: int,
        threats: int,
        mapped_curves: np.ndarray | None = None,
        obstacles: dict[str, np.ndarray] | None = None,
        corridor_curves: np.ndarray | None = None,
    ):
        self._keep(scenario, seed, replications, wall_s, summary, curves, targets, minutes)
        self.threats = int(threats)
        self._mapped_curves = None if mapped_curves is None else _matrix(mapped_curves)
        self._obstacles = obstacles or {}
        self._corridor = None if corridor_curves is None else _matrix(corridor_curves)  # [risk] (risk.py)

    def _keep(self, scenario: Scenario, seed: int, replications: int, wall_s: float,
              summary: dict[str, np.ndarray], curves: np.ndarray, targets: dict[str, Any], minutes: int) -> None:
        """What every model's result holds."""
        self.scenario = scenario
        self.seed = seed
        self.replications = replications
        self.wall_s = float(wall_s)
        self.minutes = int(minutes)
        self._summary = summary
        self._curves = _matrix(curves)
        self._mapped_curves: Any = None  # the lane's obstacles mapped by each minute
        self._targets = targets
        #: the folder a stored result reads its tables from (``run(..., out=DIR)``), else None
        self._folder: Path | None = None
        #: what run.json records beyond the result (``ss.run`` and the command fill it in)
        self.provenance: dict[str, Any] = {}

    @property
    def to_find(self) -> int:
        """The count of objects to find: the lane's threat targets."""
        return self.threats

    # -- tables ---------------------------------------------------------------------------
    @cached_property
    def summary(self) -> pd.DataFrame:
        """One row per replication, in replication order, with ``end_min`` = ``end_s`` / 60."""
        frame = pd.DataFrame({key: np.asarray(values) for key, values in self._summary.items()})
        frame.insert(frame.columns.get_loc("end_s") + 1, "end_min", frame["end_s"] / 60.0)
        return frame

    @cached_property
    def curves(self) -> pd.DataFrame:
        """Long table (replication, minute, identified): threats identified by each minute
        (land: ``cleared``, targets at the pile)."""
        count, columns = self._curves.shape
        frame = pd.DataFrame(
            {
                "replication": np.repeat(np.asarray(self._summary["replication"]), columns),
                "minute": np.tile(np.arange(columns, dtype=np.uint32), count),
                self.FOUND: np.asarray(self._curves).reshape(-1),
            }
        )
        if self.has_risk():  # [risk]: the corridor's threats left by each minute
            frame[LEFT] = np.asarray(self._corridor).reshape(-1)
        return frame

    @cached_property
    def targets(self) -> pd.DataFrame:
        """Per target: position, kind, mean encounters / TO / NTO per replication, P(identified)."""
        t, n = self._targets, self.replications
        return pd.DataFrame(
            {
                "target": np.arange(len(t["kind"]), dtype=np.uint32),
                "x_m": np.asarray(t["x_m"], dtype=np.float64),
                "y_m": np.asarray(t["y_m"], dtype=np.float64),
                "kind": list(t["kind"]),
                "encounters": np.asarray(t["encounters"], dtype=np.float64) / n,
                "to": np.asarray(t["to"], dtype=np.float64) / n,
                "nto": np.asarray(t["nto"], dtype=np.float64) / n,
                "p_identified": np.asarray(t["identified"], dtype=np.float64) / n,
            }
        )

    def clearance(self) -> pd.DataFrame:
        """Per minute: mean threats identified, its sd, and the 95% confidence band of the mean
        (land: ``mean_cleared``, ``sd_cleared``...), clipped to [0, ``to_find``]."""
        mean, sd, half = band95(self._curves)
        low, high = clipped_band(mean, half, 0.0, self.to_find)
        return pd.DataFrame(
            {
                "minute": np.arange(self._curves.shape[1]),
                f"mean_{self.FOUND}": mean,
                f"sd_{self.FOUND}": sd,
                "ci95_low": low,
                "ci95_high": high,
            }
        )

    # -- numbers --------------------------------------------------------------------------
    def _measures(self) -> tuple[str, ...]:
        """MEASURES, then each of OPTIONAL_MEASURES this run's summary has."""
        return tuple(self.MEASURES) + tuple(m for m in OPTIONAL_MEASURES if m in self._summary)

    def _measure(self, name: str) -> np.ndarray:
        s = self._summary
        if name == "end_min":
            return np.asarray(s["end_s"], dtype=np.float64) / 60.0
        if name == "classifications":
            return np.asarray(s["to_classifications"], dtype=np.float64) + np.asarray(
                s["nto_classifications"], dtype=np.float64
            )
        return np.asarray(s[name], dtype=np.float64)

    def _goal_counts(self) -> Any:
        """The count to find of each replication, for the time to 95%: the lane's threats."""
        return self.to_find

    @cached_property
    def t95_minutes(self) -> np.ndarray:
        """Per replication: the first minute with 95% of ``to_find`` found (``stats.goal``), NaN
        where it never came (read a block of rows at a time from a stored run)."""
        counts, parts, start = self._goal_counts(), [], 0
        for block in row_blocks(self._curves):
            mine = counts if np.ndim(counts) == 0 else np.asarray(counts)[start:start + block.shape[0]]
            parts.append(minute_goal_reached(block, mine))
            start += block.shape[0]
        return np.concatenate(parts) if parts else np.empty(0)

    def stats(self) -> dict[str, Any]:
        """Mean and 95% CI half-width of each measure, P(all threats identified) (land: P(all
        cleared)), total vehicle-steps; with obstacles, ``mapped_pct`` (percent mapped at the end);
        ``t95_min``, the time to 95% found: ``mean`` and ``ci95`` with a replication that never got
        there counted as :attr:`minutes` (the curves' last minute: :mod:`swarmsearch.stats`) and
        ``censored_frac``, the share of such replications; with limited communication, failures or a
        current ``identified_onboard``, ``vehicles_failed``, ``swept_out``; with clutter
        ``clutter_false_alarms`` (issue #26)."""
        out: dict[str, Any] = {}
        for name in self._measures():
            mean, ci95 = mean_ci95(self._measure(name))
            out[name] = {"mean": mean, "ci95": ci95}
        out["t95_min"] = t95_stats(self.t95_minutes, self.minutes)
        key = f"all_{self.FOUND}"
        out[f"p_{key}"] = float(np.mean(np.asarray(self._summary[key], dtype=bool)))
        out["vehicle_steps"] = int(np.sum(np.asarray(self._summary["vehicle_steps"], dtype=np.uint64)))
        pct = self._pct()
        if pct is not None:  # with obstacles: the percent mapped at the mission end (as --json's)
            mean, ci95 = mean_ci95(final_pct(pct))
            out["mapped_pct"] = {"mean": mean, "ci95": ci95}
        stuck = self.stuck()
        if stuck is not None:  # the lane's stuck vehicles (docs/model.md, "Stuck vehicles")
            mean, ci95 = mean_ci95(stuck.astype(np.float64))
            out["stuck"] = {"mean": mean, "ci95": ci95}
        out.update(self._risk_stats())  # [risk]: risk_by_minute, t_risk_min (risk.py)
        return out

    def stuck(self) -> np.ndarray | None:
        """Per replication, the vehicles that stayed in transit, an edge stop, circumnavigation or
        an escape longer than that mode's bound (docs/model.md, "Stuck vehicles"); None for a
        result without the column (a land field's, or one saved before it)."""
        return np.asarray(self._summary["stuck"], dtype=np.int64) if "stuck" in self._summary else None

    def worst_stuck(self, count: int = 5) -> list[tuple[int, int]]:
        """The replications with the most stuck vehicles, most first (replication, stuck): at
        most ``count``, only those with any (replay one with ``swarmsearch run --trace K``)."""
        stuck = self.stuck()
        if stuck is None:
            return []
        reps = np.asarray(self._summary["replication"], dtype=np.int64)
        order = np.lexsort((reps, -stuck))  # most stuck first, then replication order
        return [(int(reps[i]), int(stuck[i])) for i in order[:count] if stuck[i] > 0]

    @property
    def vehicle_steps_per_s(self) -> float:
        steps = self.stats()["vehicle_steps"]
        return steps / self.wall_s if self.wall_s > 0 else float("inf")

    def to_json_dict(self) -> dict[str, Any]:
        """The headline numbers as plain JSON-ready values."""
        stats = self.stats()
        out: dict[str, Any] = {
            "scenario": self.scenario.name,
            "replications": self.replications,
            "seed": self.seed,
            "threats": self.threats,
            "minutes": self.minutes,
        }
        out.update(self._headline(stats))
        if "stuck" in stats:
            out["mean_stuck"] = stats["stuck"]["mean"]
        out.update(mapping_json(self._pct()))
        by_kind = self._mapped_pct_by_kind()
        if set(by_kind) - {"rock"}:  # with a hedgehog, wire or polygon (rocks alone: as before)
            out["mapped_pct_by_kind"] = by_kind
        if self.coverage_maps is not None:  # run with coverage: mean_swept_pct, swept_pct_by_minute
            out.update(self.coverage_maps.json_dict())
        out.update(self._risk_json(stats))
        out.update(self._throughput(stats))
        return out

    def _headline(self, stats: dict) -> dict[str, Any]:
        """Each measure's mean and CI, P(all found), the time to 95% found (``mean_t95_min``,
        ``ci95_t95_min``, ``t95_censored_frac``) and the mean found by each minute, for the JSON summary."""
        out: dict[str, Any] = {}
        for name in self._measures():
            out[f"mean_{name}"] = stats[name]["mean"]
            out[f"ci95_{name}"] = stats[name]["ci95"]
        out[f"p_all_{self.FOUND}"] = stats[f"p_all_{self.FOUND}"]
        t95 = stats["t95_min"]  # censored at `minutes`
        out.update(mean_t95_min=t95["mean"], ci95_t95_min=t95["ci95"], t95_censored_frac=t95["censored_frac"])
        out[f"{self.FOUND}_by_minute"] = [float(v) for v in self.clearance()[f"mean_{self.FOUND}"]]
        return out

    # -- pictures and files ---------------------------------------------------------------
    def plot_clearance(self, ax: Axes | None = None, theory: bool = False, label: str | None = None,
                       color: str | None = None) -> Axes:
        """Mean threats identified (land: targets cleared) against mission time, with its 95% band
        and the line of 95% of them (ceil(0.95 x N), once per axes). Several results can share
        ``ax``: each takes ``label`` (default: its overrides) and ``color`` (default: the next colour)."""
        from .plots.clearance import CURVE_GID, clearance_axes, curves_on, legend

        if theory and not self.THEORY:
            raise ValueError(f"{type(self).__name__} has no random-search theory curves (they are the lane's)")
        ax = clearance_axes(self, ax, self.NOUN, label=label, color=color)
        if theory:
            mine = [line for line in ax.get_lines() if line.get_gid() == CURVE_GID][-1]
            several = curves_on(ax) > 1 or label is not None
            self._plot_theory(ax, mine.get_color() if several else "C3",
                              f"random-search theory ({mine.get_label()})" if several else "random-search theory")
        legend(ax)
        return ax

    def _plot_theory(self, ax: Axes, color: str, label: str) -> None:
        """Washburn/Koopman random search and the exhaustive line, from the scenario's own U, r, p, N, A."""
        from .theory import random_search_curve

        th = random_search_curve(self.scenario, self.minutes)
        ax.plot(th["minute"], th["random_search"], color=color, linestyle=":", label=label)
        if not any(line.get_gid() == "swarmsearch-exhaustive" for line in ax.get_lines()):
            ax.plot(th["minute"], th["exhaustive_search"], color="0.5", linestyle="-.", linewidth=1,
                    label="exhaustive search", gid="swarmsearch-exhaustive")

    def _throughput(self, stats: dict) -> dict:
        """The engine's work and speed, for the JSON summary."""
        return {
            "vehicle_steps": stats["vehicle_steps"],
            "wall_s": self.wall_s,
            "vehicle_steps_per_s": self.vehicle_steps_per_s if self.wall_s > 0 else None,
        }

    def save(self, out_dir: str | Path, overwrite: bool = False) -> Path:
        """Write summary.parquet, curves.parquet, targets.csv (and .parquet), scenario.toml,
        run.json (versions, seed, replications, overrides, the scenario's hash, the command line,
        start and wall times: :mod:`swarmsearch.provenance`), clearance.png, and with obstacles
        obstacles.parquet and mapped.parquet. :meth:`load` reads the folder back. A result
        stored in ``out_dir`` (``run(..., out=out_dir)``) already has its per-replication tables
        there: the rest is written (:mod:`swarmsearch.results_io`). Any other folder that holds
        files is refused (FolderInUseError) unless ``overwrite``; the new folder is written beside
        it and swapped in whole once complete, so that the old files never mix with the new."""
        return results_io.save(self, out_dir, overwrite)

    #: the per-replication tables also written as CSV
    CSV_TABLES: tuple[str, ...] = ()

    def _replication_tables(self) -> dict[str, pd.DataFrame]:
        """The tables with rows per replication, as ``save`` writes them (a stored run appends
        each chunk's): summary, curves, and the obstacles mapped by each minute and per obstacle."""
        tables = {"summary": self.summary, "curves": self.curves}
        if self._mapped_curves is not None:
            count, columns = self._mapped_curves.shape
            tables["mapped"] = pd.DataFrame({
                "replication": np.repeat(np.asarray(self._summary["replication"]), columns),
                "minute": np.tile(np.arange(columns, dtype=np.uint32), count),
                "mapped": np.asarray(self._mapped_curves).reshape(-1)})
        tables["obstacles"] = self.obstacles
        return tables

    def _save_totals(self, out: Path) -> None:
        """The tables over all replications: the lane's per-target counts (targets.csv and .parquet)."""
        self.targets.to_csv(out / "targets.csv", index=False)
        self.targets.to_parquet(out / "targets.parquet", index=False)

    @classmethod
    def _stored(cls, scenario: Scenario, seed: int, replications: int, wall_s: float, folder: Path,
                minutes: int, to_find: int, width: int, targets: dict[str, Any] | None) -> Result:
        """The result of a run whose per-replication tables were streamed to ``folder``
        (:mod:`swarmsearch.stored`); ``targets`` are the lane's per-target sums."""
        extra: dict[str, Any] = {}
        if (folder / "mapped.parquet").exists():
            extra["mapped_curves"] = StoredMatrix(folder / "mapped.parquet", "mapped", replications, width)
        if (folder / "obstacles.parquet").exists():
            extra["obstacles"] = StoredColumns(folder / "obstacles.parquet")
        if scenario.get("risk", None) is not None:
            extra["corridor_curves"] = StoredMatrix(folder / "curves.parquet", LEFT, replications, width)
        result = cls(scenario, seed, replications, wall_s, StoredColumns(folder / "summary.parquet", ("end_min",)),
                     StoredMatrix(folder / "curves.parquet", cls.FOUND, replications, width), targets, minutes,
                     to_find, **extra)
        result._folder = folder.resolve()
        return result

    @classmethod
    def load(cls, folder: str | Path) -> Result:
        """A result saved by :meth:`save` (or ``swarmsearch run --out``): the same tables and
        statistics (a land folder gives a LandResult). A folder without run.json, or whose tables disagree
        with it (:mod:`swarmsearch.saved_checks`), is refused: RunFolderError naming the file."""
        return results_io.load(folder, RESULT_CLASSES)

    @classmethod
    def _loaded(cls, scenario: Scenario, record: dict[str, Any], parts: dict[str, Any], folder: Path) -> Result:
        """The lane's result from a saved folder's tables (per-target counts from the means)."""
        n, t = record["replications"], parts["targets"]
        targets: dict[str, Any] = {"x_m": t["x_m"].to_numpy(), "y_m": t["y_m"].to_numpy(), "kind": list(t["kind"])}
        for key, column in (("encounters", "encounters"), ("to", "to"), ("nto", "nto"), ("identified", "p_identified")):
            targets[key] = np.rint(t[column].to_numpy(np.float64) * n).astype(np.uint64)
        extra: dict[str, Any] = {}
        if "mapped" in parts:  # (results_io.load read and checked them)
            extra["mapped_curves"] = parts["mapped"]["mapped"].to_numpy().reshape(n, -1)
        if "obstacles" in parts:
            rows = parts["obstacles"]
            extra["obstacles"] = {k: rows[k].to_numpy() for k in [*OBSTACLE_COLUMNS, *SHAPE_COLUMNS] if k in rows}
        if "corridor" in parts:  # [risk]
            extra["corridor_curves"] = parts["corridor"]
        return cls(scenario, record["seed"], n, float(record.get("wall_s") or 0.0), parts["summary"],
                   parts["curves"], targets, record["minutes"], int(record["to_find"]), **extra)

    # -- coverage (see coverage.py) ----------------------------------------------------------
    def coverage(self, density: float | None = None) -> pd.DataFrame:
        """Per map time and cell of a run with ``coverage=CELL_M``: x_m, y_m (the cell's centre),
        time_min, p_swept, p_identified (uniform targets; else NaN) and residual, the expected
        threats left in the cell at ``density`` per m² (default :attr:`threat_density`, else the
        scenario's threats ÷ the lane's area). Raises ValueError for a run without coverage."""
        from .coverage import table

        return table(self, density)

    def replay(self, replication: int = 0, **kwargs: Any):
        """Watch replication `replication` in the browser (inline in a notebook); see swarmsearch.replay."""
        from .replay import replay

        return replay(self, replication, **kwargs)

    def plot_trace(self, replication: int = 0, ax: Axes | None = None, every_s: int = 5,
                   minutes: float | None = None) -> Axes:
        """The lane, its zones, targets, rock rings and every vehicle's path in one replication;
        ``minutes`` draws only the first minutes (targets in their state at that time)."""
        from .plots.lane import plot_trace

        return plot_trace(self.scenario, self.seed, replication, ax=ax, every_s=every_s, minutes=minutes)

    def __repr__(self) -> str:
        s = self.stats()
        end, found = s["end_min"], s["identified"]
        return (
            f"<Result {self.scenario.name or 'scenario'!r}: {self.replications} replications, "
            f"seed {self.seed}; end {end['mean']:.1f} ± {end['ci95']:.1f} min, "
            f"identified {found['mean']:.2f} ± {found['ci95']:.2f} of {self.threats}, "
            f"P(all) {s['p_all_identified']:.3f}; {self.wall_s:.2f} s>"
        )


def _matrix(values: Any) -> Any:
    """A (replication x minute) matrix: a stored one as it is, anything else as an array."""
    return values if isinstance(values, StoredMatrix) else np.asarray(values)


RESULT_CLASSES[Result.KIND] = Result
