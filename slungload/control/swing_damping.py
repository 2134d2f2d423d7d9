"""The swing-damping MBA, ``swing_damping``: the paper's model-based controller with the
load's swing fed back into its position loop (beyond the paper).

The paper's MBA compensates the cable's pull through its model, so its position error
obeys ``e_ddot + Kd e_dot + Kp e = 0`` whatever the load does: the swing is neither excited
nor damped by the position loop, and it stays undamped (identified damping ratio about
0). Here the commanded acceleration gets a term from the load's motion relative to the
quadrotor, ``d = -r n`` (n the cable direction, from the load up to the quadrotor):

    a_c = a_c,MBA + c (d_dot - d_dot_eq) + k (d - d_eq),   horizontal components only,

with ``d_eq = -r n_eq``, ``n_eq = (a_d + g e3) / |a_d + g e3|`` the direction the cable
takes when the load is carried at the reference's acceleration ``a_d``, and ``d_dot_eq``
its rate, differenced over the control period and bounded by ``swing_ref_rate_limit``
(the paper's paths have steps in acceleration, whose difference would be an impulse).

Why it damps: a pendulum of length r hung from a point accelerating at ``a`` obeys, for
small angles, ``d_ddot = -(g / r) d - a``; with ``a = c d_dot + k d`` it becomes
``d_ddot + c d_dot + (g / r + k) d = 0``, a damped oscillator of damping ratio
``c / (2 sqrt(g / r + k))``. The position loop pulls the other way, so the gains are
placed on the pendulum coupled to the position loop (both gains are needed: the rate
alone barely damps it, as the position loop pulls the quadrotor back), and checked on the
full linearised closed loop (:mod:`slungload.analysis.modes`). By default the gains are
placed for the controller's own model and position gains (:func:`swing_gains`), so a
different cable or position loop keeps the swing's damping. On a steady manoeuvre the
load hangs at ``n_eq`` and the feedback vanishes, so tracking is the MBA's; but a steady
force the controller does not know (a steady wind on the load's drag) holds the load off
``n_eq``, and the angle term then holds the quadrotor off its reference, by about
``k d / Kp`` (a load pushed 0.18 m downwind by a 7.7 m/s wind gives about 0.4 m).

The MBA trusts its model for the thrust: with a load lighter or heavier than it believes,
it hovers off its height by the thrust error over ``(m + m_L) Kp`` (a load 20 % lighter
than the paper's: about 0.16 m). An integral of the height error (``ki_z``, on by default)
trims that away; the vertical loop does not enter the swing's placement, which is
horizontal.

Everything else (the cable-force model, the attitude loop, the limits) is the MBA's
(:mod:`slungload.control.model_based`, :func:`~slungload.control.model_based.mba_command`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from slungload import validation as check
from slungload._jit import njit
from slungload.control.gains import GainError
from slungload.control.model_based import (
    MBAGains,
    ModelBasedController,
    cable_motion,
    carried_direction,
    clamp,
    integrate_bounded,
    mba_command,
    position_accel,
)
from slungload.models.state import Z
from slungload.params import I_G, I_R, Params
from slungload.trajectories.base import R_POS

__all__ = ["SwingDampingGains", "SwingDampingController", "swing_damping_update",
           "swing_gains", "TARGET_DAMPING"]

#: The swing mode's damping ratio the gains are placed at by default.
TARGET_DAMPING = 0.5

# Layout of SwingDampingGains.to_array: the MBA's 17 entries, then these.
G_SWING_RATE, G_SWING_ANGLE, G_SWING_REF_RATE, G_KI_Z, G_I_LIMIT_Z = 17, 18, 19, 20, 21
# Memory after the MBA's 6 entries: the previous equilibrium direction, a flag, the
# height error's integral.
C_NEQ_X, C_NEQ_Y, C_NEQ_PRIMED, C_INT_Z = 6, 7, 8, 9


@njit(cache=True, error_model="numpy", inline="always")
def swing_damping_update(t: float, y: np.ndarray, ref: np.ndarray, gains: np.ndarray,
                         cstate: np.ndarray, pm: np.ndarray, dt: float,
                         U: np.ndarray) -> None:
    """One step of the swing-damping MBA (compiled).

    Parameters
    ----------
    t : float
        Time (s).
    y : ndarray, shape (16,)
        Measured state.
    ref : ndarray, shape (12,)
        Packed reference sample.
    gains : ndarray
        Layout of :meth:`SwingDampingGains.to_array`.
    cstate : ndarray, shape (10,)
        The MBA's memory, then the previous equilibrium cable direction (x, y), a flag,
        and the integral of the height error (m s).
    pm : ndarray
        The controller's model parameters (``Params.to_array()``).
    dt : float
        Control period (s).
    U : ndarray, shape (4,)
        Output command: thrust (N) and body torques (N m).
    """
    r, g = pm[I_R], pm[I_G]
    acx, acy, acz = position_accel(y, ref, gains)
    nx, ny, nz, ndx, ndy, ndz = cable_motion(y)
    # the cable direction that carries the load at the reference's acceleration
    ex, ey, _, _ = carried_direction(ref, g)
    rate_x = 0.0
    rate_y = 0.0
    if cstate[C_NEQ_PRIMED] > 0.5 and dt > 0.0:
        lim = gains[G_SWING_REF_RATE]
        rate_x = clamp((ex - cstate[C_NEQ_X]) / dt, lim)
        rate_y = clamp((ey - cstate[C_NEQ_Y]) / dt, lim)
    cstate[C_NEQ_X] = ex
    cstate[C_NEQ_Y] = ey
    cstate[C_NEQ_PRIMED] = 1.0
    # the load's position relative to the quadrotor is -r n: feed back its deviation
    c, k = gains[G_SWING_RATE], gains[G_SWING_ANGLE]
    acx += -r * (c * (ndx - rate_x) + k * (nx - ex))
    acy += -r * (c * (ndy - rate_y) + k * (ny - ey))
    # the height error's integral trims a thrust the model gets wrong (a load's mass)
    ki = gains[G_KI_Z]
    if ki > 0.0:
        acz += ki * integrate_bounded(cstate, C_INT_Z, ref[R_POS + 2] - y[Z], ki,
                                      gains[G_I_LIMIT_Z], dt)
    mba_command(y, ref, gains, cstate, pm, dt, acx, acy, acz, nx, ny, nz, ndx, ndy, ndz, U)


def swing_gains(params: Params | None = None, kp: float = 4.0, kd: float = 4.0,
                zeta: float = TARGET_DAMPING) -> tuple[float, float]:
    """The swing feedback gains that place the swing mode: pole placement at a hover.

    At a hover the MBA makes the quadrotor's acceleration what it commands (its model
    compensates the cable's pull), so along one horizontal axis, for small swings, with x
    the quadrotor's position error and d the load's displacement from below it,

        x_ddot = a,    d_ddot = -w^2 d - a,    a = -Kp x - Kd x_dot + c d_dot + k d,

    with ``w^2 = g / r``. Its characteristic polynomial is

        s^4 + (Kd + c) s^3 + (w^2 + Kp + k) s^2 + Kd w^2 s + Kp w^2.

    With ``c = k = 0`` it is ``(s^2 + Kd s + Kp)(s^2 + w^2)``: the paper's MBA, whose swing
    is undamped. The feedback moves only the s^3 and s^2 coefficients, so two roots' places
    can be chosen: put the swing pair at the pendulum's frequency ``w`` with the damping
    ratio ``zeta`` asked; the last two coefficients then fix the other pair,
    ``w2^2 = Kp`` and ``zeta2 = (Kd w^2 - 2 zeta w Kp) / (2 w2 w^2)``, and

        c = 2 zeta w + 2 zeta2 w2 - Kd,    k = 4 zeta zeta2 w w2.

    :class:`SwingDampingGains` places them so by default, for the controller's own model
    and its x position gains (for the paper's system and Kp = Kd = 4: c = 1.854 1/s,
    k = 8.526 1/s^2). The full sampled closed loop
    (:func:`slungload.analysis.modes.closed_loop_modes`: rotor and attitude dynamics, the
    sampling, the cable's nonlinear geometry) is the check: a test asks that every mode
    decays and that the swing sits near sqrt(g / r) with a damping ratio near ``zeta``.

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


@dataclass
class SwingDampingGains(MBAGains):
    """Gains of the swing-damping MBA: the MBA's, and the swing feedback's.

    Parameters
    ----------
    kp_pos, kd_pos, kp_att, kd_att, max_tilt_deg, setpoint_rate_limit, setpoint_accel_limit
        As :class:`~slungload.control.model_based.MBAGains` (its tuned values).
    swing_rate_gain : float or None
        ``c`` (1/s): acceleration commanded per m/s of the load's velocity relative to
        the quadrotor, beyond the equilibrium's; >= 0. None (default): placed by
        :func:`swing_gains` for the controller's model and the x position gains.
    swing_angle_gain : float or None
        ``k`` (1/s^2): acceleration commanded per m of the load's displacement from its
        equilibrium under the quadrotor; >= 0. None (default): placed, as ``c``.
    swing_ref_rate_limit : float
        Bound (1/s) on the rate of the equilibrium cable direction, differenced over the
        control period; >= 0 (0 leaves the equilibrium's rate out).
    swing_damping_ratio : float
        The damping ratio (unitless, in (0, 1)) the placed gains give the swing.
    ki_z : float
        Integral gain on the height error (1/s^3), >= 0; 0 switches it off. With the
        MBA's vertical loop ``e_ddot + Kd e_dot + Kp e = 0`` it gives
        ``s^3 + Kd s^2 + Kp s + ki_z``, stable for ``ki_z < Kp Kd``.
    i_limit_z : float
        Bound on the integral's contribution (m/s^2), anti-windup.
    """

    swing_rate_gain: float | None = None
    swing_angle_gain: float | None = None
    swing_ref_rate_limit: float = 2.0
    swing_damping_ratio: float = TARGET_DAMPING
    ki_z: float = 4.0
    i_limit_z: float = 3.0

    PRESETS = {"tuned": {}}

    def __post_init__(self) -> None:
        super().__post_init__()  # None, the default, stays None: placed in to_array
        check.in_range("swing_damping_ratio", self.swing_damping_ratio, 0.0, 1.0,
                       low_open=True, high_open=True, error=GainError)

    def placed(self, params: Params) -> tuple[float, float]:
        """The swing gains flown: as given, or placed (:func:`swing_gains`).

        Parameters
        ----------
        params : Params
            The controller's model of the plant.

        Returns
        -------
        tuple of 2 floats
            ``c`` (1/s) and ``k`` (1/s^2).
        """
        if self.swing_rate_gain is not None and self.swing_angle_gain is not None:
            return self.swing_rate_gain, self.swing_angle_gain
        try:
            c, k = swing_gains(params, self.kp_pos[0], self.kd_pos[0],
                               self.swing_damping_ratio)
        except ValueError as exc:
            raise GainError(f"swing gains: cannot be placed ({exc}); give swing_rate_gain "
                            "and swing_angle_gain") from None
        return (c if self.swing_rate_gain is None else self.swing_rate_gain,
                k if self.swing_angle_gain is None else self.swing_angle_gain)

    def to_array(self, params: Params) -> np.ndarray:
        """The array :func:`swing_damping_update` reads.

        Parameters
        ----------
        params : Params
            The controller's model of the plant (for the thrust limits).

        Returns
        -------
        ndarray, shape (22,)
            :meth:`MBAGains.to_array`, then the swing gains :meth:`placed` gives (1/s,
            1/s^2), ``swing_ref_rate_limit`` (1/s), ``ki_z`` (1/s^3) and ``i_limit_z``
            (m/s^2).
        """
        return np.concatenate([super().to_array(params), [
            *self.placed(params), self.swing_ref_rate_limit, self.ki_z, self.i_limit_z]])


class SwingDampingController(ModelBasedController):
    """The paper's MBA with the load's swing fed back into its position loop.

    Parameters
    ----------
    params : Params
        The controller's model of the plant.
    gains : SwingDampingGains or str, optional
        Gains, or the preset ``"tuned"`` (default).
    dt : float
        Control period (s); :func:`slungload.simulate` sets it.
    """

    name = "swing_damping"
    gains_class = SwingDampingGains
    state_size = 10  # the MBA's 6, the previous equilibrium direction (x, y), a flag, int z
    step = staticmethod(swing_damping_update)

    @classmethod
    def memory(cls, gains: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
        """The MBA's memory and the height integral; the equilibrium direction is held.

        At a hover the reference's acceleration is 0, so the previous equilibrium
        direction is (0, 0) whatever the state: it is held there (primed) and left out
        of the linearisation. The height integral (fixed point 0) is carried when its
        gain is not zero.

        Parameters
        ----------
        gains : ndarray
            The gains array (:meth:`SwingDampingGains.to_array`).

        Returns
        -------
        c0 : ndarray, shape (10,)
            The memory at hover.
        index : ndarray of int64
            The entries the linearisation carries.
        names : tuple of str
            Their names.
        """
        c0, index, names = super().memory(gains)  # sized by state_size
        c0[C_NEQ_PRIMED] = 1.0
        if gains[G_KI_Z] > 0.0:
            index = np.append(index, C_INT_Z)
            names = (*names, "int_z")
        return c0, index, names
