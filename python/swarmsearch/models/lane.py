"""The surf-zone lane (no ``kind``, or ``kind = "lane"``): thesis chapters IV and V.C.

The engine gives per-replication summaries, the threats identified and the obstacles mapped by
each minute, per-obstacle mapping rows and per-target counts summed over a chunk's
replications; the result is a :class:`~swarmsearch.Result`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import kinds
from ..report_tables import T95_NOTE
from ..result import MEASURES, OPTIONAL_MEASURES, Result
from ..risk import LEFT
from ..stats import goal
from . import base

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    import pyarrow as pa

    from ..scenario import Scenario
    from ..study.data import StudyData
    from ..report_tables import Group

TARGET_COUNTS = ("encounters", "to", "nto", "identified")  # per target, summed over replications


class Lane(base.Model):
    kind = kinds.LANE
    label = "swarmsearch"
    title = "surf-zone lane"
    found = "identified"
    total = "threats"
    study_found = "target identification"
    intro = ("Mean mission end time (minutes), mean threats identified and mean time to 95% identified per "
             "cell, each with its 95% confidence half-width (1.96 s / √n); clearance curves show the mean threats "
             "identified by each minute with the 95% confidence band of the mean. " + T95_NOTE)
    intro_md = ("Mean mission end time (minutes), mean threats identified and mean time to 95% identified per "
                "cell, each with its 95% confidence half-width (1.96 s / √n). " + T95_NOTE)

    # -- a run ------------------------------------------------------------------------------
    def chunk_to_find(self, raw: Mapping[str, Any]) -> int:
        """The threats in the lane (the same in every replication)."""
        return int(raw["threats"])

    def last_minute(self, scenario: Scenario) -> int:
        """ceil(duration / 60): the last column counts the mission's end (lane/replication.rs minutes())."""
        return -(-int(scenario.get("mission.duration_s")) // 60)

    def result(self, scenario: Scenario, seed: int, replications: int, wall_s: float,
               chunks: list[dict[str, Any]]) -> Result:
        """Join the chunks in replication order; sum the per-target counts."""
        summary, curves = base.merged_summary(chunks, replications)
        first = chunks[0]
        targets: dict[str, Any] = {
            "x_m": np.asarray(first["targets"]["x_m"]),
            "y_m": np.asarray(first["targets"]["y_m"]),
            "kind": list(first["targets"]["kind"]),
        }
        for key in TARGET_COUNTS:
            targets[key] = np.sum([np.asarray(c["targets"][key], dtype=np.uint64) for c in chunks], axis=0)
        return Result(
            scenario=scenario, seed=seed, replications=replications, wall_s=wall_s,
            summary=summary, curves=curves, targets=targets,
            mapped_curves=np.concatenate([np.asarray(c["mapped_curves"]) for c in chunks], axis=0),
            obstacles=base.concatenated(chunks, "obstacles"),
            minutes=int(first["minutes"]), threats=self.chunk_to_find(first),
            corridor_curves=None if "corridor_curves" not in first else
            np.concatenate([np.asarray(c["corridor_curves"]) for c in chunks], axis=0),
        )

    def summed_targets(self, total: dict[str, Any] | None, part: Result) -> dict[str, Any]:
        """The per-target counts summed over the chunks so far (positions and kinds as they are)."""
        if total is None:
            return dict(part._targets)
        return {**total, **{key: total[key] + np.asarray(part._targets[key], dtype=np.uint64) for key in TARGET_COUNTS}}

    def print_table(self, result: Result) -> None:
        from rich.console import Console
        from rich.table import Table

        stats = result.stats()
        table = Table(title=f"{result.scenario.name or 'scenario'}: {result.replications} replications, "
                            f"seed {result.seed}")
        table.add_column("measure")
        table.add_column("mean", justify="right")
        table.add_column("95% CI", justify="right")

        def row(label: str, key: str, digits: int = 2) -> None:
            m = stats[key]
            table.add_row(label, f"{m['mean']:.{digits}f}", f"± {m['ci95']:.{digits}f}")

        row("mission end time (min)", "end_min", 1)
        row(f"threats identified (of {result.threats})", "identified")
        if "identified_onboard" in stats:  # limited communication: what the station has not heard of too
            row("  called TO on board", "identified_onboard")
        row("encounters", "encounters", 1)
        row("classifications (TO + NTO)", "classifications", 1)
        row("  threat-object (TO)", "to_classifications", 1)
        row("  non-threat-object (NTO)", "nto_classifications", 1)
        row("false alarms", "false_alarms")
        if "clutter_false_alarms" in stats:  # with clutter: those on clutter objects (issue #26)
            row("  on clutter", "clutter_false_alarms")
        if "mapped_pct" in stats:  # with obstacles: the percent mapped at the mission end
            row("obstacles mapped (%)", "mapped_pct", 1)
        if "stuck" in stats:  # vehicles stuck in one mode longer than its bound (docs/model.md)
            row("stuck vehicles", "stuck")
        table.add_row("P(all threats identified)", f"{stats['p_all_identified']:.3f}", "")
        base.t95_row(table, result, "identified")
        if "t_risk_min" in stats:  # [risk]: the minute the transit risk first falls below the goal
            from ..risk import t_risk_cells

            table.add_row(*t_risk_cells(stats["t_risk_min"]))

        console = Console()
        console.print(table)
        note = base.t95_note(result, "identified")
        if note:
            console.print(note)
        console.print(
            f"{stats['vehicle_steps']:,} vehicle-steps in {result.wall_s:.2f} s "
            f"({result.vehicle_steps_per_s:,.0f} vehicle-steps/s)"
        )

    # -- a study's chunk files ----------------------------------------------------------------
    def chunk_tables(self, cell: int, raw: Mapping[str, Any]) -> dict[str, pa.Table]:
        """replications, curves (with ``mapped``: obstacles mapped by each minute), targets (per
        chunk and target: the summed counts) and obstacles (per replication and obstacle)."""
        import pyarrow as pa

        summary, reps, curves = base.chunk_arrays(raw)
        n = reps.size
        replications = pa.table(base.replication_columns(cell, summary, reps, curves, self.chunk_to_find(raw)))
        curve_cols = base.curve_columns(cell, reps, curves, self.found)
        if raw.get("mapped_curves") is not None:  # obstacles mapped by each minute
            curve_cols["mapped"] = np.asarray(raw["mapped_curves"], dtype=np.uint32).reshape(-1)
        t = raw["targets"]
        count = len(t["kind"])
        first = int(reps[0]) if n else 0
        targets = pa.table(
            {
                "cell": np.full(count, cell, dtype=np.uint32),
                "first": np.full(count, first, dtype=np.uint64),
                "count": np.full(count, n, dtype=np.uint64),
                "target": np.arange(count, dtype=np.uint32),
                "x_m": np.asarray(t["x_m"], dtype=np.float64),
                "y_m": np.asarray(t["y_m"], dtype=np.float64),
                "kind": pa.array(list(t["kind"]), type=pa.string()),
                **{key: np.asarray(t[key], dtype=np.uint64) for key in TARGET_COUNTS},
            }
        )
        if raw.get("corridor_curves") is not None:  # [risk]: the corridor's threats left by each minute
            curve_cols[LEFT] = np.asarray(raw["corridor_curves"], dtype=np.uint32).reshape(-1)
        if raw.get("coverage") is not None:  # [coverage]: swept cells by each minute
            curve_cols["swept"] = np.asarray(raw["coverage"]["swept_curves"], dtype=np.uint32).reshape(-1)
        out = {"replications": replications, "curves": pa.table(curve_cols), "targets": targets}
        if raw.get("coverage") is not None:
            from ..coverage import chunk_table

            out["coverage"] = chunk_table(cell, first, n, raw["coverage"])
        obstacles = raw.get("obstacles")
        if obstacles is not None:
            out["obstacles"] = pa.table(base.with_cell(cell, obstacles))
        return out

    # -- reading a study back -------------------------------------------------------------------
    def cell_result(self, data: StudyData, cell: int, rows: pd.DataFrame) -> Result:
        curves = data.curves[data.curves["cell"] == cell]
        n = len(rows)
        matrix = curves[self.found].to_numpy(dtype=np.uint32).reshape(n, -1)
        targets = data.target_sums[data.target_sums["cell"] == cell]
        target_dict = {
            "x_m": targets["x_m"].to_numpy(),
            "y_m": targets["y_m"].to_numpy(),
            "kind": list(targets["kind"]),
            **{k: targets[k].to_numpy(dtype=np.uint64) for k in TARGET_COUNTS},
        }
        extra: dict[str, Any] = {}
        if LEFT in curves.columns and curves[LEFT].notna().all():  # [risk]: the corridor's threats left
            extra["corridor_curves"] = curves[LEFT].to_numpy(dtype=np.uint32).reshape(n, -1)
        if "mapped" in curves.columns:
            extra["mapped_curves"] = curves["mapped"].to_numpy(dtype=np.uint32).reshape(n, -1)
            obstacles = data.obstacle_rows
            obstacles = obstacles[obstacles["cell"] == cell] if len(obstacles) else obstacles
            extra["obstacles"] = {k: obstacles[k].to_numpy() for k in obstacles.columns if k != "cell"}
        result = Result(
            scenario=data.cell_scenario(cell), seed=data.seed, replications=n, wall_s=0.0,
            summary=base.cell_summary(rows), curves=matrix, targets=target_dict,
            minutes=matrix.shape[1] - 1, threats=int(rows[self.total].iloc[0]), **extra,
        )
        if data.has_coverage:  # [coverage]: the cell's maps
            result.coverage_maps = data.coverage_maps(cell, curves)
        return result

    def cell_record(self, data: StudyData, cell: int, frame: pd.DataFrame, record: dict[str, Any]) -> None:
        """``threats``, each of Result's measures, P(all identified), P(95% identified within the
        mission), the time to 95% identified, and the percent of obstacles mapped (with obstacles)."""
        threats = int(frame["threats"].iloc[0])
        record["threats"] = threats
        for name in MEASURES:
            if name == "classifications":
                values = frame["to_classifications"].to_numpy(np.float64) + frame[
                    "nto_classifications"
                ].to_numpy(np.float64)
            else:
                values = frame[name].to_numpy(np.float64)
            base.put_mean(record, name, values)
        for name in OPTIONAL_MEASURES:  # where the cell's scenario turned them on (limited comms, failures)
            if name in frame.columns and frame[name].notna().all():
                base.put_mean(record, name, frame[name].to_numpy(np.float64))
        record["p_all_identified"] = float(frame["all_identified"].astype(bool).mean())
        record["p_95_identified"] = float((frame["identified"].to_numpy() >= goal(threats)).mean())
        base.put_t95(record, data, cell, frame)
        if LEFT in data.curves.columns and "corridor_threats" in frame.columns and frame["corridor_threats"].notna().all():
            t = data.result(cell).stats()["t_risk_min"]  # [risk]: the first minute the risk is below the goal
            record.update(t_risk_min=t["minute"], t_risk_low_min=t["low"], t_risk_high_min=t["high"],
                          t_risk_censored=t["censored"], t_risk_high_censored=t["high_censored"], risk_goal=t["goal"])
        if data.has_coverage:  # [coverage]: percent of the lane swept at the mission end
            base.put_mean(record, "swept_pct", data.coverage_maps(cell).swept_pct()[:, -1])
        if "obstacles" in frame.columns and (frame["obstacles"] > 0).any():
            count = frame["obstacles"].to_numpy(np.float64)
            pct = 100.0 * frame["mapped"].to_numpy(np.float64) / np.where(count > 0, count, 1)
            base.put_mean(record, "mapped_pct", pct[count > 0])

    # -- the study's tables and report ----------------------------------------------------------
    def cells_columns(self) -> list[str]:
        return ["end time (min)", "identified"]

    def cells_row(self, row: pd.Series) -> list[str]:
        return [
            f"{row['mean_end_min']:.2f} ± {row['ci95_end_min']:.2f}",
            f"{row['mean_identified']:.2f} ± {row['ci95_identified']:.2f}",
            f"{row['p_all_identified']:.3f}",
        ]

    def table_rows(self, data: StudyData, stats: pd.DataFrame, group: Group) -> tuple[list[str], list[list[str]]]:
        """Tables 5.3-5.6's columns, and the percent of obstacles mapped in a study with obstacles."""
        from ..labels import axis_label
        from ..report_tables import cell_rows, num, pm, t95_cell

        others = [p for p in data.axis_paths if p not in data.group_by]
        threats = stats["threats"].dropna()
        of = f" (of {int(threats.iloc[0])})" if len(threats) else ""
        mapping = data.has_obstacles
        risk = "t_risk_min" in stats.columns  # [risk]: the transit risk's time to its goal
        header = [axis_label(p) for p in others] + [
            "mean end time (min) ± 95% CI",
            f"mean threats identified{of} ± 95% CI",
            "mean time to 95% identified (min) ± 95% CI",
        ] + (["mean % obstacles mapped ± 95% CI"] if mapping else []) + (
            ["transit risk below its goal from (min; 95% range)"] if risk else []) + [
            "P(all identified)",
            "P(≥95% identified)",
            "replications",
        ]

        def measures(row: pd.Series) -> list[str]:
            cells = [
                pm(row["mean_end_min"], row["ci95_end_min"]),
                pm(row["mean_identified"], row["ci95_identified"]),
                t95_cell(row),
            ]
            if mapping:
                cells.append(pm(row.get("mean_mapped_pct"), row.get("ci95_mapped_pct"), 1))
            if risk:
                cells.append(_t_risk_cell(row))
            return cells + [num(row["p_all_identified"], 3), num(row["p_95_identified"], 3)]

        return cell_rows(data, stats, group, others, header, measures)

    def figures(self, data: StudyData, stats: pd.DataFrame, grouped: list[Group], number: int) -> list[tuple[str, str]]:
        """Identification curves per group (Figs 5.14-5.22), obstacle mapping per group (with
        obstacles) and, with several groups, the best cell of each."""
        from ..plots.panels import curves_panel
        from ..report_tables import best_cells, by_cell, line_label

        pictures = []
        curves = by_cell(data.clearance())
        threats = stats["threats"].dropna()
        threats_n = int(threats.iloc[0]) if len(threats) else None
        for k, group in enumerate(grouped, start=1):
            lines = [(line_label(data, c), curves[c]) for c in group.cells if c in curves]
            if not lines:
                continue
            caption = f"Figure {number}.{k}. {group.title}: identification rate comparison (mean, 95% band)"
            if data.range_band and len(lines) > 1:
                caption += "; shaded: the range of the cells' means"
            pictures.append((caption, curves_panel(f"{data.name}: {group.title}", lines, threats_n,
                                                   range_band=data.range_band)))
        if data.has_obstacles:
            mapped = by_cell(data.mapping())
            k = len(pictures)
            for group in grouped:
                lines = [(line_label(data, c), mapped[c]) for c in group.cells if c in mapped]
                if not lines:
                    continue
                k += 1
                caption = f"Figure {number}.{k}. {group.title}: obstacle mapping comparison (mean %, 95% band)"
                pictures.append((caption, curves_panel(f"{data.name}: {group.title}, obstacles mapped", lines, None,
                                                       column="mean_mapped_pct",
                                                       ylabel="obstacles mapped (%, mean, 95% band)", ymax=105)))
        if "t_risk_min" in stats.columns:  # [risk]: the transit risk by minute, per group
            pictures += _risk_panels(data, grouped, number, len(pictures))
        if data.has_coverage:  # [coverage]: each cell's maps
            from ..plots.coverage import study_panels

            pictures += study_panels(data, number, len(pictures))
        if len(grouped) > 1:
            best = [(f"{g.title}: {line_label(data, c)}", curves[c])
                    for g, c in best_cells(stats, grouped, "mean_identified", curves)]
            if best:
                k = len(pictures) + 1
                caption = (f"Figure {number}.{k}. Summary of identification rates, all groups "
                           "(the best cell of each group: most threats identified)")
                pictures.append((caption, curves_panel(f"{data.name}: summary, all groups", best, threats_n)))
        return pictures


def _t_risk_cell(row: pd.Series) -> str:
    """A cell's t_risk_min with its 95% range ("≥" where censored); "–" for a cell without [risk]."""
    from ..risk import t_risk_cells

    value = row.get("t_risk_min")
    if value is None or value != value:  # (NaN: a cell without [risk], or without replications)
        return "–"
    t = {"minute": int(value), "low": int(row["t_risk_low_min"]), "high": int(row["t_risk_high_min"]),
         "censored": bool(row["t_risk_censored"]), "high_censored": bool(row["t_risk_high_censored"]),
         "goal": float(row["risk_goal"])}
    _, minute, span = t_risk_cells(t)
    return f"{minute} ({span})"


def _risk_panels(data: StudyData, grouped: list[Group], number: int, before: int) -> list[tuple[str, str]]:
    """One panel per group: each cell's mean transit risk by minute with its 95% band."""
    from ..plots.panels import curves_panel
    from ..report_tables import line_label

    pictures = []
    for group in grouped:
        lines = []
        for c in group.cells:
            if not (data.replication_rows["cell"] == c).any():
                continue
            frame = data.result(c).risk().rename(columns={"risk": "mean_risk"})
            lines.append((line_label(data, c), frame))
        if lines:
            caption = (f"Figure {number}.{before + len(pictures) + 1}. {group.title}: transit risk to the landing craft "
                       "(mean P(it meets an actuating threat) if it transits at that minute, 95% band)")
            pictures.append((caption, curves_panel(f"{data.name}: {group.title}, transit risk", lines, None,
                                                   column="mean_risk", ylabel="transit risk (mean, 95% band)", ymax=1.05)))
    return pictures


MODEL = Lane()
