"""Frames and kinematics shared by every model, controller and report.

One source of truth for the rotation matrix (paper eq. 2), the Euler-rate matrices
(paper eqs. 3 and 4) and the cable direction of CONVENTIONS.md. All functions are compiled
with numba and callable from Python with floats.

Conventions
-----------
- ``R = Rz(psi) Ry(theta) Rx(phi)`` maps body to world (z up).
- ``eta_dot = P(phi, theta) omega`` and ``omega = W(phi, theta) eta_dot``, omega in the body
  frame.
- Cable unit vector from the load up to the quadrotor:
  ``n = Ry(beta) Rx(alpha) e3 = [cos a sin b, -sin a, cos a cos b]``; load at ``p - r n``.
"""

from __future__ import annotations

import math

import numpy as np

from slungload._jit import njit

__all__ = [
    "rotation",
    "rotation_tuple",
    "cable_direction_tuple",
    "cable_jacobian_tuple",
    "euler_rate_matrix",
    "body_rate_matrix",
    "body_rate_matrix_dot",
    "body_rates_tuple",
    "euler_rates_tuple",
    "body_rate_matrix_dot_tuple",
    "cable_curvature_tuple",
    "rotation_sc",
    "body_rates_sc",
    "euler_rates_sc",
    "body_rate_matrix_dot_sc",
    "cable_direction_sc",
    "cable_jacobian_sc",
    "cable_chart_rates",
    "cable_curvature_sc",
    "cable_direction",
    "cable_jacobian",
    "cable_direction_dot",
    "swing_angle",
    "swing_azimuth",
]


@njit(cache=True, error_model="numpy")
def rotation_tuple(phi: float, theta: float, psi: float) -> tuple:
    """Elements of the body-to-world rotation ``Rz(psi) Ry(theta) Rx(phi)`` (paper eq. 2).

    Allocation-free form for compiled hot loops.

    Parameters
    ----------
    phi, theta, psi : float
        Roll, pitch, yaw (rad).

    Returns
    -------
    tuple of 9 floats
        ``(R00, R01, R02, R10, R11, R12, R20, R21, R22)``, row-major.
    """
    return rotation_sc(math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
                       math.cos(psi), math.sin(psi))


@njit(cache=True, error_model="numpy")
def rotation_sc(cf: float, sf: float, ct: float, st: float, cp: float, sp: float) -> tuple:
    """:func:`rotation_tuple` from the cosines and sines of phi, theta, psi.

    Parameters
    ----------
    cf, sf : float
        Cosine and sine of the roll phi.
    ct, st : float
        Cosine and sine of the pitch theta.
    cp, sp : float
        Cosine and sine of the yaw psi.

    Returns
    -------
    tuple of 9 floats
        ``(R00, R01, R02, R10, R11, R12, R20, R21, R22)``, row-major.
    """
    return (
        ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,
        ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,
        -st, ct * sf, ct * cf,
    )


@njit(cache=True, error_model="numpy")
def rotation(phi: float, theta: float, psi: float) -> np.ndarray:
    """Body-to-world rotation matrix ``Rz(psi) Ry(theta) Rx(phi)`` (paper eq. 2).

    Parameters
    ----------
    phi, theta, psi : float
        Roll, pitch, yaw (rad).

    Returns
    -------
    ndarray, shape (3, 3)
    """
    e = rotation_tuple(phi, theta, psi)
    R = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            R[i, j] = e[3 * i + j]
    return R


@njit(cache=True, error_model="numpy")
def body_rates_tuple(phi: float, theta: float, phid: float, thetad: float,
                     psid: float) -> tuple:
    """Body angular velocity ``omega = W(phi, theta) eta_dot`` (rad/s), allocation-free.

    Parameters
    ----------
    phi, theta : float
        Roll and pitch (rad).
    phid, thetad, psid : float
        Euler-angle rates (rad/s).

    Returns
    -------
    tuple of 3 floats
        ``(omega_x, omega_y, omega_z)`` in the body frame (rad/s).
    """
    return body_rates_sc(math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
                         phid, thetad, psid)


@njit(cache=True, error_model="numpy")
def body_rates_sc(cf: float, sf: float, ct: float, st: float, phid: float, thetad: float,
                  psid: float) -> tuple:
    """:func:`body_rates_tuple` from the cosines and sines of phi and theta.

    Parameters
    ----------
    cf, sf : float
        Cosine and sine of the roll phi.
    ct, st : float
        Cosine and sine of the pitch theta.
    phid, thetad, psid : float
        Euler-angle rates (rad/s).

    Returns
    -------
    tuple of 3 floats
        ``(omega_x, omega_y, omega_z)`` in the body frame (rad/s).
    """
    return (phid - st * psid, cf * thetad + sf * ct * psid, -sf * thetad + cf * ct * psid)


@njit(cache=True, error_model="numpy")
def euler_rates_tuple(phi: float, theta: float, wx: float, wy: float, wz: float) -> tuple:
    """Euler-angle rates ``eta_dot = P(phi, theta) omega`` (paper eq. 4), allocation-free.

    Singular at theta = +-pi/2.

    Parameters
    ----------
    phi, theta : float
        Roll and pitch (rad).
    wx, wy, wz : float
        Body angular velocity (rad/s), or any body-frame vector to map.

    Returns
    -------
    tuple of 3 floats
        ``(phi_dot, theta_dot, psi_dot)`` (rad/s).
    """
    return euler_rates_sc(math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
                          wx, wy, wz)


@njit(cache=True, error_model="numpy")
def euler_rates_sc(cf: float, sf: float, ct: float, st: float, wx: float, wy: float,
                   wz: float) -> tuple:
    """:func:`euler_rates_tuple` from the cosines and sines of phi and theta.

    Parameters
    ----------
    cf, sf : float
        Cosine and sine of the roll phi.
    ct, st : float
        Cosine and sine of the pitch theta (``ct`` must not be 0).
    wx, wy, wz : float
        Body angular velocity (rad/s), or any body-frame vector to map.

    Returns
    -------
    tuple of 3 floats
        ``(phi_dot, theta_dot, psi_dot)`` (rad/s).
    """
    return (wx + (sf * wy + cf * wz) * st / ct, cf * wy - sf * wz, (sf * wy + cf * wz) / ct)


@njit(cache=True, error_model="numpy")
def body_rate_matrix_dot_tuple(phi: float, theta: float, phid: float,
                               thetad: float) -> tuple:
    """Elements of ``dW/dt`` (1/s), row-major, allocation-free.

    Parameters
    ----------
    phi, theta : float
        Roll and pitch (rad).
    phid, thetad : float
        Their rates (rad/s).

    Returns
    -------
    tuple of 9 floats
    """
    return body_rate_matrix_dot_sc(math.cos(phi), math.sin(phi), math.cos(theta),
                                   math.sin(theta), phid, thetad)


@njit(cache=True, error_model="numpy")
def body_rate_matrix_dot_sc(cf: float, sf: float, ct: float, st: float, phid: float,
                            thetad: float) -> tuple:
    """:func:`body_rate_matrix_dot_tuple` from the cosines and sines of phi and theta.

    Parameters
    ----------
    cf, sf : float
        Cosine and sine of the roll phi.
    ct, st : float
        Cosine and sine of the pitch theta.
    phid, thetad : float
        Roll and pitch rates (rad/s).

    Returns
    -------
    tuple of 9 floats
        Elements of ``dW/dt`` (1/s), row-major.
    """
    return (
        0.0, 0.0, -ct * thetad,
        0.0, -sf * phid, cf * ct * phid - sf * st * thetad,
        0.0, -cf * phid, -sf * ct * phid - cf * st * thetad,
    )


@njit(cache=True, error_model="numpy")
def euler_rate_matrix(phi: float, theta: float) -> np.ndarray:
    """``P`` of paper eq. 4: ``eta_dot = P omega`` (singular at theta = +-pi/2).

    Parameters
    ----------
    phi, theta : float
        Roll and pitch (rad).

    Returns
    -------
    ndarray, shape (3, 3)
    """
    P = np.empty((3, 3))
    for j in range(3):
        c = euler_rates_tuple(phi, theta, 1.0 * (j == 0), 1.0 * (j == 1), 1.0 * (j == 2))
        for i in range(3):
            P[i, j] = c[i]
    return P


@njit(cache=True, error_model="numpy")
def body_rate_matrix(phi: float, theta: float) -> np.ndarray:
    """``W = P^-1``: body angular velocity ``omega = W eta_dot``.

    Parameters
    ----------
    phi, theta : float
        Roll and pitch (rad).

    Returns
    -------
    ndarray, shape (3, 3)
    """
    W = np.empty((3, 3))
    for j in range(3):
        c = body_rates_tuple(phi, theta, 1.0 * (j == 0), 1.0 * (j == 1), 1.0 * (j == 2))
        for i in range(3):
            W[i, j] = c[i]
    return W


@njit(cache=True, error_model="numpy")
def body_rate_matrix_dot(phi: float, theta: float, phid: float, thetad: float) -> np.ndarray:
    """Time derivative of :func:`body_rate_matrix` (1/s).

    Parameters
    ----------
    phi, theta : float
        Roll and pitch (rad).
    phid, thetad : float
        Their rates (rad/s).

    Returns
    -------
    ndarray, shape (3, 3)
    """
    e = body_rate_matrix_dot_tuple(phi, theta, phid, thetad)
    Wd = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            Wd[i, j] = e[3 * i + j]
    return Wd


@njit(cache=True, error_model="numpy")
def cable_direction_tuple(alpha: float, beta: float) -> tuple:
    """Allocation-free :func:`cable_direction`: ``(n_x, n_y, n_z)``.

    Parameters
    ----------
    alpha, beta : float
        Cable angles (rad).

    Returns
    -------
    tuple of 3 floats
        ``(n_x, n_y, n_z)``, the unit vector from the load up to the quadrotor.
    """
    return cable_direction_sc(math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta))


@njit(cache=True, error_model="numpy")
def cable_direction_sc(ca: float, sa: float, cb: float, sb: float) -> tuple:
    """:func:`cable_direction_tuple` from the cosines and sines of alpha and beta.

    Parameters
    ----------
    ca, sa : float
        Cosine and sine of the cable angle alpha.
    cb, sb : float
        Cosine and sine of the cable angle beta.

    Returns
    -------
    tuple of 3 floats
        ``(n_x, n_y, n_z)``.
    """
    return (ca * sb, -sa, ca * cb)


@njit(cache=True, error_model="numpy")
def cable_direction(alpha: float, beta: float) -> np.ndarray:
    """Unit vector from the load up to the quadrotor, ``Ry(beta) Rx(alpha) e3``.

    Parameters
    ----------
    alpha, beta : float
        Cable angles (rad); hanging straight down is alpha = beta = 0.

    Returns
    -------
    ndarray, shape (3,)
    """
    nx, ny, nz = cable_direction_tuple(alpha, beta)
    n = np.empty(3)
    n[0] = nx
    n[1] = ny
    n[2] = nz
    return n


@njit(cache=True, error_model="numpy")
def cable_jacobian_tuple(alpha: float, beta: float) -> tuple:
    """Allocation-free :func:`cable_jacobian`: ``(dn/dalpha (3), dn/dbeta (3))`` flattened.

    Parameters
    ----------
    alpha, beta : float
        Cable angles (rad).

    Returns
    -------
    tuple of 6 floats
        ``dn/dalpha`` then ``dn/dbeta`` (1/rad).
    """
    return cable_jacobian_sc(math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta))


@njit(cache=True, error_model="numpy")
def cable_jacobian_sc(ca: float, sa: float, cb: float, sb: float) -> tuple:
    """:func:`cable_jacobian_tuple` from the cosines and sines of alpha and beta.

    Parameters
    ----------
    ca, sa : float
        Cosine and sine of the cable angle alpha.
    cb, sb : float
        Cosine and sine of the cable angle beta.

    Returns
    -------
    tuple of 6 floats
        ``dn/dalpha`` then ``dn/dbeta`` (1/rad).
    """
    return (-sa * sb, -ca, -sa * cb, ca * cb, 0.0, -ca * sb)


@njit(cache=True, error_model="numpy")
def cable_chart_rates(alpha: float, beta: float, ndx: float, ndy: float,
                      ndz: float) -> tuple:
    """The cable angles' rates from the direction's rate: the inverse of the chart.

    ``n_dot = (dn/dalpha) alpha_dot + (dn/dbeta) beta_dot``; the two tangent vectors are
    orthogonal, with squared lengths 1 and ``cos(alpha)^2``, so each rate is ``n_dot``'s
    part along its vector (exact for ``n_dot`` across ``n``, as a unit vector's rate is).

    Parameters
    ----------
    alpha, beta : float
        The cable angles (rad).
    ndx, ndy, ndz : float
        The rate of the cable direction n (1/s).

    Returns
    -------
    tuple of 2 floats
        ``(alpha_dot, beta_dot)`` (rad/s); beta_dot 0 at ``cos(alpha) = 0`` (the chart's
        pole, where beta has no meaning).
    """
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    Jn = cable_jacobian_sc(ca, sa, cb, sb)
    alpha_dot = Jn[0] * ndx + Jn[1] * ndy + Jn[2] * ndz
    beta_dot = (Jn[3] * ndx + Jn[4] * ndy + Jn[5] * ndz) / (ca * ca) if ca > 0.0 else 0.0
    return alpha_dot, beta_dot


@njit(cache=True, error_model="numpy")
def cable_jacobian(alpha: float, beta: float) -> np.ndarray:
    """Columns ``dn/dalpha`` and ``dn/dbeta`` of the cable direction (1/rad).

    The columns are orthogonal, of norms 1 and cos(alpha).

    Parameters
    ----------
    alpha, beta : float
        Cable angles (rad).

    Returns
    -------
    ndarray, shape (3, 2)
    """
    e = cable_jacobian_tuple(alpha, beta)
    Jn = np.empty((3, 2))
    for i in range(3):
        Jn[i, 0] = e[i]
        Jn[i, 1] = e[3 + i]
    return Jn


@njit(cache=True, error_model="numpy")
def cable_direction_dot(alpha: float, beta: float, alphad: float, betad: float) -> np.ndarray:
    """Time derivative of :func:`cable_direction` (1/s).

    Parameters
    ----------
    alpha, beta : float
        Cable angles (rad).
    alphad, betad : float
        Their rates (rad/s).

    Returns
    -------
    ndarray, shape (3,)
    """
    Jn = cable_jacobian(alpha, beta)
    return Jn[:, 0] * alphad + Jn[:, 1] * betad


@njit(cache=True, error_model="numpy")
def cable_curvature_tuple(alpha: float, beta: float, alphad: float, betad: float) -> tuple:
    """The velocity part of the cable direction's second derivative (1/s^2).

    ``n_ddot = dn/dalpha alpha_ddot + dn/dbeta beta_ddot + h`` with
    ``h = n_aa alphad^2 + 2 n_ab alphad betad + n_bb betad^2``.

    Parameters
    ----------
    alpha, beta : float
        Cable angles (rad).
    alphad, betad : float
        Their rates (rad/s).

    Returns
    -------
    tuple of 3 floats
        ``h`` (1/s^2).
    """
    return cable_curvature_sc(math.cos(alpha), math.sin(alpha), math.cos(beta),
                              math.sin(beta), alphad, betad)


@njit(cache=True, error_model="numpy")
def cable_curvature_sc(ca: float, sa: float, cb: float, sb: float, alphad: float,
                       betad: float) -> tuple:
    """:func:`cable_curvature_tuple` from the cosines and sines of alpha and beta.

    Parameters
    ----------
    ca, sa : float
        Cosine and sine of the cable angle alpha.
    cb, sb : float
        Cosine and sine of the cable angle beta.
    alphad, betad : float
        Cable angle rates (rad/s).

    Returns
    -------
    tuple of 3 floats
        ``h`` (1/s^2).
    """
    aa = alphad * alphad
    ab = 2.0 * alphad * betad
    bb = betad * betad
    # n_aa = -n, n_ab = [-sa cb, 0, sa sb], n_bb = [-ca sb, 0, -ca cb]
    return (
        -ca * sb * aa - sa * cb * ab - ca * sb * bb,
        sa * aa,
        -ca * cb * aa + sa * sb * ab - ca * cb * bb,
    )


@njit(cache=True, error_model="numpy")
def swing_angle(alpha: float, beta: float) -> float:
    """Angle of the cable from the downward vertical, ``arccos(cos a cos b)`` (rad).

    Parameters
    ----------
    alpha, beta : float
        Cable angles (rad).

    Returns
    -------
    float
        Swing angle in [0, pi] (rad).
    """
    c = math.cos(alpha) * math.cos(beta)
    if c > 1.0:
        c = 1.0
    elif c < -1.0:
        c = -1.0
    return math.acos(c)


@njit(cache=True, error_model="numpy")
def swing_azimuth(alpha: float, beta: float) -> float:
    """Azimuth of the cable direction in the horizontal plane, ``atan2(n_y, n_x)`` (rad).

    Parameters
    ----------
    alpha, beta : float
        Cable angles (rad).

    Returns
    -------
    float
        Azimuth in [-pi, pi] (rad).
    """
    return math.atan2(-math.sin(alpha), math.cos(alpha) * math.sin(beta))
