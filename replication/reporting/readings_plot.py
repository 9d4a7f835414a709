"""The figure of the reading search: main effects and two-way interactions of the factors on the winner
agreement with the paper and on the proposed-best count (both of 36 cell-metrics).

    python -m replication readings_plot [--readings results/readings.csv] [--out figures/readings]

Reads results/readings.csv only.  For two-level factors the main effect of f is mean(y | f on) - mean(y | f
off); the interaction of f and g is half the difference between f's effect with g on and with g off,
((y11 - y01) - (y10 - y00)) / 2 over the cell means, as in a 2^k factorial analysis.  Every reading enters
(the design stays balanced); a reading with a diverged run counts those cells as neither agreement nor win,
so beside each factor's bar the figure gives how many of the readings with it on and with it off have one.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
import pandas as pd

from ..analysis.readings import FACTORS, NAMES
from ..outputs import save_figure
from ..paper import N_CELL_METRICS as N
from ..style import INK, MUTED, ON_DARK, STYLE, WIDTH, diverging, ends

NOTE_PT = 5.5  # [pt] the counts beside the bars, their header, the map's numbers
RESPONSES = {"agree": "winner agrees with the paper", "best": "proposed strategy lowest"}


def main_effects(R: pd.DataFrame, y: str) -> pd.Series:
    return pd.Series({n: R[R[n] == 1][y].mean() - R[R[n] == 0][y].mean() for n in NAMES})


def interactions(R: pd.DataFrame, y: str) -> pd.DataFrame:
    M = pd.DataFrame(np.nan, index=NAMES, columns=NAMES)
    for i, a in enumerate(NAMES):
        for b in NAMES[:i]:
            m = R.groupby([a, b])[y].mean()
            M.loc[a, b] = ((m[1, 1] - m[0, 1]) - (m[1, 0] - m[0, 0])) / 2
    return M


def labels() -> list[str]:
    """Numbered factor names (the numbers label the columns of the interaction maps; two factors share the
    tag D-REACH); the REPORT's table of factors says what each alternative is."""
    return [f"{k} {f.id} {f.name}" for k, f in enumerate(FACTORS, start=1)]


def draw(R: pd.DataFrame):
    """Main effects as bars (the diverging map's ends: positive green, negative pink) and the two-way
    interactions as a map centred on 0 in the same colours."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update(STYLE)
    fig, axes = plt.subplots(2, 2, figsize=(WIDTH, 6.6), gridspec_kw={"width_ratios": [1, 1.2]}, layout="constrained")
    default = R[R.changes == 0].iloc[0]
    worse, better = ends()[1], ends()[0]
    cmap = diverging().reversed()  # positive (more cell-metrics) green, as BETTER in the ratio maps
    for row, (y, what) in enumerate(RESPONSES.items()):
        eff = main_effects(R, y)
        ax = axes[row, 0]
        pos = np.arange(len(NAMES))[::-1]
        ax.barh(pos, eff.to_numpy(), color=[better if v >= 0 else worse for v in eff], height=0.6)
        ax.axvline(0, color=INK, lw=0.6)
        ax.set_yticks(pos, labels())
        ax.set_xlabel(f"main effect [cell-metrics of {N}]")
        head = f"diverged\n(on / off,\nof {len(R) // 2})"  # the counts' header, on the axes' top edge
        ax.set_title(
            f"({'ac'[row]}) {what}\ndefault reading {int(default[y])}/{N}; readings range {R[y].min()}-{R[y].max()}"
            + f"; {int((R.diverged > 0).sum())} with a diverged run",
            pad=(head.count("\n") + 2) * 1.25 * NOTE_PT + 4,  # above the counts' header, a line to spare
        )
        ax.grid(axis="y", visible=False)
        bad = R.diverged > 0
        for p, n in zip(pos, NAMES):
            on, off = int((bad & (R[n] == 1)).sum()), int((bad & (R[n] == 0)).sum())
            ax.annotate(
                f"{on} / {off}",
                (1.0, p),
                xycoords=("axes fraction", "data"),
                xytext=(3, 0),
                textcoords="offset points",
                va="center",
                fontsize=NOTE_PT,
                color=MUTED,
            )
        ax.annotate(
            head,
            (1.0, 1.0),
            xycoords="axes fraction",
            xytext=(3, 2),
            textcoords="offset points",
            va="bottom",
            fontsize=NOTE_PT,
            color=MUTED,
        )
        M = interactions(R, y)
        lim = np.nanmax(np.abs(M.to_numpy())) or 1.0
        ax = axes[row, 1]
        im = ax.imshow(M.to_numpy(), cmap=cmap, vmin=-lim, vmax=lim)
        # two-digit numbers in cells a few points wide: small, and every other one a line lower, so none touch
        ax.set_xticks(range(len(NAMES)), [("\n" if k % 2 == 0 else "") + str(k) for k in range(1, len(NAMES) + 1)])
        ax.tick_params(axis="x", labelsize=NOTE_PT + 0.5)
        ax.set_yticks(range(len(NAMES)), labels())
        ax.grid(False)
        for i in range(len(NAMES)):
            for j in range(i):
                v = M.iloc[i, j]
                if abs(v) >= 0.5:
                    text = ON_DARK if abs(v) > lim / 2 else INK
                    ax.text(j, i, f"{v:.0f}", ha="center", va="center", fontsize=NOTE_PT, color=text)
        ax.set_xlabel("factor (number as in the rows)")
        ax.set_title(f"({'bd'[row]}) two-way interactions")
        fig.colorbar(im, ax=ax, shrink=0.8, label=f"interaction [cell-metrics of {N}]")
    return fig


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--readings", default="results/readings.csv")
    ap.add_argument("--out", default="figures/readings")
    a = ap.parse_args(argv)
    save_figure(draw(pd.read_csv(a.readings)), a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
