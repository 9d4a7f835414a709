"""The one visual language of every figure of the package (Figures 4-18, the study figures, the readings
figure, one run's figure).  Every colour a figure module uses comes from here (tests/test_style.py fails on a
colour literal in a figure module).  The rules:

- a **strategy** is colour + line style together (``LINES``, from conf/controller/*.yaml ``style``), so a
  figure reads in greyscale too; the reference is black dotted;
- **NESO** is always the marker's shape: a circle without NESO, a square with it (``NESO_MARKER``), never
  the fill, a row or a column alone;
- **hollow** has one meaning: the same cell under the *comparison* setting a figure names (another reading,
  step or record rate: ``COMPARE``); every other marker is filled;
- **any other factor** (path, speed, a swept key, a signal of one run) is shown by marker shape
  (``MARKERS``, ``FACTOR_MARKERS``), grey level (``GREYS``) or panel, never by another colour;
- **axis breaks** (a 0 or "none" beside a log axis, the transient beside the rest of a run) are separate
  axes joined by two slashes (``break_marks``), never a made-up position on one axis;
- **failures** (diverged, never settled) go to a strip above the axes, as ``FAILED`` crosses in the
  strategy's colour, never into the data area; a run that finished but left the path is a ``LOST``
  pentagon there (not a diamond: that is a factor's second level);
- **maps**: one diverging map (``DIVERGING``, centred on 1 for a ratio, on 0 for a difference) whose two
  ends (``BETTER``, ``WORSE``) also colour signed bars; over-range cells get ``OVER``;
- **marks that are not data**: the disturbance window (``WINDOW``), the numerical floor (``FLOOR_BAND``),
  limit and default lines (``LIMIT``, ``DEFAULT``), thin guides labelled where they are drawn (``GUIDE``),
  the +-20 % band around the paper's values (``TOLERANCE``), a cell whose winner is not the paper's
  (``MISMATCH``);
- **verdicts** (the scorecard, the sensitivity map): the diverging map's two ends, light (holds: its
  "better" end, fails: its "worse" end), a share of readings on the map between them, ties and claims not
  judged in greys (``verdict_colour``).

7.0 in wide (double column), 8 pt sans-serif, no LaTeX.  Imports matplotlib only when a map is asked for
(no numba, no Hydra)."""

from __future__ import annotations

from . import layout

WIDTH = 7.0  # in
INK = "black"  # text, reference, limit and default lines
GREYS = ("black", "0.45", "0.7")  # grey levels of a non-strategy factor, darkest first
MUTED = "0.45"  # secondary text and annotations
WINDOW = dict(color="0.88", lw=0, zorder=0)  # the disturbance window (axvspan keywords)
FLOOR_BAND = dict(facecolor="white", edgecolor="0.55", hatch="////", lw=0, zorder=0.5)  # below the numerical floor
BELOW_FLOOR = dict(alpha=0.3)  # a line where it runs inside the numerical floor's band (the integrator's level)
LIMIT = dict(color=INK, lw=0.6, ls=(0, (4, 2)))  # a limit line (+-12 V supply, 2x "stops tracking", bound = T)
DEFAULT = dict(color=INK, lw=0.6, ls=":")  # the default value of a swept key
GUIDE = dict(color=MUTED, lw=0.5, ls="-", zorder=1)  # a guide that is not data (a reference slope), labelled in place
FAILED = dict(marker="x", ms=4, mew=1.1, ls="")  # a failed run in a failure strip (colour: its strategy's)
LOST = dict(marker="p", ms=4, mew=0, ls="")  # a run that left the path (strip; its strategy's colour)
NESO_MARKER = {False: "o", True: "s"}  # NESO off / on, in every figure that marks the NESO setting
COMPARE = dict(mfc="none")  # hollow: the comparison setting a figure names (best-fit reading, h/2, 100 Hz record)
# circles and squares mean NESO off / on only (NESO_MARKER); every other factor takes the other shapes
MARKERS = {"circle": "^", "eight": "D", "square": "v"}  # paths by marker
FACTOR_MARKERS = ("^", "D", "v", "P", "h", "*")  # the levels of any other factor, in order
DIVERGING = "PiYG_r"  # low (better, a ratio < 1) to high (worse); shares no hue with LINES
DIVERGING_WORDS = ("green", "pink")  # its low and high ends, as a caption names them
OVER = "#3b0a26"  # a cell beyond the map's range
TOLERANCE = dict(color="0.9", lw=0, zorder=0)  # the +-20 % band around the paper's values (axhspan keywords)
MISMATCH = dict(marker="x", ms=4, mew=1.0, ls="", color=INK)  # a cell-metric whose lowest strategy is not the paper's
TIE_GREY, UNJUDGED = "0.82", "0.96"  # a tie; n/a or not in the tables
CELL_GAP = "white"  # the gap between the cells of a grid of verdicts
ON_DARK = "white"  # text on a dark cell of a map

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
    # a line drawn without a colour is grey, never a colour that could read as a strategy
    "axes.prop_cycle": __import__("cycler").cycler(color=list(GREYS)),
    "image.cmap": DIVERGING,
    "hatch.linewidth": 0.4,
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.02,
    "pdf.fonttype": 42,
    "svg.hashsalt": "replication",
}
# Controllers without a ``style`` in their YAML take, in order, the (colour, dashes) pairs of spare_styles():
# hues apart from the paper's three and from the diverging map, with dash patterns none of them uses.
SPARE_COLOURS = ("#7570b3", "#e6ab02", "#17becf", "#8c564b", "#e7298a")
SPARE_DASHES = ((3, 1, 1, 1, 1, 1), (1, 1), (8, 2), (2, 3), (4, 1, 1, 1), (6, 3))


def spare_styles():
    """Every (colour, dashes) pair for controllers without a style of their own, without end and without
    repeating a pair: the colours and dash patterns in turn (their counts are coprime, so the first
    5 x 6 pairs are all different), then the same colours with ever longer dashes."""
    k = 0
    while True:
        n = len(SPARE_COLOURS) * len(SPARE_DASHES)
        colour = SPARE_COLOURS[k % len(SPARE_COLOURS)]
        dashes = SPARE_DASHES[k % len(SPARE_DASHES)] if k < n else (8 + k // len(SPARE_COLOURS), 2, 1, 2)
        yield colour, dashes
        k += 1


def _linestyle(dashes) -> object:
    return "-" if not dashes else (0, tuple(dashes))


def _lines() -> dict[str, tuple[str, str, object]]:
    """(label, colour, line style) of the reference and of every controller of conf/controller/."""
    out = {"reference": ("reference", INK, (0, (1, 1)))}
    declared = {c: layout.option("controller", c).get("style") for c in layout.controllers()}
    taken = {(d["colour"], tuple(d.get("dashes", []))) for d in declared.values() if d}
    hues, n = {c for c, _ in taken}, len(SPARE_COLOURS) * len(SPARE_DASHES)
    # a declared colour is skipped among the first n pairs only, so that the spares never run out
    spare = (s for i, s in enumerate(spare_styles()) if s not in taken and (s[0] not in hues or i >= n))
    for c, style in declared.items():
        colour, dashes = (style["colour"], style.get("dashes", [])) if style else next(spare)
        out[c] = (layout.label("controller", c), colour, _linestyle(dashes))
    return out


LINES = _lines()


def colour(who: str) -> str:
    """The colour of a strategy (or "reference")."""
    return LINES[who][1]


def name(who: str) -> str:
    """A strategy's short name, as the legends use it ("Group 1", "This Paper")."""
    return LINES[who][0].split(" (")[0]


def palette() -> set[str]:
    """Every colour this module hands out (the test of the visual language checks figures against it)."""
    return (
        {c for _, c, _ in LINES.values()}
        | set(GREYS)
        | {INK, MUTED, OVER, ON_DARK, WINDOW["color"], FLOOR_BAND["edgecolor"], TOLERANCE["color"]}
        | {TIE_GREY, UNJUDGED, CELL_GAP}
    )


def ordered(names) -> list[str]:
    """Strategy names in the order figures draw them: the paper's three in its tables' column order, then
    every other controller by name (so a study draws every controller it ran)."""
    from .paper import STRATEGIES

    names = set(names)
    return [s for s in STRATEGIES if s in names] + sorted(names - set(STRATEGIES))


def plot(ax, x, y, who: str, **kw):
    """A line in the style of ``who`` (a strategy or "reference")."""
    label, c, ls = LINES[who]
    kw.setdefault("label", label)
    kw["linestyle"] = kw.pop("ls", kw.get("linestyle", ls))  # markers alone: ls="" overrides the strategy's
    return ax.plot(x, y, color=c, **kw)


def break_gap(ax, a: float, b: float, size: float = 6.0) -> None:
    """An axis break inside one axes: the stretch [a, b] of its width (axes fraction) covered by a white band
    over the data, the grid and both spines, two slashes at each of its edges, top and bottom; ``size`` in
    points."""
    from matplotlib.patches import Rectangle

    ax.add_patch(
        Rectangle(
            (a, -0.03),
            b - a,
            1.06,
            transform=ax.transAxes,
            facecolor=CELL_GAP,
            edgecolor="none",
            zorder=20,
            clip_on=False,
        )
    )
    kw = dict(marker=[(-1, -1.6), (1, 1.6)], markersize=size, ls="", color=INK, mew=0.8, clip_on=False, zorder=21)
    ax.plot([a, a, b, b], [0, 1, 0, 1], transform=ax.transAxes, label="_break", **kw)


def break_marks(left, right, size: float = 6.0) -> None:
    """The two slashes of an axis break between two axes side by side (``left``'s right spine and
    ``right``'s left spine hidden), at the top and bottom of the gap; ``size`` in points."""
    left.spines["right"].set_visible(False)
    right.spines["left"].set_visible(False)
    right.tick_params(axis="y", which="both", left=False)
    kw = dict(marker=[(-1, -1.6), (1, 1.6)], markersize=size, ls="", color=INK, mew=0.8, clip_on=False)
    left.plot([1, 1], [0, 1], transform=left.transAxes, label="_break", **kw)
    right.plot([0, 0], [0, 1], transform=right.transAxes, label="_break", **kw)


def diverging(n: int = 256):
    """The diverging colormap, with ``OVER`` for values above its range."""
    import matplotlib

    cmap = matplotlib.colormaps[DIVERGING].resampled(n).with_extremes(over=OVER)
    return cmap


def ends() -> tuple[str, str]:
    """(BETTER, WORSE): the two ends of the diverging map as hex colours, for signed bars."""
    from matplotlib.colors import to_hex

    cmap = diverging()
    return to_hex(cmap(0.15)), to_hex(cmap(0.85))


def log_ratio_range(ratios, step: float = 0.5) -> float:
    """Half-range L (in decades) of a map of log10(ratio) centred on 1: the largest |log10 r| of the data,
    rounded up to ``step`` decades, so that the colours cover the data and 2x and 1/2x look alike."""
    import math

    import numpy as np

    r = np.asarray(ratios, dtype=float)
    r = r[np.isfinite(r) & (r > 0)]
    top = float(np.abs(np.log10(r)).max()) if r.size else step
    return max(step, math.ceil(top / step - 1e-9) * step)


def top_legend(fig, ax, ncol: int = 3, **kw):
    """The figure's legend above the panels: the entries of ``ax`` (one axes or several; each label once, so
    an entry drawn in one panel only still appears): the strategies and the reference first, in
    the paper's order, then the other entries in the order first met."""
    entries = {}
    for a in ax if isinstance(ax, (list, tuple)) or hasattr(ax, "flat") else [ax]:
        for h, label in zip(*a.get_legend_handles_labels()):
            if not label.startswith("_"):
                entries.setdefault(label, h)
    from .paper import STRATEGIES

    first = [*STRATEGIES, *(k for k in LINES if k not in STRATEGIES and k != "reference"), "reference"]
    rank = {LINES[k][0]: i for i, k in enumerate(first)}
    order = sorted(entries, key=lambda label: rank.get(label, len(rank) + list(entries).index(label)))
    return fig.legend(
        [entries[k] for k in order],
        order,
        loc="lower center",
        ncol=ncol,
        frameon=False,
        bbox_to_anchor=(0.5, 1.0),
        **kw,
    )


def verdict_colour(verdict: str | float) -> str:
    """The fill of a verdict: "holds" and "fails" the diverging map's light ends, a share of readings (0..1)
    where a claim holds the map between them, "tie" and anything not judged in greys."""
    from matplotlib.colors import to_hex

    share = {"holds": 1.0, "fails": 0.0}.get(verdict, verdict) if isinstance(verdict, str) else verdict
    if isinstance(share, str):
        return TIE_GREY if share == "tie" else UNJUDGED
    return to_hex(diverging()(0.3 + 0.4 * (1 - float(share))))
