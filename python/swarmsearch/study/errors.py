"""What can go wrong with a study or an atlas, and the command's exit codes for it."""

from __future__ import annotations

from collections.abc import Sequence

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_USAGE = 2


class StudyError(ValueError):
    """A study that cannot be run as asked; ``.problems`` lists every problem found."""

    def __init__(self, problems: Sequence[str] | str, source: str | None = None, head: str | None = None):
        self.problems = [problems] if isinstance(problems, str) else list(problems)
        self.source = source
        if head is None:
            count = len(self.problems)
            where = f" {source}" if source else ""
            head = f"invalid study{where} ({count} problem{'s' if count != 1 else ''}):"
        self.head = head
        lines = [head] + [f"  - {p}" for p in self.problems] if head else self.problems
        super().__init__("\n".join(lines))


class DaskMissingError(RuntimeError):
    """``--dask`` was asked for but dask / distributed are not installed."""


class ChunkFailedError(RuntimeError):
    """A chunk failed on a Dask worker (the engine missing there, a worker error...)."""
