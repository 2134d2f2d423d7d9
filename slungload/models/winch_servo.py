"""The winch: a commanded cable length, and the servo that pulls the cable to follow it.

A :class:`Winch` is part of the plant: the drum at the quadrotor that pays the cable out
and hauls it in (r, the ninth coordinate of :mod:`slungload.models.winch`). It is given
either

- a **reference** ``[[t0, r0], [t1, r1], ...]`` (s, m; times increasing): the length
  rests at ``r0`` until ``t0``, moves from each point to the next along the quintic
  smoothstep ``r_i + (r_{i+1} - r_i) (10 s^3 - 15 s^4 + 6 s^5)`` (zero rate and
  acceleration at every point: continuous up to the acceleration), and rests at the last
  length after the last time; or
- a **force** ``[[t0, T0], [t1, T1], ...]`` (s, N): the cable's tension directly,
  linear between points and held outside them (a direct cable-force input).

The servo runs at the control rate, as the flight controller does, and holds its pull
``T_w`` over the period (a zero-order hold). From the length error it asks for a rate,
then for the cable acceleration that reaches it:

``r_d,cmd = clip(r_d,ref + k_r (r_ref - r), -max_rate, max_rate)``,
``r_dd,cmd = r_dd,ref + k_v (r_d,cmd - r_d)`` (the feed-forward ``r_dd,ref`` dropped
while the rate is clipped),

and pulls with the tension that gives that acceleration at the period's start. Along the
cable ``r_dd = A - T_w / mu`` (``mu = m m_L / (m + m_L)``, ``A`` the cable's acceleration
with no pull: gravity, thrust, drag and the swing's centripetal term), so

``T_w = clip(mu (A - r_dd,cmd), 0, max_force)``.

It is an ideal force servo: it knows the masses and evaluates ``A`` from the
Newton-Euler 9-DOF model at the measured state (an internal model, whichever plant model
flies). A cable pulls and never pushes: where the command would need a push the servo
pulls nothing, and the line pays out at whatever rate the bodies' free flight takes it
(the cable stays straight: a slack line beside a winch is not modelled). ``max_rate``
limits the rate the servo asks for, not the line's: with the pull at its limit, or at
zero, the line runs at whatever rate the load takes it. A ``max_force`` below the load's
weight cannot hold it (the line runs out); a force input above ``max_force`` is clipped
to it. The loop is discrete: ``k_r dt`` and ``k_v dt`` must be below 1 (checked by
:func:`slungload.simulate`). Defaults:
``k_r = 4 /s``, ``k_v = 20 /s`` (a rate loop five times faster than the length loop,
well inside a 100 Hz control rate), ``max_rate = 1 m/s``, ``max_force = 20 N`` (about
seven times the paper's load's weight).
"""

from __future__ import annotations

import math

import numpy as np

from slungload import validation as check
from slungload._jit import njit
from slungload.models.state import R_DOT, R
from slungload.models.winch import I_WINCH_FORCE, ne_winch_derivative
from slungload.params import I_M, I_ML, RANGES

__all__ = ["Winch", "winch_force", "smoothstep_profile", "W_MODE", "W_NONE", "W_LENGTH",
           "W_FORCE", "NO_WINCH", "MIN_LENGTH", "MAX_LENGTH", "MIN_INTERVAL"]

#: The servo's settings array: mode, k_r (1/s), k_v (1/s), max_rate (m/s), max_force (N).
W_MODE, _W_KR, _W_KV, _W_RATE, _W_FORCE = range(5)
#: Modes: no winch (the 8-DOF models), a length reference, a force input.
W_NONE, W_LENGTH, W_FORCE = -1.0, 0.0, 1.0
#: The settings of a run with no winch, and the reference row it is given.
NO_WINCH = np.array([W_NONE, 0.0, 0.0, 0.0, 0.0])
#: The shortest cable a reference may ask for, and below which a flight stops (m).
MIN_LENGTH = 0.05
#: The longest (m), as for a cable of fixed length (:data:`slungload.params.RANGES`).
MAX_LENGTH = RANGES["cable_length"][1]
#: The least time between two points of a reference or a force (s).
MIN_INTERVAL = 1e-6


def smoothstep_profile(points: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The length, rate and acceleration of a reference through points (see the module).

    Parameters
    ----------
    points : ndarray, shape (K, 2)
        ``[t_i, r_i]`` (s, m), times strictly increasing.
    t : ndarray, shape (N,)
        Times (s).

    Returns
    -------
    ndarray, shape (N, 3)
        ``r`` (m), ``r_dot`` (m/s), ``r_ddot`` (m/s^2).
    """
    t = np.asarray(t, dtype=float)
    out = np.zeros((t.size, 3))
    out[:, 0] = points[0, 1]
    for (t0, r0), (t1, r1) in zip(points[:-1], points[1:], strict=True):
        on = (t >= t0) & (t < t1)
        T = t1 - t0
        s = (t[on] - t0) / T
        dr = r1 - r0
        out[on, 0] = r0 + dr * s ** 3 * (10.0 - 15.0 * s + 6.0 * s * s)
        out[on, 1] = dr / T * 30.0 * s * s * (1.0 - s) ** 2
        out[on, 2] = dr / T ** 2 * 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s)
    out[t >= points[-1, 0], 0] = points[-1, 1]
    return out


class Winch:
    """A winch on the cable: a length reference tracked by its servo, or a force input.

    Parameters
    ----------
    reference : array_like, shape (K, 2), optional
        ``[[t0, r0], [t1, r1], ...]``: times (s, >= 0, strictly increasing) and cable
        lengths (m, >= :data:`MIN_LENGTH`); smooth between points (see the module). One
        point holds that length.
    force : array_like, shape (K, 2), optional
        ``[[t0, T0], ...]``: times (s, increasing) and the cable's tension (N, >= 0),
        linear between points; instead of ``reference``.
    max_rate : float
        The drum's fastest pay-out or haul-in (m/s), > 0; default 1.
    max_force : float
        The largest pull (N), > 0; default 20.
    position_gain : float
        ``k_r`` (1/s), > 0; default 4.
    rate_gain : float
        ``k_v`` (1/s), > 0; default 20.
    initial_length : float, optional
        With ``force``, the cable's length at t = 0 (m); default the plant's.
    """

    def __init__(self, reference: object = None, *, force: object = None,
                 max_rate: float = 1.0, max_force: float = 20.0, position_gain: float = 4.0,
                 rate_gain: float = 20.0, initial_length: float | None = None) -> None:
        if (reference is None) == (force is None):
            raise ValueError("winch: give a length reference or a force, one of the two "
                             "(reference = [[t0, r0], ...] in s and m, or force = [[t0, T0], "
                             "...] in s and N)")
        name = "reference" if force is None else "force"
        unit = "m" if force is None else "N"
        pts = check.array(f"winch {name}", reference if force is None else force,
                          (None, 2), f"[[t0, {'r0' if force is None else 'T0'}], ...] "
                          f"pairs of numbers (s, {unit})")
        if np.any(pts[:, 0] < 0.0) or np.any(np.diff(pts[:, 0]) < MIN_INTERVAL):
            raise ValueError(f"winch {name}: times {check.show(pts[:, 0].tolist())} must be "
                             f">= 0 and strictly increasing, at least {MIN_INTERVAL:g} s "
                             "apart (s)")
        if force is None and np.any((pts[:, 1] < MIN_LENGTH) | (pts[:, 1] > MAX_LENGTH)):
            raise ValueError(f"winch reference: lengths {check.show(pts[:, 1].tolist())} "
                             f"must be in [{MIN_LENGTH}, {MAX_LENGTH:g}] m")
        if force is not None and np.any(pts[:, 1] < 0.0):
            raise ValueError(f"winch force: tensions {check.show(pts[:, 1].tolist())} must "
                             "be >= 0 N (a cable cannot push)")
        self.points = pts
        self.mode = "length" if force is None else "force"
        self.max_rate = check.positive("winch max_rate", max_rate, "m/s")
        self.max_force = check.positive("winch max_force", max_force, "N")
        self.position_gain = check.positive("winch position_gain", position_gain, "1/s")
        self.rate_gain = check.positive("winch rate_gain", rate_gain, "1/s")
        if initial_length is not None:
            if force is None:
                raise ValueError("winch initial_length: only with a force input (a "
                                 "reference starts at its first length)")
            initial_length = check.in_range("winch initial_length", initial_length,
                                            MIN_LENGTH, MAX_LENGTH, "m")
        self._initial = initial_length

    def __repr__(self) -> str:
        kind = "reference" if self.mode == "length" else "force"
        return (f"Winch({kind}={self.points.tolist()!r}, max_rate={self.max_rate!r}, "
                f"max_force={self.max_force!r})")

    def to_dict(self) -> dict:
        """The winch's settings, as a scenario's ``[winch]`` table gives them.

        Returns
        -------
        dict
            ``reference`` ([t, r] pairs, s and m) or ``force`` ([t, T] pairs, s and N),
            ``max_rate`` (m/s), ``max_force`` (N), ``position_gain``, ``rate_gain`` (1/s)
            and, for a force input, ``initial_length`` (m, None for the plant's).
        """
        out: dict = {"reference" if self.mode == "length" else "force": self.points.tolist(),
                     "max_rate": self.max_rate, "max_force": self.max_force,
                     "position_gain": self.position_gain, "rate_gain": self.rate_gain}
        if self.mode != "length":
            out["initial_length"] = self._initial
        return out

    def initial_length(self, default: float) -> float:
        """The cable's length at t = 0 (m).

        Parameters
        ----------
        default : float
            The plant's cable length (m), for a force input given no initial length.

        Returns
        -------
        float
            The reference's first length, or the force input's initial length.
        """
        if self.mode == "length":
            return float(self.points[0, 1])
        return float(default if self._initial is None else self._initial)

    def check_period(self, dt: float) -> None:
        """Check that the servo's discrete loop is stable at the control period dt.

        Parameters
        ----------
        dt : float
            Control period (s).

        Raises
        ------
        ValueError
            If ``position_gain * dt`` or ``rate_gain * dt`` is 1 or more.
        """
        for name, k in (("position_gain", self.position_gain), ("rate_gain", self.rate_gain)):
            if not k * dt < 1.0:
                raise ValueError(f"winch {name} = {k:g} /s: with the control period dt = "
                                 f"{dt:g} s it must be below 1 / dt = {1.0 / dt:g} /s (the "
                                 "servo's loop is discrete)")

    def settings(self) -> np.ndarray:
        """The servo's settings, as the compiled :func:`winch_force` reads them.

        Returns
        -------
        ndarray, shape (5,)
            Mode, ``k_r`` (1/s), ``k_v`` (1/s), ``max_rate`` (m/s), ``max_force`` (N).
        """
        return np.array([W_LENGTH if self.mode == "length" else W_FORCE, self.position_gain,
                         self.rate_gain, self.max_rate, self.max_force])

    def sample(self, t: np.ndarray) -> np.ndarray:
        """The reference rows on the control grid.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Control instants (s).

        Returns
        -------
        ndarray, shape (N, 3)
            ``r, r_dot, r_ddot`` (m, m/s, m/s^2) of a reference, or the tension (N) and two
            zeros of a force input.
        """
        t = np.asarray(t, dtype=float)
        if self.mode == "length":
            return smoothstep_profile(self.points, t)
        out = np.zeros((t.size, 3))
        out[:, 0] = np.interp(t, self.points[:, 0], self.points[:, 1])
        return out


@njit(cache=True, error_model="numpy")
def winch_force(t: float, y: np.ndarray, u: tuple, d: tuple, p: np.ndarray,
                row: np.ndarray, w: np.ndarray, dy: np.ndarray) -> float:
    """The servo's pull for this control period (see the module).

    Parameters
    ----------
    t : float
        Time (s).
    y : ndarray, shape (18,)
        The state of a winch model.
    u : tuple of 4 float
        The delivered command (N, N m).
    d : tuple of N_D float
        External-input row.
    p : ndarray
        A winch model's parameter array; its pull slot is left at zero.
    row : ndarray, shape (3,)
        The reference row (:meth:`Winch.sample`).
    w : ndarray, shape (5,)
        The settings (:meth:`Winch.settings`).
    dy : ndarray, shape (18,)
        Scratch.

    Returns
    -------
    float
        ``T_w`` (N), in ``[0, max_force]``.
    """
    if w[W_MODE] == W_FORCE:
        return min(max(row[0], 0.0), w[_W_FORCE])
    p[I_WINCH_FORCE] = 0.0
    ne_winch_derivative(t, y, u, d, p, dy)
    rate = row[1] + w[_W_KR] * (row[0] - y[R])
    ff = row[2]
    if abs(rate) > w[_W_RATE]:
        rate = math.copysign(w[_W_RATE], rate)
        ff = 0.0
    rdd = ff + w[_W_KV] * (rate - y[R_DOT])
    mu = p[I_M] * p[I_ML] / (p[I_M] + p[I_ML])
    return min(max(mu * (dy[R_DOT] - rdd), 0.0), w[_W_FORCE])
