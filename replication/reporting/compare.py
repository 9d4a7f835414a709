"""Compare two trees of result files bit for bit: what a refactor must leave unchanged.

    python -m replication compare results/runs /tmp/before/results/runs

Every ``result.npz`` under the first tree is matched by its relative path in the second; every array is
compared byte for byte and the metrics and config JSON as parsed values.  Prints one line per difference
(with the largest absolute difference of a numeric array), the largest relative RMS change, and exits 1 if
anything differs, 0 if the trees are identical.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np


def compare(a: Path, b: Path) -> tuple[int, int, float]:
    """(files compared, differences, largest relative change of RMS_xy or RMS_theta)."""
    files = sorted(p.relative_to(a) for p in a.rglob("result.npz"))
    bad, worst = 0, 0.0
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
                if x.dtype.kind == "U":
                    same = json.loads(str(x)) == json.loads(str(y))
                    if k == "__metrics__":
                        ma, mb = json.loads(str(x)), json.loads(str(y))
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
    return len(files), bad, worst


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    a = ap.parse_args(argv)
    n, bad, worst = compare(a.a, a.b)
    print(f"{n} result files compared, {bad} differences; largest relative RMS change {worst:.3g}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
