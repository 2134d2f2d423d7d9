"""The model-based (computed-torque) controller of the paper, "MBA" (eqs. 19 to 28).

Position loop (eq. 26): the commanded quadrotor acceleration
``a_c = p_ddot_d + Kp e + Kd e_dot`` (e = p_d - p) is turned into the force the rotors must
give through the translational model of quadrotor and load:

    F = m (a_c + g e3) + k_l v + T_c n,    T_c = m_L (n . (a_c + g e3) + r |n_dot|^2)

where ``T_c`` is the tension the cable would carry if the quadrotor accelerated at a_c, from
the measured swing state: the cable's pull is part of the model, so it is compensated. With
a perfect attitude the position error then obeys ``e_ddot + Kd e_dot + Kp e = 0`` exactly
(eq. 24), whatever the load does.

Thrust and attitude set-points (eq. 27, solved without its circularity): the desired body
z axis is ``F / |F|``; ``phi_d = asin((Fx s_psi - Fy c_psi) / |F|)``,
``theta_d = atan2(Fx c_psi + Fy s_psi, Fz)``, and ``U1 = Fz / (c_theta c_phi)`` with the
measured angles, as the paper writes it. Before that, the horizontal force is limited so
that the tilt stays below ``max_tilt`` and Fz is kept positive, so a large error cannot
demand an impossible attitude. Both angles are computed as arctangents of ratios
(:func:`attitude_setpoint`: the arcsine's angle, with no domain to leave), and every sine,
cosine and arctangent with :mod:`slungload.trig`, arithmetic only: the same function
(:func:`mba_core`) is the controller of a run flown alone and, in its lane form, of runs
flown as the lanes of a vector (:mod:`slungload.sim.lanes`), float for float.

Attitude loop (eq. 28), computed torque through the rotational model:
``omega_dot_d = W v + W_dot eta_dot``, ``tau = J omega_dot_d + omega x J omega + k_r omega``
with ``v = eta_ddot_d + Kpr e_eta + Kdr e_eta_dot``. The paper's eq. 28 needs the
set-points' rates and accelerations, which the position loop does not give: the tuned
preset estimates them by differencing the roll and pitch set-points over the control
period (bounded, so that a reference's velocity step cannot demand an impulse); the
``paper`` preset takes them as zero. The yaw follows the reference with its rates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from slungload._jit import njit
from slungload.control.base import CompiledLoopController
from slungload.control.gains import Gains
from slungload.frames import (
    body_rate_matrix_dot_sc,
    body_rates_sc,
    cable_direction_sc,
    cable_jacobian_sc,
)
from slungload.models.state import (
    ALPHA,
    ALPHA_DOT,
    BETA,
    BETA_DOT,
    PHI,
    PHI_DOT,
    PSI,
    PSI_DOT,
    THETA,
    THETA_DOT,
    VX,
    VY,
    VZ,
    X,
    Y,
    Z,
)
from slungload.params import I_G, I_JX, I_JY, I_JZ, I_KL, I_KR, I_M, I_ML, I_R, Params
from slungload.rotors import max_thrust
from slungload.trajectories.base import R_ACC, R_POS, R_VEL, R_YAW, R_YAW_ACC, R_YAW_RATE
from slungload.trig import MEDIUM, atan, sincos, sincos_medium

# Layout of MBAGains.to_array (three entries for the per-axis gains).
G_KP_POS, G_KD_POS, G_KP_ATT, G_KD_ATT = 0, 3, 6, 9
G_MAX_TILT, G_FZ_MIN, G_U1_MAX, G_RATE_LIMIT, G_ACCEL_LIMIT = 12, 13, 14, 15, 16
# Layout of the memory cstate.
C_PHI_D, C_THETA_D, C_PRIMED, C_PHI_D_RATE, C_THETA_D_RATE, C_RATES_PRIMED = range(6)

__all__ = ["ModelBasedController", "MBAGains", "mba_update", "mba_command", "force_command",
           "position_accel", "cable_motion", "carried_direction", "clamp", "integrate_bounded",
           "attitude_setpoint", "wrap_angle", "mba_core"]


@njit(cache=True, error_model="numpy")
def wrap_angle(a: float) -> float:
    """Angle wrapped to [-pi, pi) (rad).

    Parameters
    ----------
    a : float
        Angle (rad).

    Returns
    -------
    float
        ``a`` shifted by a multiple of 2 pi into [-pi, pi) (rad); ``a`` itself if already
        there.
    """
    if -math.pi <= a < math.pi:  # the usual case, without the cost of a modulo
        return a
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True, error_model="numpy", inline="always")
def _setpoint(Fx: float, Fy: float, Fz: float, cp: float, sp: float, tan_tilt: float,
              fz_min: float) -> tuple:
    """:func:`attitude_setpoint` from the desired yaw's cosine and sine and the tilt
    limit's tangent, with selects only (a loop over runs vectorises it)."""
    Fz = fz_min if Fz < fz_min else Fz
    fh = math.sqrt(Fx * Fx + Fy * Fy)
    fh_max = Fz * tan_tilt
    s = fh_max / fh if fh > fh_max else 1.0  # (times 1: the force as it is, exactly)
    Fx = Fx * s
    Fy = Fy * s
    a = Fx * sp - Fy * cp  # |F| sin(phi_d)
    b = Fx * cp + Fy * sp  # |F| cos(phi_d) sin(theta_d)
    phi_d = atan(a / math.sqrt(b * b + Fz * Fz))
    theta_d = atan(b / Fz)
    return Fx, Fy, Fz, phi_d, theta_d


@njit(cache=True, error_model="numpy")
def attitude_setpoint(Fx: float, Fy: float, Fz: float, psi_d: float,
                      max_tilt: float, fz_min: float) -> tuple:
    """Limit a desired force and turn it into roll and pitch set-points.

    The body z axis along the force: ``sin(phi_d) = (Fx s_psi - Fy c_psi) / |F|`` and
    ``tan(theta_d) = (Fx c_psi + Fy s_psi) / Fz``, computed as arctangents of ratios
    (``phi_d = atan(a / sqrt(b^2 + Fz^2))``, ``theta_d = atan(b / Fz)``, a and b the two
    numerators), the same angles as eq. 27's arcsine, never out of its domain, with
    :func:`slungload.trig.atan`. A NaN in the force gives NaN angles.

    Parameters
    ----------
    Fx, Fy, Fz : float
        Desired rotor force in the world frame (N).
    psi_d : float
        Desired yaw (rad).
    max_tilt : float
        Largest tilt of the body z axis from vertical (rad), in (0, pi/2).
    fz_min : float
        Smallest vertical force allowed (N), > 0.

    Returns
    -------
    tuple
        ``(Fx, Fy, Fz, phi_d, theta_d)`` with the limited force (N) and angles (rad).
    """
    sp, cp = sincos(psi_d)
    return _setpoint(Fx, Fy, Fz, cp, sp, math.tan(max_tilt), fz_min)


@njit(cache=True, error_model="numpy", inline="always")
def _wrapped(a: float, lane: bool) -> tuple:
    """``(wrap_angle(a), True)``; in a lane (no modulo there) ``(a, a in [-pi, pi))``:
    where it is not, the lane leaves its batch and the loop of one run wraps it."""
    if lane:
        return a, (a >= -math.pi) & (a < math.pi)
    return wrap_angle(a), True


@njit(cache=True, error_model="numpy", inline="always")
def _sin_cos(x: float, lane: bool) -> tuple:
    """``(sin x, cos x, True)`` (:func:`slungload.trig.sincos`); in a lane
    :func:`~slungload.trig.sincos_medium`'s values, the same, and whether x is within
    its range."""
    s, c = sincos_medium(x)  # (one copy of it for both forms: compile time)
    inside = abs(x) <= MEDIUM
    if not lane and not inside:
        s, c = math.sin(x), math.cos(x)  # as sincos gives them there
    return s, c, inside | (not lane)


@njit(cache=True, error_model="numpy", inline="always")
def position_accel(y: np.ndarray, ref: np.ndarray, gains: np.ndarray) -> tuple:
    """The position loop (eq. 26): the commanded acceleration of the quadrotor.

    Parameters
    ----------
    y : ndarray, shape (16,)
        Measured state.
    ref : ndarray, shape (12,)
        Packed reference sample.
    gains : ndarray
        Layout of :meth:`MBAGains.to_array` (indices ``G_*``).

    Returns
    -------
    tuple of 3 floats
        ``a_c = p_ddot_d + Kp e + Kd e_dot`` (m/s^2), world frame.
    """
    acx = (ref[R_ACC] + gains[G_KP_POS] * (ref[R_POS] - y[X])
           + gains[G_KD_POS] * (ref[R_VEL] - y[VX]))
    acy = (ref[R_ACC + 1] + gains[G_KP_POS + 1] * (ref[R_POS + 1] - y[Y])
           + gains[G_KD_POS + 1] * (ref[R_VEL + 1] - y[VY]))
    acz = (ref[R_ACC + 2] + gains[G_KP_POS + 2] * (ref[R_POS + 2] - y[Z])
           + gains[G_KD_POS + 2] * (ref[R_VEL + 2] - y[VZ]))
    return acx, acy, acz


@njit(cache=True, error_model="numpy", inline="always")
def _cable_motion(y, lane: bool) -> tuple:
    """:func:`cable_motion`, and whether its angles were in range (:func:`_sin_cos`)."""
    sa, ca, oka = _sin_cos(y[ALPHA], lane)
    sb, cb, okb = _sin_cos(y[BETA], lane)
    nx, ny, nz = cable_direction_sc(ca, sa, cb, sb)
    Jn = cable_jacobian_sc(ca, sa, cb, sb)
    alphad, betad = y[ALPHA_DOT], y[BETA_DOT]
    ndx = Jn[0] * alphad + Jn[3] * betad
    ndy = Jn[1] * alphad + Jn[4] * betad
    ndz = Jn[2] * alphad + Jn[5] * betad
    return nx, ny, nz, ndx, ndy, ndz, oka & okb


@njit(cache=True, error_model="numpy", inline="always")
def cable_motion(y: np.ndarray) -> tuple:
    """The measured cable direction n (from the load up to the quadrotor) and its rate.

    Parameters
    ----------
    y : ndarray, shape (16,)
        Measured state.

    Returns
    -------
    tuple of 6 floats
        ``(n_x, n_y, n_z, dn_x/dt, dn_y/dt, dn_z/dt)`` (unitless, 1/s).
    """
    m = _cable_motion(y, False)
    return m[0], m[1], m[2], m[3], m[4], m[5]


@njit(cache=True, error_model="numpy", inline="always")
def carried_direction(ref: np.ndarray, g: float) -> tuple:
    """The direction and size of the specific force the reference asks for, ``a_d + g e3``.

    A quadrotor and its load carried together at the reference's acceleration ``a_d``
    (drag neglected) hang along it: the cable (from the load up) and the body z axis.

    Parameters
    ----------
    ref : ndarray, shape (12,)
        Packed reference sample.
    g : float
        Gravity (m/s^2).

    Returns
    -------
    tuple of 4 floats
        The unit vector's world components, then ``|a_d + g e3|`` (m/s^2).
    """
    sx, sy, sz = ref[R_ACC], ref[R_ACC + 1], ref[R_ACC + 2] + g
    s = math.sqrt(sx * sx + sy * sy + sz * sz)
    return sx / s, sy / s, sz / s, s


@njit(cache=True, error_model="numpy", inline="always")
def clamp(v: float, limit: float) -> float:
    """``v`` held within ``[-limit, limit]``.

    Parameters
    ----------
    v : float
        A value.
    limit : float
        The bound (>= 0), in v's unit.

    Returns
    -------
    float
    """
    return min(max(v, -limit), limit)


@njit(cache=True, error_model="numpy", inline="always")
def integrate_bounded(cstate: np.ndarray, i: int, e: float, ki: float, limit: float,
                      dt: float) -> float:
    """Integrate an error into ``cstate[i]``, its contribution ``ki * cstate[i]`` bounded.

    Parameters
    ----------
    cstate : ndarray
        The controller's memory; entry i is the integral (the error's unit times s).
    i : int
        Which entry.
    e : float
        The error this period.
    ki : float
        The integral gain (>= 0); 0 leaves the integral as it is.
    limit : float
        Bound on ``|ki * integral|`` (anti-windup), in the contribution's unit.
    dt : float
        Control period (s).

    Returns
    -------
    float
        The integral after this period.
    """
    if ki > 0.0:
        bound = limit / ki
        cstate[i] = clamp(cstate[i] + e * dt, bound)
    return cstate[i]


@njit(cache=True, error_model="numpy", inline="always")
def mba_core(y, ref, gains, mem, pm, dt: float, tan_tilt: float, lane: bool) -> tuple:
    """The MBA's command and memory as values: the batched runs' MBA
    (:mod:`slungload.sim.lanes`, its arguments tuples). :func:`mba_update` takes the same
    steps with its last one called (:func:`force_command`), to the same floats (tested).

    Parameters
    ----------
    y, ref, gains, mem, pm
        The measured state, the packed reference sample, the gains, the memory and the
        model's parameters, as for :func:`mba_update` (arrays, or tuples of the same
        entries).
    dt : float
        Control period (s).
    tan_tilt : float
        ``tan(gains[G_MAX_TILT])`` (unitless), computed once by a caller that can.
    lane : bool
        Written for a loop over runs: :func:`slungload.trig.sincos_medium` and no wrap
        of an angle (see the third output).

    Returns
    -------
    tuple
        The command ``(U1, U2, U3, U4)`` (N, N m), the new memory (6 floats) and whether
        the lane form's shortcuts held (its angles within :data:`slungload.trig.MEDIUM`,
        the angle differences within [-pi, pi)); always True otherwise.
    """
    acx, acy, acz = position_accel(y, ref, gains)
    nx, ny, nz, ndx, ndy, ndz, ok = _cable_motion(y, lane)
    Fx, Fy, Fz = _carried_force(y, pm, acx, acy, acz, nx, ny, nz, ndx, ndy, ndz)
    U, m, ok2 = _force_core(y, ref, gains, mem, pm, dt, Fx, Fy, Fz, tan_tilt, lane)
    return U, m, ok & ok2


@njit(cache=True, error_model="numpy", inline="always")
def mba_update(t: float, y: np.ndarray, ref: np.ndarray, gains: np.ndarray,
               cstate: np.ndarray, pm: np.ndarray, dt: float, U: np.ndarray) -> None:
    """One step of the model-based controller (compiled).

    Parameters
    ----------
    t : float
        Time (s).
    y : ndarray, shape (16,)
        Measured state.
    ref : ndarray, shape (12,)
        Packed reference sample.
    gains : ndarray
        Layout of :meth:`MBAGains.to_array` (indices ``G_*``).
    cstate : ndarray
        Memory: previous roll and pitch set-points, a flag, their previous rates, a flag.
    pm : ndarray
        The controller's model parameters (``Params.to_array()``).
    dt : float
        Control period (s).
    U : ndarray, shape (4,)
        Output command: thrust (N) and body torques (N m).
    """
    # mba_core's steps, its last one called (mba_command ends in force_command, compiled
    # once for the controllers that share it; the lanes inline mba_core's lane form)
    acx, acy, acz = position_accel(y, ref, gains)
    nx, ny, nz, ndx, ndy, ndz = cable_motion(y)
    mba_command(y, ref, gains, cstate, pm, dt, acx, acy, acz, nx, ny, nz, ndx, ndy, ndz, U)


@njit(cache=True, error_model="numpy", inline="always")
def _store(u: tuple, m: tuple, cstate: np.ndarray, U: np.ndarray) -> None:
    """A command and the new memory into U and the first 6 entries of cstate."""
    U[0], U[1], U[2], U[3] = u[0], u[1], u[2], u[3]
    cstate[C_PHI_D], cstate[C_THETA_D], cstate[C_PRIMED] = m[0], m[1], m[2]
    cstate[C_PHI_D_RATE], cstate[C_THETA_D_RATE], cstate[C_RATES_PRIMED] = m[3], m[4], m[5]


@njit(cache=True, error_model="numpy", inline="always")
def _carried_force(y, pm, acx: float, acy: float, acz: float, nx: float, ny: float,
                   nz: float, ndx: float, ndy: float, ndz: float) -> tuple:
    """The translational model with the cable's pull (eq. 27): the force (N) that gives
    the quadrotor the acceleration a_c (see :func:`mba_command`)."""
    m, mL, r, g = pm[I_M], pm[I_ML], pm[I_R], pm[I_G]
    kl = pm[I_KL]
    Tc = mL * (nx * acx + ny * acy + nz * (acz + g) + r * (ndx * ndx + ndy * ndy + ndz * ndz))
    Tc = 0.0 if Tc < 0.0 else Tc  # a cable only pulls
    return (m * acx + kl * y[VX] + Tc * nx, m * acy + kl * y[VY] + Tc * ny,
            m * (acz + g) + kl * y[VZ] + Tc * nz)


@njit(cache=True, error_model="numpy", inline="always")
def mba_command(y: np.ndarray, ref: np.ndarray, gains: np.ndarray, cstate: np.ndarray,
                pm: np.ndarray, dt: float, acx: float, acy: float, acz: float, nx: float,
                ny: float, nz: float, ndx: float, ndy: float, ndz: float,
                U: np.ndarray) -> None:
    """The MBA's command for a commanded acceleration: the translational model with the
    cable's pull (eq. 27), the attitude set-points and the computed-torque attitude loop
    (eq. 28).

    Parameters
    ----------
    y : ndarray, shape (16,)
        Measured state.
    ref : ndarray, shape (12,)
        Packed reference sample.
    gains : ndarray
        Layout of :meth:`MBAGains.to_array` (indices ``G_*``).
    cstate : ndarray
        Memory (:func:`mba_update`); its first 6 entries are used.
    pm : ndarray
        The controller's model parameters (``Params.to_array()``).
    dt : float
        Control period (s).
    acx, acy, acz : float
        Commanded acceleration of the quadrotor (m/s^2).
    nx, ny, nz, ndx, ndy, ndz : float
        Cable direction and its rate (:func:`cable_motion`).
    U : ndarray, shape (4,)
        Output command: thrust (N) and body torques (N m).
    """
    Fx, Fy, Fz = _carried_force(y, pm, acx, acy, acz, nx, ny, nz, ndx, ndy, ndz)
    force_command(y, ref, gains, cstate, pm, dt, Fx, Fy, Fz, U)


@njit(cache=True, error_model="numpy")
def force_command(y: np.ndarray, ref: np.ndarray, gains: np.ndarray, cstate: np.ndarray,
                  pm: np.ndarray, dt: float, Fx: float, Fy: float, Fz: float,
                  U: np.ndarray) -> None:
    """The command that gives the quadrotor a desired rotor force: the attitude
    set-points and thrust (eq. 27) and the computed-torque attitude loop (eq. 28).

    Parameters
    ----------
    y : ndarray, shape (16,)
        Measured state.
    ref : ndarray, shape (12,)
        Packed reference sample (its yaw and yaw rates).
    gains : ndarray
        Read at the MBA's indices ``G_MAX_TILT`` to ``G_ACCEL_LIMIT`` and ``G_KP_ATT``,
        ``G_KD_ATT``.
    cstate : ndarray
        Memory: its first 6 entries (the previous set-points and their rates, flags).
    pm : ndarray
        The controller's model parameters (inertia and rotor friction).
    dt : float
        Control period (s).
    Fx, Fy, Fz : float
        The desired rotor force (N), world frame.
    U : ndarray, shape (4,)
        Output command: thrust (N) and body torques (N m).
    """
    u, m, _ = _force_core(y, ref, gains, cstate, pm, dt, Fx, Fy, Fz,
                          math.tan(gains[G_MAX_TILT]), False)
    _store(u, m, cstate, U)


@njit(cache=True, error_model="numpy", inline="always")
def _force_core(y, ref, gains, mem, pm, dt: float, Fx: float, Fy: float, Fz: float,
                tan_tilt: float, lane: bool) -> tuple:
    """:func:`force_command` as values (see :func:`mba_core`): the command, the new
    memory and whether the lane form's shortcuts held. Branch-free but for ``lane``."""
    kr = pm[I_KR]
    Jx, Jy, Jz = pm[I_JX], pm[I_JY], pm[I_JZ]
    phi, theta = y[PHI], y[THETA]
    phid, thetad, psid = y[PHI_DOT], y[THETA_DOT], y[PSI_DOT]

    psi_d = ref[R_YAW]
    sp, cp, ok = _sin_cos(psi_d, lane)
    Fx, Fy, Fz, phi_d, theta_d = _setpoint(Fx, Fy, Fz, cp, sp, tan_tilt, gains[G_FZ_MIN])
    sf, cf, ok_phi = _sin_cos(phi, lane)
    st, ct, ok_theta = _sin_cos(theta, lane)
    U1 = Fz / (ct * cf)
    U1 = min(max(U1, 0.0), gains[G_U1_MAX])

    # ---- set-point rates by differencing over the control period (feed-forward)
    lim, alim = gains[G_RATE_LIMIT], gains[G_ACCEL_LIMIT]
    primed = (lim > 0.0) & (mem[C_PRIMED] > 0.5) & (dt > 0.0)
    dphi, ok_dphi = _wrapped(phi_d - mem[C_PHI_D], lane)
    dtheta, ok_dtheta = _wrapped(theta_d - mem[C_THETA_D], lane)
    rphi = clamp(dphi / dt, lim) if primed else 0.0
    rtheta = clamp(dtheta / dt, lim) if primed else 0.0
    accel = primed & (alim > 0.0) & (mem[C_RATES_PRIMED] > 0.5)
    aphi = clamp((rphi - mem[C_PHI_D_RATE]) / dt, alim) if accel else 0.0
    atheta = clamp((rtheta - mem[C_THETA_D_RATE]) / dt, alim) if accel else 0.0
    rates_primed = 1.0 if primed else mem[C_RATES_PRIMED]

    # ---- attitude loop: computed torque through the rotational model
    e_phi, ok_phi_e = _wrapped(phi_d - phi, lane)
    e_theta, ok_theta_e = _wrapped(theta_d - theta, lane)
    e_psi, ok_psi_e = _wrapped(psi_d - y[PSI], lane)
    vphi = aphi + gains[G_KP_ATT] * e_phi + gains[G_KD_ATT] * (rphi - phid)
    vtheta = (atheta + gains[G_KP_ATT + 1] * e_theta
              + gains[G_KD_ATT + 1] * (rtheta - thetad))
    vpsi = (ref[R_YAW_ACC] + gains[G_KP_ATT + 2] * e_psi
            + gains[G_KD_ATT + 2] * (ref[R_YAW_RATE] - psid))
    wx, wy, wz = body_rates_sc(cf, sf, ct, st, phid, thetad, psid)
    ax, ay, az = body_rates_sc(cf, sf, ct, st, vphi, vtheta, vpsi)  # W v
    Wd = body_rate_matrix_dot_sc(cf, sf, ct, st, phid, thetad)
    ax += Wd[0] * phid + Wd[1] * thetad + Wd[2] * psid
    ay += Wd[3] * phid + Wd[4] * thetad + Wd[5] * psid
    az += Wd[6] * phid + Wd[7] * thetad + Wd[8] * psid
    U = (U1, Jx * ax + (Jz - Jy) * wy * wz + kr * wx, Jy * ay + (Jx - Jz) * wz * wx + kr * wy,
         Jz * az + (Jy - Jx) * wx * wy + kr * wz)
    ok = (ok & ok_phi & ok_theta & ok_phi_e & ok_theta_e & ok_psi_e
          & ((ok_dphi & ok_dtheta) | (not primed)))
    return U, (phi_d, theta_d, 1.0, rphi, rtheta, rates_primed), ok


@dataclass
class MBAGains(Gains):
    """Gains of the model-based controller (eqs. 26 and 28).

    Parameters
    ----------
    kp_pos, kd_pos : float or 3 floats
        Position gains Kpt (1/s^2) and Kdt (1/s) for x, y, z.
    kp_att, kd_att : float or 3 floats
        Attitude gains Kpr (1/s^2) and Kdr (1/s) for roll, pitch, yaw.
    max_tilt_deg : float
        Largest commanded tilt (deg), in (0, 90).
    setpoint_rate_limit : float
        Bound (rad/s) on the roll and pitch set-point rates that the attitude loop takes
        as feed-forward (differenced over one control period); 0 turns the feed-forward
        off, as in the paper, whose eq. 28 has no attitude set-point rates.
    setpoint_accel_limit : float
        Bound (rad/s^2) on the set-point accelerations fed forward (the rates differenced
        once more); 0 turns it off. Needs the rate feed-forward.
    """

    kp_pos: tuple[float, float, float] | float = 4.0
    kd_pos: tuple[float, float, float] | float = 4.0
    kp_att: tuple[float, float, float] | float = 900.0
    kd_att: tuple[float, float, float] | float = 60.0
    max_tilt_deg: float = 35.0
    setpoint_rate_limit: float = 10.0
    setpoint_accel_limit: float = 50.0

    TRIPLES = ("kp_pos", "kd_pos", "kp_att", "kd_att")
    PRESETS = {
        "tuned": {},
        # Table 1: Kpt = Kpr = 100, Kdt = Kdr = 80; eq. 28 has no set-point rates
        "paper": dict(kp_pos=100.0, kd_pos=80.0, kp_att=100.0, kd_att=80.0,
                      setpoint_rate_limit=0.0, setpoint_accel_limit=0.0),
    }

    def to_array(self, params: Params) -> np.ndarray:
        """The array :func:`mba_update` reads (indices ``G_*`` of this module).

        Parameters
        ----------
        params : Params
            The controller's model of the plant (for the thrust limits).

        Returns
        -------
        ndarray, shape (17,)
            Gains, the tilt limit (rad), the smallest vertical force and the largest
            thrust (N), the set-point rate (rad/s) and acceleration (rad/s^2) bounds.
        """
        return np.array([
            *self.kp_pos, *self.kd_pos, *self.kp_att, *self.kd_att,
            math.radians(self.max_tilt_deg),
            0.1 * params.hover_thrust,  # smallest vertical force (N)
            max_thrust(params),  # largest thrust (N)
            self.setpoint_rate_limit,
            self.setpoint_accel_limit,
        ])


class ModelBasedController(CompiledLoopController):
    """The paper's model-based controller (MBA), eqs. 19 to 28.

    Parameters
    ----------
    params : Params
        The controller's model of the plant (it may differ from the plant's, for
        robustness studies).
    gains : MBAGains or str, optional
        Gains, or a preset name: ``"tuned"`` (default) or ``"paper"`` (Table 1).
    dt : float
        Control period (s), for the set-point rates; :func:`slungload.simulate` sets it.
    """

    name = "mba"
    gains_class = MBAGains
    state_size = 6  # previous roll/pitch set-points, flag, previous rates, flag
    step = staticmethod(mba_update)

    @classmethod
    def memory(cls, gains: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
        """The previous set-points (and their rates), when the feed-forward uses them.

        At hover the set-points are 0, so the memory's fixed point is 0 with the "primed"
        flags held set (steady operation, not the first step). With the feed-forward off
        (``setpoint_rate_limit = 0``, the paper's preset) the memory does not affect the
        command and is left out.

        Parameters
        ----------
        gains : ndarray
            The gains array (:meth:`MBAGains.to_array`).

        Returns
        -------
        c0 : ndarray, shape (6,)
            The memory at hover.
        index : ndarray of int64
            The entries the linearisation carries.
        names : tuple of str
            Their names.
        """
        c0 = np.zeros(cls.state_size)
        c0[C_PRIMED] = 1.0
        c0[C_RATES_PRIMED] = 1.0
        if gains[G_RATE_LIMIT] > 0.0 and gains[G_ACCEL_LIMIT] > 0.0:
            return c0, np.array([C_PHI_D, C_THETA_D, C_PHI_D_RATE, C_THETA_D_RATE],
                                dtype=np.int64), (
                "phi_d_prev", "theta_d_prev", "phi_d_rate_prev", "theta_d_rate_prev")
        if gains[G_RATE_LIMIT] > 0.0:
            return c0, np.array([C_PHI_D, C_THETA_D], dtype=np.int64), (
                "phi_d_prev", "theta_d_prev")
        return c0, np.zeros(0, dtype=np.int64), ()
