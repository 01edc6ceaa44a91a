"""The model adapters: from a scenario's top-level ``kind`` to everything the package does
differently for that kind.

An adapter (a :class:`~swarmsearch.models.base.Model`) says how the engine's chunks become a
result, the run's table, the study's Parquet tables and per-cell measures, and the study report's
tables and figures. What a kind is and supports, as plain data, is :mod:`swarmsearch.kinds`.

Adding a model kind: one :class:`~swarmsearch.kinds.Kind`, one adapter module here (a ``MODEL``
object) and one line in ``_ADAPTERS``.
"""

from __future__ import annotations

from typing import Any

from ..kinds import DEFAULT_KIND, NAMES as KINDS, kind_of, manifest_kind
from . import land, lane
from .base import Model

__all__ = ["DEFAULT_KIND", "KINDS", "Model", "adapter", "kind_of", "manifest_kind", "of"]

_ADAPTERS: dict[str, Model] = {model.kind: model for model in (lane.MODEL, land.MODEL)}


def adapter(kind: str) -> Model:
    """The adapter of ``kind``; KeyError for a kind this package does not know."""
    return _ADAPTERS[kind]


def of(scenario: Any) -> Model:
    """The adapter of a scenario (a Scenario or its dict). A Scenario of an unknown kind raises
    its ScenarioError (which lists every problem), a dict a KeyError."""
    kind = kind_of(scenario)
    if kind not in _ADAPTERS and hasattr(scenario, "validate"):
        scenario.validate()
    return adapter(kind)
