"""Draw one run from its result file: path against the reference, pose errors, velocity errors and the
armature voltages, the disturbance window shaded.  Reads the file only.  The run's strategy in its colour and
line style (style.py); the signals of a panel by grey level.

    python -m replication plot_run results/runs/circle_proposed_v0.5_nesoTrue      # -> <folder>/run.{pdf,png}
    python -m replication plot_run path/to/result.npz --out /tmp/one_run
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..engine.result import SimResult  # noqa: E402
from ..model.metrics import disturbance_window  # noqa: E402
from ..model.state import UNITS  # noqa: E402
from ..outputs import exit_status, save_figure  # noqa: E402
from ..style import GREYS, INK, LINES, STYLE, WIDTH, WINDOW, plot  # noqa: E402


def draw(res: SimResult):
    s, c = res.signals, res.config
    t = s["t"]
    who = c["controller"]["name"]
    fig, ax = plt.subplots(2, 2, figsize=(WIDTH, 4.8), layout="constrained")
    a = ax[0, 0]
    plot(a, s["x_ref"], s["y_ref"], "reference")
    if who in LINES:
        plot(a, s["x"], s["y"], who, label=f"robot ({LINES[who][0]})")
    else:  # a controller this tree does not declare: no style of its own
        a.plot(s["x"], s["y"], color=INK, label=f"robot ({who})")
    a.plot(s["x"][0], s["y"][0], "o", mfc="none", color=INK, ms=4, label="start")
    a.set_aspect("equal", adjustable="datalim")
    a.set_xlabel("x [m]")
    a.set_ylabel("y [m]")
    a.legend(frameon=False, fontsize=6)
    d = c["disturbance"]
    w = disturbance_window(d, float(t[-1]))
    window = w if w[1] > w[0] else None
    for a, names, ylabel in (
        (ax[0, 1], ("e_x", "e_y", "e_theta"), "pose error"),
        (ax[1, 0], ("e_v", "e_omega"), "velocity error"),
        (ax[1, 1], ("u_r", "u_l"), "armature voltage"),
    ):
        for n, grey in zip(names, GREYS):
            a.plot(t, s[n], color=grey, lw=0.9, label=f"{n} [{UNITS[n]}]")
        if window:
            a.axvspan(*window, **WINDOW, label="disturbance")
        a.set_xlabel("t [s]")
        a.set_ylabel(ylabel)
        a.legend(frameon=False, fontsize=6)
    m = res.metrics
    fig.suptitle(
        f"{c['trajectory']['name']}, {c['controller']['name']}, {c['speed']} m/s, NESO "
        f"{'on' if c['neso'] else 'off'}: RMS_xy {m['RMS_xy']:.4g} m, RMS_theta {m['RMS_theta']:.4g} rad",
        fontsize=8,
    )
    return fig


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("result", help="a run folder or its result.npz")
    ap.add_argument("--out", help="output stem (default: <run folder>/run)")
    a = ap.parse_args(argv)
    f = Path(a.result)
    f = f / "result.npz" if f.is_dir() else f
    if not f.exists():
        failed = f.parent / "failed.json"
        if failed.exists():  # a job that failed: why, instead of "no result file"
            why = json.loads(failed.read_text())
            print(
                f"error: {f.parent} holds no result: the run failed ({why.get('error')}: "
                f"{' '.join(str(why.get('reason', '')).split())[:300]}); nothing to draw",
                file=sys.stderr,
            )
        else:
            print(f"error: no result file at {f} (a run folder or its result.npz)", file=sys.stderr)
        return 2

    def draw_and_save() -> int:  # a result file that cannot be read (SystemExit) or a folder that cannot be written
        with plt.rc_context(STYLE):
            fig = draw(SimResult.load(f))
            out = save_figure(fig, a.out or f.parent / "run")
            plt.close(fig)
        print(" ".join(str(p) for p in out))
        return 0

    return exit_status(draw_and_save, "use --out in a writable folder")


if __name__ == "__main__":
    sys.exit(main())
