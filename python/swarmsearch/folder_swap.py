"""Replacing a result's folder whole: what ``swarmsearch run --out DIR --force`` and
``Result.save(DIR, overwrite=True)`` write through.

The new result is written into a sibling folder (same parent, ``.NAME.partial-PID``) and swapped
in only once complete, so that a kill at any moment leaves the old result or the new one in
``DIR``, never a mix of the two (a kill before the swap leaves the old result and a stray
``.NAME.partial-PID`` beside it, which may be removed). On Linux the swap is one atomic
``renameat2(RENAME_EXCHANGE)``; elsewhere the old folder is renamed aside and the new one renamed
in, two renames apart. ``DIR`` given through a symlink: the link is kept and the folder it points
to is the one replaced. A folder that is missing or empty holds nothing to refuse.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import sys
from pathlib import Path
from types import TracebackType


class FolderInUseError(FileExistsError):
    """A folder that already holds files, given where a result is to be written without
    ``overwrite`` (``--force``)."""


def target(folder: str | os.PathLike[str]) -> Path:
    """The folder a result written to ``folder`` ends up in (a symlink: the folder it points to)."""
    return Path(os.path.realpath(folder))


def holds_files(folder: str | os.PathLike[str]) -> bool:
    """Whether ``folder`` (through a symlink, the folder it points to) exists and is not empty."""
    path = target(folder)
    if not path.is_dir():
        return path.exists()
    with os.scandir(path) as entries:
        return any(True for _ in entries)


def _exchange(a: Path, b: Path) -> bool:
    """Swap the two paths atomically (Linux's renameat2 RENAME_EXCHANGE); False where it can't."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    renameat2.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    if renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    return False  # (EINVAL, ENOSYS: a file system or kernel without it; the renames below)


def swap_in(partial: Path, final: Path) -> None:
    """Put the complete folder ``partial`` at ``final``; the folder there before is removed."""
    if not holds_files(final):
        os.rename(partial, final)  # (nothing there, or an empty folder: one rename)
        return
    if _exchange(partial, final):
        shutil.rmtree(partial)  # (now the old folder)
        return
    aside = final.with_name(f".{final.name}.old-{os.getpid()}")
    os.rename(final, aside)
    os.rename(partial, final)
    shutil.rmtree(aside)


class ReplacedFolder:
    """``with ReplacedFolder(DIR, overwrite) as folder:`` write the result into ``folder.partial``,
    call ``folder.complete()`` once every file is there; on leaving, a complete folder is swapped
    in at ``DIR`` (even when what follows ``complete()`` raises), an incomplete one removed.
    A ``DIR`` that holds files is refused (:class:`FolderInUseError`) unless ``overwrite``."""

    def __init__(self, folder: str | os.PathLike[str], overwrite: bool = False, what: str = ""):
        self.given = Path(folder)
        self.final = target(folder)
        if self.final.exists() and not self.final.is_dir():
            raise FolderInUseError(f"{what}{self.given}: exists and is not a folder")
        if holds_files(folder) and not overwrite:
            link = f" (a link to {self.final})" if self.given.is_symlink() else ""
            raise FolderInUseError(f"{what}{self.given}{link} already holds files (a result?); pass "
                                   f"{'--force' if what else 'overwrite=True'} to replace it, or choose another folder")
        self.partial = self.final.with_name(f".{self.final.name}.partial-{os.getpid()}")
        self._complete = False

    def __enter__(self) -> ReplacedFolder:
        self.final.parent.mkdir(parents=True, exist_ok=True)
        if self.partial.exists():
            shutil.rmtree(self.partial)
        self.partial.mkdir()
        return self

    def complete(self) -> None:
        """Every file of the new result is in ``partial``: swap it in on leaving."""
        self._complete = True

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 trace: TracebackType | None) -> None:
        if self._complete:
            swap_in(self.partial, self.final)
        else:
            shutil.rmtree(self.partial, ignore_errors=True)
