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


@nb.njit
def _read_through_pointer(a, i):
    return pointer(a)[i]


def test_a_pointer_is_refused_for_a_strided_view():
    """A column of a C array has a stride of a whole row: a pointer to it would read the row's neighbours
    (p[1] of the column [1, 4, 7] read 2.0, the element after 1.0 in memory, not 4.0).  numba types such a
    view with layout "A", and pointer() refuses it at compile time, naming the layout (every array of the
    loops is C-contiguous: the other tests of the engine run through it)."""
    a = np.arange(1.0, 10.0).reshape(3, 3)
    column = a[:, 0]
    assert column[1] == 4.0 and not column.flags.c_contiguous
    with pytest.raises(
        nb.core.errors.TypingError, match=r"pointer\(\) needs a C-contiguous array, got array\(float64, 1d, A\)"
    ):
        _read_through_pointer(column, 1)
    every_other = np.arange(1.0, 10.0)[::2]
    with pytest.raises(nb.core.errors.TypingError, match="needs a C-contiguous array"):
        _read_through_pointer(every_other, 1)
    assert _read_through_pointer(np.ascontiguousarray(column), 1) == 4.0  # the way the message names
