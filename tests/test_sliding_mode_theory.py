"""Theorem 2 on the ideal reduced model (7) (F_m = 0, no NESO): the PTNFTSMC surface S reaches the
sat() boundary layer before T3, over a grid of initial velocity errors and derivatives (de_V(0) = 0
included, the singular point of the 'proof' placement), for several T3; the 'nonsingular' placement
keeps u bounded but loses the T3 bound (measured).  The Group 1 surface reaches too (fixed time)."""
from __future__ import annotations

import itertools

import numpy as np
import pytest

from replication.simulation import velocity_loop

H = 1e-4
E0 = (-10.0, -1.0, -1e-2, 1e-2, 1.0, 10.0)
DE0 = (-10.0, -1.0, 0.0, 1e-2, 1.0, 10.0)
GRID = list(itertools.product(E0, DE0))


def reach_times(kernel, layer, duration):
    """Per grid point and channel: the time after which |S| <= layer for good."""
    out = []
    n = int(round(duration / H))
    for e0, de0 in GRID:
        # channel v gets (e0, de0), channel omega the mirrored (-e0, de0) so both signs meet every de0
        rec = velocity_loop(np.array([e0, -e0]), np.array([de0, de0]), kernel, H, n)
        t = rec[:, 0]
        for c, e in ((1, e0), (2, -e0)):
            above = np.nonzero(np.abs(rec[:, c]) > layer)[0]
            ts = 0.0 if above.size == 0 else t[min(above[-1] + 1, t.size - 1)]
            out.append((ts, e, de0, rec[0, c]))
    return out


@pytest.mark.parametrize("T3", [0.25, 0.5, 1.0])
def test_S_reaches_layer_before_T3_proof_placement(params_of, T3):
    p = params_of(f"controller.dynamic.T3={T3}", "controller.dynamic.reaching=proof")
    layer = p.controller.dynamic.sat_layer
    res = reach_times(p.kernel(), layer, 2.0 * T3 + 0.5)
    late = [(ts, e, de, S0) for ts, e, de, S0 in res if ts > T3]
    assert not late, f"T3={T3}: S outside |S|<={layer} after T3 for (t, e0, de0, S0) = {late[:5]}"
    worst = max(r[0] for r in res)
    assert worst > 0.4 * T3, f"T3={T3}: slowest reaching {worst:.3f} s; the bound should be nearly used"


def test_nonsingular_placement_exceeds_T3(params_of):
    """Measured: with the reaching terms outside (beta/q1)|de|^(1-q1) (bounded u), dS/dt is scaled by
    (q1/beta)|de|^(q1-1) and several grid points reach the layer only after T3."""
    p = params_of("controller.dynamic.reaching=nonsingular")
    res = reach_times(p.kernel(), p.controller.dynamic.sat_layer, 4.0)
    T3 = p.controller.dynamic.T3
    assert all(ts < 4.0 for ts, *_ in res), "some S never reached the layer"
    assert max(ts for ts, *_ in res) > T3


def test_group1_surface_reaches(params_of):
    p = params_of("controller=group1")
    res = reach_times(p.kernel(), 0.05, 4.0)
    assert all(ts < 4.0 for ts, *_ in res), [r for r in res if r[0] >= 4.0][:5]
