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
full linearised closed loop (:mod:`slungload.analysis.modes`):
:func:`slungload.analysis.swing_design.swing_gains` gives the tuned preset's gains. On
a steady manoeuvre the load hangs at ``n_eq`` and the feedback vanishes, so tracking is
the MBA's.

Everything else (the cable-force model, the attitude loop, the limits) is the MBA's
(:mod:`slungload.control.model_based`, :func:`~slungload.control.model_based.mba_command`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from slungload.control.model_based import (
    MBAGains,
    ModelBasedController,
    cable_motion,
    mba_command,
    position_accel,
)
from slungload.params import I_G, I_R, Params
from slungload.trajectories.base import R_ACC

__all__ = ["SwingDampingGains", "SwingDampingController", "swing_damping_update"]

# Layout of SwingDampingGains.to_array: the MBA's 17 entries, then these.
G_SWING_RATE, G_SWING_ANGLE, G_SWING_REF_RATE = 17, 18, 19
# Memory after the MBA's 6 entries: the previous equilibrium direction, a flag.
C_NEQ_X, C_NEQ_Y, C_NEQ_PRIMED = 6, 7, 8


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
    cstate : ndarray, shape (9,)
        The MBA's memory, then the previous equilibrium cable direction (x, y) and a flag.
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
    sx, sy, sz = ref[R_ACC], ref[R_ACC + 1], ref[R_ACC + 2] + g
    s = math.sqrt(sx * sx + sy * sy + sz * sz)
    ex, ey = sx / s, sy / s
    rate_x = 0.0
    rate_y = 0.0
    if cstate[C_NEQ_PRIMED] > 0.5 and dt > 0.0:
        lim = gains[G_SWING_REF_RATE]
        rate_x = min(max((ex - cstate[C_NEQ_X]) / dt, -lim), lim)
        rate_y = min(max((ey - cstate[C_NEQ_Y]) / dt, -lim), lim)
    cstate[C_NEQ_X] = ex
    cstate[C_NEQ_Y] = ey
    cstate[C_NEQ_PRIMED] = 1.0
    # the load's position relative to the quadrotor is -r n: feed back its deviation
    c, k = gains[G_SWING_RATE], gains[G_SWING_ANGLE]
    acx += -r * (c * (ndx - rate_x) + k * (nx - ex))
    acy += -r * (c * (ndy - rate_y) + k * (ny - ey))
    mba_command(y, ref, gains, cstate, pm, dt, acx, acy, acz, nx, ny, nz, ndx, ndy, ndz, U)


@dataclass
class SwingDampingGains(MBAGains):
    """Gains of the swing-damping MBA: the MBA's, and the swing feedback's.

    Parameters
    ----------
    kp_pos, kd_pos, kp_att, kd_att, max_tilt_deg, setpoint_rate_limit, setpoint_accel_limit
        As :class:`~slungload.control.model_based.MBAGains` (its tuned values).
    swing_rate_gain : float
        ``c`` (1/s): acceleration commanded per m/s of the load's velocity relative to
        the quadrotor, beyond the equilibrium's; >= 0.
    swing_angle_gain : float
        ``k`` (1/s^2): acceleration commanded per m of the load's displacement from its
        equilibrium under the quadrotor; >= 0.
    swing_ref_rate_limit : float
        Bound (1/s) on the rate of the equilibrium cable direction, differenced over the
        control period; >= 0 (0 leaves the equilibrium's rate out).
    """

    # placed by slungload.analysis.swing_design.swing_gains (zeta = 0.5), 2 decimals
    swing_rate_gain: float = 1.85
    swing_angle_gain: float = 8.53
    swing_ref_rate_limit: float = 2.0

    PRESETS = {"tuned": {}}

    def to_array(self, params: Params) -> np.ndarray:
        """The array :func:`swing_damping_update` reads.

        Parameters
        ----------
        params : Params
            The controller's model of the plant (for the thrust limits).

        Returns
        -------
        ndarray, shape (20,)
            :meth:`MBAGains.to_array`, then ``swing_rate_gain`` (1/s),
            ``swing_angle_gain`` (1/s^2) and ``swing_ref_rate_limit`` (1/s).
        """
        return np.concatenate([super().to_array(params), [
            self.swing_rate_gain, self.swing_angle_gain, self.swing_ref_rate_limit]])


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
    state_size = 9  # the MBA's 6, the previous equilibrium direction (x, y), a flag
    step = staticmethod(swing_damping_update)

    @classmethod
    def memory(cls, gains: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
        """The MBA's memory; the equilibrium direction's is fixed by the reference.

        At a hover the reference's acceleration is 0, so the previous equilibrium
        direction is (0, 0) whatever the state: it is held there (primed) and left out
        of the linearisation.

        Parameters
        ----------
        gains : ndarray
            The gains array (:meth:`SwingDampingGains.to_array`).

        Returns
        -------
        c0 : ndarray, shape (9,)
            The memory at hover.
        index : ndarray of int64
            The entries the linearisation carries.
        names : tuple of str
            Their names.
        """
        c0, index, names = super().memory(gains)  # sized by state_size
        c0[C_NEQ_PRIMED] = 1.0
        return c0, index, names
