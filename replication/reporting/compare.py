"""Compare two trees of result files bit for bit: what a refactor must leave unchanged.

    python -m replication compare results/runs /tmp/before/results/runs [--signals-only]

Every ``result.npz`` under the first tree is matched by its relative path in the second; every signal array
is compared byte for byte, the metrics as parsed values, and the recorded configs key by key (flattened, so
that a change of the config's layout is listed as the keys added, removed or changed, with how many files
show it).  Prints one line per differing array (with the largest absolute difference), one line per config
change, the largest relative RMS change, and exits 1 if anything differs (with ``--signals-only``, if a
signal or a metric differs), 0 otherwise.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

import numpy as np


def flatten(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        key = f"{prefix}.{k}" if prefix else k
        out.update(flatten(v, key) if isinstance(v, dict) else {key: v})
    return out


def compare(a: Path, b: Path) -> tuple[int, int, float, Counter]:
    """(files compared, signal or metric differences, largest relative change of RMS_xy or RMS_theta,
    config changes: Counter of "+ key", "- key", "~ key" over the files)."""
    files = sorted(p.relative_to(a) for p in a.rglob("result.npz"))
    bad, worst, config = 0, 0.0, Counter()
    for f in files:
        if not (b / f).exists():
            print(f"missing in {b}: {f}")
            bad += 1
            continue
        with np.load(a / f) as za, np.load(b / f) as zb:
            if set(za.files) != set(zb.files):
                print(f"{f}: signals differ: {sorted(set(za.files) ^ set(zb.files))}")
                bad += 1
                continue
            for k in za.files:
                x, y = za[k], zb[k]
                if k == "__config__":
                    ca, cb = flatten(json.loads(str(x))), flatten(json.loads(str(y)))
                    config.update(f"+ {k}" for k in ca.keys() - cb.keys())
                    config.update(f"- {k}" for k in cb.keys() - ca.keys())
                    config.update(f"~ {k}" for k in ca.keys() & cb.keys() if ca[k] != cb[k])
                    continue
                if k == "__metrics__":
                    ma, mb = json.loads(str(x)), json.loads(str(y))
                    same = ma == mb
                    for m in ("RMS_xy", "RMS_theta"):
                        worst = max(worst, abs(ma[m] - mb[m]) / abs(ma[m]))
                else:
                    same = x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes()
                if not same:
                    extra = (
                        f" (max |diff| {np.abs(x - y).max():.3g})" if x.dtype.kind == "f" and x.shape == y.shape else ""
                    )
                    print(f"{f}: {k} differs{extra}")
                    bad += 1
    return len(files), bad, worst, config


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("--signals-only", action="store_true", help="a changed config layout alone is no difference")
    a = ap.parse_args(argv)
    n, bad, worst, config = compare(a.a, a.b)
    for change, k in sorted(config.items()):
        print(f"config {change} ({k} of {n} files)")
    print(
        f"{n} result files compared, {bad} signal or metric differences, {len(config)} config keys changed; "
        f"largest relative RMS change {worst:.3g}"
    )
    return 1 if bad or (config and not a.signals_only) else 0


if __name__ == "__main__":
    sys.exit(main())
