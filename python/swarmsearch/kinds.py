"""The model kinds as plain data: each kind's name, its bundled default scenario and what it supports.

A scenario's top-level ``kind`` names its model: the surf-zone lane (no ``kind``, or
``kind = "lane"``) or the land UXO field (``kind = "land-puca"``). What the package does
differently for a kind lives in that kind's adapter (:mod:`swarmsearch.models`); this module
is the data every layer may read without importing an adapter: whether a run of the kind can
keep a trace for the replay, record coverage maps or be searched by ``swarmsearch optimize``,
and the shape of its results and traces.

Adding a model kind: one :class:`Kind` here and one adapter in ``models/``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

LANE = "lane"
LAND = "land-puca"
DEFAULT_KIND = LANE  # a scenario without ``kind`` is the surf-zone lane


@dataclass(frozen=True)
class Kind:
    """What one model kind is and supports."""

    name: str               #: the scenario's top-level ``kind``
    scenario: str           #: the bundled scenario of this kind (the fallback of "did you mean")
    replay: bool            #: a run can keep a trace for the HTML replay (``--trace``)
    coverage: bool          #: a run can record coverage maps (``--coverage``)
    optimizable: bool       #: ``swarmsearch optimize`` searches it
    targets_per_replication: bool  #: its targets are rows per (replication, target), drawn anew each replication
    maps_obstacles: bool    #: a result keeps per-obstacle rows and the obstacles mapped by each minute
    trace: str              #: the layout of its traces (:mod:`swarmsearch.replay.traces`): "lane" or "field"


KINDS: dict[str, Kind] = {
    LANE: Kind(LANE, "surf-zone-thesis", replay=True, coverage=True, optimizable=True,
               targets_per_replication=False, maps_obstacles=True, trace="lane"),
    LAND: Kind(LAND, "land-puca-thesis", replay=True, coverage=False, optimizable=False,
               targets_per_replication=True, maps_obstacles=False, trace="field"),
}

NAMES = tuple(KINDS)
DEFAULT_SCENARIO = KINDS[DEFAULT_KIND].scenario  # what a command runs without a scenario


def kind_of(scenario: Any) -> str:
    """A scenario's kind: its top-level ``kind`` (a Scenario, a dict or a trace), the lane without one."""
    return str(scenario.get("kind", DEFAULT_KIND))


def of(kind: str) -> Kind:
    """The :class:`Kind` named ``kind``; KeyError for a kind this package does not know."""
    return KINDS[kind]


def lookup(kind: str) -> Kind:
    """The :class:`Kind` named ``kind``; the default kind (the lane) for a kind this package does not
    know (a scenario being checked, a file from elsewhere)."""
    return KINDS.get(kind, KINDS[DEFAULT_KIND])


def manifest_kind(manifest: Mapping[str, Any]) -> str:
    """A study manifest's scenario kind; folders from before land studies have none (lane)."""
    kind = manifest.get("scenario_kind")
    if kind is None:
        scenario = manifest.get("content", {}).get("scenario", {})
        kind = kind_of(scenario) if isinstance(scenario, Mapping) else DEFAULT_KIND
    return str(kind)
