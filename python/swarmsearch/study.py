"""Studies: a parameter matrix over a scenario, run locally or on a Dask cluster, resumable.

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

Each cell's replications are split into chunks; a chunk is one call of the engine, run on the
local cores (rayon) or as a Dask task on a single-threaded engine. Results go to a study
folder (:mod:`swarmsearch.study_store`) chunk by chunk, so a run that is stopped, by Ctrl-C or
``kill -9`` or a lost worker, is resumed by running the same command again: only the missing
replications are computed. A replication's random stream depends only on (seed, replication),
so the numbers are the same locally and on Dask, with any chunk size and any worker count.
"""

from __future__ import annotations

import argparse
import copy
import datetime as _dt
import hashlib
import itertools
import json
import math
import numbers
import os
import sys
import time
import uuid
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Callable

from . import scenarios
from ._native import core, core_version
from .scenario import Scenario, ScenarioError
from .study_store import StudyData, StudyStore, StudyStoreError, missing_ranges, open_study, split_range

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = [
    "Axis", "Cell", "Study", "StudyError", "DaskMissingError", "RunSummary",
    "load_study", "study_names", "run_study", "open_study", "StudyData",
]

STUDY_KEYS = ("name", "description", "scenario", "replications", "seed", "set", "axes", "report")
RANGE_KEYS = ("start", "stop", "step")
MAX_CELLS = 10_000
MAX_SEED = 2**64 - 1
DEFAULT_REPLICATIONS = 1000
DEFAULT_SEED = 1
MAX_CHUNK = 100
HASH_FORMAT = 1

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_USAGE = 2


class StudyError(ValueError):
    """A study that cannot be run as asked; ``.problems`` lists every problem found."""

    def __init__(self, problems: Sequence[str] | str, source: str | None = None, head: str | None = None):
        self.problems = [problems] if isinstance(problems, str) else list(problems)
        self.source = source
        if head is None:
            count = len(self.problems)
            where = f" {source}" if source else ""
            head = f"invalid study{where} ({count} problem{'s' if count != 1 else ''}):"
        self.head = head
        lines = [head] + [f"  - {p}" for p in self.problems] if head else self.problems
        super().__init__("\n".join(lines))


class DaskMissingError(RuntimeError):
    """``--dask`` was asked for but dask / distributed are not installed."""


class ChunkFailedError(RuntimeError):
    """A chunk failed on a Dask worker (the engine missing there, a worker error...)."""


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
        return ", ".join(f"{path}={_show(value)}" for path, value in self.params.items()) or "(base)"


def _show(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, str):
        return value
    return json.dumps(value)


def _is_number(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _norm_path(path: str) -> str | None:
    parts = [part.strip() for part in str(path).split(".")]
    if not path or any(not part for part in parts):
        return None
    return ".".join(parts)


def _flatten(table: Mapping[str, Any], prefix: str, is_leaf: Callable[[Any], bool]) -> list[tuple[str, Any]]:
    """Nested tables to (dotted path, value); ``"fleet.vehicles" = ...`` and ``[x.fleet] vehicles = ...`` alike."""
    out: list[tuple[str, Any]] = []
    for key, value in table.items():
        path = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, Mapping) and not is_leaf(value):
            out.extend(_flatten(value, path, is_leaf))
        else:
            out.append((path, value))
    return out


def _is_range(value: Any) -> bool:
    return isinstance(value, Mapping) and bool(set(value) & set(RANGE_KEYS))


def expand_axis(path: str, spec: Any) -> tuple[list[Any], list[str]]:
    """An axis's values from a list or a ``{start, stop, step}`` table (stop included); and problems."""
    if isinstance(spec, list):
        if not spec:
            return [], [f"axis {path}: the list of values is empty"]
        seen: list[Any] = []
        dupes = []
        for value in spec:
            if value in seen and value not in dupes:
                dupes.append(value)
            seen.append(value)
        if dupes:
            return [], [f"axis {path}: repeated value(s) {', '.join(_show(v) for v in dupes)}"]
        return list(spec), []
    if not _is_range(spec):
        return [], [f"axis {path}: expected a list of values or {{start, stop, step}}, not {_show(spec)}"]
    problems = []
    extra = sorted(set(spec) - set(RANGE_KEYS))
    if extra:
        problems.append(f"axis {path}: unknown key(s) {', '.join(extra)} in {{start, stop, step}}")
    missing = [k for k in RANGE_KEYS if k not in spec]
    if missing:
        problems.append(f"axis {path}: {{start, stop, step}} lacks {', '.join(missing)}")
    for key in RANGE_KEYS:
        if key in spec and not _is_number(spec[key]):
            problems.append(f"axis {path}: {key} = {_show(spec[key])}: expected a number")
    if problems:
        return [], problems
    start, stop, step = (spec[k] for k in RANGE_KEYS)
    if not all(math.isfinite(v) for v in (start, stop, step)):
        return [], [f"axis {path}: start, stop and step must be finite numbers"]
    if step <= 0:
        return [], [f"axis {path}: step = {_show(step)}: expected a number > 0"]
    if stop < start:
        return [], [f"axis {path}: stop = {_show(stop)} is below start = {_show(start)}"]
    count = int(math.floor((stop - start) / step + 1e-9)) + 1
    if count > MAX_CELLS:
        return [], [f"axis {path}: {count} values; at most {MAX_CELLS} cells are allowed"]
    if all(isinstance(v, int) for v in (start, stop, step)):
        return [start + i * step for i in range(count)], []
    return [round(start + i * step, 12) for i in range(count)], []


def _whole(name: str, value: Any, low: int, high: int) -> tuple[int | None, list[str]]:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        return None, [f"{name} = {_show(value)}: expected a whole number in [{low}, {high}]"]
    if not low <= int(value) <= high:
        return None, [f"{name} = {value}: expected a whole number in [{low}, {high}]"]
    return int(value), []


def _looks_like_path(text: str) -> bool:
    return text.endswith(".toml") or "/" in text or os.sep in text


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
    ):
        self.source = source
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
        self.replications, found = _whole(where, reps, 1, 10_000_000)
        problems += found
        raw_seed = data.get("seed", DEFAULT_SEED) if seed is None else seed
        self.seed, found = _whole("--seed" if seed is not None else "seed", raw_seed, 0, MAX_SEED)
        problems += found

        # the base scenario
        self.scenario_ref = data.get("scenario", scenarios.DEFAULT)
        self.base: Scenario | None = None
        if not isinstance(self.scenario_ref, str) or not self.scenario_ref:
            problems.append(f"scenario = {_show(self.scenario_ref)}: expected a bundled scenario name or a path")
        else:
            try:
                if _looks_like_path(self.scenario_ref):
                    path = Path(self.scenario_ref)
                    self.base = Scenario.from_toml(path if path.is_absolute() else self.base_dir / path)
                else:
                    self.base = scenarios.load(self.scenario_ref)
            except ScenarioError as err:
                problems += [f"scenario: {p['message']}" for p in err.problems]

        # fixed settings
        self.fixed: dict[str, Any] = {}
        fixed = data.get("set", {})
        if not isinstance(fixed, Mapping):
            problems.append("set: expected a table of settings (dotted path = value)")
            fixed = {}
        for path, value in _flatten(fixed, "", lambda v: False):
            norm = _norm_path(path)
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
        for path, spec in _flatten(axes, "", _is_range):
            norm = _norm_path(path)
            if norm is None:
                problems.append(f"axes: {path!r} is not a dotted path such as fleet.vehicles")
                continue
            if any(a.path == norm for a in self.axes):
                problems.append(f"axis {norm}: given twice")
                continue
            if norm in self.fixed:
                problems.append(f"axis {norm}: also fixed in [set]; give it in one place")
            values, found = expand_axis(norm, spec)
            problems += found
            if values:
                self.axes.append(Axis(norm, tuple(values)))
        cells = math.prod(len(a.values) for a in self.axes)
        if cells > MAX_CELLS:
            problems.append(f"axes: {cells} cells; at most {MAX_CELLS} are allowed")

        # report options (not part of the hash: they change how results are shown, not what they are)
        report = data.get("report", {})
        self.group_by: list[str] = []
        if not isinstance(report, Mapping):
            problems.append("report: expected a table")
            report = {}
        for key in report:
            if key != "group_by":
                problems.append(f"report.{key}: unknown key (report has group_by)")
        if "group_by" in report:
            group = report["group_by"]
            if isinstance(group, str):
                group = [group]
            if not isinstance(group, list) or not all(isinstance(g, str) for g in group):
                problems.append(f"report.group_by = {_show(group)}: expected a list of axis paths")
            else:
                paths = [a.path for a in self.axes]
                for g in group:
                    if _norm_path(g) not in paths:
                        problems.append(f"report.group_by: {g} is not one of the axes ({', '.join(paths) or 'none'})")
                self.group_by = [_norm_path(g) or g for g in group]
        elif len(self.axes) >= 2:
            self.group_by = [self.axes[0].path]

    # -- cells ----------------------------------------------------------------------------
    @property
    def cells(self) -> list[Cell]:
        """Every cell (the product of the axes, first axis slowest), each with its scenario."""
        if self._cells is None:
            if self.base is None:
                raise StudyError(self.problems or ["no base scenario"], source=self.source)
            cells = []
            paths = [a.path for a in self.axes]
            for index, combo in enumerate(itertools.product(*(a.values for a in self.axes))):
                scenario = self.base
                for path, value in zip(paths, combo):
                    scenario = scenario.set(path, value)
                cells.append(Cell(index, dict(zip(paths, combo)), scenario))
            self._cells = cells
        return self._cells

    def check(self) -> list[str]:
        """Every problem of the study file and of every cell's scenario (by the core), each once."""
        problems = list(self.problems)
        if self.base is None or any(p.startswith("set ") for p in problems):
            return problems
        base_problems = self.base.check()
        base_found = {p["message"] for p in base_problems}
        for p in base_problems:
            where = "set" if p["path"] in self.fixed else f"scenario {self.scenario_ref}:"
            problems.append(f"{where} {p['message']}")
        axis_paths = [a.path for a in self.axes]

        def axis_of(path: str) -> str | None:
            for a in axis_paths:
                if path == a or path.startswith(a + "."):
                    return a
            return None

        seen: set[Any] = set()
        paths = [a.path for a in self.axes]
        for index, combo in enumerate(itertools.product(*(a.values for a in self.axes))):
            scenario = self.base
            broken = False
            for path, value in zip(paths, combo):
                try:
                    scenario = scenario.set(path, value)
                except ScenarioError as err:
                    broken = True
                    if ("set", path) not in seen:
                        seen.add(("set", path))
                        problems.append(f"axis {path}: cannot be set ({err.problems[0]['message']})")
            if broken:
                continue
            for p in scenario.check():
                if p["message"] in base_found:
                    continue
                axis = axis_of(p["path"])
                if axis is not None and "unknown key" in p["allowed"]:
                    key: Any = ("unknown", axis)
                    text = f"axis {axis}: {p['path']} is not a scenario setting (unknown key)"
                elif axis is not None:
                    key = ("value", p["path"], p["value"], p["allowed"])
                    text = f"axis {p['message']}"
                else:
                    key = ("other", p["message"])
                    label = ", ".join(f"{k}={_show(v)}" for k, v in zip(paths, combo))
                    text = f"{p['message']} (in cell {index}: {label})"
                if key not in seen:
                    seen.add(key)
                    problems.append(text)
        return problems

    def validate(self) -> Study:
        """Raise :class:`StudyError` listing every problem; return self if the study can run."""
        problems = self.check()
        if problems:
            raise StudyError(problems, source=self.source or self.name)
        return self

    # -- identity -------------------------------------------------------------------------
    def content(self) -> dict[str, Any]:
        """What the study computes: base scenario resolved, axes (expanded), replications, seed."""
        if self.base is None:
            raise StudyError(self.problems or ["no base scenario"], source=self.source)
        resolved = self.base.resolved().to_dict()
        out: dict[str, Any] = {
            "format": HASH_FORMAT,
            "scenario": resolved,
            "axes": [[a.path, list(a.values)] for a in self.axes],
            "replications": self.replications,
            "seed": self.seed,
        }
        targets = resolved.get("targets", {})
        if isinstance(targets, dict) and targets.get("layout") == "file" and targets.get("file"):
            path = Path(str(targets["file"]))
            path = path if path.is_absolute() else self.base.base_dir / path
            try:
                out["targets_file_sha256"] = hashlib.sha256(path.read_bytes()).hexdigest()
            except OSError:
                pass
        return out

    @property
    def hash(self) -> str:
        """sha256 of the canonical JSON of :meth:`content`."""
        text = json.dumps(self.content(), sort_keys=True, separators=(",", ":"), allow_nan=False)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()

    def __repr__(self) -> str:
        axes = " x ".join(f"{a.path}[{len(a.values)}]" for a in self.axes) or "no axes"
        return f"Study({self.name!r}: {axes}, {self.replications} replications, seed {self.seed})"


def load_study(name_or_path: str | os.PathLike[str], replications: int | None = None,
               seed: int | None = None) -> Study:
    """A study from a file path or a bundled study name (see :func:`study_names`).

    ``replications`` / ``seed`` override the file's (and so change the study's hash). A file
    that cannot be read or is not valid TOML raises :class:`StudyError`; the other problems
    are collected in ``study.problems`` and raised by :meth:`Study.validate`.
    """
    text_name = os.fspath(name_or_path)
    path = Path(text_name)
    if not path.is_file():
        stem = path.stem if path.suffix == ".toml" else path.name
        bundled = _studies_dir().joinpath(f"{stem}.toml")
        if bundled.is_file() and (not _looks_like_path(text_name) or path.parent.name == "studies"):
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
    return Study(data, base_dir, source, replications=replications, seed=seed)


# -- running ----------------------------------------------------------------------------------
@dataclass
class RunSummary:
    """What :func:`run_study` did."""

    out: Path
    name: str
    cells: int
    replications: int
    chunks_total: int
    chunks_before: int
    chunks_computed: int
    wall_s: float
    mode: str
    workers: int
    complete: bool
    hash: str
    extra: dict[str, Any] = field(default_factory=dict)


def default_chunk(replications: int, threads: int = 0) -> int:
    """About ten chunks per cell, at most MAX_CHUNK replications, whole rounds of threads."""
    workers = threads or os.cpu_count() or 1
    size = max(1, math.ceil(replications / 10))
    if workers > 1 and size > workers:
        size = math.ceil(size / workers) * workers
    return max(1, min(size, MAX_CHUNK, replications))


def plan_chunks(study: Study, done: list[tuple[int, int, int]], chunk: int) -> list[tuple[int, int, int]]:
    """The (cell, first, count) chunks still to run, given the chunks already done."""
    per_cell: dict[int, list[tuple[int, int]]] = {}
    for cell, first, count in done:
        per_cell.setdefault(cell, []).append((first, count))
    todo = []
    assert study.replications is not None
    for cell in range(len(study.cells)):
        for start, stop in missing_ranges(per_cell.get(cell, []), study.replications):
            todo += [(cell, first, count) for first, count in split_range(start, stop, chunk)]
    return todo


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def _manifest(study: Study, content: dict[str, Any], digest: str) -> dict[str, Any]:
    assert study.base is not None
    return {
        "format": HASH_FORMAT,
        "kind": "swarmsearch-study",
        "name": study.name,
        "description": study.description,
        "source": study.source,
        "hash": digest,
        "content": content,
        "base": study.base.to_dict(),
        "base_dir": str(study.base.base_dir),
        "group_by": study.group_by,
        "cells": [{"cell": c.index, "params": c.params, "label": c.label} for c in study.cells],
        "engine": core_version(),
        "created": _now(),
        "runs": [],
    }


def _prepare(store: StudyStore, study: Study, force: bool) -> tuple[dict[str, Any], bool]:
    """The manifest to use: the folder's (same study), or a new one. Refuses a different study."""
    content = study.content()
    digest = study.hash
    existing = store.read_manifest()
    if existing is not None and existing.get("hash") != digest and not force:
        was = existing.get("source") or existing.get("name") or "?"
        raise StudyError(
            [
                f"{store.root} holds the results of a different study (from {was}, created "
                f"{existing.get('created', '?')}, hash {str(existing.get('hash'))[:12]}); this study "
                f"hashes {digest[:12]}: its scenario, axes, replications or seed changed.",
                "Use --force to discard the old results and start again, or choose another --out.",
            ],
            head="",
        )
    if existing is None and store.has_data() and not force:
        raise StudyError([f"{store.root} has study data but no manifest; use --force to start again"], head="")
    if existing is not None and existing.get("hash") == digest:
        if existing.get("engine") != core_version():
            print(
                f"swarmsearch: warning: {store.root} was started with engine {existing.get('engine')}, "
                f"this is {core_version()}; resuming anyway",
                file=sys.stderr,
            )
        # what is not part of the hash (titles, report grouping) follows the study file
        existing.update(name=study.name, description=study.description, source=study.source,
                        group_by=study.group_by)
        for entry, cell in zip(existing.get("cells", []), study.cells):
            entry["label"] = cell.label
        store.write_manifest(existing)
        return existing, True
    store.reset()
    manifest = _manifest(study, content, digest)
    store.write_manifest(manifest)
    assert study.base is not None
    store.write_text("scenario.toml", Scenario(content["scenario"]).to_toml())
    return manifest, False


@contextmanager
def _chunk_bar(total: int, label: str, enabled: bool) -> Iterator[Callable[[int], None]]:
    if not enabled or total == 0:
        yield lambda n: None
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    columns = (
        TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(), TextColumn("chunks"),
        TimeElapsedColumn(), TimeRemainingColumn(),
    )
    with Progress(*columns, console=Console(stderr=True)) as bar:
        task = bar.add_task(label, total=total)
        yield lambda n: bar.advance(task, n)


def _chunk_task(scenario_json: str, base_dir: str, seed: int, first: int, count: int) -> dict[str, Any]:
    """One chunk on a Dask worker: the engine, single-threaded."""
    from swarmsearch._native import core as _core

    return _core().run_chunk(scenario_json, base_dir, seed, first, count, 1)


def _import_distributed():
    try:
        import dask  # noqa: F401
        import distributed
    except ImportError as err:
        raise DaskMissingError(
            f"--dask needs dask and distributed ({err}); install them with "
            "`pip install 'swarmsearch[dask]'` (or `pip install dask distributed`)"
        ) from err
    return distributed


@contextmanager
def dask_client(spec: Any) -> Iterator[Any]:
    """A ``distributed.Client`` for ``spec``: an existing Client (left open), ``local`` /
    ``local:N`` (a LocalCluster of N single-threaded worker processes) or a scheduler address."""
    if not isinstance(spec, str):
        yield spec
        return
    distributed = _import_distributed()
    import logging

    if spec == "local" or spec.startswith("local:"):
        tail = spec.partition(":")[2]
        if tail and (not tail.isdigit() or int(tail) < 1):
            raise StudyError([f"--dask {spec}: expected local:N with N >= 1 workers"], head="")
        workers = int(tail) if tail else (os.cpu_count() or 1)
        cluster = distributed.LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
            silence_logs=logging.ERROR,
        )
        try:
            with distributed.Client(cluster) as client:
                yield client
        finally:
            cluster.close()
        return
    try:
        client = distributed.Client(spec, timeout="20s")
    except (OSError, TimeoutError, ValueError) as err:
        raise StudyError([f"--dask {spec}: cannot reach the Dask scheduler ({err})"], head="") from err
    try:
        yield client
    finally:
        client.close()


def run_study(
    study: Study | str | os.PathLike[str],
    out: str | os.PathLike[str],
    *,
    dask: Any = None,
    chunk: int | None = None,
    threads: int = 0,
    progress: bool = False,
    force: bool = False,
    on_chunk: Callable[[int, int, int], None] | None = None,
) -> RunSummary:
    """Run (or resume) ``study`` into the folder ``out``; return what was done.

    ``dask`` is None (local: the engine on ``threads`` cores, 0 = all), a ``distributed.Client``,
    ``"local:N"`` or a scheduler address. ``chunk`` sets the replications per engine call.
    Only chunks that are not already in ``out`` are computed. A folder holding a different
    study is refused unless ``force`` (which discards it).
    """
    if not isinstance(study, Study):
        study = load_study(study)
    study.validate()
    assert study.replications is not None and study.seed is not None
    if chunk is not None and (isinstance(chunk, bool) or not isinstance(chunk, int) or chunk < 1):
        raise StudyError([f"--chunk = {chunk!r}: expected a whole number >= 1"], head="")
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 0:
        raise StudyError([f"--threads = {threads!r}: expected a whole number >= 0"], head="")
    if isinstance(dask, str):
        _import_distributed()  # a missing dask is reported before the folder is touched
        tail = dask.partition(":")[2]
        if (dask == "local" or dask.startswith("local:")) and tail and (not tail.isdigit() or int(tail) < 1):
            raise StudyError([f"--dask {dask}: expected local:N with N >= 1 workers"], head="")
    store = StudyStore(out)
    started = time.perf_counter()
    with store.lock():
        manifest, resumed = _prepare(store, study, force)
        store.clean()
        done = store.committed()
        size = chunk or default_chunk(study.replications, threads if dask is None else 1)
        todo = plan_chunks(study, done, size)
        cells = study.cells
        texts = [c.scenario.to_json() for c in cells]
        dirs = [str(c.scenario.base_dir) for c in cells]
        seed = study.seed
        run_log: dict[str, Any] = {
            "started": _now(), "mode": "local" if dask is None else "dask", "chunk": size,
            "chunks_before": len(done), "chunks_planned": len(todo), "chunks_computed": 0,
        }
        computed = 0
        workers = 1
        label = study.name

        def write(cell: int, first: int, count: int, raw: dict[str, Any]) -> None:
            nonlocal computed
            store.write_chunk(cell, first, count, raw)
            computed += 1
            if on_chunk is not None:
                on_chunk(cell, first, count)

        try:
            if dask is None:
                engine = core()
                workers = threads or os.cpu_count() or 1
                with _chunk_bar(len(todo), label, progress) as advance:
                    for cell, first, count in todo:
                        write(cell, first, count, engine.run_chunk(texts[cell], dirs[cell], seed, first, count, threads))
                        advance(1)
            else:
                with dask_client(dask) as client:
                    distributed = _import_distributed()
                    workers = len(client.scheduler_info().get("workers", {})) or 1
                    run_log["workers"] = workers
                    token = uuid.uuid4().hex[:8]
                    futures = {}
                    for cell, first, count in todo:
                        key = f"swarmsearch-chunk-{token}-c{cell}-r{first}-n{count}"
                        fut = client.submit(_chunk_task, texts[cell], dirs[cell], seed, first, count,
                                            key=key, retries=2)
                        futures[fut] = (cell, first, count)
                    try:
                        with _chunk_bar(len(todo), label, progress) as advance:
                            for fut in distributed.as_completed(list(futures)):
                                cell, first, count = futures.pop(fut)
                                try:
                                    raw = fut.result()
                                except Exception as err:  # a task's own error, re-raised here by Dask
                                    raise ChunkFailedError(
                                        f"chunk {first}..{first + count - 1} of cell {cell} failed on Dask: "
                                        f"{type(err).__name__}: {err}"
                                    ) from err
                                write(cell, first, count, raw)
                                fut.release()
                                advance(1)
                    finally:
                        if futures:
                            client.cancel(list(futures))
        finally:
            wall = time.perf_counter() - started
            run_log.update(chunks_computed=computed, wall_s=round(wall, 3), workers=workers, ended=_now())
            committed = store.committed()
            complete = not plan_chunks(study, committed, size)
            run_log["complete"] = complete
            manifest.setdefault("runs", []).append(run_log)
            store.write_manifest(manifest)
        if complete:
            data = open_study(store.root)
            store.write_cells(data.cell_stats())
    return RunSummary(
        out=store.root, name=study.name, cells=len(cells), replications=study.replications,
        chunks_total=len(done) + len(todo), chunks_before=len(done), chunks_computed=computed,
        wall_s=wall, mode=run_log["mode"], workers=workers, complete=complete, hash=manifest["hash"],
        extra={"resumed": resumed, "chunk": size},
    )


# -- the command ------------------------------------------------------------------------------
def _print_cells(data: StudyData) -> None:
    from rich.console import Console
    from rich.table import Table

    from .report import axis_label, format_value

    stats = data.cell_stats()
    table = Table(title=f"{data.name}: {len(stats)} cells x {data.replications} replications, seed {data.seed}")
    for path in data.axis_paths:
        table.add_column(axis_label(path))
    table.add_column("end time (min)", justify="right")
    table.add_column("identified", justify="right")
    table.add_column("P(all)", justify="right")
    table.add_column("n", justify="right")
    for _, row in stats.iterrows():
        cells = [format_value(p, data.params[int(row["cell"])][p]) for p in data.axis_paths]
        if row["n"] > 0:
            cells += [
                f"{row['mean_end_min']:.2f} ± {row['ci95_end_min']:.2f}",
                f"{row['mean_identified']:.2f} ± {row['ci95_identified']:.2f}",
                f"{row['p_all_identified']:.3f}",
                f"{int(row['n'])}",
            ]
        else:
            cells += ["-", "-", "-", "0"]
        table.add_row(*cells)
    Console().print(table)


def _study_command(args: argparse.Namespace) -> int:
    if args.list:
        for name in study_names():
            study = load_study(name)
            line = f"{name}\t{study.description}" if study.description else name
            print(line)
        return EXIT_OK
    if not args.study:
        print("swarmsearch study: error: give a study file or a bundled study name (or --list)", file=sys.stderr)
        return EXIT_USAGE
    if not args.out:
        print("swarmsearch study: error: --out DIR is required", file=sys.stderr)
        return EXIT_USAGE
    try:
        study = load_study(args.study, replications=args.replications, seed=args.seed)
        study.validate()
        progress = not args.no_progress and sys.stderr.isatty()
        summary = run_study(study, args.out, dask=args.dask, chunk=args.chunk, threads=args.threads,
                            progress=progress, force=args.force)
    except (StudyError, StudyStoreError) as err:
        print(f"swarmsearch: {err}", file=sys.stderr)
        return EXIT_USAGE
    except (DaskMissingError, ChunkFailedError) as err:
        print(f"swarmsearch: {err}", file=sys.stderr)
        return EXIT_FAILED
    where = "locally" if summary.mode == "local" else f"on Dask ({summary.workers} workers)"
    print(
        f"{summary.name}: {summary.cells} cells x {summary.replications} replications; "
        f"{summary.chunks_computed} chunks computed {where}, {summary.chunks_before} already done, "
        f"in {summary.wall_s:.1f} s; results in {summary.out}",
        file=sys.stderr,
    )
    if not args.quiet:
        _print_cells(open_study(summary.out))
    return EXIT_OK if summary.complete else EXIT_FAILED


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``swarmsearch study``, ``swarmsearch report`` (:mod:`swarmsearch.report`) and
    ``swarmsearch optimize`` (:mod:`swarmsearch.optimize`) to the command's sub-parsers
    (cli.build_parser calls this once for all three)."""
    cmd = commands.add_parser(
        "study",
        help="run (or resume) a study: a parameter matrix over a scenario",
        description="Run every cell of a study file into a study folder, locally or on Dask. "
        "Running the same command again resumes: only missing replications are computed.",
    )
    cmd.add_argument("study", nargs="?", metavar="STUDY",
                     help="a study .toml file or a bundled study name (see --list)")
    cmd.add_argument("--out", "-o", metavar="DIR", help="the study folder to write (and resume)")
    cmd.add_argument("--dask", metavar="ADDRESS",
                     help="run chunks as Dask tasks: a scheduler address (tcp://host:8786) or local:N")
    cmd.add_argument("-n", "--replications", type=int, metavar="N",
                     help="replications per cell (overrides the file; part of the study's hash)")
    cmd.add_argument("--seed", type=int, metavar="S", help="random seed (overrides the file; part of the hash)")
    cmd.add_argument("--chunk", type=int, metavar="C", help="replications per engine call (default: about 1/10 of a cell, at most 100)")
    cmd.add_argument("--threads", type=int, default=0, metavar="T",
                     help="local engine threads, 0 = all cores (default: 0)")
    cmd.add_argument("--force", action="store_true", help="discard the results of a different study in DIR")
    cmd.add_argument("--no-progress", action="store_true", help="never draw the progress bar")
    cmd.add_argument("--quiet", "-q", action="store_true", help="do not print the table of cells at the end")
    cmd.add_argument("--list", action="store_true", help="list the bundled studies and exit")
    cmd.set_defaults(func=_study_command)

    from . import optimize, report

    report.register(commands)
    optimize.register(commands)
