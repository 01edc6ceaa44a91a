"""An atlas file: a grid of lane geometries and vehicle parameters, and the settings to choose
at every grid point (the thesis's recommendation VI.B: "a table of optimum sensor and TBHC
values that will be utilized for a vehicle with given speed parameters")::

    name = "thesis-atlas"
    scenario = "surf-zone-thesis"     # a bundled name or a path (relative to the atlas file)
    objective = "t95"                 # or "p95"
    replications = 400                # per candidate at the end of successive halving
    first_round = 25                  # per candidate in the first round
    seed = 1
    [set]                             # optional: fixed settings applied to the base scenario
    "fleet.vehicles" = 25
    [grid]                            # dotted paths: a list, or {start, stop, step} (stop included)
    "lane.width_ft" = [100, 200, 300]
    "fleet.search_speed_mps" = [0.3048, 0.6096]
    [optimize]                        # the settings chosen at every grid point (their product)
    "search.tbhc_s" = { start = 5, stop = 33, step = 4 }
    "sensor.target_radius_ft" = [1, 2, 3, 4, 5]

A length may be given in any of the units the scenario accepts (``_m``, ``_ft``, ``_yd``): a
grid or optimize key replaces the base scenario's same setting in another unit.

Internally an atlas is a study (:class:`swarmsearch.study.Study`) whose axes are the grid keys
then the optimize keys: cell ``point * candidates + candidate`` is one grid point with one
candidate setting, so its replications are stored, checked and resumed exactly like a study's.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from importlib import resources
from pathlib import Path
from typing import Any

from .. import kinds
from ..kinds import DEFAULT_SCENARIO
from ..scenario import Scenario, ScenarioError, document_problems, load as load_scenario, looks_like_path
from ..study.axes import flatten, is_range, norm_path, show_value, whole_setting
from ..study.design import design_content, is_bound
from .sampled import sample_problems
from ..study.optimize import Halving
from .._native import MAX_SEED
from ..study.errors import StudyError
from ..study.spec import DEFAULT_SEED, Study

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = ["Atlas", "AtlasError", "GridPoint", "OBJECTIVES", "CONFIRM_REPLICATIONS", "load_atlas", "atlas_names"]

ATLAS_KEYS = ("name", "description", "scenario", "objective", "replications", "first_round", "seed", "set",
              "grid", "optimize", "sample")
OBJECTIVES = {
    "t95": "mean time to 95% identified (min; a replication that never gets there counts as the mission's "
           "length): the least wins",
    "p95": "P(95% identified by the mission end): the highest wins (ties: the least mean time to 95%)",
    "t_risk": "the first minute the mean transit risk to the landing craft is below risk.goal (min; never: the "
              "mission's last minute; needs [risk]): the least wins (ties: the least mean risk over the minutes)",
}
DEFAULT_OBJECTIVE = "t95"
DEFAULT_REPLICATIONS = 400
DEFAULT_FIRST_ROUND = 25
CONFIRM_REPLICATIONS = 100_000  # an atlas that runs more replications than this needs --yes
_UNITS = ("_m", "_ft", "_yd")


class AtlasError(StudyError):
    """An atlas that cannot be run as asked; ``.problems`` lists every problem found."""

    def __init__(self, problems, source: str | None = None, head: str | None = None):
        if head is None:
            count = len([problems] if isinstance(problems, str) else problems)
            where = f" {source}" if source else ""
            head = f"invalid atlas{where} ({count} problem{'s' if count != 1 else ''}):"
        super().__init__(problems, source=source, head=head)


@dataclass(frozen=True)
class GridPoint:
    """One grid point: its index and its grid values (dotted path -> value)."""

    index: int
    params: dict[str, Any]

    @property
    def label(self) -> str:
        return ", ".join(f"{path}={show_value(value)}" for path, value in self.params.items()) or "(base)"


def _atlases_dir():
    return resources.files("swarmsearch").joinpath("atlases")


def atlas_names() -> list[str]:
    """The bundled atlas names (files in ``swarmsearch/atlases``, without ``.toml``)."""
    folder = _atlases_dir()
    if not folder.is_dir():
        return []
    return sorted(e.name[: -len(".toml")] for e in folder.iterdir() if e.is_file() and e.name.endswith(".toml"))


def _without_other_units(base: Scenario, paths: list[str]) -> Scenario:
    """The base scenario without the settings that ``paths`` give again in another unit
    (``lane.width_ft`` in the grid replaces the base's ``lane.width_m``)."""
    data = base.to_dict()
    changed = False
    for path in paths:
        *sections, key = path.split(".")
        unit = next((u for u in _UNITS if key.endswith(u)), None)
        if unit is None:
            continue
        node: Any = data
        for part in sections:
            node = node.get(part) if isinstance(node, Mapping) else None
        if not isinstance(node, dict):
            continue
        stem = key[: -len(unit)]
        for other in _UNITS:
            if other != unit and stem + other in node:
                del node[stem + other]
                changed = True
    return Scenario(data, base.base_dir, base.source) if changed else base


class Atlas:
    """A parsed atlas file. Build with :func:`load_atlas`; :meth:`check` lists every problem."""

    def __init__(self, data: Mapping[str, Any], base_dir: str | os.PathLike[str] = ".", source: str | None = None,
                 replications: int | None = None, seed: int | None = None):
        self.source = source
        self.base_dir = Path(base_dir).resolve()
        self.problems: list[str] = []
        self.study: Study | None = None
        self._checked: list[str] | None = None
        self._parse(dict(data), replications, seed)

    def _parse(self, data: dict[str, Any], replications: int | None, seed: int | None) -> None:
        problems = self.problems
        for key in data:
            if key not in ATLAS_KEYS:
                problems.append(f"{key}: unknown key (an atlas file has {', '.join(ATLAS_KEYS)})")
        self.name = str(data.get("name", Path(self.source).stem if self.source else "atlas"))
        self.description = str(data.get("description", ""))
        self.objective = data.get("objective", DEFAULT_OBJECTIVE)
        if self.objective not in OBJECTIVES:
            problems.append(f"objective = {show_value(self.objective)}: expected one of "
                            + "; ".join(f'"{k}" ({v})' for k, v in OBJECTIVES.items()))
        reps = data.get("replications", DEFAULT_REPLICATIONS) if replications is None else replications
        self.replications, found = whole_setting("--replications" if replications is not None else "replications",
                                          reps, 1, 10_000_000)
        problems += found
        self.first_round, found = whole_setting("first_round", data.get("first_round", DEFAULT_FIRST_ROUND), 1, 10_000_000)
        problems += found
        if replications is not None and self.replications is not None and self.first_round is not None:
            self.first_round = min(self.first_round, self.replications)  # -n below the file's first round
        if self.replications is not None and self.first_round is not None and self.first_round > self.replications:
            problems.append(f"first_round = {self.first_round}: expected at most replications = {self.replications}")
        raw_seed = data.get("seed", DEFAULT_SEED) if seed is None else seed
        self.seed, found = whole_setting("--seed" if seed is not None else "seed", raw_seed, 0, MAX_SEED)
        problems += found

        tables: dict[str, dict[str, Any]] = {}
        for section in ("set", "grid", "optimize"):
            table = data.get(section, {})
            tables[section] = {}
            if not isinstance(table, Mapping):
                problems.append(f"{section}: expected a table (dotted path = value)")
                continue
            leaf = (lambda v: False) if section == "set" else (lambda v: is_range(v) or is_bound(v))
            for path, value in flatten(table, "", leaf):
                norm = norm_path(path)
                if norm is None:
                    problems.append(f"{section}: {path!r} is not a dotted path such as fleet.vehicles")
                elif norm in tables[section]:
                    problems.append(f"{section} {norm}: given twice")
                else:
                    tables[section][norm] = value
        found = sample_problems(data, tables["grid"], tables["optimize"])  # a sampled grid: .sampled
        problems += found
        if not tables["optimize"] and isinstance(data.get("optimize", {}), Mapping) and not found:
            problems.append("optimize: expected at least one setting to choose (for example "
                            '"search.tbhc_s" = { start = 5, stop = 25, step = 2 })')
        for path in tables["grid"]:
            if path in tables["optimize"]:
                problems.append(f"grid {path}: also in [optimize]; a setting is either a grid key or chosen")
        self.grid_paths = list(tables["grid"])
        self.optimize_paths = [p for p in tables["optimize"] if p not in tables["grid"]]

        base = self._base(data.get("scenario", DEFAULT_SCENARIO))
        if base is None:
            return
        if not kinds.of(kinds.kind_of(base)).optimizable:
            problems.append(f"scenario: kind = {show_value(base.get('kind'))} (the land field); an atlas chooses "
                            "the settings of the surf-zone lane only")
            return
        base = _without_other_units(base, list(tables["set"]) + self.grid_paths + self.optimize_paths)
        axes = {p: tables["grid"][p] for p in self.grid_paths}
        axes.update({p: tables["optimize"][p] for p in self.optimize_paths})
        study_data = {"name": self.name, "replications": self.replications or 1, "seed": self.seed or 0,
                      "set": tables["set"], "axes": axes, **({"sample": data["sample"]} if "sample" in data else {})}
        self.study = Study(study_data, self.base_dir, self.source, base=base, cross=True)
        problems += [self._translate(p) for p in self.study.problems]
        if self.objective == "t_risk" and any(c.scenario.get("risk", None) is None for c in self.study.cells):
            problems.append('objective = "t_risk": expected a scenario with a [risk] section (the craft\'s corridor: '
                            "risk.corridor or risk.corridor_m, and risk.width_m), in the scenario or [set]")

    def _base(self, ref: Any) -> Scenario | None:
        if not isinstance(ref, str) or not ref:
            self.problems.append(f"scenario = {show_value(ref)}: expected a bundled scenario name or a path")
            return None
        self.scenario_ref = ref
        try:
            if looks_like_path(ref):
                path = Path(ref)
                return Scenario.from_toml(path if path.is_absolute() else self.base_dir / path)
            return load_scenario(ref)
        except ScenarioError as err:
            self.problems += [f"scenario: {p['message']}" for p in err.problems]
            return None

    def _translate(self, text: str) -> str:
        """A study's problem in the atlas's words: an axis is a grid or an optimize key."""
        if text.startswith("axes: "):
            return "grid x optimize: " + text[len("axes: "):].replace("cells", "scenarios (grid points x candidates)")
        if text.startswith("axis "):
            rest = text[len("axis "):]
            for path in sorted(self.grid_paths + self.optimize_paths, key=len, reverse=True):
                if rest.startswith(path):
                    section = "grid" if path in self.grid_paths else "optimize"
                    return f"{section} {rest}"
        return text.replace("(in cell ", "(in scenario ")

    # -- the grid and the candidates --------------------------------------------------------
    def _axes(self) -> list[tuple[str, tuple[Any, ...]]]:
        if self.study is None:
            raise AtlasError(self.problems or ["no base scenario"], source=self.source)
        return [(a.path, a.values) for a in self.study.axes]

    @property
    def design(self) -> dict[str, Any] | None:
        """A sampled grid's design (method, points, ranges: as a study manifest records it), else None."""
        assert self.study is not None
        return design_content(self.study.design, self.study.bounds) if self.study.design is not None else None

    @property
    def grid(self) -> list[tuple[str, tuple[Any, ...]]]:
        """The grid keys and their values, in the file's order (a sampled grid: each point's)."""
        return [(p, v) for p, v in self._axes() if p in self.grid_paths]

    @property
    def optimize(self) -> list[tuple[str, tuple[Any, ...]]]:
        """The settings to choose and their values, in the file's order."""
        return [(p, v) for p, v in self._axes() if p in self.optimize_paths]

    @cached_property
    def points(self) -> list[GridPoint]:
        """Every grid point (the product of the grid keys, the first slowest; or the sampled points)."""
        count = len(self.candidates)
        cells = self.study.cells if self.study is not None else []
        paths = [p for p, _ in self.grid]
        return [GridPoint(i, {p: cells[i * count].params[p] for p in paths}) for i in range(len(cells) // count)]

    @cached_property
    def candidates(self) -> list[dict[str, Any]]:
        """The candidate settings at each grid point (the product of the optimize keys)."""
        assert self.study is not None
        paths = [p for p, _ in self.optimize]
        count = math.prod(len(v) for _, v in self.optimize)
        return [{p: cell.params[p] for p in paths} for cell in self.study.cells[:count]]

    def cell(self, point: int, candidate: int) -> int:
        """The study cell of one grid point with one candidate."""
        return point * len(self.candidates) + candidate

    def scenario(self, point: int, candidate: int) -> Scenario:
        assert self.study is not None
        return self.study.cells[self.cell(point, candidate)].scenario

    def point_scenario(self, point: int) -> Scenario:
        """A grid point's scenario with the base's values of the optimize keys."""
        assert self.study is not None and self.study.base is not None
        scenario = self.study.base
        for path, value in self.points[point].params.items():
            scenario = scenario.set(path, value)
        return scenario

    def cost(self) -> int:
        """The replications the whole atlas runs (successive halving's schedule is fixed in advance)."""
        assert self.replications is not None and self.first_round is not None
        return len(self.points) * Halving.cost(len(self.candidates), self.first_round, self.replications)

    # -- checking and identity --------------------------------------------------------------
    def check(self) -> list[str]:
        """Every problem of the atlas file and of every scenario it runs, each once."""
        if self.study is None or self.problems:
            return list(self.problems)
        if self._checked is None:  # every scenario is checked by the core once
            self._checked = [self._translate(p) for p in self.study.check()]
        return list(self._checked)

    def validate(self) -> Atlas:
        problems = self.check()
        if problems:
            raise AtlasError(problems, source=self.source or self.name)
        return self

    @property
    def hash(self) -> str:
        """The identity of the atlas's data: its study's hash (base scenario, grid and optimize
        keys, seed). The objective and the halving schedule only choose which replications run,
        so a folder is reused when they change."""
        assert self.study is not None
        return self.study.hash

    def __repr__(self) -> str:
        keys = " x ".join(self.grid_paths) or "no grid"
        return f"Atlas({self.name!r}: {keys}; choosing {', '.join(self.optimize_paths)}; {self.objective})"


def load_atlas(name_or_path: str | os.PathLike[str], replications: int | None = None,
               seed: int | None = None) -> Atlas:
    """An atlas from a file path or a bundled atlas name (see :func:`atlas_names`). A file that
    cannot be read or is not valid TOML raises :class:`AtlasError`; the other problems are in
    ``atlas.problems`` and raised by :meth:`Atlas.validate`."""
    text_name = os.fspath(name_or_path)
    path = Path(text_name)
    if not path.is_file():
        stem = path.stem if path.suffix == ".toml" else path.name
        bundled = _atlases_dir().joinpath(f"{stem}.toml")
        if bundled.is_file() and not looks_like_path(text_name):
            base_dir = Path(str(bundled)).parent if isinstance(bundled, Path) else Path.cwd()
            return _from_text(bundled.read_text(encoding="utf-8"), base_dir, f"{stem}.toml", replications, seed)
        known = ", ".join(atlas_names()) or "none"
        raise AtlasError([f"atlas {text_name}: no such file, and not a bundled atlas ({known})"], head="")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        reason = err.strerror if isinstance(err, OSError) and err.strerror else str(err)
        raise AtlasError([f"{path}: cannot read: {reason}"], head="") from err
    return _from_text(text, path.parent, str(path), replications, seed)


def _from_text(text: str, base_dir: Path, source: str, replications: int | None, seed: int | None) -> Atlas:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise AtlasError([f"{source}: TOML syntax error: {err}"], head="") from err
    except RecursionError as err:
        raise AtlasError([f"{source}: nested too deeply to read"], head="") from err
    deep = [p["message"] for p in document_problems(data) if p["value"] == "..."]
    if deep:
        raise AtlasError(deep, head="")
    return Atlas(data, base_dir, source, replications=replications, seed=seed)
