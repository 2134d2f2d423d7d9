"""The compiled loop's borrowed arrays (slungload.sim.borrow): same data, no counting."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit
from numba.core.errors import TypingError

from slungload.sim.borrow import borrowed


@njit(cache=True)
def _write_through(a: np.ndarray, b: np.ndarray) -> float:
    x = borrowed(a)
    pair = borrowed((a, b))
    x[0] = 7.0  # a write through the borrowed array lands in the owner
    pair[1][1, 2] = -1.0
    v = x[1:]  # a view of a borrowed array
    v[0] = 3.0
    return pair[0][0] + x.sum()


@njit(cache=True)
def _not_an_array(x: float) -> float:
    return borrowed(x)


def test_borrowed_arrays_share_the_owners_data() -> None:
    a = np.arange(4.0)
    b = np.zeros((2, 3))
    total = _write_through(a, b)
    assert a.tolist() == [7.0, 3.0, 2.0, 3.0]
    assert b[1, 2] == -1.0 and np.count_nonzero(b) == 1
    assert total == 7.0 + 15.0


def test_borrowed_keeps_shape_strides_and_layout() -> None:
    @njit
    def shape_of(a: np.ndarray) -> tuple:
        x = borrowed(a)
        return x.shape, x.strides

    a = np.zeros((5, 3))
    assert shape_of(a) == (a.shape, a.strides)
    t = a.T  # a Fortran-ordered view keeps its strides
    assert shape_of(t) == (t.shape, t.strides)


def test_borrowed_refuses_what_is_not_an_array() -> None:
    with pytest.raises(TypingError):
        _not_an_array(1.0)
