"""The bundled scenarios (``ss.scenarios``): ``load("surf-zone-thesis")`` reads one by name (or a
file by path), ``names()`` lists them, ``DEFAULT`` is the one a command runs without one.

Their files are the ``*.toml`` of the data folder ``scenarios/`` beside this module; reading
them is :mod:`swarmsearch.scenario`'s, and this module names those functions where
``import swarmsearch`` users have always found them.
"""

from .scenario import DEFAULT, load, names

__all__ = ["DEFAULT", "load", "names"]
