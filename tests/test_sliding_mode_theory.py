"""Theorem 2 on the ideal reduced model (7) (F_m = 0, no NESO): the PTNFTSMC surface S reaches the
sat() boundary layer before T3, over a grid of initial velocity errors and derivatives (de_V(0) = 0
included, the singular point of the 'proof' placement), for several T3; the 'nonsingular' placement
keeps u bounded but loses the T3 bound (measured).  The Group 1 surface reaches too (fixed time)."""

from __future__ import annotations

import pytest

from replication.analysis.reduced_loops import reach_times
from replication.analysis.theory import t3_grid


@pytest.mark.parametrize("T3", t3_grid())
def test_S_reaches_layer_before_T3_proof_placement(params_of, T3):
    p = params_of(f"controller.dynamic.T3={T3}", "controller.dynamic.reaching=proof")
    layer = p.controller.dynamic.sat_layer
    res = reach_times(p, layer, 2.0 * T3 + 0.5)
    late = [r for r in res if r[0] > T3]
    assert not late, f"T3={T3}: S outside |S|<={layer} after T3 for (t, e0, de0) = {late[:5]}"
    worst = max(r[0] for r in res)
    assert worst > 0.4 * T3, f"T3={T3}: slowest reaching {worst:.3f} s; the bound should be nearly used"


def test_nonsingular_placement_exceeds_T3(params_of):
    """Measured: with the reaching terms outside (beta/q1)|de|^(1-q1) (bounded u), dS/dt is scaled by
    (q1/beta)|de|^(q1-1) and several grid points reach the layer only after T3."""
    p = params_of("controller.dynamic.reaching=nonsingular")
    res = reach_times(p, p.controller.dynamic.sat_layer, 4.0)
    T3 = p.controller.dynamic.T3
    assert all(ts < 4.0 for ts, *_ in res), "some S never reached the layer"
    assert max(ts for ts, *_ in res) > T3


def test_group1_surface_reaches(params_of):
    p = params_of("controller=group1")
    res = reach_times(p, 0.05, 4.0)
    assert all(ts < 4.0 for ts, *_ in res), [r for r in res if r[0] >= 4.0][:5]
