"""Bundled scenarios (the ``*.toml`` files beside this module).

``load("surf-zone-thesis")`` reads a bundled scenario by name; ``load("my.toml")`` reads
a file. ``names()`` lists the bundled ones.
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

from ..scenario import Scenario, ScenarioError, problem

DEFAULT = "surf-zone-thesis"


def _bundle():
    return resources.files(__name__)


def names() -> list[str]:
    """The bundled scenario names, sorted (file names without ``.toml``)."""
    return sorted(
        entry.name[: -len(".toml")]
        for entry in _bundle().iterdir()
        if entry.is_file() and entry.name.endswith(".toml")
    )


def _looks_like_path(name: str) -> bool:
    return name.endswith(".toml") or os.sep in name or "/" in name or Path(name).exists()


def load(name_or_path: str | os.PathLike[str]) -> Scenario:
    """A bundled scenario by name, or a scenario file by path."""
    if isinstance(name_or_path, os.PathLike) or _looks_like_path(str(name_or_path)):
        return Scenario.from_toml(Path(name_or_path))
    name = str(name_or_path)
    entry = _bundle() / f"{name}.toml"
    if not entry.is_file():
        known = ", ".join(names()) or "none"
        raise ScenarioError(
            [problem("scenario", name, f"a bundled scenario name ({known}) or a path to a .toml file")]
        )
    if isinstance(entry, Path):
        return Scenario.from_toml(entry)
    # Bundled inside an archive: no directory on disk, so file paths resolve from the cwd.
    return Scenario.from_toml_text(entry.read_text(encoding="utf-8"), source=f"{name}.toml")
