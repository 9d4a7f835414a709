"""NESO bandwidth omega0 under the force disturbance, over several disturbance seeds: under the force reading
one seed's RMS moves by more than the bandwidth does (section 4's seed spread), so each point is a mean over
the seeds with whiskers of +-2 sd, and the finding names the steps between bandwidths that the seeds do not
explain."""

from __future__ import annotations

import pandas as pd

from ...style import name
from .common import StudySummary, failures_text, fixed_text, strategies
from .plotting import by_param, default_of
from .seeds import BEYOND, seed_means, seed_steps

KEY = "observer.omega0"


def summarize(df: pd.DataFrame) -> StudySummary:
    fig, _ = by_param(df, KEY, logx=True)
    ok = df[df.status == "ok"]
    seeds = int(ok.groupby(["strategy", "trajectory_name", KEY]).size().min()) if len(ok) else 0
    parts, beyond, total, single = [], 0, 0, 0
    for c in strategies(df):
        per_path = []
        for traj in sorted(ok.trajectory_name.unique()):
            d = seed_means(ok[(ok.strategy == c) & (ok.trajectory_name == traj)], [KEY], "RMS_xy").sort_values(KEY)
            if not len(d):
                continue
            st = seed_steps(d[KEY], d["mean"], d.se)
            beyond += sum(s[3] for s in st)
            total += len(st)
            sd = dict(zip(d[KEY], d.sd))
            one = {(a, b) for a, b, dm, _ in st if abs(dm) > 2 * max(sd[a], sd[b])}  # a single run shows it too
            real = [
                f"{a:g}->{b:g} ({100 * dm / d['mean'].iloc[0]:+.0f} %{', one run shows it' if (a, b) in one else ''})"
                for a, b, dm, out in st
                if out
            ]
            single += len(one)
            per_path.append(
                f"{traj} {d['mean'].min():.3f}-{d['mean'].max():.3f} m (2 sd over the seeds "
                f"{2 * d.sd.min():.3f}-{2 * d.sd.max():.3f} m); beyond twice the means' standard error: "
                + (", ".join(real) if real else "no step")
            )
        parts.append(f"{name(c)}: " + "; ".join(per_path))
    failed = df[df.status == "failed"].groupby([KEY, "strategy"]).size()
    runs_per = df.groupby([KEY, "strategy"]).size()
    text = (
        f"Mean RMS_xy over {seeds} seeds per point, range over the bandwidths that finished (a step's change in % of "
        "the mean at the lowest of them): "
        + ". ".join(parts)
        + f". Of the {total} steps between neighbouring bandwidths, {beyond} move the mean over the seeds by more "
        f"than {BEYOND:g} standard errors, and {single} by more than one run's 2 sd (what a single seed, as in the "
        "paper's tables, could show); the others lie inside the seed band. Diverged: "
        + (", ".join(f"{name(c)} at {w:g} ({n} of {runs_per[(w, c)]})" for (w, c), n in failed.items()) or "none")
        + f" ({failures_text(df, 'diverged')})."
    )
    caption = (
        f"RMS_xy against the NESO bandwidth omega0 (log axis; dotted: the default {default_of(KEY, df):g} rad/s), "
        f"one panel per path: the mean over {seeds} disturbance seeds, whiskers +-2 sd over them (a single run's "
        f"spread); the strip above each panel for runs that diverged ({fixed_text(df)}). Finding: {text}"
    )
    return StudySummary(fig, caption)
