"""The model kinds: a registry from a scenario's top-level ``kind`` to its adapter.

An adapter (a :class:`~swarmsearch.models.base.Model`) is everything the package does
differently for one kind: how the engine's chunks become a result, the run's table, the
study's Parquet tables and per-cell measures, and the study report's tables and figures.
Nothing outside this package asks which kind it has; it asks the adapter.

Adding a model kind: one adapter module here (a ``MODEL`` object) and one line in ``_REGISTRY``.
The adapters are imported on first use (``import swarmsearch`` stays light).
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from .base import Model

DEFAULT_KIND = "lane"  # a scenario without ``kind`` is the surf-zone lane

_REGISTRY = {
    "lane": "lane",        # the surf-zone lane (thesis ch. IV-V.C): models/lane.py
    "land-puca": "land",   # the land UXO field (thesis ch. II-III, V.B): models/land.py
}

KINDS = tuple(_REGISTRY)


def adapter(kind: str) -> Model:
    """The adapter of ``kind``; KeyError for a kind this package does not know."""
    module = importlib.import_module(f".{_REGISTRY[kind]}", __name__)
    return module.MODEL


def kind_of(scenario: Any) -> str:
    """A scenario's kind: its top-level ``kind`` (a Scenario or a dict), the lane without one."""
    return str(scenario.get("kind", DEFAULT_KIND))


def of(scenario: Any) -> Model:
    """The adapter of a scenario (a Scenario or its dict). A Scenario of an unknown kind raises
    its ScenarioError (which lists every problem), a dict a KeyError."""
    kind = kind_of(scenario)
    if kind not in _REGISTRY and hasattr(scenario, "validate"):
        scenario.validate()
    return adapter(kind)


def manifest_kind(manifest: Mapping[str, Any]) -> str:
    """A study manifest's scenario kind; folders from before land studies have none (lane)."""
    kind = manifest.get("scenario_kind")
    if kind is None:
        scenario = manifest.get("content", {}).get("scenario", {})
        kind = kind_of(scenario) if isinstance(scenario, Mapping) else DEFAULT_KIND
    return str(kind)
