"""Closed-form zero-vibration shapers: ZV, ZVD, ZVDD, ZVDDD and Singhose's modified ZV.

``T_d = 2 pi / omega_d`` is the damped period of the design mode and
``K = exp(-zeta pi / sqrt(1 - zeta^2))`` (paper eq. 38).

``zv``
    Two impulses, zero vibration at the design frequency; duration ``T_d / 2``.
``zvd``, ``zvdd``, ``zvddd``
    Zero vibration and zero first (second, third) derivative with respect to frequency:
    the ZV shaper convolved with itself 2, 3 and 4 times, binomial amplitudes in ``K`` at
    multiples of ``T_d / 2`` (paper eqs. 37, 38).
``mzv``
    Singhose's modified ZV shaper: three impulses at 0, 3/8 and 3/4 of ``T_d``, whose
    vectors at the design frequency close a triangle; shorter than ZVD, more robust than ZV.

All are exact for any damping ratio in [0, 1). The design functions follow the contract of
:mod:`slungload.shaping.base`: design natural frequency 1 rad/s, so times are in units of
``1 / omega_n`` (s rad/s); amplitudes unitless, positive, summing to 1.
"""

from __future__ import annotations

import math

import numpy as np

from slungload.shaping.base import ShaperKind

__all__ = ["zv", "zvd", "zvdd", "zvddd", "mzv",
           "ZV_KIND", "MZV_KIND", "ZVD_KIND", "ZVDD_KIND", "ZVDDD_KIND"]


def _k_factor(zeta: float, fraction: float = 0.5) -> float:
    """``exp(-zeta omega_n t)`` for ``t = fraction * T_d`` (paper eq. 38 for fraction 1/2)."""
    return math.exp(-2.0 * fraction * zeta * math.pi / math.sqrt(1.0 - zeta * zeta))


def _binomial_zv(zeta: float, order: int) -> tuple[np.ndarray, np.ndarray]:
    """ZV convolved with itself ``order`` times (order 1 ZV, 2 ZVD, ...), normalised."""
    k = _k_factor(zeta)
    idx = np.arange(order + 1)
    amps = np.array([math.comb(order, int(i)) for i in idx]) * k**idx
    half_period = math.pi / math.sqrt(1.0 - zeta * zeta)
    return idx * half_period, amps / amps.sum()


def zv(zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """Zero-vibration shaper: 2 impulses, ``[1, K] / (1 + K)`` at 0 and ``T_d / 2``.

    Parameters
    ----------
    zeta : float
        Design damping ratio (unitless), in [0, 1).

    Returns
    -------
    times : ndarray, shape (2,)
        Impulse times in units of ``1 / omega_n`` (s rad/s), for omega_n = 1 rad/s.
    amplitudes : ndarray, shape (2,)
        Impulse amplitudes (unitless), positive, summing to 1.
    """
    return _binomial_zv(zeta, 1)


def zvd(zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """ZVD shaper: 3 impulses ``[1, 2K, K^2] / (1 + K)^2`` at 0, ``T_d / 2``, ``T_d``.

    Parameters
    ----------
    zeta : float
        Design damping ratio (unitless), in [0, 1).

    Returns
    -------
    times : ndarray, shape (3,)
        Impulse times in units of ``1 / omega_n`` (s rad/s), for omega_n = 1 rad/s.
    amplitudes : ndarray, shape (3,)
        Impulse amplitudes (unitless), positive, summing to 1.
    """
    return _binomial_zv(zeta, 2)


def zvdd(zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """ZVDD shaper: ZV convolved with itself 3 times, 4 impulses at multiples of ``T_d / 2``.

    Parameters
    ----------
    zeta : float
        Design damping ratio (unitless), in [0, 1).

    Returns
    -------
    times : ndarray, shape (4,)
        Impulse times in units of ``1 / omega_n`` (s rad/s), for omega_n = 1 rad/s.
    amplitudes : ndarray, shape (4,)
        Impulse amplitudes (unitless), positive, summing to 1.
    """
    return _binomial_zv(zeta, 3)


def zvddd(zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """ZVDDD shaper: ZV convolved with itself 4 times, 5 impulses at multiples of ``T_d / 2``.

    Parameters
    ----------
    zeta : float
        Design damping ratio (unitless), in [0, 1).

    Returns
    -------
    times : ndarray, shape (5,)
        Impulse times in units of ``1 / omega_n`` (s rad/s), for omega_n = 1 rad/s.
    amplitudes : ndarray, shape (5,)
        Impulse amplitudes (unitless), positive, summing to 1.
    """
    return _binomial_zv(zeta, 4)


def mzv(zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """Modified ZV (Singhose): impulses at 0, 3/8 and 3/4 of ``T_d``.

    Parameters
    ----------
    zeta : float
        Design damping ratio (unitless), in [0, 1).

    Returns
    -------
    times : ndarray, shape (3,)
        Impulse times in units of ``1 / omega_n`` (s rad/s), for omega_n = 1 rad/s.
    amplitudes : ndarray, shape (3,)
        Impulse amplitudes (unitless), positive, summing to 1.

    Notes
    -----
    At the design frequency the impulse vectors point at 0, 135 and 270 degrees. With the
    damping weights ``exp(zeta omega t_i)`` they close a triangle when
    ``A_2 e^{zeta w t_2} = sqrt(2) A_1`` and ``A_3 e^{zeta w t_3} = A_1``, so
    ``A ~ [1, sqrt(2) K, K^2]`` with ``K = exp(-zeta omega 3 T_d / 8)``: exact for any damping.
    """
    k = _k_factor(zeta, 0.375)
    amps = np.array([1.0, math.sqrt(2.0) * k, k * k])
    period = 2.0 * math.pi / math.sqrt(1.0 - zeta * zeta)
    return np.array([0.0, 0.375, 0.75]) * period, amps / amps.sum()


ZV_KIND = ShaperKind("zv", zv, 1.0, description="zero vibration, 2 impulses")
MZV_KIND = ShaperKind("mzv", mzv, 1.0, description="modified ZV (Singhose), 3 impulses")
ZVD_KIND = ShaperKind("zvd", zvd, 1.0, description="zero vibration and derivative, 3 impulses")
ZVDD_KIND = ShaperKind("zvdd", zvdd, 1.0, description="ZV and two derivatives, 4 impulses")
ZVDDD_KIND = ShaperKind("zvddd", zvddd, 1.0, description="ZV and three derivatives, 5 impulses")
