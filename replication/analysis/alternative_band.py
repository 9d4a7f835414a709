"""The band of the alternative readings' cells: every table cell that one alternative reading of the
sensitivity table changes (alone), measured as errors.py measures the core's cells, at h/8 and on the first
band.ALTERNATIVE_SEEDS seeds of band.SEEDS.  The reading search and the sensitivity table read it; the core's
band (results/band.csv) is apart, so that it depends on neither the reading factors nor the variants.

    python -m replication alternative_band [--out results/band_alternatives.csv]
"""

from __future__ import annotations

import argparse
import sys

import pandas as pd

from ..engine.params import RunParams
from ..outputs import write_text
from ..running.compose import cell_key, compose_all
from .band import ALTERNATIVE_SEEDS, ALTERNATIVES_CSV, REFINEMENT, SEEDS
from .errors import measure, reading_cells, summary
from .readings import FACTORS
from .sensitivity import VARIANTS, variant_sets


def alternative_cells() -> list[tuple[str, tuple, RunParams]]:
    """(alternative, cell key, parameters) of every table cell each alternative reading of the sensitivity
    table changes, alone (every factor of the search is one of them)."""
    base = dict(reading_cells())
    post_hoc = {f.alternative for f in FACTORS if f.post_hoc}  # measured on the defaults' runs: no run of their own
    out = []
    for v in VARIANTS:
        if v[1] in post_hoc:
            continue
        for c in compose_all(variant_sets(v)):
            key, p = cell_key(c), RunParams.from_cfg(c)
            if p != base[key]:
                out.append((v[1], key, p))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=ALTERNATIVES_CSV)
    ap.add_argument("--seeds", type=int, default=ALTERNATIVE_SEEDS, help="how many of band.SEEDS (at most 4)")
    ap.add_argument("--refinement", type=int, default=REFINEMENT, help="the reference step is h / this")
    a = ap.parse_args(argv)
    fc = alternative_cells()
    parts = [
        measure(
            [(k, p) for g, k, p in fc if g == v],
            f"band {v}",
            SEEDS[: min(a.seeds, ALTERNATIVE_SEEDS)],
            a.refinement,
        ).assign(alternative=v)
        for v in dict.fromkeys(g for g, _, _ in fc)
    ]
    E = pd.concat(parts, ignore_index=True)
    E = E[["alternative", *E.columns.drop("alternative")]]
    write_text(a.out, E.to_csv(index=False, float_format="%.9g"))
    print(summary(E), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
