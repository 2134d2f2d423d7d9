"""Sine, cosine, arctangent and arccosine written out, so that compiled loops over many
runs can vectorise them.

The C library's ``sin`` and ``cos`` are calls, and a call stops the compiler from turning
a loop over runs into vector instructions. :func:`sincos_medium` computes both with
nothing but arithmetic and selects: for ``|x| <= pi/4`` fdlibm's minimax polynomials of x
itself; beyond, x reduced by the nearest multiple of pi/2 first (Cody and Waite, pi/2 split
in three parts, as fdlibm and musl do for arguments up to about 2^20 pi/2), the
polynomials of the remainder with its tail as a correction, and the quadrant's signs. In
a loop over runs both cases are computed and one kept, per lane.

:func:`sincos` gives the same values for a scalar kernel, and the C library's beyond
:data:`MEDIUM`. The model kernel
the batched loop flies (:mod:`slungload.models.newton_euler`) uses them in every run, batched
or not, so that a run is the same float for float however it is flown.

Accuracy: within 1 ulp of the exact value (fdlibm's bound) for ``|x| <=`` :data:`MEDIUM`;
:func:`sincos_medium` must not be given larger arguments (the three-part reduction would
lose bits there; its callers check, see :mod:`slungload.sim.lanes`). Against the C
library's (correctly rounded, on glibc) results they differ by one ulp for some arguments
(none below about 1e-8 rad, about one in ten beyond) and never by more:
``tests/test_trig.py`` checks that over 10^6 arguments of each range, that both functions
agree bit for bit, and ``sin(-x) = -sin(x)``, ``cos(-x) = cos(x)``, ``sin(+-0) = +-0``,
``cos(0) = 1`` exactly. A non-finite argument gives NaN, as the C library does.

**IEEE arithmetic only.** The reductions and the polynomials' compensated sums rely on
each operation being rounded as written: under fast-math (reassociation, contraction)
``(x / (pi/2) + 1.5 2^52) - 1.5 2^52`` is no longer a rounding and
``sincos_medium(2.0)`` would give a sine of 0. Each function therefore calls
:func:`slungload._jit.strict`, which refuses to compile it into a caller compiled with
``fastmath=True``; called, not inlined, they keep their own strict flags
(:func:`slungload._jit.njit`).

:func:`atan` is fdlibm's arctangent in the same spirit: its five argument reductions
selected, one division, its polynomial; within 1 ulp of the C library's (correctly
rounded) ``atan`` over every range, odd, exact at 0, +-1 and the infinities
(``tests/test_trig.py``). The MBA's set-points use it (:mod:`slungload.control.model_based`).
:func:`acos`, fdlibm's arccosine so written, gives the metrics' swing and tilt angles
(:mod:`slungload.metrics`), which the batched loop gathers over its lanes.
"""

from __future__ import annotations

import math

from slungload._jit import njit, strict

__all__ = ["sincos", "sincos_medium", "atan", "acos", "MEDIUM"]

#: Largest ``|x|`` (rad) for which the branch-free reduction keeps its accuracy:
#: 2^19 pi/2, within musl's medium range with room to spare.
MEDIUM = 2.0**19 * (math.pi / 2.0)

# fdlibm's minimax coefficients of sin on [-pi/4, pi/4] (__kernel_sin) ...
_S1 = -1.66666666666666324348e-01
_S2 = 8.33333333332248946124e-03
_S3 = -1.98412698298579493134e-04
_S4 = 2.75573137070700676789e-06
_S5 = -2.50507602534068634195e-08
_S6 = 1.58969099521155010221e-10
# ... and of cos (__kernel_cos)
_C1 = 4.16666666666666019037e-02
_C2 = -1.38888888888741095749e-03
_C3 = 2.48015872894767294178e-05
_C4 = -2.75573143513906633035e-07
_C5 = 2.08757232129817482790e-09
_C6 = -1.13596475577881948265e-11
# pi/2 in three 33-bit parts and their tails (fdlibm's __rem_pio2)
_TO_INT = 1.5 / 2.220446049250313e-16  # adding and removing it rounds to an integer
_INV_PIO2 = 6.36619772367581382433e-01
_PIO4 = 7.85398163397448278999e-01  # pi/4, rounded down: the polynomials' own range
_PIO2_1 = 1.57079632673412561417e+00
_PIO2_2 = 6.07710050630396597660e-11
_PIO2_2T = 2.02226624879595063154e-21
_PIO2_3 = 2.02226624871116645580e-21
_PIO2_3T = 8.47842766036889956997e-32


@njit(cache=True, error_model="numpy", inline="always")
def sincos_medium(x: float) -> tuple:
    """``(sin x, cos x)`` for ``|x| <=`` :data:`MEDIUM`, with no call: a loop over runs
    vectorises it (both of its cases computed, one kept).

    Parameters
    ----------
    x : float
        Angle (rad), ``|x| <=`` :data:`MEDIUM` (larger ones lose accuracy; not checked
        here).

    Returns
    -------
    tuple (float, float)
        The sine and the cosine (unitless), within 1 ulp; those of :func:`sincos`.
    """
    strict()  # refused inside a fast-math caller (its reductions need IEEE rounding)
    # (one body, no helper inlined into it: numba's inlining of each nested function
    # costs compile time at every call site)
    if abs(x) <= _PIO4:  # the polynomials of x itself
        z = x * x
        z2 = z * z
        rs = _S2 + z * (_S3 + z * _S4) + z * z2 * (_S5 + z * _S6)
        rc = z * (_C1 + z * (_C2 + z * _C3)) + z2 * z2 * (_C4 + z * (_C5 + z * _C6))
        hz = 0.5 * z
        w = 1.0 - hz
        # (the sine has x's sign: -0.0 gives -0.0, which the sum alone would make +0.0)
        return (math.copysign(x + z * x * (_S1 + z * rs), x),
                w + (((1.0 - w) - hz) + z * rc))
    # beyond pi/4: reduced by the nearest multiple n of pi/2 first
    fn = (x * _INV_PIO2 + _TO_INT) - _TO_INT
    # x - n pi/2 as y0 + y1, pi/2 taken in three parts
    t = x - fn * _PIO2_1
    w = fn * _PIO2_2
    r = t - w
    w = fn * _PIO2_2T - ((t - r) - w)
    t = r
    w = fn * _PIO2_3
    r = t - w
    w = fn * _PIO2_3T - ((t - r) - w)
    y0 = r - w
    y1 = (r - y0) - w
    # the polynomials on [-pi/4, pi/4], the tail y1 as a first-order correction
    z = y0 * y0
    z2 = z * z
    rs = _S2 + z * (_S3 + z * _S4) + z * z2 * (_S5 + z * _S6)
    v = z * y0
    s = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * _S1)
    rc = z * (_C1 + z * (_C2 + z * _C3)) + z2 * z2 * (_C4 + z * (_C5 + z * _C6))
    hz = 0.5 * z
    w = 1.0 - hz
    c = w + (((1.0 - w) - hz) + (z * rc - y0 * y1))
    # the quadrant q = n mod 4 (as a float: no conversion, and NaN gives NaN):
    # sin is s, c, -s, -c and cos is c, -s, -c, s
    q = fn - 4.0 * math.floor(0.25 * fn)
    odd = (q == 1.0) | (q == 3.0)
    a = c if odd else s
    b = s if odd else c
    sin_x = -a if q >= 2.0 else a
    cos_x = -b if (q == 1.0) | (q == 2.0) else b
    return sin_x, cos_x


@njit(cache=True, error_model="numpy")
def sincos(x: float) -> tuple:
    """``(sin x, cos x)`` for any x: :func:`sincos_medium`'s values, and the C library's
    beyond :data:`MEDIUM` (for a scalar kernel: a branch, which a loop over runs would
    not vectorise).

    Parameters
    ----------
    x : float
        Angle (rad), any.

    Returns
    -------
    tuple (float, float)
        The sine and the cosine (unitless), within 1 ulp; NaN for a non-finite x.
    """
    strict()  # refused inside a fast-math caller (its reductions need IEEE rounding)
    if abs(x) > MEDIUM:
        return math.sin(x), math.cos(x)
    return sincos_medium(x)


# pi/2 as a high and a low part (fdlibm's pio2_hi, pio2_lo: the arctangent's and the
# arccosine's)
_PIO2_HI = 1.57079632679489655800e+00
_PIO2_LO = 6.12323399573676603587e-17
# fdlibm's arctangent (s_atan.c): atan(0.5), atan(1), atan(1.5) and atan(inf) = pi/2 as
# high and low parts, ...
_ATAN_HI = (4.63647609000806093515e-01, 7.85398163397448278999e-01,
            9.82793723247329054082e-01, _PIO2_HI)
_ATAN_LO = (2.26987774529616870924e-17, 3.06161699786838301793e-17,
            1.39033110312309984516e-17, _PIO2_LO)
# ... and its minimax coefficients of (atan(x) - x) / x^3 in x^2 on [-7/16, 7/16]
_AT0 = 3.33333333333329318027e-01
_AT1 = -1.99999999998764832476e-01
_AT2 = 1.42857142725034663711e-01
_AT3 = -1.11111104054623557880e-01
_AT4 = 9.09088713343650656196e-02
_AT5 = -7.69187620504482999495e-02
_AT6 = 6.66107313738753120669e-02
_AT7 = -5.83357013379057348645e-02
_AT8 = 4.97687799461593236017e-02
_AT9 = -3.65315727442169155270e-02
_AT10 = 1.62858201153657823623e-02
_TINY_ATAN = 2.0**-29  # below it, atan(x) rounds to x


@njit(cache=True, error_model="numpy", inline="always")
def atan(x: float) -> float:
    """The arctangent, with no call and no branch: a loop over runs vectorises it.

    fdlibm's algorithm: ``|x|`` reduced into ``[-7/16, 7/16]`` about 0, 0.5, 1, 1.5 or
    infinity (``(2|x| - 1) / (2 + |x|)``, ``(|x| - 1) / (|x| + 1)``,
    ``(|x| - 1.5) / (1 + 1.5 |x|)``, ``-1 / |x|``), the minimax polynomial of the
    remainder, and the reduction's arctangent added back in two parts. The reductions'
    numerators and denominators are selected first, so that a single division is left;
    every case is computed and one kept.

    Parameters
    ----------
    x : float
        Any number.

    Returns
    -------
    float
        ``atan(x)`` (rad), in ``[-pi/2, pi/2]``, within 1 ulp (fdlibm's bound); ``x``
        itself for ``|x| < 2^-29`` (signed zeros kept), ``+-pi/2`` for infinities, NaN
        for NaN.
    """
    strict()  # refused inside a fast-math caller (its reductions need IEEE rounding)
    ax = abs(x)
    near = ax < 0.4375
    # the reduction: which of fdlibm's five cases (none, 0.5, 1, 1.5, infinity)
    c0 = ax < 0.6875
    c1 = ax < 1.1875
    c2 = ax < 2.4375
    num = x if near else (2.0 * ax - 1.0 if c0 else (ax - 1.0 if c1 else (
        ax - 1.5 if c2 else -1.0)))
    den = 1.0 if near else (2.0 + ax if c0 else (ax + 1.0 if c1 else (
        1.0 + 1.5 * ax if c2 else ax)))
    hi = _ATAN_HI[0] if c0 else (_ATAN_HI[1] if c1 else (_ATAN_HI[2] if c2 else _ATAN_HI[3]))
    lo = _ATAN_LO[0] if c0 else (_ATAN_LO[1] if c1 else (_ATAN_LO[2] if c2 else _ATAN_LO[3]))
    r = num / den
    z = r * r
    w = z * z
    s1 = z * (_AT0 + w * (_AT2 + w * (_AT4 + w * (_AT6 + w * (_AT8 + w * _AT10)))))
    s2 = w * (_AT1 + w * (_AT3 + w * (_AT5 + w * (_AT7 + w * _AT9))))
    small = r - r * (s1 + s2)
    big = hi - ((r * (s1 + s2) - lo) - r)
    big = -big if x < 0.0 else big
    out = small if near else big
    return x if ax < _TINY_ATAN else out


# fdlibm's arccosine (e_acos.c): pi (and pi/2, above), and the coefficients of its
# rational approximation R(z) = p(z) / q(z) of (asin(sqrt z) - sqrt z) / sqrt z
_PI = 3.14159265358979311600e+00
_PS0 = 1.66666666666666657415e-01
_PS1 = -3.25565818622400915405e-01
_PS2 = 2.01212532134862925881e-01
_PS3 = -4.00555345006794114027e-02
_PS4 = 7.91534994289814532176e-04
_PS5 = 3.47933107596021167570e-05
_QS1 = -2.40339491173441421878e+00
_QS2 = 2.02094576023350569471e+00
_QS3 = -6.88283971605453293030e-01
_QS4 = 7.70381505559019352791e-02
_SPLIT = 134217729.0  # 2^27 + 1: Veltkamp's splitting of a double into two halves


@njit(cache=True, error_model="numpy", inline="always")
def acos(x: float) -> float:
    """The arccosine, with no call and no branch: a loop over runs vectorises it.

    fdlibm's algorithm: for ``|x| < 0.5``, ``pi/2 - (x + x R(x^2))``; beyond,
    ``acos(x) = 2 asin(sqrt z)`` with ``z = (1 - |x|) / 2`` (``pi`` minus it for
    ``x < 0``), ``R`` a rational minimax approximation. For ``x > 0.5`` the square root
    is carried as a head ``d`` and a correction ``(z - d^2) / (sqrt z + d)``: fdlibm
    takes d as ``sqrt z`` with its low 32 bits cleared, this function as its upper half
    by Veltkamp's splitting (bit operations do not vectorise); either makes ``d^2``
    exact. Every case is computed and one kept.

    Parameters
    ----------
    x : float
        The cosine (unitless), in [-1, 1].

    Returns
    -------
    float
        ``acos(x)`` (rad), in [0, pi], within 1 ulp of the C library's
        (``tests/test_trig.py``); exactly 0 at 1, pi/2 (rounded) at 0, pi (rounded) at -1;
        NaN beyond [-1, 1] and for NaN.
    """
    strict()  # refused inside a fast-math caller (its reductions need IEEE rounding)
    ax = abs(x)
    small = ax < 0.5
    z = x * x if small else (1.0 - ax) * 0.5
    p = z * (_PS0 + z * (_PS1 + z * (_PS2 + z * (_PS3 + z * (_PS4 + z * _PS5)))))
    q = 1.0 + z * (_QS1 + z * (_QS2 + z * (_QS3 + z * _QS4)))
    r = p / q
    s = math.sqrt(z)
    v = s * _SPLIT
    d = v - (v - s)  # s's upper 26 bits: d * d is exact
    e = s + d
    c = (z - d * d) / (e if e > 0.0 else 1.0)  # (no 0 / 0 at x = 1, whatever the caller's
    # error model: that case is set apart below)
    near_zero = _PIO2_HI - (x - (_PIO2_LO - x * r))
    negative = _PI - 2.0 * (s + (r * s - _PIO2_LO))
    positive = 2.0 * (d + (r * s + c))
    out = near_zero if small else (negative if x < 0.0 else positive)
    return 0.0 if x == 1.0 else out
