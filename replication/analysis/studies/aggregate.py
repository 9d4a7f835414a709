"""Aggregate a multirun study folder into one tidy table, its figure and its REPORT.md section.

    python -m replication aggregate STUDY [--root results/ablations]

Reads every job folder of ``results/ablations/STUDY/``: ``result.npz`` (metrics, config and the job's
overrides) or ``failed.json`` (a job that failed: its error and reason; it is listed, never dropped).
Writes ``results/ablations/STUDY.csv`` (one row per job), ``figures/ablations/STUDY.{pdf,png}`` and
``results/ablations/STUDY.md`` (the generated REPORT.md section with its verdict).  Reads files only.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from ...layout import studies  # noqa: E402
from ...outputs import save_figure, write_text  # noqa: E402
from ...style import STYLE  # noqa: E402
from . import summarizer  # noqa: E402
from .common import FAILED_SHOWN, collect  # noqa: E402


def aggregate(
    study: str, root: str | Path = "results/ablations", figdir: str | Path = "figures/ablations"
) -> pd.DataFrame:
    folder = Path(root) / study
    df = collect(folder)
    write_text(Path(root) / f"{study}.csv", df.to_csv(index=False, float_format="%.6g"))
    with plt.rc_context(STYLE):
        out = summarizer(study)(df)
        text = out.finding
        save_figure(out.figure, Path(figdir) / study)
        plt.close(out.figure)
    extra = ""
    if out.claim is not None:
        write_text(Path(root) / f"{study}_claim.json", json.dumps(out.claim, indent=1) + "\n")
    if out.summary is not None:
        write_text(Path(root) / f"{study}_summary.csv", out.summary.to_csv(index=False, float_format="%.6g"))
        extra = f" Per-cell means and intervals: `results/ablations/{study}_summary.csv`."
    failed = df[df.status == "failed"]
    lines = [
        f"Jobs: {len(df)} ({len(failed)} failed). Table: `results/ablations/{study}.csv`.{extra}",
        "",
        f"**Finding.** {text}",
        "",
        f"![{study}](figures/ablations/{study}.png)",
        "",
    ]
    if len(failed):
        shown = failed.head(FAILED_SHOWN)
        lines += ["| failed job | reason (first 200 characters) |", "|---|---|"] + [
            f"| {r.job} | {str(r.reason)[:200].replace('|', '/')} |" for r in shown.itertuples()
        ]
        if len(failed) > len(shown):
            lines += [
                "",
                f"{len(failed) - len(shown)} more failed jobs are not shown; every job and its full reason "
                f"is a row of `results/ablations/{study}.csv` (made by `make studies`).",
            ]
    write_text(Path(root) / f"{study}.md", "\n".join(lines) + "\n")
    return df


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study", choices=studies())
    ap.add_argument("--root", default="results/ablations")
    ap.add_argument("--figures", default="figures/ablations")
    a = ap.parse_args(argv)
    df = aggregate(a.study, a.root, a.figures)
    print(f"{a.study}: {len(df)} jobs, {int((df.status == 'failed').sum())} failed")
    print(Path(a.root, f"{a.study}.md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
