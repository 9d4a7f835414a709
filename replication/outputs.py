"""Atomic output writing: every file is written under a temporary name and renamed into place, so an
interrupted ``make`` never leaves a half-written figure, table or report that a later ``make`` would
take as done.  Figures carry no timestamps, so a rebuild is byte-identical."""

from __future__ import annotations

import os
from pathlib import Path


def write_text(path: str | os.PathLike, text: str) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
    return path


def save_figure(fig, stem: str | os.PathLike, formats: tuple[str, ...] = ("pdf", "png"), dpi: int = 200) -> list[Path]:
    """Save ``fig`` as stem.pdf and stem.png (metadata without dates)."""
    out = []
    for fmt in formats:
        path = Path(f"{stem}.{fmt}")
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp")
        meta = {"CreationDate": None} if fmt == "pdf" else {"Software": None}
        fig.savefig(tmp, format=fmt, dpi=dpi, metadata=meta)
        os.replace(tmp, path)
        out.append(path)
    return out
