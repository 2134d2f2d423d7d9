"""The free state: the slack cable's free flight, the jerk that ends it, the chart-free taut cable.

A taut-cable model (:mod:`slungload.models.base`) holds the load on the sphere of radius
r; the hybrid cable (:mod:`slungload.sim.hybrid`) leaves the sphere when the tension
would go negative. Then the two bodies fly apart, each under its own forces:

- quadrotor, a free rigid body: ``m a = U1 R e3 - k_l (v - w) - k_l2 |v - w| (v - w)
  - m g e3 + F_q``, and Euler's equation as in the taut models (the cable is attached at
  the centre of mass, so it never exerted a torque);
- load, a point mass: ``m_L a_L = -m_L g e3 - 1/2 rho C_d A |v_L - w| (v_L - w) + F_L``.

The free state is the taut state's 16 entries, with the quadrotor's as they are and the
cable's four (alpha, beta and their rates) kept as *outputs*: the direction from the load
to the quadrotor and its rate in the same chart (so that a controller and the record read
it as before), followed by the load's position and velocity (:data:`LOAD_X`,
:data:`LOAD_V`): 22 values.

The same state, with the tension added (:func:`sphere_derivative`), is a taut cable
written without the (alpha, beta) chart: the simulator flies it so where the chart is
singular (a horizontal cable along y, alpha = +-90 deg), and returns to the model's own
coordinates once away from there.

When the distance reaches r with the bodies moving apart, the cable jerks taut: an
impulse ``J`` along it, equal and opposite on the two bodies (so the total momentum is
kept), with Newton's restitution ``e`` on the relative speed along the cable ``v_r``:
``J = (1 + e) mu v_r``, ``mu = m m_L / (m + m_L)``. It takes ``(1 - e**2) mu v_r**2 / 2``
of kinetic energy, all of it for ``e = 0`` (inelastic, the default: the cable is then
taut and the load back on the sphere). For ``e > 0`` the load rebounds and flies free
again.
"""

from __future__ import annotations

import math

import numpy as np

from slungload._jit import njit
from slungload.environment.base import D_FORCE_LOAD, D_FORCE_QUADROTOR, D_WIND
from slungload.frames import (
    cable_chart_rates,
    cable_direction_sc,
    cable_jacobian_sc,
    rotation_sc,
)
from slungload.models.newton_euler import attitude_accelerations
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
    THETA,
    THETA_DOT,
    VX,
    VY,
    VZ,
    X,
    Y,
    Z,
)
from slungload.params import (
    I_CDL,
    I_G,
    I_JX,
    I_JY,
    I_JZ,
    I_KL,
    I_KL2,
    I_KR,
    I_M,
    I_ML,
    I_R,
)
from slungload.trig import sincos

__all__ = ["N_FREE", "LOAD_X", "LOAD_V", "free_derivative", "sphere_derivative",
           "onto_sphere", "leave_sphere", "chart", "separation", "jerk", "taut_load",
           "cable_end", "load_position_sc"]

#: First index of the load's position and of its velocity in the free state.
LOAD_X = N_STATE
LOAD_V = N_STATE + 3
#: Length of the free state.
N_FREE = N_STATE + 6


@njit(cache=True, error_model="numpy", inline="always")
def _line(c: np.ndarray) -> tuple:
    """The distance from the quadrotor to the load (m) and the unit vector along it."""
    rx, ry, rz = c[LOAD_X] - c[X], c[LOAD_X + 1] - c[Y], c[LOAD_X + 2] - c[Z]
    dist = math.sqrt(rx * rx + ry * ry + rz * rz)
    return dist, rx / dist, ry / dist, rz / dist


@njit(cache=True, error_model="numpy", inline="always")
def free_derivative(t: float, c: np.ndarray, u: tuple, d: tuple, p: np.ndarray,
                    dc: np.ndarray) -> float:
    """Derivative of the free state: both bodies in free flight (see the module).

    Parameters
    ----------
    t : float
        Time (s); autonomous.
    c : ndarray, shape (N_FREE,)
        The free state (SI units, rad).
    u : tuple of 4 float
        Thrust (N) and body torques (N m) delivered.
    d : tuple of N_D float
        External-input row (:mod:`slungload.environment.base`).
    p : ndarray
        Parameter array (``Params.to_array()``).
    dc : ndarray, shape (N_FREE,)
        Output: the derivative; zero for the cable's output entries (kept by
        :func:`chart`).

    Returns
    -------
    float
        The tension: 0 (N).
    """
    m, mL, g = p[I_M], p[I_ML], p[I_G]
    kl, kl2, cdl = p[I_KL], p[I_KL2], p[I_CDL]
    cf, sf = math.cos(c[PHI]), math.sin(c[PHI])
    ct, st = math.cos(c[THETA]), math.sin(c[THETA])
    R = rotation_sc(cf, sf, ct, st, math.cos(c[PSI]), math.sin(c[PSI]))
    sx, sy, sz = c[VX] - d[D_WIND], c[VY] - d[D_WIND + 1], c[VZ] - d[D_WIND + 2]
    k = kl + kl2 * math.sqrt(sx * sx + sy * sy + sz * sz)
    dc[VX] = (u[0] * R[2] - k * sx + d[D_FORCE_QUADROTOR]) / m
    dc[VY] = (u[0] * R[5] - k * sy + d[D_FORCE_QUADROTOR + 1]) / m
    dc[VZ] = (u[0] * R[8] - k * sz + d[D_FORCE_QUADROTOR + 2]) / m - g
    phidd, thetadd, psidd = attitude_accelerations(
        cf, sf, ct, st, c[PHI_DOT], c[THETA_DOT], c[PSI_DOT], u[1], u[2], u[3],
        p[I_JX], p[I_JY], p[I_JZ], p[I_KR])
    dc[PHI_DOT], dc[THETA_DOT], dc[PSI_DOT] = phidd, thetadd, psidd
    for i in range(6):
        dc[i] = c[N_Q + i]
    dc[ALPHA] = dc[BETA] = dc[ALPHA_DOT] = dc[BETA_DOT] = 0.0
    lx, ly, lz = (c[LOAD_V] - d[D_WIND], c[LOAD_V + 1] - d[D_WIND + 1],
                  c[LOAD_V + 2] - d[D_WIND + 2])
    kL = cdl * math.sqrt(lx * lx + ly * ly + lz * lz)
    for i in range(3):
        dc[LOAD_X + i] = c[LOAD_V + i]
    dc[LOAD_V] = (d[D_FORCE_LOAD] - kL * lx) / mL
    dc[LOAD_V + 1] = (d[D_FORCE_LOAD + 1] - kL * ly) / mL
    dc[LOAD_V + 2] = (d[D_FORCE_LOAD + 2] - kL * lz) / mL - g
    return 0.0


@njit(cache=True, error_model="numpy", inline="always")
def sphere_derivative(t: float, c: np.ndarray, u: tuple, d: tuple, p: np.ndarray,
                      dc: np.ndarray) -> float:
    """Derivative of the free state with the cable taut: free flight plus the tension.

    The chart-free taut cable: with ``u`` the unit vector from the quadrotor to the load
    and ``w = v_L - v``, holding ``|p_L - p|`` constant takes ``u . (a_L - a) = -|w|^2 /
    |p_L - p|``, so the tension ``T`` that joins the free accelerations (``+T u / m`` on
    the quadrotor, ``-T u / m_L`` on the load) is ``mu (u . (a_L - a)_free + |w|^2 /
    |p_L - p|)``, ``mu = m m_L / (m + m_L)``: the Newton-Euler model's tension, written
    without angles.

    Parameters
    ----------
    t, c, u, d, p, dc
        As for :func:`free_derivative`.

    Returns
    -------
    float
        The tension (N); negative if the cable could not stay taut.
    """
    m, mL = p[I_M], p[I_ML]
    free_derivative(t, c, u, d, p, dc)
    dist, ux, uy, uz = _line(c)
    wx, wy, wz = c[LOAD_V] - c[VX], c[LOAD_V + 1] - c[VY], c[LOAD_V + 2] - c[VZ]
    along = (ux * (dc[LOAD_V] - dc[VX]) + uy * (dc[LOAD_V + 1] - dc[VY])
             + uz * (dc[LOAD_V + 2] - dc[VZ]))
    T = m * mL / (m + mL) * (along + (wx * wx + wy * wy + wz * wz) / dist)
    dc[VX] += T * ux / m
    dc[VY] += T * uy / m
    dc[VZ] += T * uz / m
    dc[LOAD_V] -= T * ux / mL
    dc[LOAD_V + 1] -= T * uy / mL
    dc[LOAD_V + 2] -= T * uz / mL
    return T


@njit(cache=True, error_model="numpy")
def onto_sphere(c: np.ndarray, p: np.ndarray) -> None:
    """Put a taut free state back on the sphere, keeping the centre of mass's motion.

    The load is placed at exactly r from the quadrotor along their line and the relative
    velocity along the line is removed, both moved so that the centre of mass's position
    and velocity do not change (the total momentum is kept): this removes the drift of the
    integrated constraint, of the order of the RK4 step's error.

    Parameters
    ----------
    c : ndarray, shape (N_FREE,)
        The free state, changed in place.
    p : ndarray
        Parameter array.
    """
    m, mL, r = p[I_M], p[I_ML], p[I_R]
    fq, fl = mL / (m + mL), m / (m + mL)
    dist, ux, uy, uz = _line(c)
    gap = r - dist
    c[X] -= fq * gap * ux
    c[Y] -= fq * gap * uy
    c[Z] -= fq * gap * uz
    c[LOAD_X] += fl * gap * ux
    c[LOAD_X + 1] += fl * gap * uy
    c[LOAD_X + 2] += fl * gap * uz
    wr = ((c[LOAD_V] - c[VX]) * ux + (c[LOAD_V + 1] - c[VY]) * uy
          + (c[LOAD_V + 2] - c[VZ]) * uz)
    c[VX] += fq * wr * ux
    c[VY] += fq * wr * uy
    c[VZ] += fq * wr * uz
    c[LOAD_V] -= fl * wr * ux
    c[LOAD_V + 1] -= fl * wr * uy
    c[LOAD_V + 2] -= fl * wr * uz


@njit(cache=True, error_model="numpy", inline="always")
def load_position_sc(x: float, y: float, z: float, r: float, nx: float, ny: float,
                     nz: float) -> tuple:
    """The load's position ``p - r n`` on a taut cable, from scalars (the one formula:
    :func:`cable_end`, and the lanes' metrics in :mod:`slungload.sim.lanes`).

    Parameters
    ----------
    x, y, z : float
        The quadrotor's position (m).
    r : float
        Cable length (m).
    nx, ny, nz : float
        The cable's unit direction from the load to the quadrotor
        (:func:`slungload.frames.cable_direction_sc`).

    Returns
    -------
    tuple of 3 float
        The load's position (m), world frame.
    """
    return x - r * nx, y - r * ny, z - r * nz


@njit(cache=True, error_model="numpy")
def cable_end(y: np.ndarray, r: float, r_dot: float, v: int, out: np.ndarray) -> None:
    """The load's position ``p - r n`` and velocity ``v - r_dot n - r n_dot``.

    The one formula of the load's place on a taut cable, for a cable of fixed length
    (:func:`taut_load`) and for the winch's (:func:`slungload.models.winch.winch_load`).

    Parameters
    ----------
    y : ndarray
        A taut state: the eight coordinates first, their rates from index ``v``.
    r, r_dot : float
        Cable length (m) and its rate (m/s).
    v : int
        Where the rates start in y (``N_Q``, or 9 with a winch).
    out : ndarray, shape (>= 6,)
        Output: position (m) and velocity (m/s), world frame.
    """
    sa, ca = sincos(y[ALPHA])
    sb, cb = sincos(y[BETA])
    nx, ny, nz = cable_direction_sc(ca, sa, cb, sb)
    Jn = cable_jacobian_sc(ca, sa, cb, sb)
    ad, bd = y[v + ALPHA], y[v + BETA]
    out[0], out[1], out[2] = load_position_sc(y[X], y[Y], y[Z], r, nx, ny, nz)
    out[3] = y[v] - r_dot * nx - r * (Jn[0] * ad + Jn[3] * bd)
    out[4] = y[v + 1] - r_dot * ny - r * (Jn[1] * ad + Jn[4] * bd)
    out[5] = y[v + 2] - r_dot * nz - r * (Jn[2] * ad + Jn[5] * bd)


@njit(cache=True, error_model="numpy", inline="always")
def taut_load(y: np.ndarray, r: float, out: np.ndarray) -> None:
    """The load's position ``p - r n`` and velocity ``v - r n_dot`` of a taut state.

    Parameters
    ----------
    y : ndarray, shape (>= N_STATE,)
        A taut state.
    r : float
        Cable length (m).
    out : ndarray, shape (6,)
        Output: position (m) and velocity (m/s), world frame.
    """
    cable_end(y, r, 0.0, N_Q, out)


@njit(cache=True, error_model="numpy")
def leave_sphere(c: np.ndarray, r: float) -> None:
    """Make a taut state free: write the load's position and velocity after it.

    Parameters
    ----------
    c : ndarray, shape (N_FREE,)
        Its first N_STATE entries a taut state; the load's entries are written.
    r : float
        Cable length (m).
    """
    taut_load(c, r, c[LOAD_X:])


@njit(cache=True, error_model="numpy")
def separation(c: np.ndarray) -> tuple:
    """Distance between the bodies and the relative speed along the line between them.

    Parameters
    ----------
    c : ndarray, shape (N_FREE,)
        A free state.

    Returns
    -------
    tuple (float, float)
        ``|p_L - p|`` (m) and ``(v_L - v) . (p_L - p) / |p_L - p|`` (m/s, > 0 when they
        move apart).
    """
    rx, ry, rz = c[LOAD_X] - c[X], c[LOAD_X + 1] - c[Y], c[LOAD_X + 2] - c[Z]
    dist = math.sqrt(rx * rx + ry * ry + rz * rz)
    if dist == 0.0:
        return 0.0, 0.0
    wx, wy, wz = c[LOAD_V] - c[VX], c[LOAD_V + 1] - c[VY], c[LOAD_V + 2] - c[VZ]
    return dist, (wx * rx + wy * ry + wz * rz) / dist


@njit(cache=True, error_model="numpy")
def chart(c: np.ndarray) -> None:
    """Write the cable's output entries of a free state from the bodies' positions.

    ``n = (p - p_L) / |p - p_L|`` in the (alpha, beta) chart, ``alpha = -asin(n_y)``,
    ``beta = atan2(n_x, n_z)`` taken within pi of the state's previous beta (so that beta
    runs on continuously, as the chart's own integration does, rather than jump by
    2 pi), and their rates from ``n_dot`` (its part across ``n`` over the distance) on the
    chart's tangent vectors. Left as they are when the bodies touch (no direction).

    Parameters
    ----------
    c : ndarray, shape (N_FREE,)
        A free state; its ALPHA, BETA, ALPHA_DOT, BETA_DOT entries are written.
    """
    dist, ux, uy, uz = _line(c)
    if not dist > 0.0:
        return
    nx, ny, nz = -ux, -uy, -uz
    wx, wy, wz = c[VX] - c[LOAD_V], c[VY] - c[LOAD_V + 1], c[VZ] - c[LOAD_V + 2]
    along = wx * nx + wy * ny + wz * nz
    ndx, ndy, ndz = ((wx - along * nx) / dist, (wy - along * ny) / dist,
                     (wz - along * nz) / dist)
    alpha = -math.asin(min(1.0, max(-1.0, ny)))
    beta = math.atan2(nx, nz)
    prev = c[BETA]
    if math.isfinite(prev):  # the turn beta is on: no 2 pi jump
        beta += 2.0 * math.pi * math.floor((prev - beta) / (2.0 * math.pi) + 0.5)
    c[ALPHA] = alpha
    c[BETA] = beta
    c[ALPHA_DOT], c[BETA_DOT] = cable_chart_rates(alpha, beta, ndx, ndy, ndz)


@njit(cache=True, error_model="numpy")
def jerk(c: np.ndarray, p: np.ndarray, e: float, v_end: float) -> bool:
    """The cable jerks taut: the impulse along it, and whether it stays taut.

    Applies ``J = (1 + e) mu v_r`` along the cable (see the module) to a free state whose
    bodies are ``r`` apart and moving apart (``v_r > 0``; otherwise nothing happens and
    the cable stays slack: it never pushes). With ``e = 0``, or when the
    rebound speed ``e v_r`` is below ``v_end`` (a bounce too small to leave the sphere
    within a step, which would otherwise repeat without end), the load stays on the
    sphere: it is placed at exactly ``r`` along the line and the chart entries are
    written, so that the first N_STATE entries are a taut state.

    Parameters
    ----------
    c : ndarray, shape (N_FREE,)
        The free state, changed in place.
    p : ndarray
        Parameter array.
    e : float
        Restitution, in [0, 1].
    v_end : float
        Rebound speed (m/s) below which the cable stays taut.

    Returns
    -------
    bool
        True if the cable is taut afterwards.
    """
    m, mL, r = p[I_M], p[I_ML], p[I_R]
    dist, v_r = separation(c)
    if not v_r > 0.0:  # a cable never pushes
        return False
    _, ux, uy, uz = _line(c)
    taut = e * v_r < v_end
    impulse = (1.0 if taut else 1.0 + e) * m * mL / (m + mL) * v_r
    c[VX] += impulse / m * ux
    c[VY] += impulse / m * uy
    c[VZ] += impulse / m * uz
    c[LOAD_V] -= impulse / mL * ux
    c[LOAD_V + 1] -= impulse / mL * uy
    c[LOAD_V + 2] -= impulse / mL * uz
    if taut:  # on the sphere exactly (the crossing was found to round-off)
        c[LOAD_X] = c[X] + r * ux
        c[LOAD_X + 1] = c[Y] + r * uy
        c[LOAD_X + 2] = c[Z] + r * uz
    chart(c)
    return taut
