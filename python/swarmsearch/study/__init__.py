"""Studies: a parameter matrix over a scenario, run locally or on a Dask cluster, resumable.

* :mod:`.spec`: the study file (parsing, axes, cells, hash): :func:`load_study`, :class:`Study`;
* :mod:`.run`: running it into a folder, chunk by chunk: :func:`run_study`;
* :mod:`.store`: the folder's files, written atomically (the writer);
* :mod:`.data`: reading a folder back, per-cell statistics: :func:`open_study`, :class:`StudyData`;
* :mod:`.report`: HTML / Markdown reports of study folders (:mod:`.labels`, :mod:`.tables`: their pieces);
* :mod:`.optimize`: beyond the thesis, the best TBHC and the smallest sufficient fleet.

The commands (``swarmsearch study``, ``report``, ``optimize``) are in :mod:`swarmsearch.cli`; a
matrix run in memory from Python, as tidy tables, is :func:`swarmsearch.sweep` (:mod:`swarmsearch.sweep`).
"""

from .axes import MAX_CELLS, RANGE_KEYS, expand_axis
from .data import StudyData, open_study
from .run import RunSummary, run_study
from .errors import EXIT_FAILED, EXIT_OK, EXIT_USAGE, ChunkFailedError, DaskMissingError, StudyError
from .spec import (
    DEFAULT_REPLICATIONS,
    DEFAULT_SEED,
    HASH_FORMAT,
    MAX_CHUNK,
    MAX_SEED,
    STUDY_KEYS,
    Axis,
    Cell,
    Study,
    load_study,
    study_names,
)
from .store import StudyStore, StudyStoreError

__all__ = [
    "DEFAULT_REPLICATIONS", "DEFAULT_SEED", "EXIT_FAILED", "EXIT_OK", "EXIT_USAGE", "HASH_FORMAT", "MAX_CELLS",
    "MAX_CHUNK", "MAX_SEED", "RANGE_KEYS", "STUDY_KEYS",
    "Axis", "Cell", "Study", "StudyError", "DaskMissingError", "ChunkFailedError", "load_study", "study_names",
    "expand_axis", "open_study", "StudyData", "run_study", "RunSummary", "StudyStore", "StudyStoreError",
]
