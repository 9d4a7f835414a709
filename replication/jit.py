"""The package's compiled functions: ``@njit(...)`` is ``numba.njit(cache=True, ...)`` with the compilation
cache in a folder of this exact source tree.

Why a folder per source tree.  numba decides whether a cached function is stale from the file that defines
it only, so ``closed_loop`` (engine/closed_loop.py) would keep an edited law (model/sliding_mode.py)
compiled in.  The cache therefore lives in a folder named by a hash of every source file of the package
(``source_hash``): any edit gives a new folder and a fresh compilation, for make, the tests and direct runs
alike.  The root is ``$REPLICATION_CACHE_DIR`` (made absolute; if unset or empty, ``.numba_cache/`` beside
the package, or ``~/.cache/replication`` if that is not writable).

Only the package's own functions.  numba fixes a function's cache folder when it is decorated; ``njit``
sets numba's ``CACHE_DIR`` to the folder, and its locators to ``TreeLocator`` only (when numba cannot
write there it would fall back to the in-tree ``__pycache__``, keyed on file contents, and run an edited
law's stale code), for that moment and restores both at once: another library's functions cache where they
would without this package, and importing the package changes no setting of the process.

Any copy of the same sources.  numba's own user-provided locator names a file's subfolder by a hash of its
absolute folder, so a copy of the tree elsewhere (a fresh clone, the tests' tree copies) compiled the closed
loop again (about 80 s) into the same hash folder; ``TreeLocator`` names it by the file's path inside the
package, so every copy of the same sources reads one compilation.  If
the folder cannot be created or written, the functions compile into a private temporary folder removed at
exit (no persistent cache; ``cache_problem()`` says why, and the runners print it); if not even that can be
written, the program stops with one line.
"""

from __future__ import annotations

import atexit
import hashlib
import os
import shutil
import tempfile
from functools import cache
from pathlib import Path

_PKG = Path(__file__).resolve().parent


def source_hash() -> str:
    """sha256 (16 hex digits) over the paths and bytes of every ``replication/**/*.py``."""
    h = hashlib.sha256()
    for f in sorted(_PKG.rglob("*.py")):
        h.update(f.relative_to(_PKG).as_posix().encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def cache_dir() -> Path:
    """The compilation cache folder of this exact source tree (whether or not it can be written)."""
    root = os.environ.get("REPLICATION_CACHE_DIR", "").strip() or None  # set but empty: not set
    if root is None:
        root = _PKG.parent / ".numba_cache"
        if not os.access(root if root.exists() else root.parent, os.W_OK):
            root = Path.home() / ".cache" / "replication"
    return Path(root).expanduser().absolute() / source_hash()  # one folder whatever a thread's working folder


def _unwritable(folder: Path) -> str | None:
    """None if ``folder`` can be created and written (as numba checks it: a temporary file), else why not."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()
    except OSError as exc:
        return exc.strerror or str(exc)
    return None


@cache
def _folder() -> tuple[Path, str | None]:
    """(the folder the package's functions cache in, why cache_dir() could not be used or None); decided once."""
    folder = cache_dir()
    problem = _unwritable(folder)
    if problem is not None:
        try:
            folder = Path(tempfile.mkdtemp(prefix=f"replication-uncached-{folder.name}-"))
        except OSError as exc:
            raise SystemExit(
                f"error: the compilation cache {folder} cannot be written ({problem}), nor a temporary "
                f"folder ({exc.strerror or exc}): set REPLICATION_CACHE_DIR to a writable folder"
            ) from None
        atexit.register(shutil.rmtree, folder, True)
    return folder, problem


def cache_folder() -> Path:
    """Where the package's compiled functions are cached in this process."""
    return _folder()[0]


def cache_problem() -> str | None:
    """Why the persistent cache folder cannot be used (then the cache is a temporary folder), or None."""
    return _folder()[1]


@cache
def _tree_locator():
    """numba's user-provided locator with the subfolder named by the path inside the package (made when
    numba asks for it: numba is imported only then)."""
    from numba.core.caching import UserProvidedCacheLocator

    class TreeLocator(UserProvidedCacheLocator):
        @classmethod
        def get_suitable_cache_subpath(cls, py_file):
            path = Path(py_file).resolve()
            if not path.is_relative_to(_PKG):  # pragma: no cover  (njit decorates the package's functions)
                return super().get_suitable_cache_subpath(py_file)
            return path.parent.relative_to(_PKG.parent).as_posix().replace("/", "_")

    return TreeLocator


def __getattr__(name: str):
    if name == "TreeLocator":  # numba imports it by name (numba.config.CACHE_LOCATOR_CLASSES)
        return _tree_locator()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def njit(**options):
    """``numba.njit(cache=True, **options)``, cached in ``cache_folder()`` (see the module docstring)."""
    import numba

    def decorate(function):
        saved = numba.config.CACHE_DIR, numba.config.CACHE_LOCATOR_CLASSES
        numba.config.CACHE_DIR, numba.config.CACHE_LOCATOR_CLASSES = str(cache_folder()), f"{__name__}.TreeLocator"
        try:
            return numba.njit(cache=True, **options)(function)
        finally:
            numba.config.CACHE_DIR, numba.config.CACHE_LOCATOR_CLASSES = saved

    return decorate
