"""The errors of a bad argument to a run, and the one check of a whole-number argument."""

from __future__ import annotations

import numbers
from typing import Any


class RunArgumentError(ValueError):
    """A bad ``replications``, ``seed``, ``threads`` or ``chunk`` argument to :func:`swarmsearch.run`."""


def whole_number(name: str, value: Any, low: int, high: int | None = None,
                 error: type[Exception] = RunArgumentError) -> int:
    """``value`` as an int in [low, high] (no upper bound: ``high`` None), else ``error`` naming
    the argument."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise error(f"{name} must be a whole number, not {value!r}")
    value = int(value)
    if value < low or (high is not None and value > high):
        span = f">= {low}" if high is None else f"in [{low}, {high}]"
        raise error(f"{name} must be {span}, not {value}")
    return value
