"""Modules that register themselves by being imported: ``import_all`` imports every submodule of a
package, so that adding a path (model/paths/<name>.py) needs no list to be edited.  make.py reads a call
``import_all(__name__)`` as an import of every submodule (the Make rules depend on them)."""

from __future__ import annotations

import importlib
import pkgutil
import sys


def import_all(package: str) -> list:
    """Import every submodule of ``package`` (sorted by name) and return them."""
    path = sys.modules[package].__path__
    return [
        importlib.import_module(f"{package}.{m.name}") for m in sorted(pkgutil.iter_modules(path), key=lambda m: m.name)
    ]
