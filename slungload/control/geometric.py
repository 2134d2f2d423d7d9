"""The geometric load-position controller, ``geometric`` (beyond the paper), after Sreenath,
Lee and Kumar, "Geometric control and differential flatness of a quadrotor UAV with a
cable-suspended load" (CDC 2013): the load's position is what it tracks; the cable's
direction is the means; the quadrotor's force is what it commands.

Model (written here from Newton's laws, the notation of the paper). With ``q`` the unit
vector along the cable from the quadrotor down to the load (``q = -n``), ``r`` the cable's
length, the load at ``x_L = x_Q + r q``, ``M = m_Q + m_L`` and ``f`` the rotor force:

- along the cable: ``M (x_L_ddot + g e3) = (f . q - m_Q r |q_dot|^2) q`` (the load is
  pulled along the cable only, so its acceleration and gravity add up along q);
- across it: ``m_Q r (q_ddot + |q_dot|^2 q) = q x (q x f)``, or with the cable's angular
  velocity ``w = q x q_dot``, ``m_Q r w_dot = -q x f``.

Law. The force the load needs is ``A = M (a_d + g e3 + Kp e + Kd e_dot + Ki int(e))``
(``e = x_L,d - x_L``, the load's reference ``x_L,d`` the point one cable length below the
reference, where it hangs when the quadrotor hovers there), so the cable must point along
``q_c = -A / |A|`` and pull with ``A . q``:

- along the cable: ``f_par = (A . q + m_Q r |q_dot|^2) q`` gives the load
  ``M (x_L_ddot + g e3) = (A . q) q``, which is A where the cable points along q_c;
- across it, the cable's direction tracked on the sphere: ``e_q = q_c x q``,
  ``e_w = w + q x (q x w_c)`` with ``w_c = q_c x q_c_dot``, and
  ``w_dot = -kp_cable e_q - kd_cable e_w - (q . w_c) q_dot``, given by
  ``f_perp = m_Q r q x w_dot``. (The paper's law has one more feed-forward term,
  ``-q x (q x w_c_dot)``; see Derivatives.)

The rotor force ``f = f_par + f_perp`` (and the drag the model knows) is then flown as the
MBA flies its force (:func:`~slungload.control.model_based.force_command`): roll and pitch
set-points from its direction, thrust, and the computed-torque attitude loop. The
paper's controller uses a geometric attitude controller on SO(3) instead; the Euler-angle
loop is the same away from 90 deg of pitch, which the simulator refuses anyway.

Derivatives. ``q_c_dot`` is differenced over the control period and bounded
(``cable_rate_limit``); on a smooth reference at 1 kHz this is the derivative to O(dt).
The paper's lines and squares have steps in acceleration, where the difference would be
an impulse: there the bound holds it, and the controller flies them with that
feed-forward clipped (measured in ``slungload compare``). ``q_c`` depends on the measured
load velocity, so differencing it twice, for ``w_c_dot``, would feed the cable's
acceleration (which the rotor force sets at once) back into the force: the sampled closed
loop (``slungload modes``) is then unstable, at about 250 rad/s through the attitude
loop; so that term is left out, as are the MBA's differenced attitude set-point rates
(``setpoint_rate_limit = setpoint_accel_limit = 0`` by default, for the same reason).
A model of the load mass that is wrong gives the thrust along the cable wrong; the
integral (``ki_pos``) trims it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from slungload._jit import njit
from slungload.control.gains import GainError
from slungload.control.model_based import (
    G_KD_POS,
    G_KP_POS,
    MBAGains,
    ModelBasedController,
    cable_motion,
    clamp,
    force_command,
    integrate_bounded,
)
from slungload.models.state import VX, VY, VZ, X, Y, Z
from slungload.params import I_G, I_KL, I_M, I_ML, I_R
from slungload.trajectories.base import R_ACC, R_POS, R_VEL

__all__ = ["GeometricGains", "GeometricController", "geometric_update"]

# Layout of GeometricGains.to_array: the MBA's 17 entries, then these.
G_KI, G_I_LIMIT, G_KP_CABLE, G_KD_CABLE, G_CABLE_RATE, G_POSITION_LIMIT = 17, 20, 21, 22, 23, 24
# Memory after the MBA's 6 entries: the previous commanded direction, a flag, integrals.
C_QC, C_QC_PRIMED, C_INT = 6, 9, 10


@njit(cache=True, error_model="numpy", inline="always")
def _cross(ax: float, ay: float, az: float, bx: float, by: float, bz: float) -> tuple:
    return ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx


@njit(cache=True, error_model="numpy", inline="always")
def geometric_update(t: float, y: np.ndarray, ref: np.ndarray, gains: np.ndarray,
                     cstate: np.ndarray, pm: np.ndarray, dt: float, U: np.ndarray) -> None:
    """One step of the geometric load-position controller (compiled).

    Parameters
    ----------
    t : float
        Time (s).
    y : ndarray, shape (16,)
        Measured state.
    ref : ndarray, shape (12,)
        Packed reference sample (the quadrotor's; the load's is one cable length below).
    gains : ndarray
        Layout of :meth:`GeometricGains.to_array`.
    cstate : ndarray, shape (13,)
        The MBA's memory (its attitude set-points), the previous commanded cable
        direction (3) and a flag, and the integrals of the load's position error (3,
        m s).
    pm : ndarray
        The controller's model parameters (masses, cable length, g, drag).
    dt : float
        Control period (s).
    U : ndarray, shape (4,)
        Output command: thrust (N) and body torques (N m).
    """
    mQ, mL, r, g, kl = pm[I_M], pm[I_ML], pm[I_R], pm[I_G], pm[I_KL]
    M = mQ + mL
    nx, ny, nz, ndx, ndy, ndz = cable_motion(y)
    qx, qy, qz, qdx, qdy, qdz = -nx, -ny, -nz, -ndx, -ndy, -ndz
    # the load's error against the point one cable length below the reference
    ex = ref[R_POS] - (y[X] + r * qx)
    ey = ref[R_POS + 1] - (y[Y] + r * qy)
    ez = ref[R_POS + 2] - r - (y[Z] + r * qz)
    evx = ref[R_VEL] - (y[VX] + r * qdx)
    evy = ref[R_VEL + 1] - (y[VY] + r * qdy)
    evz = ref[R_VEL + 2] - (y[VZ] + r * qdz)
    lim = gains[G_POSITION_LIMIT]  # a reference far away asks no more than this
    ex, ey, ez = clamp(ex, lim), clamp(ey, lim), clamp(ez, lim)
    ix = integrate_bounded(cstate, C_INT, ex, gains[G_KI], gains[G_I_LIMIT], dt)
    iy = integrate_bounded(cstate, C_INT + 1, ey, gains[G_KI + 1], gains[G_I_LIMIT], dt)
    iz = integrate_bounded(cstate, C_INT + 2, ez, gains[G_KI + 2], gains[G_I_LIMIT], dt)
    kp, kd, ki = G_KP_POS, G_KD_POS, G_KI  # the load's position gains, per axis
    Ax = M * (ref[R_ACC] + gains[kp] * ex + gains[kd] * evx + gains[ki] * ix)
    Ay = M * (ref[R_ACC + 1] + gains[kp + 1] * ey + gains[kd + 1] * evy + gains[ki + 1] * iy)
    Az = M * (ref[R_ACC + 2] + g + gains[kp + 2] * ez + gains[kd + 2] * evz
              + gains[ki + 2] * iz)
    An = math.sqrt(Ax * Ax + Ay * Ay + Az * Az)
    if An > 1e-9 * M * g:
        cx, cy, cz = -Ax / An, -Ay / An, -Az / An  # the commanded cable direction q_c
    else:  # no force asked of the load (a free fall commanded): keep the cable down
        cx, cy, cz = 0.0, 0.0, -1.0
    # its rate, differenced and bounded
    cdx = cdy = cdz = 0.0
    if cstate[C_QC_PRIMED] > 0.5 and dt > 0.0:
        lim = gains[G_CABLE_RATE]
        cdx = clamp((cx - cstate[C_QC]) / dt, lim)
        cdy = clamp((cy - cstate[C_QC + 1]) / dt, lim)
        cdz = clamp((cz - cstate[C_QC + 2]) / dt, lim)
    cstate[C_QC], cstate[C_QC + 1], cstate[C_QC + 2] = cx, cy, cz
    cstate[C_QC_PRIMED] = 1.0
    wcx, wcy, wcz = _cross(cx, cy, cz, cdx, cdy, cdz)
    # along the cable: the pull the load needs, and the centripetal term
    qd2 = qdx * qdx + qdy * qdy + qdz * qdz
    par = Ax * qx + Ay * qy + Az * qz + mQ * r * qd2
    # across it: the direction on the sphere
    wx, wy, wz = _cross(qx, qy, qz, qdx, qdy, qdz)
    eqx, eqy, eqz = _cross(cx, cy, cz, qx, qy, qz)
    t1x, t1y, t1z = _cross(qx, qy, qz, wcx, wcy, wcz)
    t2x, t2y, t2z = _cross(qx, qy, qz, t1x, t1y, t1z)  # q x (q x w_c)
    ewx, ewy, ewz = wx + t2x, wy + t2y, wz + t2z
    qwc = qx * wcx + qy * wcy + qz * wcz
    kq, kw = gains[G_KP_CABLE], gains[G_KD_CABLE]
    ax = -kq * eqx - kw * ewx - qwc * qdx
    ay = -kq * eqy - kw * ewy - qwc * qdy
    az = -kq * eqz - kw * ewz - qwc * qdz
    px, py, pz = _cross(qx, qy, qz, ax, ay, az)
    Fx = par * qx + mQ * r * px + kl * y[VX]
    Fy = par * qy + mQ * r * py + kl * y[VY]
    Fz = par * qz + mQ * r * pz + kl * y[VZ]
    force_command(y, ref, gains, cstate, pm, dt, Fx, Fy, Fz, U)


@dataclass
class GeometricGains(MBAGains):
    """Gains of the geometric load-position controller.

    Parameters
    ----------
    kp_pos, kd_pos : float or 3 floats
        The load's position gains (1/s^2, 1/s), x, y, z: the acceleration asked of it
        per m and per m/s of its error (default 4 and 3.6).
    kp_att, kd_att, max_tilt_deg
        The attitude loop's, as :class:`~slungload.control.model_based.MBAGains`.
    setpoint_rate_limit, setpoint_accel_limit : float
        As the MBA's, but 0 (off) by default: see the module.
    ki_pos : float or 3 floats
        Integral gains on the load's position error (1/s^3), >= 0; 0 switches one off.
        With the cable tracking its command, each axis is ``s^3 + kd s^2 + kp s + ki``,
        stable for ``ki < kp kd`` (default 4: roots -2.66 and -0.47 +- 1.13j).
    i_limit : float
        Bound on each integral's contribution (m/s^2), anti-windup.
    kp_cable, kd_cable : float
        The cable direction's gains on the sphere (1/s^2 per rad, 1/s): its loop's
        natural frequency is ``sqrt(kp_cable)`` (default 4 rad/s, critically damped:
        a twice faster cable loop demands more tilt than the rotors give for a 20 deg
        swing, and the attitude loop, at 30 rad/s, lags it).
    cable_rate_limit : float
        Bound on the commanded direction's differenced rate (1/s); 0 leaves the
        feed-forward out.
    position_error_limit : float
        Bound on each component of the load's position error fed to the law (m), > 0:
        a reference far away (a step) asks no more than this.
    """

    kd_pos: tuple[float, float, float] | float = 3.6
    setpoint_rate_limit: float = 0.0
    setpoint_accel_limit: float = 0.0
    ki_pos: tuple[float, float, float] | float = 4.0
    i_limit: float = 3.0
    kp_cable: float = 16.0
    kd_cable: float = 8.0
    cable_rate_limit: float = 5.0
    position_error_limit: float = 2.0

    TRIPLES = (*MBAGains.TRIPLES, "ki_pos")
    PRESETS = {"tuned": {}}

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.position_error_limit > 0.0:
            raise GainError(f"position_error_limit = {self.position_error_limit!r}: must be "
                            "> 0 (m)")

    def to_array(self, params) -> np.ndarray:  # noqa: ANN001 (Params)
        """The array :func:`geometric_update` reads.

        Parameters
        ----------
        params : Params
            The controller's model of the plant (for the thrust limits).

        Returns
        -------
        ndarray, shape (25,)
            :meth:`MBAGains.to_array`, then ``ki_pos`` (1/s^3), ``i_limit`` (m/s^2),
            ``kp_cable`` (1/s^2), ``kd_cable`` (1/s), ``cable_rate_limit`` (1/s) and
            ``position_error_limit`` (m).
        """
        return np.concatenate([super().to_array(params), [
            *self.ki_pos, self.i_limit, self.kp_cable, self.kd_cable,
            self.cable_rate_limit, self.position_error_limit]])


class GeometricController(ModelBasedController):
    """The geometric load-position controller (Sreenath, Lee and Kumar 2013).

    Parameters
    ----------
    params : Params
        The controller's model of the plant.
    gains : GeometricGains or str, optional
        Gains, or the preset ``"tuned"`` (default).
    dt : float
        Control period (s); :func:`slungload.simulate` sets it.
    """

    name = "geometric"
    gains_class = GeometricGains
    state_size = 13
    step = staticmethod(geometric_update)

    @classmethod
    def memory(cls, gains: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
        """The MBA's memory, the commanded cable direction's, and the integrals.

        At a hover the commanded direction is straight down, ``(0, 0, -1)``, with no
        rate; the memory holds it there (primed). The linearisation carries the
        horizontal components of the previous direction (they set the differenced rate;
        its vertical component moves only to second order about the hover) and the
        integrals whose gain is not zero.

        Parameters
        ----------
        gains : ndarray
            The gains array (:meth:`GeometricGains.to_array`).

        Returns
        -------
        c0 : ndarray, shape (13,)
            The memory at hover.
        index : ndarray of int64
            The entries the linearisation carries.
        names : tuple of str
            Their names.
        """
        c0, index, names = super().memory(gains)
        c0[C_QC + 2] = -1.0
        c0[C_QC_PRIMED] = 1.0
        idx = [C_QC, C_QC + 1] if gains[G_CABLE_RATE] > 0.0 else []
        labels = ["qc_x_prev", "qc_y_prev"][:len(idx)]
        for k, axis in enumerate("xyz"):
            if gains[G_KI + k] > 0.0:
                idx.append(C_INT + k)
                labels.append(f"int_load_{axis}")
        return (c0, np.concatenate([index, np.array(idx, dtype=np.int64)]),
                (*names, *labels))
