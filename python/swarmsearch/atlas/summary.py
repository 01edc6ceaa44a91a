"""What an atlas run gives: the best candidate at each grid point (:class:`PointResult`) and the
run as a whole (:class:`AtlasSummary`); :mod:`swarmsearch.atlas.run` makes them and
:mod:`swarmsearch.atlas.report` writes them."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = ["AtlasSummary", "PointResult"]


@dataclass
class PointResult:
    """The best candidate at one grid point. ``value`` is the objective (minutes for ``t95``, a
    probability for ``p95``) with its 95% interval; the runner-up's ``gap`` is how much worse it
    is, paired over the same replications, with its 95% half-width."""

    point: int
    params: dict[str, Any]
    best: dict[str, Any]
    value: float
    ci_low: float
    ci_high: float
    mean_t95_min: float
    t95_ci95_min: float
    p95: float
    replications: int
    runner_up: dict[str, Any] | None
    runner_up_value: float | None
    gap: float | None
    gap_ci95: float | None
    rounds: list[dict[str, Any]] = field(default_factory=list)


@dataclass
class AtlasSummary:
    """What :func:`run_atlas` did, and the atlas (``results``, one per grid point)."""

    out: Path
    name: str
    objective: str
    points: int
    candidates: int
    replications: int
    replications_planned: int
    replications_computed: int
    chunks_before: int
    chunks_computed: int
    wall_s: float
    mode: str
    workers: int
    results: list[PointResult]
