"""One figure style for Figures 4-18 and the study figures: 7.0 in wide (double column), 8 pt sans-serif,
no LaTeX; strategies differ by line style as well as colour, so the figures read in greyscale.
Imports matplotlib only (no numba, no Hydra)."""

from __future__ import annotations

from .paper import STRATEGY_LABEL

WIDTH = 7.0  # in
STYLE = {
    "font.family": "DejaVu Sans",
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.labelsize": 8,
    "legend.fontsize": 7,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "lines.linewidth": 1.0,
    "axes.grid": True,
    "grid.linewidth": 0.3,
    "grid.alpha": 0.5,
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.02,
    "pdf.fonttype": 42,
    "svg.hashsalt": "replication",
}
# (label, colour, line style): distinct in colour and in greyscale
LINES = {
    "reference": ("reference", "black", (0, (1, 1))),
    "group2": (STRATEGY_LABEL["group2"], "#9e9e9e", (0, (5, 2))),
    "group1": (STRATEGY_LABEL["group1"], "#d95f02", (0, (6, 2, 1, 2))),
    "proposed": (STRATEGY_LABEL["proposed"], "#1f3c88", "-"),
}


def plot(ax, x, y, who: str, **kw):
    """A line in the style of ``who`` (a strategy or "reference")."""
    label, colour, ls = LINES[who]
    return ax.plot(x, y, color=colour, linestyle=ls, label=label, **kw)


def top_legend(fig, ax, ncol: int = 3, **kw):
    """The figure's legend above the panels: the entries of ``ax`` (one axes or several; each label once,
    in the order first met, so an entry drawn in one panel only still appears)."""
    entries = {}
    for a in ax if isinstance(ax, (list, tuple)) or hasattr(ax, "flat") else [ax]:
        for h, label in zip(*a.get_legend_handles_labels()):
            entries.setdefault(label, h)
    fig.legend(
        entries.values(), entries.keys(), loc="lower center", ncol=ncol, frameon=False, bbox_to_anchor=(0.5, 1.0), **kw
    )
