"""The design atlas (issue #16, the thesis's recommendation VI.B): over a grid of lane
geometries and vehicle parameters, the best search settings (e.g. TBHC and sensor radius) at
every grid point, by the optimiser's successive halving with common random numbers.

* :mod:`.spec`: the atlas file (grid, optimize, objective): :func:`load_atlas`, :class:`Atlas`;
* :mod:`.run`: running it into a folder (a study store: resumable, local or Dask): :func:`run_atlas`;
* :mod:`.summary`: what a run gives (:class:`AtlasSummary`, a :class:`PointResult` per grid point);
* :mod:`.report`: ``atlas.parquet`` and ``atlas.html``.

The command is ``swarmsearch atlas`` (:mod:`swarmsearch.cli.atlas`); docs/atlas.md.
"""

from .run import run_atlas
from .spec import CONFIRM_REPLICATIONS, OBJECTIVES, Atlas, AtlasError, GridPoint, atlas_names, load_atlas
from .summary import AtlasSummary, PointResult

__all__ = ["Atlas", "AtlasError", "AtlasSummary", "GridPoint", "PointResult", "CONFIRM_REPLICATIONS", "OBJECTIVES",
           "atlas_names", "load_atlas", "run_atlas"]
