"""Tables 3-8: for each cell the paper's value, ours, and ours/paper, as tidy CSV, Markdown and LaTeX.

    python -m replication tables [--results results/runs] [--out tables]

Reads the 54 result files and ``data/paper_tables.csv`` (the only place the paper's numbers live; they
appear only in the "paper" rows): nothing of the exploration (the readings, the studies) enters them.
Writes tables/table{3..8}.{csv,md,tex} and tables/all.csv.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from ..engine.result import load_cell
from ..outputs import write_text
from ..paper import PAPER_TABLES as PAPER
from ..paper import PATH_LABEL, STRATEGIES, STRATEGY_LABEL, TABLES

METRIC = {"RMS_xy": "RMS_xy [m]", "RMS_theta": "RMS_theta [rad]"}


def ours(results: str | Path) -> pd.DataFrame:
    """Our RMS for the 54 table cells, one row per (trajectory, neso, strategy, speed)."""
    paper = pd.read_csv(PAPER)
    rows = []
    for (traj, neso, ctrl, speed), _ in paper.groupby(["trajectory", "neso", "strategy", "speed"]):
        res = load_cell(results, traj, ctrl, speed, bool(neso))
        rows.append(
            {
                "trajectory": traj,
                "neso": bool(neso),
                "strategy": ctrl,
                "speed": speed,
                "RMS_xy": res.metrics["RMS_xy"],
                "RMS_theta": res.metrics["RMS_theta"],
            }
        )
    return pd.DataFrame(rows)


OURS_LABEL = "ours (default)"
ROWS = {  # column of the tidy table -> (row label, format)
    "paper": ("paper", "{:.5g}"),
    "ours": (OURS_LABEL, "{:.5f}"),
    "ratio": ("ratio", "{:.2f}"),
}
KEY = ["trajectory", "neso", "strategy", "speed"]


def side_by_side(results: str | Path) -> pd.DataFrame:
    """Tidy table: table, trajectory, neso, metric, strategy, speed, paper, ours, ratio (= ours / paper)."""
    paper = pd.read_csv(PAPER).rename(columns={"value": "paper"})
    o = ours(results).melt(id_vars=KEY, var_name="metric", value_name="ours")
    df = paper.merge(o, on=[*KEY, "metric"], how="left", validate="1:1")
    df["ratio"] = df["ours"] / df["paper"]
    order = {s: i for i, s in enumerate(STRATEGIES)}
    df = df.sort_values(
        ["table", "metric", "strategy", "speed"], key=lambda c: c.map(order) if c.name == "strategy" else c
    )
    return df.reset_index(drop=True)


def _wide(df: pd.DataFrame, ours_label: str = OURS_LABEL) -> list[tuple[str, list[str]]]:
    """Rows (label, cells) in the paper's layout: columns strategy x speed."""
    rows = []
    for metric in ("RMS_xy", "RMS_theta"):
        d = df[df.metric == metric]
        for what, (label, fmt) in ROWS.items():
            if what not in df:
                continue
            label = ours_label if what == "ours" else label
            cells = [
                fmt.format(d[(d.strategy == s) & (d.speed == v)][what].iloc[0])
                for s in STRATEGIES
                for v in sorted(d[d.strategy == s].speed.unique())
            ]
            rows.append((f"{METRIC[metric]} {label}", cells))
    return rows


def markdown(df: pd.DataFrame, number: int, ours_label: str = OURS_LABEL) -> str:
    traj, neso = df.trajectory.iloc[0], bool(df.neso.iloc[0])
    speeds = sorted(df.speed.unique())
    head = ["RMS"] + [f"{STRATEGY_LABEL[s].split(' (')[0]} {v}" for s in STRATEGIES for v in speeds]
    lines = [
        f"**Table {number}.** RMS of {PATH_LABEL[traj]} trajectory tracking {'with' if neso else 'without'} "
        f"NESO (speeds in m/s; ratio = the row above / paper).",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    lines += ["| " + " | ".join([label, *cells]) + " |" for label, cells in _wide(df, ours_label)]
    return "\n".join(lines) + "\n"


def latex(df: pd.DataFrame, number: int, ours_label: str = OURS_LABEL) -> str:
    traj, neso = df.trajectory.iloc[0], bool(df.neso.iloc[0])
    speeds = sorted(df.speed.unique())
    cols = "l" + "r" * (3 * len(speeds))
    lines = [
        r"\begin{table}[ht]",
        r"\centering",
        r"\small",
        rf"\caption{{RMS of {PATH_LABEL[traj]} trajectory tracking {'with' if neso else 'without'} NESO: "
        r"paper, ours (default reading), ratio to the paper.}",
        rf"\label{{tab:table{number}}}",
        rf"\begin{{tabular}}{{{cols}}}",
        r"\hline",
        " & " + " & ".join(rf"\multicolumn{{{len(speeds)}}}{{c}}{{{STRATEGY_LABEL[s]}}}" for s in STRATEGIES) + r" \\",
        "Speed (m/s) & " + " & ".join(str(v) for _ in STRATEGIES for v in speeds) + r" \\",
        r"\hline",
    ]
    for label, cells in _wide(df, ours_label):
        lines.append(label.replace("_", r"\_") + " & " + " & ".join(cells) + r" \\")
    lines += [r"\hline", r"\end{tabular}", r"\end{table}"]
    return "\n".join(lines) + "\n"


def write_all(results: str | Path, out: str | Path, ours_label: str = OURS_LABEL) -> pd.DataFrame:
    df = side_by_side(results)
    out = Path(out)
    write_text(out / "all.csv", df.to_csv(index=False, float_format="%.6g"))
    for number in TABLES.values():
        d = df[df.table == number]
        write_text(out / f"table{number}.csv", d.to_csv(index=False, float_format="%.6g"))
        write_text(out / f"table{number}.md", markdown(d, number, ours_label))
        write_text(out / f"table{number}.tex", latex(d, number, ours_label))
    return df


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default="results/runs")
    ap.add_argument("--out", default="tables")
    ap.add_argument("--label", default=OURS_LABEL, help="row label of the results' values")
    a = ap.parse_args(argv)
    write_all(a.results, a.out, a.label)
    return 0


if __name__ == "__main__":
    sys.exit(main())
