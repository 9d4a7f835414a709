"""One visual language (style.py): no figure module picks a colour or a colormap of its own, the default
colour cycle is grey (a line without a colour never reads as a strategy), and the strategies, the greys and
the diverging map stay apart."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import matplotlib
import pytest
from matplotlib.colors import to_hex, to_rgb

from replication import style

ROOT = Path(__file__).resolve().parent.parent / "replication"
# the modules that draw (those that import matplotlib) and the style-driven helpers beside them
FIGURE_MODULES = sorted(
    p
    for p in [*(ROOT / "reporting").glob("*.py"), *(ROOT / "analysis" / "studies").glob("*.py")]
    if "matplotlib" in p.read_text() or "style import" in p.read_text()
)
COLOUR_KEYS = {
    "color",
    "colour",
    "colors",
    "c",
    "ec",
    "fc",
    "edgecolor",
    "facecolor",
    "mfc",
    "mec",
    "markerfacecolor",
    "markeredgecolor",
    "markerfacecoloralt",
    "cmap",
}
ALLOWED = {"none"}  # hollow markers and unfilled patches: the absence of a colour
HEX = re.compile(r"^#(?:[0-9a-fA-F]{3}|[0-9a-fA-F]{6}|[0-9a-fA-F]{8})$")
FMT = re.compile(r"^[.,ov^<>1-4sp*hH+xXDd|_:-]*[bgrcmykw][.,ov^<>1-4sp*hH+xXDd|_:-]*$")


def violations(source: str) -> list[str]:
    """Colours a module picks itself: a colour keyword given a literal, a hex colour or a colormap name
    anywhere as a string, a plot format string with a colour letter."""
    cmaps = set(matplotlib.colormaps)
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.keyword) and node.arg in COLOUR_KEYS:
            v = node.value
            literal = isinstance(v, ast.Constant) or (
                isinstance(v, ast.Tuple) and all(isinstance(e, ast.Constant) for e in v.elts)
            )
            if literal and not (isinstance(v, ast.Constant) and v.value in ALLOWED):
                found.append(f"line {node.value.lineno}: {node.arg}={ast.unparse(v)}")
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            s = node.value
            if HEX.match(s) or s in cmaps:
                found.append(f"line {node.lineno}: {s!r}")
        elif isinstance(node, ast.Call) and getattr(node.func, "attr", None) == "plot":
            for a in node.args:
                if isinstance(a, ast.Constant) and isinstance(a.value, str) and FMT.match(a.value):
                    found.append(f"line {a.lineno}: format {a.value!r}")
    return found


def test_the_check_finds_a_colour_picked_outside_style():
    bad = (
        'ax.plot(x, y, color="red")\n'
        'ax.imshow(m, cmap="viridis")\n'
        'COL = "#1f77b4"\n'
        'ax.plot(x, y, "ko")\n'
        "ax.axhspan(0, 1, fc=(0.5, 0.5, 0.5))\n"
        'ax.plot(x, y, color="C1")\n'
    )
    flagged = {int(v.split(":")[0].removeprefix("line ")) for v in violations(bad)}
    assert flagged == {1, 2, 3, 4, 5, 6}, violations(bad)
    good = 'ax.plot(x, y, color=colour("proposed"), mfc="none")\nax.plot(x, y, "o")\nax.text(0, 0, "red")\n'
    assert violations(good) == []


@pytest.mark.parametrize("module", FIGURE_MODULES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_figure_modules_take_their_colours_from_style(module):
    found = violations(module.read_text())
    assert not found, f"{module.name} picks colours outside style.py: {found}"


def test_the_default_colour_cycle_is_grey():
    cycle = [to_hex(c) for c in style.STYLE["axes.prop_cycle"].by_key()["color"]]
    assert cycle and all(len(set(to_rgb(c))) == 1 for c in cycle), cycle
    assert set(cycle) <= {to_hex(c) for c in style.palette()}


def test_strategies_greys_and_map_stay_apart():
    """Every strategy has its own colour and line style; no strategy colour is a grey level of the factors'
    or an end of the diverging map."""
    strategies = {k: v for k, v in style.LINES.items() if k != "reference"}
    colours = [to_hex(c) for _, c, _ in strategies.values()]
    dashes = [str(ls) for _, _, ls in strategies.values()]
    assert len(set(colours)) == len(colours) and len(set(dashes)) == len(dashes)
    assert not set(colours) & {to_hex(g) for g in style.GREYS}
    ends = set(style.ends())
    assert not ends & set(colours)
    for end in ends:  # far from every strategy colour in RGB, not only different
        assert min(sum((a - b) ** 2 for a, b in zip(to_rgb(end), to_rgb(c))) ** 0.5 for c in colours) > 0.25


def test_the_ratio_map_covers_the_data_symmetrically():
    assert style.log_ratio_range([1.0, 2.0, 440.0]) == 3.0  # log10(440) = 2.64 -> 3 decades
    assert style.log_ratio_range([0.5, 1.0, 1.5]) == 0.5
    assert style.log_ratio_range([0.01, 1.0]) == 2.0


def test_every_strategy_is_a_real_hue_not_a_grey():
    """Group 2 was mid grey, the family reserved for marks that are not data: every strategy's colour is
    saturated (HSV saturation, the distance from the grey axis)."""
    from matplotlib.colors import rgb_to_hsv

    for who, (_, c, _) in style.LINES.items():
        if who != "reference":
            assert rgb_to_hsv(to_rgb(c))[1] > 0.5, f"{who}'s colour {c} reads as a grey"


def test_spare_styles_never_run_out_and_never_repeat():
    pairs = [p for _, p in zip(range(300), style.spare_styles())]
    assert len(set((c, tuple(d)) for c, d in pairs)) == len(pairs)
    assert not {c for c, _ in pairs[: len(style.SPARE_COLOURS)]} & {c for _, c, _ in style.LINES.values()}


def test_a_fifth_and_a_fiftieth_controller_without_a_style_get_one(monkeypatch):
    """conf/controller/ with many controllers that declare no style: style's lines build (no IndexError),
    each distinct in colour and line style from every other."""
    from replication import layout

    names = [*layout.controllers(), *(f"extra{k:02d}" for k in range(50))]
    real = layout.option
    monkeypatch.setattr(layout, "controllers", lambda: names)
    monkeypatch.setattr(layout, "option", lambda g, n: {} if n.startswith("extra") else real(g, n))
    monkeypatch.setattr(layout, "label", lambda g, n: n)
    lines = style._lines()
    got = [(c, str(ls)) for k, (_, c, ls) in lines.items() if k != "reference"]
    assert len(lines) == len(names) + 1 and len(set(got)) == len(got)


def test_circles_and_squares_mean_neso_only():
    """NESO off / on is the marker's shape (circle / square) wherever it is marked; no other factor uses
    those two shapes, so a circle or a square never means anything else."""
    neso = set(style.NESO_MARKER.values())
    assert neso == {"o", "s"}
    assert not neso & set(style.FACTOR_MARKERS) and not neso & set(style.MARKERS.values())
    assert style.FAILED["marker"] not in neso and style.LOST["marker"] not in neso
    # a failure's mark is no factor's level either (the disturbance study marks its windows by FACTOR_MARKERS)
    marks = set(style.FACTOR_MARKERS) | set(style.MARKERS.values())
    assert style.FAILED["marker"] not in marks and style.LOST["marker"] not in marks


def test_strategies_are_ordered_paper_first_then_any_other_by_name():
    from replication.paper import STRATEGIES

    assert style.ordered(["zeta_law", *reversed(STRATEGIES), "alpha_law"]) == [*STRATEGIES, "alpha_law", "zeta_law"]
    assert style.ordered([STRATEGIES[-1]]) == [STRATEGIES[-1]]
