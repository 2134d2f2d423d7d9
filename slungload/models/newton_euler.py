"""Newton-Euler model of the quadrotor with a swing load, written in vector form.

Independent of the Lagrange derivation: Newton's law for the quadrotor and for the load,
Euler's equation for the quadrotor body, and the cable tension from the inextensibility
constraint.

- Quadrotor: ``m a = U1 R e3 - k_l v - m g e3 - T n``
- Load: ``m_L a_L = T n - m_L g e3``
- Constraint ``|p - p_L| = r``: differentiating twice, ``n . (a - a_L) = -r |n_dot|^2``,
  which gives ``T = mu (n . (F/m + g e3) + r |n_dot|^2)`` with ``mu = m m_L / (m + m_L)``
  and F the non-cable force on the quadrotor.
- Body: ``J omega_dot = tau - omega x J omega - k_r omega``; then
  ``eta_ddot = P (omega_dot - W_dot eta_dot)``.
- Cable angles from ``r n_ddot = a - a_L``, projected on the orthogonal tangent vectors
  ``dn/dalpha`` (norm 1) and ``dn/dbeta`` (norm cos alpha).

The cable is attached at the centre of mass, so its pull exerts no torque on the body.
"""

from __future__ import annotations

import math

import numpy as np

from slungload._jit import njit
from slungload.environment.base import D_FORCE_LOAD, D_FORCE_QUADROTOR, D_WIND, ZERO_ROW
from slungload.frames import (
    body_rate_matrix_dot_sc,
    body_rates_sc,
    cable_curvature_sc,
    cable_direction_sc,
    cable_jacobian_sc,
    euler_rates_sc,
    rotation_sc,
)
from slungload.models.base import Model
from slungload.models.state import (
    ALPHA,
    ALPHA_DOT,
    BETA,
    BETA_DOT,
    N_Q,
    N_STATE,
    PHI,
    PHI_DOT,
    PSI,
    PSI_DOT,
    TAUT_CABLE,
    THETA,
    THETA_DOT,
    VX,
    VY,
    VZ,
)
from slungload.params import I_CDL, I_G, I_JX, I_JY, I_JZ, I_KL, I_KL2, I_KR, I_M, I_ML, I_R
from slungload.trig import sincos

__all__ = ["NewtonEulerModel", "ne_derivative", "ne_accel", "ne_params", "ne_accelerations",
           "attitude_accelerations"]


@njit(cache=True, error_model="numpy")
def attitude_accelerations(cf: float, sf: float, ct: float, st: float, phid: float,
                           thetad: float, psid: float, U2: float, U3: float, U4: float,
                           Jx: float, Jy: float, Jz: float, kr: float) -> tuple:
    """Euler-angle accelerations of the quadrotor body from Euler's equation.

    ``J omega_dot = tau - omega x J omega - k_r omega``, then
    ``eta_ddot = P (omega_dot - W_dot eta_dot)``. The cable is attached at the centre of
    mass, so it exerts no torque.

    Parameters
    ----------
    cf, sf, ct, st : float
        cos and sin of the roll phi and of the pitch theta (unitless).
    phid, thetad, psid : float
        Euler-angle rates (rad/s).
    U2, U3, U4 : float
        Body torques (N m).
    Jx, Jy, Jz : float
        Principal moments of inertia (kg m^2).
    kr : float
        Rotational friction factor (N m s/rad).

    Returns
    -------
    tuple (float, float, float)
        ``phi_ddot, theta_ddot, psi_ddot`` (rad/s^2).
    """
    wx, wy, wz = body_rates_sc(cf, sf, ct, st, phid, thetad, psid)
    wdx = (U2 - (Jz - Jy) * wy * wz - kr * wx) / Jx
    wdy = (U3 - (Jx - Jz) * wz * wx - kr * wy) / Jy
    wdz = (U4 - (Jy - Jx) * wx * wy - kr * wz) / Jz
    Wd = body_rate_matrix_dot_sc(cf, sf, ct, st, phid, thetad)
    cx = Wd[0] * phid + Wd[1] * thetad + Wd[2] * psid
    cy = Wd[3] * phid + Wd[4] * thetad + Wd[5] * psid
    cz = Wd[6] * phid + Wd[7] * thetad + Wd[8] * psid
    return euler_rates_sc(cf, sf, ct, st, wdx - cx, wdy - cy, wdz - cz)


@njit(cache=True, error_model="numpy", inline="always")
def ne_derivative(t: float, y: np.ndarray, u: tuple, d: tuple, p: np.ndarray,
                  dy: np.ndarray) -> float:
    """State derivative of the Newton-Euler model, allocation-free (the model kernel).

    Parameters
    ----------
    t : float
        Time (s); the model is autonomous.
    y : ndarray, shape (16,)
        State ``[q, q_dot]`` (SI units, rad).
    u : tuple of 4 float
        Thrust (N) and body torques (N m) actually applied.
    d : tuple of N_D float
        External-input row (:mod:`slungload.environment.base`): wind (m/s, acting through
        the quadrotor's drag ``k_l``), forces on the quadrotor and on the load (N).
    p : ndarray
        Parameter array (``Params.to_array()``).
    dy : ndarray, shape (16,)
        Output: ``[q_dot, q_ddot]``.

    Returns
    -------
    float
        Cable tension (N); negative means the cable could not stay taut.
    """
    sf, cf = sincos(y[PHI])
    st, ct = sincos(y[THETA])
    sp, cp = sincos(y[PSI])
    sa, ca = sincos(y[ALPHA])
    sb, cb = sincos(y[BETA])
    ax, ay, az, phidd, thetadd, psidd, alphadd, betadd, T = ne_accel(
        (sf, cf, st, ct, sp, cp, sa, ca, sb, cb),
        (y[VX], y[VY], y[VZ], y[PHI_DOT], y[THETA_DOT], y[PSI_DOT], y[ALPHA_DOT],
         y[BETA_DOT]), u, d, ne_params(p), True)
    for i in range(N_Q):
        dy[i] = y[N_Q + i]
    dy[VX] = ax
    dy[VY] = ay
    dy[VZ] = az
    dy[PHI_DOT] = phidd
    dy[THETA_DOT] = thetadd
    dy[PSI_DOT] = psidd
    dy[ALPHA_DOT] = alphadd
    dy[BETA_DOT] = betadd
    return T


@njit(cache=True, error_model="numpy", inline="always")
def ne_params(p: np.ndarray) -> tuple:
    """The parameters :func:`ne_accel` reads, out of the parameter array.

    Parameters
    ----------
    p : ndarray
        Parameter array (``Params.to_array()``).

    Returns
    -------
    tuple of 11 float
        ``m, m_load`` (kg), ``r`` (m), ``g`` (m/s^2), ``k_l`` (N s/m), ``k_l2`` (N s^2/m^2),
        ``c_dl`` (N s^2/m^2), ``J_x, J_y, J_z`` (kg m^2), ``k_r`` (N m s/rad).
    """
    return (p[I_M], p[I_ML], p[I_R], p[I_G], p[I_KL], p[I_KL2], p[I_CDL], p[I_JX], p[I_JY],
            p[I_JZ], p[I_KR])


@njit(cache=True, error_model="numpy", inline="always")
def ne_accel(trig: tuple, rates: tuple, u: tuple, d: tuple, pp: tuple,
             drag: bool) -> tuple:
    """The accelerations and the cable tension, from scalars only: the model's formulas.

    :func:`ne_derivative` reads them out of arrays; the batched loop
    (:mod:`slungload.sim.lanes`) calls them lane by lane, in a loop the compiler turns
    into vector instructions, so that both give the same floats.

    Parameters
    ----------
    trig : tuple of 10 float
        ``sin, cos`` of phi, theta, psi, alpha and beta, in turn
        (:func:`slungload.trig.sincos`).
    rates : tuple of 8 float
        ``vx, vy, vz`` (m/s), ``phi_dot, theta_dot, psi_dot, alpha_dot, beta_dot`` (rad/s).
    u : tuple of 4 float
        Thrust (N) and body torques (N m) actually applied.
    d : tuple of N_D float
        External-input row (:func:`ne_derivative`).
    pp : tuple of 11 float
        :func:`ne_params`.
    drag : bool
        Whether the optional quadratic drags (``k_l2``, ``c_dl``) are applied where
        positive; False leaves them out (a caller that knows them to be zero).

    Returns
    -------
    tuple of 9 float
        ``ax, ay, az`` (m/s^2), ``phi_ddot, theta_ddot, psi_ddot, alpha_ddot, beta_ddot``
        (rad/s^2) and the cable tension (N; negative means the cable could not stay taut).

    Notes
    -----
    The masses, the cable length and ``cos^2 alpha`` divide as products with their
    reciprocals, each computed once: four divisions beside the chain of dependent
    operations from the cable's angles through the tension to the accelerations, in
    place of fourteen on it. That chain sets what an RK4 step costs (its stages depend
    on each other). A product with a reciprocal is within about 1.5 ulp of the
    quotient, so the accelerations are the formulas' to the last bit or two; the
    Lagrange model, derived apart, agrees with them (``tests/test_newton_euler.py``).
    """
    m, mL, r, g, kl, kl2, cdl, Jx, Jy, Jz, kr = pp
    sf, cf, st, ct, sp, cp, sa, ca, sb, cb = trig
    vx, vy, vz, phid, thetad, psid, alphad, betad = rates
    U1, U2, U3, U4 = u[0], u[1], u[2], u[3]
    # the divisors' reciprocals, beside the chain of dependent operations (see Notes)
    im, imL, ir, icc = 1.0 / m, 1.0 / mL, 1.0 / r, 1.0 / (ca * ca)

    # --- translation: non-cable force on the quadrotor
    # (drag on the airspeed, v - wind, and the external force of the environment's row)
    R = rotation_sc(cf, sf, ct, st, cp, sp)
    Fx = U1 * R[2] - kl * (vx - d[D_WIND]) + d[D_FORCE_QUADROTOR]
    Fy = U1 * R[5] - kl * (vy - d[D_WIND + 1]) + d[D_FORCE_QUADROTOR + 1]
    Fz = U1 * R[8] - kl * (vz - d[D_WIND + 2]) - m * g + d[D_FORCE_QUADROTOR + 2]
    if drag and kl2 > 0.0:  # the optional quadratic drag on the airspeed
        sx, sy, sz = vx - d[D_WIND], vy - d[D_WIND + 1], vz - d[D_WIND + 2]
        k = kl2 * math.sqrt(sx * sx + sy * sy + sz * sz)
        Fx -= k * sx
        Fy -= k * sy
        Fz -= k * sz
    # external (non-cable, non-gravity) force on the load
    Gx, Gy, Gz = d[D_FORCE_LOAD], d[D_FORCE_LOAD + 1], d[D_FORCE_LOAD + 2]

    # --- cable tension from the constraint
    nx, ny, nz = cable_direction_sc(ca, sa, cb, sb)
    Jn = cable_jacobian_sc(ca, sa, cb, sb)
    ndx = Jn[0] * alphad + Jn[3] * betad
    ndy = Jn[1] * alphad + Jn[4] * betad
    ndz = Jn[2] * alphad + Jn[5] * betad
    nd2 = ndx * ndx + ndy * ndy + ndz * ndz
    if drag and cdl > 0.0:  # the load's drag on its airspeed, v_L - w with v_L = v - r n_dot
        rx = vx - r * ndx - d[D_WIND]
        ry = vy - r * ndy - d[D_WIND + 1]
        rz = vz - r * ndz - d[D_WIND + 2]
        k = cdl * math.sqrt(rx * rx + ry * ry + rz * rz)
        Gx -= k * rx
        Gy -= k * ry
        Gz -= k * rz
    mu = m * mL / (m + mL)
    # n . (a - a_L) = -r n . n_ddot = r |n_dot|^2, with m a = F - T n and
    # m_L a_L = T n + G - m_L g e3:
    # (written so that a calm row, G = 0, gives the calm formula's floats bit for bit)
    T = mu * (nx * Fx * im + ny * Fy * im + nz * (Fz * im + g) + r * nd2
              - (nx * Gx + ny * Gy + nz * Gz) * imL)

    ax = (Fx - T * nx) * im
    ay = (Fy - T * ny) * im
    az = (Fz - T * nz) * im
    aLx = (T * nx + Gx) * imL
    aLy = (T * ny + Gy) * imL
    aLz = (T * nz + Gz) * imL - g

    # --- cable angles: r n_ddot = a - a_L, n_ddot = Jn [add, bdd] + h
    h = cable_curvature_sc(ca, sa, cb, sb, alphad, betad)
    ex = (ax - aLx) * ir - h[0]
    ey = (ay - aLy) * ir - h[1]
    ez = (az - aLz) * ir - h[2]
    # the tangent vectors are orthogonal, |dn/dalpha| = 1, |dn/dbeta| = cos(alpha)
    alphadd = Jn[0] * ex + Jn[1] * ey + Jn[2] * ez
    betadd = (Jn[3] * ex + Jn[4] * ey + Jn[5] * ez) * icc

    # --- rotation: Euler's equation in the body frame
    phidd, thetadd, psidd = attitude_accelerations(cf, sf, ct, st, phid, thetad, psid,
                                                   U2, U3, U4, Jx, Jy, Jz, kr)
    return ax, ay, az, phidd, thetadd, psidd, alphadd, betadd, T


@njit(cache=True, error_model="numpy")
def ne_accelerations(q: np.ndarray, qd: np.ndarray, U: np.ndarray,
                     p: np.ndarray) -> tuple[np.ndarray, float]:
    """Generalized accelerations and cable tension (compiled, no input checks).

    Parameters
    ----------
    q, qd : ndarray, shape (8,)
        Generalized coordinates (m, rad) and their rates.
    U : ndarray, shape (4,)
        Thrust (N) and body torques (N m).
    p : ndarray
        Parameter array.

    Returns
    -------
    qdd : ndarray, shape (8,)
        Accelerations (m/s^2, rad/s^2).
    T : float
        Cable tension (N).
    """
    y = np.empty(N_STATE)
    y[:N_Q] = q
    y[N_Q:] = qd
    dy = np.empty(N_STATE)
    T = ne_derivative(0.0, y, (U[0], U[1], U[2], U[3]), ZERO_ROW, p, dy)
    return dy[N_Q:].copy(), T


class NewtonEulerModel(Model):
    """The Newton-Euler model of the 8-DOF system (see the module docstring).

    Parameters
    ----------
    params : Params
        Physical parameters.

    Attributes
    ----------
    params : Params
        The parameter set.
    p : ndarray
        The parameter array the compiled code reads.
    """

    name = "newton_euler"
    winch_model = "newton_euler_winch"
    layout = TAUT_CABLE
    derivative = staticmethod(ne_derivative)
