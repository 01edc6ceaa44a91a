"""The installed package's version (``swarmsearch.__version__``, run.json's ``swarmsearch``)."""

from importlib.metadata import PackageNotFoundError, version as _dist_version

try:
    __version__ = _dist_version("swarmsearch")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0+unknown"
