"""The figure of the reading search: main effects and two-way interactions of the factors on the winner
agreement with the paper and on the proposed-best count (both of 36 cell-metrics).

    python -m replication readings_plot [--readings results/readings.csv] [--out figures/readings]

Reads results/readings.csv only.  For two-level factors the main effect of f is mean(y | f on) - mean(y | f
off); the interaction of f and g is half the difference between f's effect with g on and with g off,
((y11 - y01) - (y10 - y00)) / 2 over the cell means, as in a 2^k factorial analysis.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
import pandas as pd

from ..analysis.readings import FACTORS, NAMES
from ..outputs import save_figure
from ..paper import N_CELL_METRICS as N
from ..style import STYLE, WIDTH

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
    """Short factor names; the REPORT's table of factors says what each alternative is."""
    return [f"{f.id} {f.name}" for f in FACTORS]


def draw(R: pd.DataFrame):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update(STYLE)
    fig, axes = plt.subplots(2, 2, figsize=(WIDTH, 6.4), gridspec_kw={"width_ratios": [1, 1.15]})
    default = R[R.changes == 0].iloc[0]
    for row, (y, what) in enumerate(RESPONSES.items()):
        eff = main_effects(R, y)
        ax = axes[row, 0]
        pos = np.arange(len(NAMES))[::-1]
        ax.barh(pos, eff.to_numpy(), color=["#1f3c88" if v >= 0 else "#d95f02" for v in eff], height=0.6)
        ax.axvline(0, color="black", lw=0.6)
        ax.set_yticks(pos, labels())
        ax.set_xlabel(f"main effect [cell-metrics of {N}]")
        ax.set_title(
            f"({'ac'[row]}) {what}\ndefault reading {int(default[y])}/{N}; readings range {R[y].min()}-{R[y].max()}"
        )
        ax.grid(axis="y", visible=False)
        M = interactions(R, y)
        lim = np.nanmax(np.abs(M.to_numpy())) or 1.0
        ax = axes[row, 1]
        im = ax.imshow(M.to_numpy(), cmap="PuOr", vmin=-lim, vmax=lim)
        ax.set_xticks(range(len(NAMES)), [f.id for f in FACTORS], rotation=90)
        ax.set_yticks(range(len(NAMES)), labels())
        ax.grid(False)
        for i in range(len(NAMES)):
            for j in range(i):
                v = M.iloc[i, j]
                if abs(v) >= 0.5:
                    colour = "white" if abs(v) > lim / 2 else "black"
                    ax.text(j, i, f"{v:.0f}", ha="center", va="center", fontsize=5.5, color=colour)
        ax.set_title(f"({'bd'[row]}) two-way interactions: {what}")
        fig.colorbar(im, ax=ax, shrink=0.8, label=f"interaction [cell-metrics of {N}]")
    fig.tight_layout()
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
