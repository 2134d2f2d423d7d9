"""Choosing the swing-damping MBA's two feedback gains: pole placement, then the check on
the linearised closed loop.

At a hover the MBA makes the quadrotor's acceleration what it commands (its model
compensates the cable's pull), so along one horizontal axis, for small swings, with x the
quadrotor's position error and d the load's displacement from below it,

    x_ddot = a,    d_ddot = -w^2 d - a,    a = -Kp x - Kd x_dot + c d_dot + k d,

with ``w^2 = g / r``. Its characteristic polynomial is

    s^4 + (Kd + c) s^3 + (w^2 + Kp + k) s^2 + Kd w^2 s + Kp w^2.

With ``c = k = 0`` it is ``(s^2 + Kd s + Kp)(s^2 + w^2)``: the paper's MBA, whose swing
is undamped. The feedback moves only the s^3 and s^2 coefficients, so two roots' places
can be chosen: put the swing pair at the pendulum's frequency ``w`` with the damping ratio
``zeta`` asked; the last two coefficients then fix the other pair,
``w2^2 = Kp`` and ``zeta2 = (Kd w^2 - 2 zeta w Kp) / (2 w2 w^2)``, and

    c = 2 zeta w + 2 zeta2 w2 - Kd,    k = 4 zeta zeta2 w w2.

:func:`swing_gains` computes these; the tuned preset holds them, for the paper's system,
the MBA's tuned position gains (Kp = Kd = 4) and ``zeta = 0.5``, rounded to two decimals.
The full sampled closed loop (:func:`slungload.analysis.modes.closed_loop_modes`: rotor
and attitude dynamics, the sampling, the cable's nonlinear geometry) is the check: a
test asks that every mode decays and that the swing's damping ratio is at least 0.3.
"""

from __future__ import annotations

import math

from slungload import validation as check
from slungload.params import Params

__all__ = ["swing_gains", "TARGET_DAMPING"]

#: The swing mode's damping ratio the tuned preset is placed at.
TARGET_DAMPING = 0.5


def swing_gains(params: Params | None = None, kp: float = 4.0, kd: float = 4.0,
                zeta: float = TARGET_DAMPING) -> tuple[float, float]:
    """The swing feedback gains that place the swing mode (see the module).

    Parameters
    ----------
    params : Params, optional
        The controller's model (its cable length, m, and g, m/s^2); default
        :meth:`Params.sadr2014`.
    kp : float
        The position loop's proportional gain (1/s^2), > 0.
    kd : float
        The position loop's derivative gain (1/s), > 0.
    zeta : float
        The swing mode's damping ratio (unitless), in (0, 1).

    Returns
    -------
    swing_rate_gain : float
        ``c`` (1/s).
    swing_angle_gain : float
        ``k`` (1/s^2).

    Raises
    ------
    ValueError
        If the position loop cannot give that damping with non-negative gains (the
        other pair would not be damped).
    """
    p = Params.sadr2014() if params is None else params
    kp = check.positive("kp", kp, "1/s^2")
    kd = check.positive("kd", kd, "1/s")
    zeta = check.in_range("zeta", zeta, 0.0, 1.0, low_open=True, high_open=True)
    w = math.sqrt(p.g / p.cable_length)
    w2 = math.sqrt(kp)
    zeta2 = (kd * w * w - 2.0 * zeta * w * kp) / (2.0 * w2 * w * w)
    c = 2.0 * zeta * w + 2.0 * zeta2 * w2 - kd
    k = 4.0 * zeta * zeta2 * w * w2
    if zeta2 <= 0.0 or c < 0.0:
        raise ValueError(f"zeta = {zeta:g}: with Kp = {kp:g} 1/s^2 and Kd = {kd:g} 1/s the "
                         "other pair would not be damped (or c < 0); ask for less damping "
                         "or raise Kd")
    return c, k
