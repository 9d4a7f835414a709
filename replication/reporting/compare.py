"""Compare two trees of result files bit for bit: what a refactor must leave unchanged.

    python -m replication compare results/runs /tmp/before/results/runs [--signals-only]

The jobs of both trees are compared, the union of them: a job is a folder holding ``result.npz`` or
``failed.json``, matched by its path relative to its tree.  A job in one tree only, a job that finished in
one tree and failed in the other, and two failures for different reasons are differences.  Every signal
array is compared byte for byte, the metrics as parsed values, and the recorded configs key by key
(flattened, so that a change of the config's layout is listed as the keys added, removed or changed, with
how many files show it).  The provenance (source hash, library versions) is printed when it differs and is
no difference: a refactor changes the source hash by definition.  Prints one line per difference (with the
largest absolute difference of an array), one line per config change, the largest relative RMS change, and
exits 1 if anything differs (with ``--signals-only``, if a job, a signal or a metric differs), 0 if nothing
does, and 2 (one line) if an argument is not a folder or neither tree holds a job.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

import numpy as np

from ..engine.result import PROVENANCE, UNREADABLE

OUTCOMES = ("result.npz", "failed.json")  # what a job folder holds when the job has ended


def flatten(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        key = f"{prefix}.{k}" if prefix else k
        out.update(flatten(v, key) if isinstance(v, dict) else {key: v})
    return out


def jobs(tree: Path) -> dict[Path, str]:
    """{job folder relative to ``tree``: the outcome file it holds} (a result wins over a stale failure)."""
    out: dict[Path, str] = {}
    for name in reversed(OUTCOMES):
        for f in tree.rglob(name):
            out[f.parent.relative_to(tree)] = name
    return out


def _npz(a: Path, b: Path, f: Path, config: Counter, provenance: Counter) -> tuple[int, float]:
    """(differences, largest relative RMS change) of one job's two result files."""
    bad, worst = 0, 0.0
    with np.load(a / f, allow_pickle=False) as za, np.load(b / f, allow_pickle=False) as zb:
        names_a, names_b = set(za.files) - {PROVENANCE}, set(zb.files) - {PROVENANCE}
        if names_a != names_b:
            print(f"{f}: signals differ: {sorted(names_a ^ names_b)}")
            return 1, 0.0
        pa, pb = (json.loads(str(z[PROVENANCE])) if PROVENANCE in z.files else {} for z in (za, zb))
        provenance.update(
            f"{k}: {pa.get(k)} -> {pb.get(k)}" for k in sorted(pa.keys() | pb.keys()) if pa.get(k) != pb.get(k)
        )
        for k in sorted(names_a):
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
                extra = f" (max |diff| {np.abs(x - y).max():.3g})" if x.dtype.kind == "f" and x.shape == y.shape else ""
                print(f"{f}: {k} differs{extra}")
                bad += 1
    return bad, worst


def compare(a: Path, b: Path, provenance: Counter | None = None) -> tuple[int, int, float, Counter]:
    """(jobs compared: the union of both trees, job, signal or metric differences, largest relative change of
    RMS_xy or RMS_theta, config changes: Counter of "+ key", "- key", "~ key" over the files).  ``provenance``
    (if given) counts the provenance changes, "key: old -> new"."""
    ja, jb = jobs(Path(a)), jobs(Path(b))
    bad, worst, config = 0, 0.0, Counter()
    provenance = Counter() if provenance is None else provenance
    for job in sorted(ja.keys() | jb.keys()):
        oa, ob = ja.get(job), jb.get(job)
        if oa is None or ob is None:
            print(f"{job}: only in {a if ob is None else b} ({oa or ob})")
            bad += 1
        elif oa != ob:
            print(f"{job}: {oa} in {a}, {ob} in {b}")
            bad += 1
        elif oa == "failed.json":
            fa, fb = (json.loads((t / job / oa).read_text()) for t in (a, b))
            if (fa.get("error"), fa.get("reason")) != (fb.get("error"), fb.get("reason")):
                print(f"{job}: failed for different reasons: {fa.get('error')} / {fb.get('error')}")
                bad += 1
        else:
            try:
                n, w = _npz(Path(a), Path(b), job / oa, config, provenance)
            except UNREADABLE as exc:
                raise SystemExit(
                    f"error: {job / oa} cannot be read in one of the trees ({type(exc).__name__}: {exc})"
                ) from None
            bad, worst = bad + n, max(worst, w)
    return len(ja.keys() | jb.keys()), bad, worst, config


def _folder(p: Path) -> Path:
    if not p.is_dir():
        what = "does not exist" if not p.exists() else "is not a folder"
        raise SystemExit(f"error: {p} {what}: give two folders of result files (e.g. results/runs /tmp/before/runs)")
    return p


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("--signals-only", action="store_true", help="a changed config layout alone is no difference")
    a = ap.parse_args(argv)
    try:
        _folder(a.a), _folder(a.b)
        if not jobs(a.a) and not jobs(a.b):
            raise SystemExit(f"error: neither {a.a} nor {a.b} holds a job (a folder with result.npz or failed.json)")
        provenance: Counter = Counter()
        n, bad, worst, config = compare(a.a, a.b, provenance)
    except SystemExit as exc:
        if not isinstance(exc.code, str):
            raise
        print(exc.code, file=sys.stderr)
        return 2
    for change, k in sorted(config.items()):
        print(f"config {change} ({k} of {n} files)")
    for change, k in sorted(provenance.items()):
        print(f"provenance {change} ({k} files; not a difference)")
    print(
        f"{n} jobs compared (the union of both trees), {bad} job, signal or metric differences, "
        f"{len(config)} config keys changed; largest relative RMS change {worst:.3g}"
    )
    return 1 if bad or (config and not a.signals_only) else 0


if __name__ == "__main__":
    sys.exit(main())
