"""Atomic output writing: every file is written under a temporary name and renamed into place, so an
interrupted ``make`` never leaves a half-written figure, table, report or result that a later ``make``
would take as done; the temporary file is removed if the write is interrupted (Ctrl-C included).
Figures carry no timestamps, so a rebuild is byte-identical."""

from __future__ import annotations

import errno
import os
import sys
from collections.abc import Callable
from pathlib import Path


def atomic_write(path: str | os.PathLike, write: Callable[[Path], None]) -> Path:
    """``write(tmp)`` then rename tmp to ``path``; tmp (unique to this process and thread) never survives."""
    import threading

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{path.name}.{os.getpid()}.{threading.get_ident()}.tmp")
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException as exc:
        tmp.unlink(missing_ok=True)
        if isinstance(exc, OSError) and exc.filename in (None, str(tmp)):  # a write through a handle names none
            exc.filename = str(path)
        raise
    return path


# what a failed write says (a full disk, a read-only tree, a quota): cannot_write gives it one line
WRITE_ERRORS = (errno.ENOSPC, errno.EROFS, errno.EACCES, errno.EPERM, errno.EDQUOT, errno.EFBIG)


def cannot_write(exc: BaseException, what: str = "free space or choose a writable folder, and rerun") -> str | None:
    """``error: cannot write <file>: <reason>: <what to do>`` for a failed write, None for any other error."""
    if not isinstance(exc, OSError) or exc.errno not in WRITE_ERRORS:
        return None
    return f"error: cannot write {exc.filename or 'a file'}: {exc.strerror or exc}: {what}"


def exit_status(run: Callable[[], int], what: str) -> int:
    """``run()``'s exit status, or 2 with one line on stderr for a SystemExit that carries a message (the
    tool's own refusal) or a write that failed (cannot_write; ``what`` says what to do).  Any other error
    propagates: a traceback is a bug to see, not a message to hide."""
    try:
        return run()
    except SystemExit as exc:
        if not isinstance(exc.code, str):
            raise
        print(exc.code, file=sys.stderr)
        return 2
    except OSError as exc:
        if (message := cannot_write(exc, what)) is None:
            raise
        print(message, file=sys.stderr)
        return 2


def require_writable(folder: str | os.PathLike, key: str = "out_dir") -> Path:
    """The folder, created if missing; ConfigError naming ``key`` if it is empty (it would be the working
    folder) or cannot be a writable directory (with the system's reason, e.g. a name too long)."""
    from .schema import ConfigError

    if not str(folder).strip():
        raise ConfigError(f"config key '{key}' is empty: name a folder, e.g. {key}=results/mine")
    folder = Path(folder)
    try:
        if folder.is_symlink() and not folder.exists():  # mkdir says only "File exists"
            raise ConfigError(
                f"config key '{key}' = '{folder}' is a symbolic link to {os.readlink(folder)}, which does not "
                "exist: create that folder, or name another"
            )
        folder.mkdir(parents=True, exist_ok=True)
        usable = folder.is_dir() and os.access(folder, os.W_OK)
        reason = "" if usable else ": it cannot be written"
    except OSError as exc:
        usable, reason = False, f": {exc.strerror or exc}"
    if not usable:
        raise ConfigError(f"config key '{key}' = '{folder}' is not a writable folder{reason}")
    return folder


def write_text(path: str | os.PathLike, text: str) -> Path:
    return atomic_write(path, lambda tmp: tmp.write_text(text))


def save_figure(fig, stem: str | os.PathLike, formats: tuple[str, ...] = ("pdf", "png"), dpi: int = 200) -> list[Path]:
    """Save ``fig`` as stem.pdf and stem.png (metadata without dates)."""
    out = []
    for fmt in formats:
        meta = {"CreationDate": None} if fmt == "pdf" else {"Software": None}
        out.append(
            atomic_write(
                f"{stem}.{fmt}", lambda tmp, fmt=fmt, meta=meta: fig.savefig(tmp, format=fmt, dpi=dpi, metadata=meta)
            )
        )
    return out
