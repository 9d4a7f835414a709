"""The loops' array views without reference counting (engine/views.py): the same data, shape and strides as
the array they view, so that what the loop writes through them is what the caller's array holds."""

from __future__ import annotations

import numba as nb
import numpy as np
import pytest

from replication.engine.views import borrowed, pointer


@nb.njit
def _through_borrowed(a, row, value):
    v = borrowed(a)
    v[row] = value  # a row of a 2-D array, an element of a 1-D one
    return v.shape, v.strides, v.sum()


@nb.njit
def _through_pointer(a, i, value):
    p = pointer(a)
    p[i] = value
    return p[i] + p[0]


@pytest.mark.parametrize("shape", [(7,), (3, 5), (1, 1)])
def test_a_borrowed_view_is_the_array(shape):
    a = np.arange(np.prod(shape), dtype=float).reshape(shape)
    expect = a.copy()
    expect[shape[0] - 1] = -2.5
    shape_v, strides_v, total = _through_borrowed(a, shape[0] - 1, -2.5)
    assert (shape_v, strides_v) == (a.shape, a.strides), f"shape {shape}"
    np.testing.assert_array_equal(a, expect, err_msg=f"a write through the view of shape {shape} is not in the array")
    assert total == expect.sum(), f"shape {shape}: the view reads other data than the array"


@pytest.mark.parametrize("i", [0, 4, 9])
def test_a_pointer_indexes_the_array(i):
    a = np.linspace(1.0, 10.0, 10)
    expect = a.copy()
    expect[i] = 7.25
    assert _through_pointer(a, i, 7.25) == 7.25 + expect[0], f"index {i}"
    np.testing.assert_array_equal(a, expect, err_msg=f"a write through the pointer at {i} is not in the array")
