"""One figure style for Figures 4-18 and the study figures: 7.0 in wide (double column), 8 pt sans-serif,
no LaTeX; strategies differ by line style as well as colour, so the figures read in greyscale.
Imports matplotlib only (no numba, no Hydra)."""

from __future__ import annotations

from . import layout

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
# Controllers without a ``style`` in their YAML take the first of these (colour, dashes) that no other
# controller uses: distinct in colour and in greyscale from the paper's three.
SPARE_STYLES = (("#1b9e77", (3, 1, 1, 1, 1, 1)), ("#e7298a", (1, 1)), ("#66a61e", (8, 2)), ("#a6761d", (2, 3)))


def _linestyle(dashes) -> object:
    return "-" if not dashes else (0, tuple(dashes))


def _lines() -> dict[str, tuple[str, str, object]]:
    """(label, colour, line style) of the reference and of every controller of conf/controller/."""
    out = {"reference": ("reference", "black", (0, (1, 1)))}
    declared = {c: layout.option("controller", c).get("style") for c in layout.controllers()}
    spare = [s for s in SPARE_STYLES if s[0] not in {d["colour"] for d in declared.values() if d}]
    for c, style in declared.items():
        colour, dashes = (style["colour"], style.get("dashes", [])) if style else spare.pop(0)
        out[c] = (layout.label("controller", c), colour, _linestyle(dashes))
    return out


LINES = _lines()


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
