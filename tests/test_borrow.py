"""The compiled loop's borrowed arrays (slungload.sim.borrow): same data, no counting."""

from __future__ import annotations

import subprocess
import sys
import textwrap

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


# A user's function that lets a borrowed view out of compiled code, its owner dropped:
# it used to crash the interpreter when printed, or read another flight's numbers.
_ESCAPE = textwrap.dedent("""
    import numpy as np
    from numba import njit
    from slungload.sim.borrow import borrowed

    @njit
    def escape(a):
        return borrowed(a)[:3]

    @njit
    def inner(a):
        return borrowed(a)

    @njit
    def outer(a):
        return inner(a).sum()

    for f in (escape, outer):
        try:
            print(f(np.arange(5.0)))
        except Exception as exc:
            print(type(exc).__name__, [l for l in str(exc).splitlines() if "borrowed" in l][0])
""")


def test_a_borrowed_array_cannot_leave_compiled_code():
    out = subprocess.run([sys.executable, "-c", _ESCAPE], capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stderr  # refused, not a crash
    lines = out.stdout.strip().splitlines()
    assert len(lines) == 2
    for line in lines:
        assert line.startswith("TypingError a borrowed array (slungload.sim.borrow.borrowed) "
                               "cannot be returned by a compiled function"), line


def test_views_of_borrowed_arrays_are_borrowed_too() -> None:
    from slungload.sim.borrow import BorrowedArray

    @njit
    def views(a: np.ndarray) -> float:
        x = borrowed(a)
        v = x[1:]
        w = x.T
        return v.sum() + w.sum()

    a = np.arange(6.0).reshape(2, 3)
    assert views(a) == a[1:].sum() + a.T.sum()
    typemap = views.overloads[views.signatures[0]].type_annotation.typemap
    kinds = {name: ty for name, ty in typemap.items() if name in ("x", "v", "w")}
    assert len(kinds) == 3 and all(isinstance(ty, BorrowedArray) for ty in kinds.values())
