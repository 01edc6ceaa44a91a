"""The compiled engine, ``swarmsearch._core`` (the PyO3 binding of swarmsearch-core), and the
package's calls into it: :func:`check`, :func:`resolve`, :func:`run_chunk`, :func:`trace`,
:func:`targets`, and the seed's bound :data:`MAX_SEED`.

This is the only module that imports the extension. It is imported on first use, so that
``swarmsearch --help`` or reading a scenario works even where the extension has not been
built, and the error then says how to build it.
"""

from __future__ import annotations

import importlib
from types import ModuleType
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from .scenario import Scenario

MAX_SEED = 2**64 - 1  # the engine's seed is a u64
EXTENSION = "swarmsearch._core"  # the compiled module (built by maturin, not a source of this package)

_BUILD_HINT = (
    "the compiled engine swarmsearch._core is not available; build and install it with "
    "`pip install .` (or `maturin develop` inside a virtual environment)"
)


class EngineMissingError(RuntimeError):
    """The compiled extension module could not be imported."""


def core() -> ModuleType:
    """Return the compiled module ``swarmsearch._core``, importing it on first use."""
    try:
        return importlib.import_module(EXTENSION)
    except ImportError as err:
        raise EngineMissingError(f"{_BUILD_HINT} ({err})") from err


def core_version() -> str:
    """The engine's version string, or ``"not built"``."""
    try:
        return str(core().version())
    except EngineMissingError:
        return "not built"


def check(scenario_json: str, base_dir: str) -> list[dict[str, Any]]:
    """Every problem the engine finds in a scenario's JSON (``[]``: valid)."""
    return core().check(scenario_json, base_dir)


def resolve(scenario_json: str, base_dir: str) -> str:
    """A scenario's JSON with every default filled in (the engine's reading of it)."""
    return core().resolve(scenario_json, base_dir)


def run_chunk(scenario_json: str, base_dir: str, seed: int, first: int, count: int, threads: int,
              coverage: tuple[float, list[int]] | None = None) -> dict[str, Any]:
    """The engine's results of replications ``first .. first + count - 1`` on ``threads`` threads
    (0: all cores); ``coverage`` = (cell size in m, times in s) also records the coverage maps."""
    if coverage is None:
        return core().run_chunk(scenario_json, base_dir, seed, first, count, threads)
    return core().run_chunk(scenario_json, base_dir, seed, first, count, threads, coverage[0], coverage[1])


def trace(scenario: Scenario, seed: int, replication: int, every_s: int = 1) -> dict[str, Any]:
    """The engine's trace of one replication (either kind), straight from the engine: frames of
    poses and modes every ``every_s`` seconds, the layout, the targets. Validates ``scenario``."""
    scenario.validate()
    return core().trace(scenario.to_json(), str(scenario.base_dir), int(seed), int(replication), int(every_s))


def targets(scenario: Scenario) -> dict[str, Any]:
    """The engine's targets of a scenario: positions and kinds."""
    return core().targets(scenario.to_json(), str(scenario.base_dir))
