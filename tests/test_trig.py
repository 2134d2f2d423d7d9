"""The vectorisable sine and cosine (slungload.trig) against the C library's."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from slungload.trig import MEDIUM, acos, atan, sincos, sincos_medium


@njit(cache=True)
def _both(x: np.ndarray, medium: bool) -> tuple:
    s, c = np.empty_like(x), np.empty_like(x)
    for i in range(x.size):
        s[i], c[i] = sincos_medium(x[i]) if medium else sincos(x[i])
    return s, c


def _ulps(got: np.ndarray, want: np.ndarray) -> np.ndarray:
    """Distance in units of the last place of the (nearly correctly rounded) C result."""
    return np.abs(got - want) / np.spacing(np.abs(want))


@pytest.mark.parametrize("half_width", [1e-300, 1e-8, 0.7, 4.0, 100.0, 1e4, MEDIUM])
def test_within_one_ulp_of_the_c_library(half_width):
    x = np.random.default_rng(7).uniform(-half_width, half_width, 1_000_000)
    s, c = _both(x, True)
    s2, c2 = _both(x, False)  # the scalar kernels' form: the same values
    np.testing.assert_array_equal(s2, s)
    np.testing.assert_array_equal(c2, c)
    s_ref, c_ref = np.array([math.sin(v) for v in x]), np.array([math.cos(v) for v in x])
    # glibc's sin and cos are within a fraction of an ulp of the exact values, ours
    # within one: together at most one apart (they coincide for most arguments)
    assert _ulps(s, s_ref).max() <= 1.0
    assert _ulps(c, c_ref).max() <= 1.0
    assert np.mean(s == s_ref) > 0.8 and np.mean(c == c_ref) > 0.8


def test_exact_values_and_symmetries():
    x = np.concatenate([np.random.default_rng(8).uniform(0, 50, 10_000), [0.0, 1e-310]])
    s, c = _both(x, True)
    sn, cn = _both(-x, True)
    np.testing.assert_array_equal(sn, -s)  # odd
    np.testing.assert_array_equal(cn, c)  # even
    assert (s[-2], c[-2]) == (0.0, 1.0)
    assert s[-1] == 1e-310  # sin x = x below the first term's reach
    np.testing.assert_allclose(s * s + c * c, 1.0, rtol=0, atol=4e-16)


def test_the_sine_keeps_the_sign_of_zero():
    x = np.array([0.0, -0.0, 5e-324, -5e-324])
    for medium in (True, False):
        s, c = _both(x, medium)
        assert [math.copysign(1.0, v) for v in s] == [1.0, -1.0, 1.0, -1.0]  # as C's sin
        np.testing.assert_array_equal(s, x)
        np.testing.assert_array_equal(c, 1.0)


def test_the_quadrants_have_the_right_signs():
    # just past each multiple of pi/2 the signs are those of the four quadrants
    k = np.arange(-8, 9)
    x = k * (math.pi / 2) + 0.1
    s, c = _both(x, True)
    np.testing.assert_allclose(s, np.sin(x), rtol=1e-15, atol=0)
    np.testing.assert_allclose(c, np.cos(x), rtol=1e-15, atol=0)


def test_large_and_non_finite_arguments():
    x = np.array([MEDIUM * 1.5, 1e22, -3e300, np.inf, -np.inf, np.nan])
    s, c = _both(x, False)
    np.testing.assert_array_equal(s[:3], [math.sin(v) for v in x[:3]])  # the C library's
    np.testing.assert_array_equal(c[:3], [math.cos(v) for v in x[:3]])
    assert np.isnan(s[3:]).all() and np.isnan(c[3:]).all()
    s, c = _both(x[3:], True)  # the branch-free core: NaN too, not a stray value
    assert np.isnan(s).all() and np.isnan(c).all()


@njit(cache=True, error_model="numpy")
def _each(x: np.ndarray, arccosine: bool) -> np.ndarray:
    out = np.empty_like(x)
    for i in range(x.size):
        out[i] = acos(x[i]) if arccosine else atan(x[i])
    return out


def _atans(x: np.ndarray) -> np.ndarray:
    return _each(x, False)


def _acoses(x: np.ndarray) -> np.ndarray:
    return _each(x, True)


@pytest.mark.parametrize("half_width", [1e-300, 1e-8, 0.5, 1.3, 3.0, 100.0, 1e20, 1e300])
def test_atan_within_one_ulp_of_the_c_library(half_width):
    x = np.random.default_rng(11).uniform(-half_width, half_width, 1_000_000)
    got = _atans(x)
    want = np.array([math.atan(v) for v in x])
    # glibc's atan is correctly rounded; fdlibm's algorithm is within one ulp of exact
    assert _ulps(got, want).max() <= 1.0
    assert np.mean(got == want) > 0.8


def test_atan_at_its_reduction_boundaries_and_special_values():
    edges = np.array([0.4375, 0.6875, 1.1875, 2.4375, 2.0**-29, 2.0**66])
    x = np.concatenate([np.nextafter(edges, 0.0), edges, np.nextafter(edges, np.inf)])
    x = np.concatenate([x, -x])
    want = np.array([math.atan(v) for v in x])
    assert _ulps(_atans(x), want).max() <= 1.0
    special = np.array([0.0, -0.0, np.inf, -np.inf, np.nan, 5e-324, -5e-324, 1.0, -1.0])
    got = _atans(special)
    assert got[0] == 0.0 and math.copysign(1.0, got[0]) == 1.0
    assert got[1] == 0.0 and math.copysign(1.0, got[1]) == -1.0  # the sign of zero kept
    assert got[2] == math.pi / 2 and got[3] == -math.pi / 2
    assert math.isnan(got[4])
    assert got[5] == 5e-324 and got[6] == -5e-324
    assert got[7] == math.pi / 4 and got[8] == -math.pi / 4  # pi/4 rounded, exactly


def test_atan_is_odd():
    x = np.random.default_rng(3).uniform(0.0, 50.0, 100_000)
    np.testing.assert_array_equal(_atans(-x), -_atans(x))


@pytest.mark.parametrize("lo, hi", [(-1.0, 1.0), (-0.5, 0.5), (0.5, 1.0), (-1.0, -0.5),
                                    (1.0 - 1e-8, 1.0), (-1.0, -1.0 + 1e-8), (-1e-9, 1e-9)])
def test_acos_within_one_ulp_of_the_c_library(lo, hi):
    x = np.random.default_rng(5).uniform(lo, hi, 1_000_000)
    got = _acoses(x)
    want = np.array([math.acos(v) for v in x])
    # fdlibm's bound is under one ulp of the exact value; glibc's is correctly rounded
    assert _ulps(got, want).max() <= 1.0
    assert np.mean(got == want) > 0.8


def test_acos_at_its_case_boundaries_and_special_values():
    edges = np.array([0.5, 1.0, 2.0**-57, 2.0**-28])
    x = np.concatenate([np.nextafter(edges, 0.0), edges[:3], np.nextafter(edges, np.inf)[:3]])
    x = np.concatenate([x, -x])
    x = x[np.abs(x) <= 1.0]
    want = np.array([math.acos(v) for v in x])
    assert _ulps(_acoses(x), want).max() <= 1.0
    special = np.array([1.0, -1.0, 0.0, -0.0, 1.0 + 2.0**-52, -1.0 - 2.0**-52, 2.0, np.inf,
                        -np.inf, np.nan])
    got = _acoses(special)
    assert got[0] == 0.0 and got[1] == math.pi and got[2] == got[3] == math.pi / 2
    assert np.isnan(got[4:]).all()  # beyond [-1, 1]


def test_acos_is_the_supplement_of_itself_at_minus_x():
    # acos(-x) = pi - acos(x): within the roundings of the subtraction
    x = np.random.default_rng(9).uniform(0.0, 1.0, 100_000)
    np.testing.assert_allclose(_acoses(-x), math.pi - _acoses(x), rtol=0, atol=4.5e-16)


def test_sin_reaches_answers_as_the_c_librarys_sine_does():
    """sin_reaches(x, lim) is ``|sin x| >= lim`` with the C library's sine, also where the
    branch-free sine is an ulp on the other side of the limit (there only the call can
    answer: a screen without its margin SURE would fail here)."""
    from slungload.sim.kernels import sin_reaches

    rng = np.random.default_rng(11)
    xs = rng.uniform(0.2, 1.5, 200_000)
    split = [x for x in xs if sincos(x)[0] != math.sin(x)]
    if len(split) < 1000:  # glibc's sine differs by an ulp in about one argument in ten
        pytest.skip(f"this C library's sine differs from trig.sincos at {len(split)} of "
                    "200,000 arguments only")
    for x in split[:2000]:
        a, b = abs(sincos(x)[0]), abs(math.sin(x))
        for lim in (a, b):  # one of the two sines reaches it, the other not
            assert sin_reaches(x, lim) == (b >= lim)
            assert sin_reaches(-x, lim) == (b >= lim)
    # near the simulator's default limit, far from it, beyond MEDIUM, NaN
    lim = math.cos(math.radians(5.0))
    x0 = math.asin(lim)
    near = x0 + rng.integers(-5000, 5000, 5000) * np.spacing(x0)
    for x in [*near, math.pi - x0, 0.0, 1e-300, MEDIUM * 4.0 + 1.3, math.nan]:
        for lm in (lim, 0.5, 2.0):
            assert sin_reaches(x, lm) == (abs(math.sin(x)) >= lm)
    for lm in (lim, 1.0):  # the sine of inf is NaN: no limit reached
        assert not sin_reaches(math.inf, lm) and not sin_reaches(-math.inf, lm)
    assert sin_reaches(math.pi / 2.0, 1.0)  # sin(pi/2) rounds to 1 exactly
