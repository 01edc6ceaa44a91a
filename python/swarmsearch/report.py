"""Reports of study folders: thesis-style tables and clearance figures, as HTML or Markdown.

Per study: one table per value of the study's ``group_by`` axes (by default its first axis;
e.g. one per fleet size, like the thesis's Tables 5.3-5.6), one row per cell, with the mean
mission end time in minutes and the mean threats identified, each with its 95% confidence
half-width; and one clearance figure per group (like Figs 5.14-5.22): the mean threats
identified against mission time with its 95% band, one line per cell of the group. The HTML
file is self-contained (figures embedded as base64 PNG, styles inline, nothing fetched).
"""

from __future__ import annotations

import argparse
import base64
import html
import io
import itertools
import json
import math
import os
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from .study_store import StudyData, StudyStoreError, goal, open_study

__all__ = ["axis_label", "format_value", "describe", "render_html", "render_markdown", "write_report"]

_LABELS = {
    "fleet.vehicles": "vehicles",
    "search.turn_range_deg": "heading changes",
    "search.tbhc_s": "TBHC",
    "sensor.pcc": "p",
    "sensor.detection_p": "P(detection)",
    "sensor.target_radius_m": "sensor radius",
    "sensor.target_radius_ft": "sensor radius",
    "sensor.obstacle_radius_m": "obstacle sensor radius",
    "mission.duration_s": "mission",
    "obstacles.count": "obstacles",
    "obstacles.shared_map": "shared obstacle map",
    "targets.memory": "target memory",
    "lane.zones": "zones",
    # land (kind = "land-puca")
    "targets.count": "targets",
    "avoidance.policy": "avoidance",
    "boundary.policy": "boundary",
    "boundary.reset_bias": "fence resets bias",
    "fleet.speed_mps": "speed",
    "field.side_m": "field side",
}


# V.B's names of the land field's fence handling (with its state-based avoidance: BRSB, SBSB)
_BOUNDARY = {"reflect": "boundary reflection (BR)", "state-based": "state-based boundary (SB)"}


def axis_label(path: str) -> str:
    """A short column heading for an axis (its dotted path when there is no better one)."""
    return _LABELS.get(path, path)


def _plain(value: Any) -> str:
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, (int, str)):
        return str(value)
    return json.dumps(value)


def _duration(seconds: Any) -> str:
    if not isinstance(seconds, (int, float)) or isinstance(seconds, bool):
        return _plain(seconds)
    if seconds % 3600 == 0:
        return f"{seconds / 3600:g} h"
    if seconds % 60 == 0:
        return f"{seconds / 60:g} min"
    return f"{seconds:g} s"


def format_value(path: str, value: Any) -> str:
    """An axis value as a table cell: ``±90°``, ``9 s``, ``4 h``, ``0.7``..."""
    if path == "search.turn_range_deg" and isinstance(value, (int, float)):
        return f"±{value:g}°"
    if path == "search.tbhc_s" and isinstance(value, (int, float)):
        return f"{value:g} s"
    if path == "mission.duration_s":
        return _duration(value)
    if path.endswith("_m") and isinstance(value, (int, float)) and not isinstance(value, bool):
        return f"{value:g} m"
    if path.endswith("_ft") and isinstance(value, (int, float)) and not isinstance(value, bool):
        return f"{value:g} ft"
    return _plain(value)


def describe(path: str, value: Any) -> str:
    """An axis value as words for a heading: ``25 vehicles``, ``4-hour mission``, ``p = 0.7``."""
    if path == "fleet.vehicles":
        return f"{value} vehicles"
    if path == "targets.count":
        return f"{value} targets"
    if path == "boundary.policy" and value in _BOUNDARY:
        return _BOUNDARY[value]
    if path == "avoidance.policy" and isinstance(value, str):
        return f"{value} avoidance"
    if path == "obstacles.count":
        return "no obstacles" if value == 0 else f"{value} obstacles"
    if path == "obstacles.shared_map" and isinstance(value, bool):
        return "shared obstacle map" if value else "no shared obstacle map"
    if path == "mission.duration_s" and isinstance(value, (int, float)) and value % 3600 == 0:
        return f"{value / 3600:g}-hour mission"
    if path == "search.turn_range_deg":
        return f"heading changes {format_value(path, value)}"
    if path == "search.tbhc_s":
        return f"TBHC {format_value(path, value)}"
    if path == "sensor.pcc":
        return f"p = {format_value(path, value)}"
    return f"{axis_label(path)} {format_value(path, value)}"


# -- the content, independent of the output format ------------------------------------------
@dataclass
class Group:
    """The cells of one table and one figure panel."""

    title: str
    cells: list[int]


def groups(data: StudyData) -> list[Group]:
    """The study's cells grouped by the values of its ``group_by`` axes (in axis order)."""
    params = data.params
    keys = data.group_by
    if not keys:
        return [Group("all cells", list(range(len(params))))]
    values = dict(data.axes)
    out = []
    for combo in itertools.product(*(values[k] for k in keys)):
        cells = [i for i, p in enumerate(params) if all(p[k] == v for k, v in zip(keys, combo))]
        if cells:
            out.append(Group(", ".join(describe(k, v) for k, v in zip(keys, combo)), cells))
    return out


def _num(value: Any, digits: int = 2) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    return f"{value:.{digits}f}"


def _pm(mean: Any, ci: Any, digits: int = 2) -> str:
    if mean is None or (isinstance(mean, float) and math.isnan(mean)):
        return "–"
    return f"{mean:.{digits}f} ± {ci:.{digits}f}"


def _of(stats: pd.DataFrame, cells: list[int], column: str) -> int | None:
    """The one value of ``column`` (a target count) over ``cells`` that have replications, else None."""
    if column not in stats.columns:
        return None
    values = stats[stats["cell"].isin(cells)][column].dropna().unique()
    return int(values[0]) if len(values) == 1 else None


def land_table_rows(data: StudyData, stats: pd.DataFrame, group: Group) -> tuple[list[str], list[list[str]]]:
    """Header and rows of one land table (Table 5.2's columns and more)."""
    others = [p for p in data.axis_paths if p not in data.group_by]
    count = _of(stats, group.cells, "targets")
    of = f" (of {count})" if count is not None else ""
    minutes = _of(stats, group.cells, "pct_minute")
    at = f"{minutes} min" if minutes is not None else "50 min"
    header = [axis_label(p) for p in others] + [
        "mean time to clear all (min) ± 95% CI",
        f"mean targets cleared{of} ± 95% CI",
        f"% cleared at {at} ± 95% CI",
        "mean time to 95% cleared (min) ± 95% CI",
        "P(all cleared)",
        "replications",
    ]

    def measures(row: pd.Series) -> list[str]:
        return [
            _pm(row["mean_end_min"], row["ci95_end_min"]),
            _pm(row["mean_cleared"], row["ci95_cleared"]),
            _pm(row["mean_pct_50"], row["ci95_pct_50"], 1),
            _pm(row["mean_t95_min"], row["ci95_t95_min"]),
            _num(row["p_all_cleared"], 3),
        ]

    return _rows(data, stats, group, others, header, measures)


def _rows(data: StudyData, stats: pd.DataFrame, group: Group, others: list[str], header: list[str],
          measures) -> tuple[list[str], list[list[str]]]:
    """A table's rows: each cell's axis values, `measures(row)` and its replication count
    ("–" and 0 for a cell with no replication done yet); the header gains a "cell" column
    when no axis is left to name the rows."""
    if not others:
        header.insert(0, "cell")
    rows = []
    by_cell = stats.set_index("cell")
    for cell in group.cells:
        row = by_cell.loc[cell]
        params = data.params[cell]
        cells = [format_value(p, params[p]) for p in others] if others else [str(cell)]
        n = int(row["n"]) if not pd.isna(row["n"]) else 0
        if n:
            cells += measures(row) + [str(n)]
        else:
            cells += ["–"] * (len(header) - len(cells) - 1) + ["0"]
        rows.append(cells)
    return header, rows


def table_rows(data: StudyData, stats: pd.DataFrame, group: Group) -> tuple[list[str], list[list[str]]]:
    """Header and rows (strings) of one thesis-style table."""
    if data.is_land:
        return land_table_rows(data, stats, group)
    others = [p for p in data.axis_paths if p not in data.group_by]
    threats = stats["threats"].dropna()
    of = f" (of {int(threats.iloc[0])})" if len(threats) else ""
    mapping = data.has_obstacles
    header = [axis_label(p) for p in others] + [
        "mean end time (min) ± 95% CI",
        f"mean threats identified{of} ± 95% CI",
    ] + (["mean % obstacles mapped ± 95% CI"] if mapping else []) + [
        "P(all identified)",
        "P(≥95% identified)",
        "replications",
    ]

    def measures(row: pd.Series) -> list[str]:
        cells = [
            _pm(row["mean_end_min"], row["ci95_end_min"]),
            _pm(row["mean_identified"], row["ci95_identified"]),
        ]
        if mapping:
            cells.append(_pm(row.get("mean_mapped_pct"), row.get("ci95_mapped_pct"), 1))
        return cells + [_num(row["p_all_identified"], 3), _num(row["p_95_identified"], 3)]

    return _rows(data, stats, group, others, header, measures)


def _line_label(data: StudyData, cell: int) -> str:
    others = [p for p in data.axis_paths if p not in data.group_by]
    params = data.params[cell]
    return ", ".join(describe(p, params[p]) for p in others) or data.name


def _png(figure) -> str:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=100)
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def _figure(title: str, lines: list[tuple[str, pd.DataFrame]], threats: int | None,
            column: str = "mean_identified", ylabel: str = "threats identified (mean, 95% band)",
            ymax: float | None = None, noun: str = "threats") -> str:
    """One panel of curves (mean and 95% band per line), as base64 PNG: clearance by default,
    or percent of obstacles mapped (``column="mean_mapped_pct"``, ``threats=None``)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(7.5, 4.6), layout="constrained")
    FigureCanvasAgg(figure)
    ax = figure.add_subplot()
    colors = [f"C{i % 10}" for i in range(len(lines))]
    styles = ["-", "--", ":", "-."]
    last = 1
    for index, (label, curve) in enumerate(lines):
        color, style = colors[index], styles[(index // 10) % len(styles)]
        ax.plot(curve["minute"], curve[column], color=color, linestyle=style, linewidth=1.4, label=label)
        ax.fill_between(curve["minute"], curve["ci95_low"], curve["ci95_high"], color=color, alpha=0.2, linewidth=0)
        last = max(last, int(curve["minute"].max()))
    if threats:
        ax.axhline(goal(threats), color="0.3", linestyle="--", linewidth=0.8, label=f"95% of {threats} {noun}")
        ax.set_ylim(0, threats * 1.05)
    elif ymax is not None:
        ax.set_ylim(0, ymax)
    ax.set_xlim(0, last)
    ax.set_xlabel("mission time (min)")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=11)
    ax.grid(True, linewidth=0.3, alpha=0.5)
    ax.legend(loc="lower right", fontsize=8)
    return _png(figure)


@dataclass
class Section:
    """One study's part of a report."""

    data: StudyData
    facts: list[tuple[str, str]]
    notes: list[str]
    tables: list[tuple[str, list[str], list[list[str]]]]
    figures: list[tuple[str, str]]  # (caption, base64 PNG)


def build_section(data: StudyData, number: int, figures: bool = True) -> Section:
    stats = data.cell_stats()
    done = int(data.done.sum())
    wanted = data.replications * len(data.params)
    runs = data.manifest.get("runs", [])
    facts = [
        ("base scenario", str(data.manifest["content"]["scenario"].get("name", "")) or "–"),
        ("model", "land UXO field (land-puca)" if data.is_land else "surf-zone lane"),
        ("axes", " × ".join(f"{axis_label(p)} [{', '.join(format_value(p, v) for v in vs)}]" for p, vs in data.axes)
         or "none"),
        ("cells", str(len(data.params))),
        ("replications per cell", str(data.replications)),
        ("seed", f"{data.seed} (the same for every cell: common random numbers)"),
        ("replications done", f"{done} of {wanted}"),
        ("study hash", data.hash[:16]),
        ("engine", str(data.manifest.get("engine", "?"))),
    ]
    if runs:
        total = sum(float(r.get("wall_s", 0)) for r in runs)
        facts.append(("compute time", f"{total:.1f} s in {len(runs)} run(s)"))
    notes = []
    if not data.complete:
        notes.append(
            f"Incomplete study: {done} of {wanted} replications are done; run the same "
            "`swarmsearch study` command again to finish it. Numbers below cover what is done."
        )
    tables = []
    grouped = groups(data)
    what = "target clearance" if data.is_land else "target identification"
    for k, group in enumerate(grouped, start=1):
        header, rows = table_rows(data, stats, group)
        title = f"Table {number}.{k}. Summary of {what} results: {group.title}"
        tables.append((title, header, rows))
    pictures: list[tuple[str, str]] = []
    if figures and data.is_land:
        pictures = _land_figures(data, stats, grouped, number)
    elif figures:
        curves = data.clearance()
        by_cell = {int(c): frame for c, frame in curves.groupby("cell")} if len(curves) else {}
        threats = stats["threats"].dropna()
        threats_n = int(threats.iloc[0]) if len(threats) else None
        for k, group in enumerate(grouped, start=1):
            lines = [(_line_label(data, c), by_cell[c]) for c in group.cells if c in by_cell]
            if not lines:
                continue
            caption = f"Figure {number}.{k}. {group.title}: identification rate comparison (mean, 95% band)"
            pictures.append((caption, _figure(f"{data.name}: {group.title}", lines, threats_n)))
        if data.has_obstacles:
            mapping = data.mapping()
            mapped = {int(c): frame for c, frame in mapping.groupby("cell")} if len(mapping) else {}
            k = len(pictures)
            for group in grouped:
                lines = [(_line_label(data, c), mapped[c]) for c in group.cells if c in mapped]
                if not lines:
                    continue
                k += 1
                caption = f"Figure {number}.{k}. {group.title}: obstacle mapping comparison (mean %, 95% band)"
                pictures.append((caption, _figure(f"{data.name}: {group.title}, obstacles mapped", lines, None,
                                                  column="mean_mapped_pct",
                                                  ylabel="obstacles mapped (%, mean, 95% band)", ymax=105)))
        if len(grouped) > 1:
            best = []
            for group in grouped:
                sub = stats[stats["cell"].isin(group.cells) & (stats["n"] > 0)]
                if sub.empty:
                    continue
                pick = sub.sort_values(["mean_identified", "mean_end_min"], ascending=[False, True]).iloc[0]
                cell = int(pick["cell"])
                if cell in by_cell:
                    label = f"{group.title}: {_line_label(data, cell)}"
                    best.append((label, by_cell[cell]))
            if best:
                k = len(pictures) + 1
                caption = (f"Figure {number}.{k}. Summary of identification rates, all groups "
                           "(the best cell of each group: most threats identified)")
                pictures.append((caption, _figure(f"{data.name}: summary, all groups", best, threats_n)))
    return Section(data, facts, notes, tables, pictures)


def _land_figures(data: StudyData, stats: pd.DataFrame, grouped: list[Group], number: int) -> list[tuple[str, str]]:
    """Clearance figures of a land study (like Figs 5.1-5.10): targets at the pile by each minute,
    one panel per group, one line per cell; and, with several groups, the best cell of each."""
    curves = data.clearance()
    by_cell = {int(c): frame for c, frame in curves.groupby("cell")} if len(curves) else {}
    label = "targets cleared (mean, 95% band)"
    pictures = []

    def panel(title: str, lines: list[tuple[str, pd.DataFrame]], cells: list[int]) -> str:
        count = _of(stats, cells, "targets")
        top = stats[stats["cell"].isin(cells)]["targets"].max() if "targets" in stats.columns else None
        return _figure(title, lines, count, column="mean_cleared", ylabel=label, noun="targets",
                       ymax=None if top is None or pd.isna(top) else float(top) * 1.05)

    for k, group in enumerate(grouped, start=1):
        lines = [(_line_label(data, c), by_cell[c]) for c in group.cells if c in by_cell]
        if not lines:
            continue
        caption = f"Figure {number}.{k}. {group.title}: clearance rate comparison (targets at the pile, mean, 95% band)"
        pictures.append((caption, panel(f"{data.name}: {group.title}", lines, group.cells)))
    if len(grouped) > 1:
        best, cells = [], []
        for group in grouped:
            sub = stats[stats["cell"].isin(group.cells) & (stats["n"] > 0)]
            if sub.empty:
                continue
            pick = sub.sort_values(["mean_cleared", "mean_end_min"], ascending=[False, True]).iloc[0]
            cell = int(pick["cell"])
            if cell in by_cell:
                best.append((f"{group.title}: {_line_label(data, cell)}", by_cell[cell]))
                cells.append(cell)
        if best:
            k = len(pictures) + 1
            caption = (f"Figure {number}.{k}. Summary of clearance rates, all groups "
                       "(the best cell of each group: most targets cleared)")
            pictures.append((caption, panel(f"{data.name}: summary, all groups", best, cells)))
    return pictures


_LAND_INTRO = (
    "Land (PUCA) studies: per cell, the mean time to clear all targets (the minute the last target "
    "reached the pile, or the mission end if some remain), the mean targets cleared, the percent cleared at "
    "50 minutes and the time to 95% cleared (a replication that never gets there counts as the mission's "
    "length), each with its 95% confidence half-width (1.96 s / √n), and P(all cleared); clearance curves "
    "show the mean targets at the pile by each minute with the 95% band of the mean (like Figs 5.1-5.10).")


# -- HTML -------------------------------------------------------------------------------------
_CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; margin: 2em auto; max-width: 70em;
       padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; } h2 { margin-top: 2em; border-bottom: 1px solid #ccc; } h3 { font-size: 1.05em; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; }
caption { caption-side: top; text-align: left; font-weight: 600; font-size: 1.05em; margin: 0.8em 0 0.4em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: right; }
th { background: #f0f0f0; } td.axis, th.axis { text-align: left; }
dl.facts { display: grid; grid-template-columns: max-content auto; gap: 0.1em 1em; font-size: 0.9em; }
dl.facts dt { font-weight: 600; } dl.facts dd { margin: 0; }
p.note { background: #fff4d6; border-left: 4px solid #e0a800; padding: 0.4em 0.8em; }
figure { margin: 1em 0 2em; } figure img { max-width: 100%; } figcaption { font-size: 0.9em; color: #444; }
"""


def _html_table(title: str, header: list[str], rows: list[list[str]], axis_columns: int) -> str:
    e = html.escape
    head = "".join(f'<th class="{"axis" if i < axis_columns else "num"}">{e(h)}</th>' for i, h in enumerate(header))
    body = "\n".join(
        "<tr>" + "".join(f'<td class="{"axis" if i < axis_columns else "num"}">{e(c)}</td>' for i, c in enumerate(r))
        + "</tr>"
        for r in rows
    )
    return f'<table class="cells">\n<caption>{e(title)}</caption>\n<thead><tr>{head}</tr></thead>\n<tbody>\n{body}\n</tbody>\n</table>'


def render_html(sections: Sequence[Section], title: str = "swarmsearch study report") -> str:
    e = html.escape
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en">',
        f'<head><meta charset="utf-8"><title>{e(title)}</title><style>{_CSS}</style></head>',
        "<body>",
        f"<h1>{e(title)}</h1>",
    ]
    if any(not sec.data.is_land for sec in sections):
        parts.append(
            "<p>Mean mission end time (minutes) and mean threats identified per cell, each with its 95% "
            "confidence half-width (1.96 s / √n); clearance curves show the mean threats identified by each "
            "minute with the 95% confidence band of the mean.</p>")
    if any(sec.data.is_land for sec in sections):
        parts.append(f"<p>{e(_LAND_INTRO)}</p>")
    for number, section in enumerate(sections, start=1):
        data = section.data
        parts.append(f'<section class="study" id="study-{number}">')
        parts.append(f"<h2>{number}. {e(data.name)}</h2>")
        if data.description:
            parts.append(f"<p>{e(data.description)}</p>")
        parts.append('<dl class="facts">' + "".join(f"<dt>{e(k)}</dt><dd>{e(v)}</dd>" for k, v in section.facts)
                     + "</dl>")
        for note in section.notes:
            parts.append(f'<p class="note">{e(note)}</p>')
        others = max(1, len([p for p in data.axis_paths if p not in data.group_by]))
        for title_, header, rows in section.tables:
            parts.append(_html_table(title_, header, rows, others))
        for caption, png in section.figures:
            parts.append(
                f'<figure><img alt="{e(caption)}" src="data:image/png;base64,{png}">'
                f"<figcaption>{e(caption)}</figcaption></figure>"
            )
        parts.append("</section>")
    parts += ["</body>", "</html>", ""]
    return "\n".join(parts)


# -- Markdown ---------------------------------------------------------------------------------
def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def render_markdown(sections: Sequence[Section], title: str = "swarmsearch study report") -> str:
    lines = [f"# {title}", ""]
    if any(not sec.data.is_land for sec in sections):
        lines += ["Mean mission end time (minutes) and mean threats identified per cell, each with its 95% "
                  "confidence half-width (1.96 s / √n).", ""]
    if any(sec.data.is_land for sec in sections):
        lines += [_LAND_INTRO, ""]
    for number, section in enumerate(sections, start=1):
        data = section.data
        lines += [f"## {number}. {data.name}", ""]
        if data.description:
            lines += [data.description, ""]
        lines += [f"- {k}: {v}" for k, v in section.facts] + [""]
        for note in section.notes:
            lines += [f"> {note}", ""]
        others = max(1, len([p for p in data.axis_paths if p not in data.group_by]))
        for title_, header, rows in section.tables:
            lines += [f"### {title_}", ""]
            lines.append("| " + " | ".join(_md_cell(h) for h in header) + " |")
            lines.append("|" + "|".join(":---" if i < others else "---:" for i in range(len(header))) + "|")
            lines += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in rows]
            lines.append("")
    return "\n".join(lines)


def write_report(dirs: Sequence[str | os.PathLike[str]], out: str | os.PathLike[str] | None = None,
                 fmt: str = "html") -> str:
    """Render a report of the study folders ``dirs``; write it to ``out`` (if given) and return it."""
    if fmt not in ("html", "md"):
        raise ValueError(f"format must be html or md, not {fmt!r}")
    studies = [open_study(d) for d in dirs]
    for data in studies:
        if int(data.done.sum()) == 0:
            raise StudyStoreError(
                f"{data.root}: no replication of the study is done yet (nothing to report); run "
                "`swarmsearch study STUDY --out DIR` first (running it again resumes)")
    sections = [build_section(data, n, figures=(fmt == "html")) for n, data in enumerate(studies, start=1)]
    title = "swarmsearch study report" + (f": {studies[0].name}" if len(studies) == 1 else "")
    text = render_html(sections, title) if fmt == "html" else render_markdown(sections, title)
    if out is not None and str(out) != "-":
        path = Path(out)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".tmp-{path.name}-{os.getpid()}")
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    return text


def _report_command(args: argparse.Namespace) -> int:
    fmt = args.format
    if fmt is None:
        fmt = "md" if args.output and str(args.output).lower().endswith((".md", ".markdown")) else "html"
    out = args.output or str(Path(args.dirs[0]) / f"report.{fmt}")
    try:
        text = write_report(args.dirs, None if out == "-" else out, fmt)
    except StudyStoreError as err:
        print(f"swarmsearch: {err}", file=sys.stderr)
        return 2
    except OSError as err:  # an unreadable folder, or a report that cannot be written
        print(f"swarmsearch: cannot write the report: {err}", file=sys.stderr)
        return 2
    if out == "-":
        sys.stdout.write(text)
    else:
        print(f"report written to {out}", file=sys.stderr)
    return 0


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``swarmsearch report`` to the command's sub-parsers."""
    cmd = commands.add_parser(
        "report",
        help="write an HTML (or Markdown) report of one or more study folders",
        description="Thesis-style tables (mean end time and threats identified with 95%% CIs, one row "
        "per cell) and clearance figures (one panel per group, one line per cell) of study folders.",
    )
    cmd.add_argument("dirs", nargs="+", metavar="DIR", help="study folders written by `swarmsearch study`")
    cmd.add_argument("-o", "--output", metavar="FILE",
                     help="the report file (default: DIR/report.html or .md; - for stdout)")
    cmd.add_argument("--format", choices=("html", "md"),
                     help="html (self-contained, figures embedded) or md (Markdown tables); default from -o, else html")
    cmd.set_defaults(func=_report_command)
