"""Reports of study folders: thesis-style tables and clearance figures, as HTML or Markdown.

Per study: one table per value of the study's ``group_by`` axes (by default its first axis;
e.g. one per fleet size, like the thesis's Tables 5.3-5.6), one row per cell, with the mean
mission end time in minutes and the mean threats identified, each with its 95% confidence
half-width; and one clearance figure per group (like Figs 5.14-5.22): the mean threats
identified against mission time with its 95% band, one line per cell of the group. The HTML
file is self-contained (figures embedded as base64 PNG, styles inline, nothing fetched).
The columns and figures of each model kind come from its adapter (:mod:`swarmsearch.models`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from .. import models
from .data import StudyData, StudyStoreError, open_study
from ..labels import axis_label, describe, format_value
from ..report_tables import groups
from ..templating import render

__all__ = ["axis_label", "format_value", "describe", "render_html", "render_markdown", "write_report"]


@dataclass
class Section:
    """One study's part of a report."""

    data: StudyData
    facts: list[tuple[str, str]]
    notes: list[str]
    tables: list[tuple[str, list[str], list[list[str]]]]
    figures: list[tuple[str, str]]  # (caption, base64 PNG)


def build_section(data: StudyData, number: int, figures: bool = True, measure: str | None = None) -> Section:
    """One study's facts, notes, tables and figures; the sensitivity section of ``measure`` when
    it is given, and of ``t95_min`` for a sampled design (:mod:`.report_extra`)."""
    stats = data.cell_stats()
    model = data.model
    done = int(data.done.sum())
    wanted = data.replications * len(data.params)
    runs = data.manifest.get("runs", [])
    facts = [
        ("base scenario", str(data.manifest["content"]["scenario"].get("name", "")) or "–"),
        ("model", model.title),
        ("axes", " × ".join(f"{axis_label(p)} [{', '.join(format_value(p, v) for v in vs)}]" for p, vs in data.axes)
         or "none"),
        ("cells", str(len(data.params))),
        ("replications per cell", data.precision.describe() if data.precision else str(data.replications)),
        ("seed", f"{data.seed} (the same for every cell: common random numbers)"),
        ("replications done", f"{done} (at most {wanted})" if data.precision else f"{done} of {wanted}"),
        ("study hash", data.hash[:16]),
        ("engine", str(data.manifest.get("engine", "?"))),
    ]
    if data.design is not None:
        design = data.design
        ranges = " × ".join(f"{axis_label(p)} [{format_value(p, lo)} – {format_value(p, hi)}]"
                            for p, lo, hi, whole in design["ranges"])
        layout = f" ({len(data.params)} cells: A, B and AB per axis)" if design["method"] == "saltelli" else ""
        facts[2] = ("sampled design", f"{design['method']}, {design['points']} points{layout} over {ranges}")
    if runs:
        total = sum(float(r.get("wall_s", 0)) for r in runs)
        facts.append(("compute time", f"{total:.1f} s in {len(runs)} run(s)"))
    notes = []
    if not data.complete:
        what = f"{done} of {wanted} replications are done" if data.precision is None else \
            f"{done} replications are done and some cells have not met the precision rule"
        notes.append(
            f"Incomplete study: {what}; run the same "
            "`swarmsearch study` command again to finish it. Numbers below cover what is done."
        )
    tables = []
    grouped = groups(data)
    for k, group in enumerate(grouped, start=1):
        header, rows = model.table_rows(data, stats, group)
        title = f"Table {number}.{k}. Summary of {model.study_found} results: {group.title}"
        tables.append((title, header, rows))
    pictures = model.figures(data, stats, grouped, number) if figures else []
    from .report_extra import precision_table, sensitivity_parts

    if data.precision is not None:
        tables.append(precision_table(data, stats, f"Table {number}.{len(tables) + 1}"))
    wanted = measure or ("t95_min" if data.design is not None else None)
    found = None if wanted is None else sensitivity_parts(data, stats, wanted, f"{number}.{len(tables) + 1}",
                                                          f"{number}.{len(pictures) + 1}", figures)
    if found is not None:
        tables.append(found[0])
        pictures += found[1]
    return Section(data, facts, notes, tables, pictures)


def _intros(sections: Sequence[Section], markdown: bool = False) -> list[str]:
    """The introductory paragraph of each model kind in the report (in the registry's order)."""
    present = {sec.data.model.kind for sec in sections}
    adapters = [models.adapter(kind) for kind in models.KINDS if kind in present]
    return [(m.intro_md or m.intro) if markdown else m.intro for m in adapters]


# -- HTML -------------------------------------------------------------------------------------
def render_html(sections: Sequence[Section], title: str = "swarmsearch study report") -> str:
    """The report page (templates/study.html.j2, autoescaped)."""
    shown = [{"name": sec.data.name, "description": sec.data.description, "facts": sec.facts, "notes": sec.notes,
              "tables": sec.tables, "figures": sec.figures,
              "axis_columns": max(1, len([p for p in sec.data.axis_paths if p not in sec.data.group_by]))}
             for sec in sections]
    return render("study.html.j2", title=title, intros=_intros(sections), sections=shown)


# -- Markdown ---------------------------------------------------------------------------------
def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def render_markdown(sections: Sequence[Section], title: str = "swarmsearch study report") -> str:
    lines = [f"# {title}", ""]
    for intro in _intros(sections, markdown=True):
        lines += [intro, ""]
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
                 fmt: str = "html", measure: str | None = None) -> str:
    """Render a report of the study folders ``dirs``; write it to ``out`` (if given) and return it.
    ``measure``: the sensitivity section's (main effects, SRCs, tornado plot); a sampled design
    has one of ``t95_min`` without it."""
    if fmt not in ("html", "md"):
        raise ValueError(f"format must be html or md, not {fmt!r}")
    studies = [open_study(d) for d in dirs]
    for data in studies:
        if int(data.done.sum()) == 0:
            raise StudyStoreError(
                f"{data.root}: no replication of the study is done yet (nothing to report); run "
                "`swarmsearch study STUDY --out DIR` first (running it again resumes)")
    sections = [build_section(data, n, figures=(fmt == "html"), measure=measure)
                for n, data in enumerate(studies, start=1)]
    title = "swarmsearch study report" + (f": {studies[0].name}" if len(studies) == 1 else "")
    text = render_html(sections, title) if fmt == "html" else render_markdown(sections, title)
    if out is not None and str(out) != "-":
        path = Path(out)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".tmp-{path.name}-{os.getpid()}")
        try:
            tmp.write_text(text, encoding="utf-8")
            os.replace(tmp, path)  # a folder at ``out``: IsADirectoryError, and no .tmp-* left beside it
        finally:
            try:
                tmp.unlink()
            except FileNotFoundError:
                pass
    return text
