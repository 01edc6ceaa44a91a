"""A study file: a parameter matrix over a scenario (parsing, axes, cells, hash).

A study file (TOML) names a base scenario, the axes, the replications per cell and a seed::

    name = "thesis-no-obstacles"
    scenario = "surf-zone-thesis"      # a bundled name or a path (relative to the study file)
    replications = 1000
    seed = 1
    [set]                              # optional: fixed settings applied to the base scenario
    "mission.duration_s" = 14400
    [axes]                             # any scenario setting by dotted path: a list, or {start, stop, step}
    "fleet.vehicles" = [25, 50, 75, 100]
    "search.turn_range_deg" = [120, 90]
    "search.tbhc_s" = { start = 5, stop = 9, step = 2 }     # 5, 7, 9 (stop included)
    [report]
    group_by = ["fleet.vehicles"]      # optional: tables and figure panels per value (default: first axis)

The cells are the Cartesian product of the axes (the first axis varies slowest). Every cell
runs with the same seed, so replication ``i`` of every cell reads the same random stream
(common random numbers: differences between cells are not blurred by sampling noise).

The base scenario's ``kind`` decides the model of the whole study: the surf-zone lane (no
``kind``) or the land UXO field (``kind = "land-puca"``, e.g. ``scenario = "land-puca-thesis"``;
docs/land.md). Each kind's study tables come from its adapter (:mod:`swarmsearch.models`);
``kind`` cannot be an axis.

This module reads and checks the study file (axes, cells, hash); :mod:`swarmsearch.study.run`
runs it, chunk by chunk (one engine call: local cores or a Dask task) into a study folder
(:mod:`swarmsearch.study.store`), so a stopped run resumes where it was. A replication's random
stream depends only on (seed, replication): the same numbers locally and on Dask, any chunking.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from .. import kinds, models
from .._native import MAX_SEED
from ..kinds import DEFAULT_SCENARIO
from ..scenario import Scenario, ScenarioError, document_problems, load as load_scenario, looks_like_path
from .. import precision as by_precision
from .axes import MAX_CELLS, expand_axis, flatten, is_range, norm_path, show_value, whole_setting
from .design import crossed, design_content, is_bound, read_sampled_axes
from .checks import cell_problems
from .coverage import coverage_table
from .errors import ChunkFailedError, DaskMissingError, StudyError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = ["Axis", "Cell", "ChunkFailedError", "DaskMissingError", "Study", "StudyError", "load_study", "study_names"]

STUDY_KEYS = ("name", "description", "scenario", "replications", "seed", "set", "axes", "report", "coverage",
              "sample", "precision")
DEFAULT_REPLICATIONS = 1000
DEFAULT_SEED = 1
MAX_CHUNK = 100
HASH_FORMAT = 2  # 2: the hash leaves out the replication count (a larger count tops a folder up); 1 had it

# -- the study file ---------------------------------------------------------------------------
@dataclass(frozen=True)
class Axis:
    """One axis of a study: a scenario setting (dotted path) and the values it takes."""

    path: str
    values: tuple[Any, ...]


@dataclass(frozen=True)
class Cell:
    """One cell of a study: its index, its axis values and its scenario."""

    index: int
    params: dict[str, Any]
    scenario: Scenario

    @property
    def label(self) -> str:
        return ", ".join(f"{path}={show_value(value)}" for path, value in self.params.items()) or "(base)"


def _studies_dir():
    return resources.files("swarmsearch").joinpath("studies")


def study_names() -> list[str]:
    """The bundled study names (files in ``swarmsearch/studies``, without ``.toml``)."""
    folder = _studies_dir()
    if not folder.is_dir():
        return []
    return sorted(e.name[: -len(".toml")] for e in folder.iterdir() if e.is_file() and e.name.endswith(".toml"))


class Study:
    """A parsed study file. Build with :func:`load_study`; :meth:`check` lists every problem."""

    def __init__(
        self,
        data: Mapping[str, Any],
        base_dir: str | os.PathLike[str] = ".",
        source: str | None = None,
        replications: int | None = None,
        seed: int | None = None,
        base: Scenario | None = None,
        cross: bool = False,
    ):
        self.source = source
        self._cross = cross  # a sampled design crosses its listed axes (the atlas's candidates)
        self._base_given = base  # a Scenario object instead of data["scenario"] (ss.sweep)
        self.base_dir = Path(base_dir).resolve()
        self.problems: list[str] = []
        self.data = copy.deepcopy(dict(data))
        self._cells: list[Cell] | None = None
        self._parse(self.data, replications, seed)

    # -- parsing --------------------------------------------------------------------------
    def _parse(self, data: dict[str, Any], replications: int | None, seed: int | None) -> None:
        problems = self.problems
        for key in data:
            if key not in STUDY_KEYS:
                problems.append(f"{key}: unknown key (a study file has {', '.join(STUDY_KEYS)})")
        default_name = Path(self.source).stem if self.source else "study"
        self.name = str(data.get("name", default_name))
        self.description = str(data.get("description", ""))

        reps = data.get("replications", DEFAULT_REPLICATIONS) if replications is None else replications
        where = "--replications" if replications is not None else "replications"
        self.precision: by_precision.Precision | None = None  # replications = "auto": the [precision] rule
        auto = reps == by_precision.AUTO
        self.replications, found = (None, []) if auto else whole_setting(where, reps, 1, 10_000_000)
        if "precision" in data and not auto and replications is None:  # (-n N runs an auto study at N)
            found.append(f'precision: given, but {where} is not "auto" (replications = "auto" uses it)')
        problems += found
        raw_seed = data.get("seed", DEFAULT_SEED) if seed is None else seed
        self.seed, found = whole_setting("--seed" if seed is not None else "seed", raw_seed, 0, MAX_SEED)
        problems += found

        # the base scenario
        self.scenario_ref = data.get("scenario", DEFAULT_SCENARIO)
        self.base: Scenario | None = None
        if self._base_given is not None:
            self.base = self._base_given
            self.scenario_ref = self.base.source or self.base.name or "(a Scenario)"
        elif not isinstance(self.scenario_ref, str) or not self.scenario_ref:
            problems.append(f"scenario = {show_value(self.scenario_ref)}: expected a bundled scenario name or a path")
        else:
            try:
                if looks_like_path(self.scenario_ref):
                    path = Path(self.scenario_ref)
                    self.base = Scenario.from_toml(path if path.is_absolute() else self.base_dir / path)
                else:
                    self.base = load_scenario(self.scenario_ref)
            except ScenarioError as err:
                problems += [f"scenario: {p['message']}" for p in err.problems]

        if auto:
            measures = (*self.model.result_class.MEASURES, "t95_min")
            self.precision, found = by_precision.read_precision(data.get("precision", {}), measures)
            self.replications = self.precision.max if self.precision else None
            problems += found

        # fixed settings
        self.fixed: dict[str, Any] = {}
        fixed = data.get("set", {})
        if not isinstance(fixed, Mapping):
            problems.append("set: expected a table of settings (dotted path = value)")
            fixed = {}
        for path, value in flatten(fixed, "", lambda v: False):
            norm = norm_path(path)
            if norm is None:
                problems.append(f"set: {path!r} is not a dotted path such as fleet.vehicles")
                continue
            self.fixed[norm] = value
            if self.base is not None:
                try:
                    self.base = self.base.set(norm, value)
                except ScenarioError as err:
                    problems += [f"set {p['message']}" for p in err.problems]

        # axes
        self.axes: list[Axis] = []
        axes = data.get("axes", {})
        if not isinstance(axes, Mapping):
            problems.append("axes: expected a table of axes (dotted path = [values] or {start, stop, step})")
            axes = {}
        sampled: list[tuple[str, Any]] = []
        self.design, self.bounds = None, []  # a sampled design ([sample]): swarmsearch.study.design
        for path, spec in flatten(axes, "", lambda v: is_range(v) or is_bound(v)):
            norm = norm_path(path)
            if norm is None:
                problems.append(f"axes: {path!r} is not a dotted path such as fleet.vehicles")
                continue
            if any(a.path == norm for a in self.axes):
                problems.append(f"axis {norm}: given twice")
                continue
            if norm == "kind":
                problems.append("axis kind: a study's cells all share the base scenario's kind (lane or "
                                "land-puca); make one study per kind")
                continue
            if norm in self.fixed:
                problems.append(f"axis {norm}: also fixed in [set]; give it in one place")
            if "sample" in data and (is_bound(spec) or not self._cross):
                sampled.append((norm, spec))
                continue
            if is_bound(spec):
                problems.append(f"axis {norm}: a {{low, high}} range is sampled: add a [sample] table "
                                "(method = \"lhs\", points = N), or give a list or {start, stop, step}")
                continue
            values, found = expand_axis(norm, spec)
            problems += found
            if values:
                self.axes.append(Axis(norm, tuple(values)))
        if "sample" in data:
            self.design, self.bounds, points, found = read_sampled_axes(data["sample"], sampled, self.base, self.seed)
            problems += found
            self.axes[:0] = [Axis(b.path, tuple(v)) for b, v in zip(self.bounds, points)]  # the rows first
        cells = math.prod(len(a.values) for a in self.axes[len(self.bounds):])
        cells *= self.design.rows(len(self.bounds)) if self.design else 1
        if cells > MAX_CELLS:
            problems.append(f"axes: {cells} cells; at most {MAX_CELLS} are allowed")

        # coverage maps per cell (part of the hash: they are computed)
        self.coverage_m: float | None = None
        self.coverage_times: list[float] | None = None
        if "coverage" in data:
            self.coverage_m, self.coverage_times, found = coverage_table(data["coverage"], self.base)
            problems += found

        # report options (not part of the hash: they change how results are shown, not what they are)
        report = data.get("report", {})
        self.group_by: list[str] = []
        if not isinstance(report, Mapping):
            problems.append("report: expected a table")
            report = {}
        for key in report:
            if key not in ("group_by", "range_band"):
                problems.append(f"report.{key}: unknown key (report has group_by, range_band)")
        self.range_band = report.get("range_band", False)  # shade each group's range across its cells
        if not isinstance(self.range_band, bool):
            problems.append(f"report.range_band = {show_value(self.range_band)}: expected true or false")
        if "group_by" in report:
            group = report["group_by"]
            if isinstance(group, str):
                group = [group]
            if not isinstance(group, list) or not all(isinstance(g, str) for g in group):
                problems.append(f"report.group_by = {show_value(group)}: expected a list of axis paths")
            else:
                paths = [a.path for a in self.axes]
                for g in group:
                    if norm_path(g) not in paths:
                        problems.append(f"report.group_by: {g} is not one of the axes ({', '.join(paths) or 'none'})")
                self.group_by = [norm_path(g) or g for g in group]
        elif len(self.axes) >= 2 and self.design is None:  # a sampled design's values are all different
            self.group_by = [self.axes[0].path]

    @property
    def kind(self) -> str:
        """The base scenario's kind: ``"lane"`` (the surf-zone lane) or ``"land-puca"`` (the land field)."""
        if self.base is None:
            return kinds.DEFAULT_KIND
        return kinds.kind_of(self.base)

    @property
    def model(self):
        """The adapter of the base scenario's kind (:mod:`swarmsearch.models`)."""
        return models.adapter(self.kind)

    # -- cells ----------------------------------------------------------------------------
    @property
    def cells(self) -> list[Cell]:
        """Every cell (the product of the axes, first axis slowest), each with its scenario."""
        if self._cells is None:
            if self.base is None:
                raise StudyError(self.problems or ["no base scenario"], source=self.source)
            cells = []
            paths = [a.path for a in self.axes]
            for index, combo in enumerate(self.combos()):
                scenario = self.base
                for path, value in zip(paths, combo):
                    scenario = scenario.set(path, value)
                cells.append(Cell(index, dict(zip(paths, combo)), scenario))
            self._cells = cells
        return self._cells

    def combos(self) -> list[tuple[Any, ...]]:
        """Each cell's axis values: the product of the axes, or a sampled design's points."""
        if self.design is not None:
            return crossed([a.values for a in self.axes], len(self.bounds))
        return list(itertools.product(*(a.values for a in self.axes)))

    def check(self) -> list[str]:
        """Every problem of the study file and of every cell's scenario (by the core), each once."""
        problems = list(self.problems)
        too_many = self.design is None and math.prod(len(a.values) for a in self.axes) > MAX_CELLS  # no cell checked
        if self.base is None or too_many or any(p.startswith("set ") for p in problems):
            return problems
        base_problems = self.base.check()
        base_found = {p["message"] for p in base_problems}
        for p in base_problems:
            where = "set" if p["path"] in self.fixed else f"scenario {self.scenario_ref}:"
            problems.append(f"{where} {p['message']}")
        problems += cell_problems(self, base_found)
        if self.coverage_m is not None and not problems:
            problems += self._coverage_problems()
        return problems

    def _coverage_problems(self) -> list[str]:
        """The ``[coverage]`` maps each cell cannot have (times after its mission, too many cells)."""
        from ..coverage import CoverageArgumentError

        found: list[str] = []
        for cell in self.cells:
            try:
                self.coverage_request(cell.scenario)
            except CoverageArgumentError as err:
                if str(err) not in found:
                    found.append(str(err))
        return found

    def validate(self) -> Study:
        """Raise :class:`StudyError` listing every problem; return self if the study can run."""
        problems = self.check()
        if problems:
            raise StudyError(problems, source=self.source or self.name)
        return self

    # -- identity -------------------------------------------------------------------------
    def coverage_request(self, scenario: Scenario) -> tuple[float, list[int]] | None:
        """(cell size, times in s) of one cell's coverage maps, or None for a study without them."""
        if self.coverage_m is None:
            return None
        from ..simulate import coverage_request

        resolved = scenario.resolved()
        return coverage_request(models.of(resolved), resolved, self.coverage_m, self.coverage_times, None)

    def content(self, format: int = HASH_FORMAT) -> dict[str, Any]:
        """What the study computes: base scenario resolved, axes (expanded), replications, seed.

        ``format`` 1 is the content as study folders before top-ups hashed it (see :meth:`legacy_hash`)."""
        if self.base is None:
            raise StudyError(self.problems or ["no base scenario"], source=self.source)
        resolved = self.base.resolved().to_dict()
        out: dict[str, Any] = {
            "format": format,
            "scenario": resolved,
            "axes": [[a.path, list(a.values)] for a in self.axes],
            "replications": self.replications,
            "seed": self.seed,
        }
        if self.design is not None:  # only then, as the precision rule: other studies keep their hash
            out["design"] = design_content(self.design, self.bounds)
        if self.precision is not None:
            out["precision"] = self.precision.as_dict()
        if self.coverage_m is not None:  # only then: studies without maps keep their hash
            out["coverage"] = {"cell_m": self.coverage_m, "times_min": self.coverage_times}
        # the bytes of the files the scenario reads (an edited rocks.csv is a different study); the
        # obstacles file joined the hash in format 2 (issue #18), so folders of format 1 still match
        sections = ("targets", "obstacles") if format >= 2 else ("targets",)
        for section in sections:
            table = resolved.get(section, {})
            if isinstance(table, dict) and table.get("layout") == "file" and table.get("file"):
                path = Path(str(table["file"]))
                path = path if path.is_absolute() else self.base.base_dir / path
                try:
                    out[f"{section}_file_sha256"] = hashlib.sha256(path.read_bytes()).hexdigest()
                except OSError:
                    pass
        return out

    @property
    def hash(self) -> str:
        """sha256 of the canonical JSON of :meth:`content` without ``replications``: the study's
        identity, whatever its replication count (a larger count tops the same folder up)."""
        content = self.content()
        del content["replications"]
        content.pop("precision", None)  # how many replications, as the count: a folder grows
        return _sha256(content)

    def legacy_hash(self, replications: int) -> str:
        """The hash a study folder of format 1 (before top-ups) recorded for this study at
        ``replications``: the count was part of it."""
        content = self.content(format=1)
        content["replications"] = replications
        return _sha256(content)

    def __repr__(self) -> str:
        axes = " x ".join(f"{a.path}[{len(a.values)}]" for a in self.axes) or "no axes"
        if self.design is not None:
            axes = f"{self.design.method} {self.design.points} points over {' x '.join(a.path for a in self.axes)}"
        reps = self.precision.describe() if self.precision else f"{self.replications} replications"
        return f"Study({self.name!r}: {axes}, {reps}, seed {self.seed})"


def _sha256(content: Mapping[str, Any]) -> str:
    text = json.dumps(content, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def load_study(name_or_path: str | os.PathLike[str], replications: int | None = None,
               seed: int | None = None) -> Study:
    """A study from a file path or a bundled study name (see :func:`study_names`).

    ``replications`` / ``seed`` override the file's (a seed changes the study's hash; the
    replication count does not: a larger one tops the study's folder up). A file
    that cannot be read or is not valid TOML raises :class:`StudyError`; the other problems
    are collected in ``study.problems`` and raised by :meth:`Study.validate`.
    """
    text_name = os.fspath(name_or_path)
    path = Path(text_name)
    if not path.is_file():
        stem = path.stem if path.suffix == ".toml" else path.name
        bundled = _studies_dir().joinpath(f"{stem}.toml")
        if bundled.is_file() and (not looks_like_path(text_name) or path.parent.name == "studies"):
            base_dir = Path(str(bundled)).parent if isinstance(bundled, Path) else Path.cwd()
            return _from_text(bundled.read_text(encoding="utf-8"), base_dir, f"{stem}.toml", replications, seed)
        known = ", ".join(study_names()) or "none"
        raise StudyError([f"study {text_name}: no such file, and not a bundled study ({known})"], head="")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        reason = err.strerror if isinstance(err, OSError) and err.strerror else str(err)
        raise StudyError([f"{path}: cannot read: {reason}"], head="") from err
    return _from_text(text, path.parent, str(path), replications, seed)


def _from_text(text: str, base_dir: Path, source: str, replications: int | None, seed: int | None) -> Study:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise StudyError([f"{source}: TOML syntax error: {err}"], head="") from err
    except RecursionError as err:
        raise StudyError([f"{source}: nested too deeply to read"], head="") from err
    deep = [p["message"] for p in document_problems(data) if p["value"] == "..."]
    if deep:
        raise StudyError(deep, head="")
    return Study(data, base_dir, source, replications=replications, seed=seed)
