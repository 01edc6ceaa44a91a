"""Access to the compiled engine, ``swarmsearch._core`` (the PyO3 binding of swarmsearch-core).

Imported on first use, so that ``swarmsearch --help`` or reading a scenario works even
where the extension has not been built, and the error then says how to build it.
"""

from __future__ import annotations

import importlib
from types import ModuleType

_BUILD_HINT = (
    "the compiled engine swarmsearch._core is not available; build and install it with "
    "`pip install .` (or `maturin develop` inside a virtual environment)"
)


class EngineMissingError(RuntimeError):
    """The compiled extension module could not be imported."""


def core() -> ModuleType:
    """Return the ``swarmsearch._core`` module, importing it on first use."""
    try:
        return importlib.import_module("swarmsearch._core")
    except ImportError as err:
        raise EngineMissingError(f"{_BUILD_HINT} ({err})") from err


def core_version() -> str:
    """The engine's version string, or ``"not built"``."""
    try:
        return str(core().version())
    except EngineMissingError:
        return "not built"
