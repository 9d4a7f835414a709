"""sig, sig_pair, power, fal and switch against their textbook definitions (eqs 13, 25, Remark 5), over
magnitudes from 1e-12 to 1e6, both signs and zero, for the exponents the laws use."""

from __future__ import annotations

import numpy as np
import pytest

from replication.model.nonlinearities import fal, power, sig, sig_pair, switch

X = np.concatenate([-np.logspace(-12, 6, 37), [0.0], np.logspace(-12, 6, 37)])
EXPONENTS = [0.1, 0.5, 0.55, 5 / 7, 1.0, 1.4, 1.5, 5 / 3, 2.5]


def textbook(x, a):
    return np.sign(x) * np.abs(x) ** a


@pytest.mark.parametrize("a", EXPONENTS)
def test_sig_and_power(a):
    for x in X:
        want = textbook(x, a)
        assert sig(x, a) == pytest.approx(want, rel=4e-16, abs=0.0), (x, a)
        assert power(abs(x), a) == pytest.approx(abs(want), rel=4e-16, abs=0.0), (x, a)


@pytest.mark.parametrize("a", [0.1, 0.5, 0.7, 0.9])
def test_sig_pair_is_the_lemma1_pair(a):
    for x in X:
        lo, hi = sig_pair(x, a)
        assert lo == pytest.approx(textbook(x, 1 - a), rel=1e-14, abs=0.0), (x, a)
        assert hi == pytest.approx(textbook(x, 1 + a), rel=1e-14, abs=0.0), (x, a)


@pytest.mark.parametrize("a,sigma", [(0.5, 1.0), (0.25, 0.1), (1.0, 2.0)])
def test_fal_is_continuous_and_matches_eq25(a, sigma):
    scale = sigma ** (1 - a)
    for e in X:
        want = textbook(e, a) if abs(e) > sigma else e / sigma ** (1 - a)
        assert fal(e, a, sigma, scale) == pytest.approx(want, rel=1e-15, abs=0.0), (e, a, sigma)
    for side in (-1, 1):  # continuous at |e| = sigma
        inner, outer = fal(side * sigma, a, sigma, scale), fal(side * sigma * (1 + 1e-12), a, sigma, scale)
        assert outer == pytest.approx(inner, rel=1e-9)


def test_switch_is_sign_or_saturation():
    for x in X:
        assert switch(x, 0.0) == np.sign(x)
        assert switch(x, 0.05) == pytest.approx(np.clip(x / 0.05, -1, 1), rel=1e-15)
