"""The ablation studies (conf/study/<name>.yaml), one module each: ``<name>.py`` defines
``summarize(df) -> StudySummary``: its figure and its caption (what is plotted, the fixed conditions and the
finding, every number computed from the table), from the study's job table (common.collect), drawn with
plotting.py in the visual language of style.py.  A study without its own module gets the generic summary
(common.generic_summary: RMS_xy against the first swept key, by strategy and path).

    python -m replication aggregate STUDY     # table, figure and REPORT.md section (aggregate.py)

Everything here reads result files only.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable

import pandas as pd

from .common import StudySummary, generic_summary


def summarizer(study: str) -> Callable[[pd.DataFrame], StudySummary]:
    """The ``summarize`` of module ``<study>.py`` of this package, or the generic one."""
    try:
        module = importlib.import_module(f"{__name__}.{study}")
    except ModuleNotFoundError as exc:
        if exc.name != f"{__name__}.{study}":
            raise
        return generic_summary
    return module.summarize
