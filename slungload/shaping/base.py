"""The input-shaper role: the value type, a shaper kind's contract, residual vibration.

An input shaper is a short train of positive impulses ``A_i`` at times ``t_i`` (``t_1 = 0``,
``sum A_i = 1``). Convolving a command with it (paper eqs. 40 to 42) gives a command that
reaches the same end point but leaves (almost) no residual vibration of the mode it was
designed for. The residual vibration of a shaper is the amplitude of the oscillation it
leaves, relative to that of a single unit impulse (paper eqs. 30 and 31)::

    V(omega, zeta) = exp(-zeta omega t_N) sqrt(C^2 + S^2) / sum(A_i)
    C = sum A_i exp(zeta omega t_i) cos(omega_d t_i)
    S = sum A_i exp(zeta omega t_i) sin(omega_d t_i),     omega_d = omega sqrt(1 - zeta^2)

Units: times in seconds (s), frequencies in rad/s, damping ratios, amplitudes and
vibration levels unitless; cable lengths in m and gravity in m/s^2.

Adding a shaper kind
--------------------
A new kind is one module (copy :mod:`slungload.shaping.template`) and one line in
:data:`slungload.shaping.registry.REGISTRY`. The module must provide:

1. A design function ``make(zeta, **options) -> (times, amplitudes)``, taking the design
   damping ratio ``zeta`` (unitless, a float in ``[0, zeta_max)``) and every option of the
   kind as a keyword float. It designs for a natural frequency of 1 rad/s: ``times`` are in
   units of ``1 / omega_n`` (the dimensionless time ``omega_n t``, so a half damped period
   is ``pi / sqrt(1 - zeta^2)``), not in seconds nor in damped periods;
   :func:`~slungload.shaping.registry.design` divides them by the design frequency
   ``omega_n`` (rad/s) to get seconds.
2. ``times`` a 1-d array starting at exactly 0.0 and strictly increasing; ``amplitudes``
   of the same length, every one > 0, summing to 1 (``design`` divides by their sum, so
   rounding is absorbed, but nothing re-checks positivity: that is the kind's duty).
3. A pure function: the same arguments give the same numbers, and returned arrays are not
   shared with a cache (:func:`functools.lru_cache` on tuples, as the EI family does, is
   fine).
4. Its options, as a mapping of name to :class:`OptionSpec` (default and allowed range,
   unit in the description); ``{}`` for none. Values outside the range never reach
   ``make``.
5. The damping it supports: ``zeta_max``, an exclusive upper limit (1.0 for exact closed
   forms), and optionally ``zeta_limit(options) -> float``, a tighter limit depending on
   the options (the numerical EI family's depends on ``v_tol``).
6. A :class:`ShaperKind` bundling these, with a unique lower-case ``name``, optional
   ``aliases`` and a one-line ``description``; it is registered by adding it to the tuple
   in :mod:`slungload.shaping.registry`, in the order listings should show it.
7. Tests in ``tests/test_shapers.py``: zero (or, for EI-like kinds, the designed) residual
   vibration at the design frequency by :func:`residual_vibration`, for undamped and
   damped designs.

What ``design()`` guarantees, for any registered kind: a :class:`Shaper` whose ``kind`` is
the canonical name, ``frequency`` the design natural frequency (rad/s), ``damping`` the
design damping ratio, ``options`` every option with defaults filled in, ``times`` in
seconds (first 0, strictly increasing) and ``amplitudes`` summing to 1 (within 1e-9); or
a :class:`ShaperError` whose one-line message names the offending field.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from slungload import validation

__all__ = [
    "G_STANDARD",
    "Shaper",
    "ShaperError",
    "ShaperKind",
    "OptionSpec",
    "residual_vibration",
    "sensitivity_curve",
    "insensitivity",
]

#: Standard gravity (m/s^2), the default ``g`` of :func:`~slungload.shaping.registry.design`.
G_STANDARD = 9.80665

#: Relative slack used when comparing a residual vibration with a tolerance it is designed to
#: touch exactly (the humps of the EI family): rounding must not split an insensitivity band.
_TOUCH_SLACK = 1e-9


class ShaperError(ValueError):
    """Bad shaper input; the message is one line naming the field, its value, what is allowed."""


# --------------------------------------------------------------------------------------------
# The value type
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Shaper:
    """An input shaper: a train of positive impulses, a plain immutable value.

    Parameters
    ----------
    times : array_like, shape (n,)
        Impulse times (s); the first is 0 and they strictly increase.
    amplitudes : array_like, shape (n,)
        Impulse amplitudes (unitless), positive, summing to 1 (within 1e-9).
    kind : str, optional
        Canonical shaper kind, e.g. ``"zvd"``; default ``"custom"`` for hand-made ones.
    frequency : float, optional
        Design natural frequency (rad/s) of the mode to cancel; default NaN (none).
    damping : float, optional
        Design damping ratio (unitless) of that mode, in [0, 1); default 0.
    options : dict, optional
        Design options actually used, defaults included (e.g. ``{"v_tol": 0.05}``).

    Raises
    ------
    ShaperError
        If the arrays are empty, of different lengths or not finite, if the first time is not
        0, the times do not strictly increase, or the amplitudes do not sum to 1.

    Notes
    -----
    The arrays are copied and made read-only. Two shapers are equal when all fields are.
    Positivity of the amplitudes is not checked here (designed kinds guarantee it).
    """

    times: np.ndarray
    amplitudes: np.ndarray
    kind: str = "custom"
    frequency: float = float("nan")
    damping: float = 0.0
    options: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        t = np.array(self.times, dtype=float).reshape(-1)
        a = np.array(self.amplitudes, dtype=float).reshape(-1)
        if t.size == 0 or t.size != a.size:
            raise ShaperError(
                f"times/amplitudes: need equal, non-zero lengths, got {t.size} and {a.size}"
            )
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(a))):
            raise ShaperError("times/amplitudes: must be finite numbers")
        if t[0] != 0.0:
            raise ShaperError(f"times[0] = {t[0]!r}: the first impulse must be at 0 s")
        if np.any(np.diff(t) <= 0.0):
            raise ShaperError(f"times = {t.tolist()}: must strictly increase")
        if abs(a.sum() - 1.0) > 1e-9:
            raise ShaperError(f"amplitudes = {a.tolist()}: must sum to 1, sum is {a.sum()!r}")
        t.setflags(write=False)
        a.setflags(write=False)
        object.__setattr__(self, "times", t)
        object.__setattr__(self, "amplitudes", a)
        object.__setattr__(self, "frequency", float(self.frequency))
        object.__setattr__(self, "damping", float(self.damping))
        object.__setattr__(self, "options", dict(self.options))

    @property
    def duration(self) -> float:
        """Time from the first to the last impulse (s): the delay the shaper adds."""
        return float(self.times[-1])

    @property
    def n_impulses(self) -> int:
        """Number of impulses."""
        return int(self.times.size)

    @property
    def damped_frequency(self) -> float:
        """Damped natural frequency of the design mode, ``omega sqrt(1 - zeta^2)`` (rad/s)."""
        return self.frequency * math.sqrt(1.0 - self.damping**2)

    @property
    def period(self) -> float:
        """Damped period of the design mode, ``T_d = 2 pi / omega_d`` (s)."""
        return 2.0 * math.pi / self.damped_frequency

    @property
    def duration_periods(self) -> float:
        """Duration in damped periods of the design mode (unitless; ZVD: 1)."""
        return self.duration / self.period

    def to_dict(self) -> dict[str, Any]:
        """Plain-Python form (JSON-ready).

        Returns
        -------
        dict
            Keys ``kind``, ``frequency`` (rad/s), ``damping``, ``options``, ``times`` (s,
            list) and ``amplitudes`` (list).
        """
        return {
            "kind": self.kind,
            "frequency": self.frequency,
            "damping": self.damping,
            "options": dict(self.options),
            "times": self.times.tolist(),
            "amplitudes": self.amplitudes.tolist(),
        }

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Shaper):
            return NotImplemented
        return (
            self.kind == other.kind
            and _same_float(self.frequency, other.frequency)
            and self.damping == other.damping
            and self.options == other.options
            and np.array_equal(self.times, other.times)
            and np.array_equal(self.amplitudes, other.amplitudes)
        )

    def __hash__(self) -> int:
        return hash((self.kind, self.frequency, self.damping,
                     tuple(sorted(self.options.items())),
                     self.times.tobytes(), self.amplitudes.tobytes()))


def _same_float(a: float, b: float) -> bool:
    return a == b or (math.isnan(a) and math.isnan(b))


# --------------------------------------------------------------------------------------------
# A shaper kind: its options and damping range
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class OptionSpec:
    """A design option of a shaper kind: a default and the allowed range.

    Parameters
    ----------
    default : float
        Value used when the option is not given (the option's unit, see ``description``).
    low : float
        Lower end of the allowed range (same unit).
    high : float
        Upper end of the allowed range, included (same unit).
    low_open : bool, optional
        Whether ``low`` itself is excluded; default True, giving ``(low, high]``.
    description : str, optional
        One line for listings, with the unit.
    """

    default: float
    low: float
    high: float
    low_open: bool = True
    description: str = ""

    def check(self, kind: str, name: str, value: Any) -> float:
        """Validate a value of this option.

        Parameters
        ----------
        kind : str
            Shaper kind (for the message).
        name : str
            Option name (for the message).
        value : Any
            The value given (a real number, in the option's unit).

        Returns
        -------
        float
            The value as a float.

        Raises
        ------
        ShaperError
            If it is not a finite number within the allowed range.
        """
        try:
            return validation.in_range(name, value, self.low, self.high,
                                       low_open=self.low_open, error=ShaperError)
        except ShaperError as exc:
            raise ShaperError(f"{exc} for shaper '{kind}'") from None


@dataclass(frozen=True)
class ShaperKind:
    """A shaper kind: its design function, options and damping range (see the module notes).

    Parameters
    ----------
    name : str
        Canonical name (lower case).
    make : callable
        ``make(zeta, **options) -> (times, amplitudes)`` for a design natural frequency of
        1 rad/s: ``zeta`` the damping ratio (unitless), times in units of ``1 / omega_n``
        (i.e. seconds times rad/s), amplitudes positive, summing to 1.
    zeta_max : float
        Designs are valid for damping ratios in ``[0, zeta_max)`` (unitless, any options).
    options : mapping of str to OptionSpec, optional
        Accepted design options; default none.
    aliases : tuple of str, optional
        Other accepted names (lower case); default none.
    description : str, optional
        One line for listings.
    zeta_limit : callable, optional
        ``zeta_limit(options) -> float``: a tighter damping limit (unitless) that depends on
        the options (the numerical EI family: on ``v_tol``); default none.
    """

    name: str
    make: Callable[..., tuple[np.ndarray, np.ndarray]]
    zeta_max: float
    options: Mapping[str, OptionSpec] = field(default_factory=dict)
    aliases: tuple[str, ...] = ()
    description: str = ""
    zeta_limit: Callable[[Mapping[str, float]], float] | None = None

    def damping_limit(self, options: Mapping[str, float] | None = None) -> float:
        """Exclusive upper limit of the design damping ratio.

        Parameters
        ----------
        options : mapping, optional
            Design options (defaults filled in for those missing).

        Returns
        -------
        float
            Designs are valid for damping ratios in ``[0, limit)`` (unitless).
        """
        opts = {k: o.default for k, o in self.options.items()} | dict(options or {})
        if self.zeta_limit is None:
            return self.zeta_max
        return min(self.zeta_max, self.zeta_limit(opts))


# --------------------------------------------------------------------------------------------
# Residual vibration
# --------------------------------------------------------------------------------------------


def _damping_ratio(value: Any) -> float:
    return validation.in_range("damping", value, 0.0, 1.0, high_open=True, error=ShaperError)


def _vibration_normalised(amplitudes: np.ndarray, times: np.ndarray, w: np.ndarray,
                          zeta: float) -> np.ndarray:
    """V for frequencies ``w`` (rad/s, any shape), times (s), damping ratio ``zeta``.

    Written as ``|sum A_i exp(w (zeta + i sqrt(1 - zeta^2)) (t_i - t_N))| / sum A_i``, which
    is eq. 30 up to a unit phase factor and never overflows (``t_i - t_N <= 0``).
    """
    lam = complex(zeta, math.sqrt(1.0 - zeta * zeta))
    tau = times - times[-1]
    z = np.exp(np.multiply.outer(w, lam * tau)) @ amplitudes
    return np.abs(z) / amplitudes.sum()


def residual_vibration(shaper: Shaper, frequency: float | np.ndarray,
                       damping: float = 0.0) -> float | np.ndarray:
    """Residual vibration of a mode excited through a shaper (paper eqs. 30, 31).

    Parameters
    ----------
    shaper : Shaper
        The impulse train (times in s).
    frequency : float or array_like
        Natural frequency (rad/s, >= 0) of the mode the shaper acts on; any shape.
    damping : float, optional
        Damping ratio (unitless) of that mode, in [0, 1). Default 0.

    Returns
    -------
    float or ndarray
        ``V`` (unitless): amplitude of the vibration left after the last impulse, as a
        fraction of the amplitude a single unit impulse would leave (1 means no reduction).
        Same shape as ``frequency`` (a float for a scalar).

    Raises
    ------
    ShaperError
        For a damping ratio outside [0, 1) or a frequency that is negative or not finite.
    """
    zeta = _damping_ratio(damping)
    w = np.asarray(frequency, dtype=float)
    if not np.all(np.isfinite(w)) or np.any(w < 0.0):
        raise ShaperError("frequency: must be finite and >= 0 (rad/s)")
    v = _vibration_normalised(shaper.amplitudes, shaper.times, w, zeta)
    return float(v) if v.ndim == 0 else v


def _require_design_frequency(shaper: Shaper) -> None:
    validation.positive("shaper.frequency", shaper.frequency, "rad/s", error=ShaperError)


def sensitivity_curve(shaper: Shaper, ratios: np.ndarray | None = None,
                      damping: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Residual vibration against the ratio of actual to design frequency.

    Parameters
    ----------
    shaper : Shaper
        A shaper with a design frequency (rad/s, > 0).
    ratios : array_like, optional
        Frequency ratios ``omega / omega_design`` (unitless, >= 0). Default: 0 to 2 in steps
        of 0.001.
    damping : float, optional
        Damping ratio (unitless) of the actual mode; default the shaper's design damping.

    Returns
    -------
    ratios : ndarray
        The frequency ratios (unitless).
    V : ndarray
        Residual vibration (unitless, fraction of the unshaped one) at each ratio.

    Raises
    ------
    ShaperError
        If the shaper has no design frequency > 0, or for a bad damping or ratio.
    """
    r = np.linspace(0.0, 2.0, 2001) if ratios is None else np.asarray(ratios, dtype=float)
    zeta = shaper.damping if damping is None else damping
    _require_design_frequency(shaper)
    return r, np.asarray(residual_vibration(shaper, r * shaper.frequency, zeta))


def insensitivity(shaper: Shaper, tol: float = 0.05, damping: float | None = None) -> float:
    """Width of the band of frequency ratio around 1 where the residual vibration is <= tol.

    Parameters
    ----------
    shaper : Shaper
        A shaper with a design frequency (rad/s, > 0).
    tol : float, optional
        Vibration tolerance (unitless fraction, in (0, 1)); default 0.05 (5 %).
    damping : float, optional
        Damping ratio (unitless) of the actual mode; default the shaper's design damping.

    Returns
    -------
    float
        ``(r_high - r_low)`` (unitless), with ``[r_low, r_high]`` the contiguous interval of
        ``omega / omega_design`` containing 1 on which ``V <= tol``: a width normalised by the
        design frequency (ZV 0.064, ZVD 0.287 at 5 %). 0 if ``V(1) > tol``; ``inf`` if the
        band has no upper end (heavy damping, where the last impulse alone is below tol).

    Raises
    ------
    ShaperError
        If the shaper has no design frequency > 0, ``tol`` is not in (0, 1) or the damping
        not in [0, 1).

    Notes
    -----
    The band is followed on a grid of step 0.001 outwards from 1, and each edge is then found
    to 1e-12 with Brent's method. Tangential touches of tol (the humps of EI-family shapers,
    designed to reach it exactly) count as inside.
    """
    _require_design_frequency(shaper)
    tol = validation.in_range("tol", tol, 0.0, 1.0, low_open=True, high_open=True,
                              error=ShaperError)
    zeta = shaper.damping if damping is None else _damping_ratio(damping)
    w0 = shaper.frequency
    amps, times = shaper.amplitudes, shaper.times

    # Edges are crossings of tol (1 + 1e-9): a hump touching tol exactly stays inside, and
    # the sign change brentq needs is guaranteed between the grid points found below.
    level = tol * (1.0 + _TOUCH_SLACK)

    def excess(r: float | np.ndarray) -> np.ndarray:
        return _vibration_normalised(amps, times, np.asarray(r) * w0, zeta) - level

    if excess(1.0) > 0.0:
        return 0.0
    from scipy.optimize import brentq  # here, not at import: scipy.optimize is slow to import

    step = 1e-3
    # Below 1: V(0) = 1 > tol, so an edge always exists in (0, 1).
    grid = np.linspace(1.0, 0.0, 1001)
    e = excess(grid)
    k = int(np.argmax(e > 0.0))
    r_low = brentq(excess, grid[k], grid[k - 1], xtol=1e-13, rtol=1e-13)
    # Above 1: walk until V exceeds tol, or until even the bound sum A_i exp(-zeta w tau_i)
    # is below tol (then V stays below it forever).
    tau = times[-1] - times
    start = 1.0
    r_high = math.inf
    while start < 100.0:
        grid = start + step * np.arange(1001)
        e = excess(grid)
        over = np.flatnonzero(e > 0.0)
        if over.size:
            k = int(over[0])
            r_high = brentq(excess, grid[k - 1], grid[k], xtol=1e-13, rtol=1e-13)
            break
        bound = np.sum(amps * np.exp(-zeta * grid[-1] * w0 * tau)) / amps.sum()
        if bound < tol:
            break
        start = float(grid[-1])
    return float(r_high - r_low)
