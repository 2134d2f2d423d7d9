"""The paper's ninth coordinate: the cable length r, paid out and hauled in by a winch.

The paper writes r as a generalized coordinate with the cable force of eq. 9 as an input
and 9 x 9 Lagrange matrices (eqs. 13 to 17), then fixes r. Here both models of the 9-DOF
system, ``q = [x, y, z, phi, theta, psi, alpha, beta, r]``, with the winch's pull on the
cable ``T_w`` (N; the cable is massless, so it is the cable's tension) as the fifth input:

- :func:`lagrange_winch_accelerations`: from the Lagrangian with r free, derived with
  SymPy (:mod:`slungload.models.lagrange_derivation` with ``winch=True``, generated into
  ``_lagrange_winch_generated.py``): ``M qdd = B U + D - V - G + E d + C T_w``;
- :func:`ne_winch_accelerations`: Newton-Euler by hand. With ``p_L = p - r n``,
  ``a_L = a - r_dd n - 2 r_d n_d - r n_dd``, the quadrotor's ``m a = F - T_w n`` and the
  load's ``m_L a_L = T_w n + F_L - m_L g e3`` give ``b = r_dd n + r n_dd = a - 2 r_d n_d
  - a_L``; along n (``n . n_dd = -|n_d|^2``) ``r_dd = n . b + r |n_d|^2``, and across it
  the cable angles as in the 8-DOF model with ``b / r`` for ``(a - a_L) / r``.

Held at its length (``r_d = 0`` and ``T_w`` the 8-DOF model's tension) the 9-DOF system is
the 8-DOF one: ``r_dd = 0`` and the same accelerations (a test, to 1e-12).

The external-input row ``d`` acts as in the 8-DOF models: the wind through the
quadrotor's drag (``k_l``, and ``k_l2`` if set) and the load's drag, forces on the
quadrotor and the load.

The compiled kernels :func:`ne_winch_derivative` and :func:`lagrange_winch_derivative`
follow the model contract (:mod:`slungload.models.base`) on the 18 states of
:data:`~slungload.models.state.WINCH_CABLE`, and read the winch's pull from the parameter
array's last entry, ``p[I_WINCH_FORCE]``: :class:`NewtonEulerWinchModel` and
:class:`LagrangeWinchModel` carry that slot, which the simulator's winch servo
(:mod:`slungload.models.winch_servo`) writes at every control instant and holds over the
period, as the rotors' command is held. They return ``T_w`` as the cable's tension. They
are compiled once and called, not inlined into the simulator's loop, so that registering
them adds nothing to the compile of the taut models' loop.
"""

from __future__ import annotations

import math

import numpy as np

from slungload import validation as check
from slungload._jit import njit
from slungload.environment.base import D_FORCE_LOAD, D_FORCE_QUADROTOR, D_WIND, N_D
from slungload.frames import (
    cable_curvature_sc,
    cable_direction_sc,
    cable_jacobian_sc,
    rotation_sc,
)
from slungload.models import _lagrange_winch_generated as gen
from slungload.models.base import Model
from slungload.models.newton_euler import attitude_accelerations
from slungload.models.slack import cable_end
from slungload.models.state import (
    ALPHA,
    BETA,
    N_Q_WINCH,
    N_STATE_WINCH,
    PHI,
    PSI,
    THETA,
    WINCH_CABLE,
    R,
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
    N_PARAM_ARRAY,
    Params,
)

__all__ = ["N_Q_WINCH", "I_WINCH_FORCE", "ne_winch_derivative", "lagrange_winch_derivative",
           "ne_winch_accelerations", "lagrange_winch_accelerations", "winch_energy",
           "winch_load", "WinchModel", "NewtonEulerWinchModel", "LagrangeWinchModel",
           "winch_params"]

#: Where the winch's pull T_w (N) sits in a winch model's parameter array: after the
#: plant's parameters (:data:`slungload.params.N_PARAM_ARRAY`).
I_WINCH_FORCE = N_PARAM_ARRAY
_V = N_Q_WINCH  # where the rates start


def winch_params(params: Params, T_w: float = 0.0) -> np.ndarray:
    """The parameter array of a winch model: the plant's, then the winch's pull.

    Parameters
    ----------
    params : Params
        The plant.
    T_w : float
        The winch's pull on the cable (N).

    Returns
    -------
    ndarray, shape (N_PARAM_ARRAY + 1,)
        ``params.to_array()`` with ``T_w`` at :data:`I_WINCH_FORCE`.
    """
    return np.append(params.to_array(), float(T_w))


@njit(cache=True, error_model="numpy")
def ne_winch_derivative(t: float, y: np.ndarray, u: tuple, d: tuple, p: np.ndarray,
                        dy: np.ndarray) -> float:
    """State derivative of the 9-DOF system, Newton-Euler (the kernel; see the module).

    Parameters
    ----------
    t : float
        Time (s); the model is autonomous.
    y : ndarray, shape (18,)
        State ``[q, q_dot]``, ``q = [x, y, z, phi, theta, psi, alpha, beta, r]`` (m, rad).
    u : tuple of 4 float
        Thrust (N) and body torques (N m).
    d : tuple of N_D float
        External-input row (:mod:`slungload.environment.base`).
    p : ndarray, shape (N_PARAM_ARRAY + 1,)
        Parameter array with the winch's pull T_w (N) last (:func:`winch_params`).
    dy : ndarray, shape (18,)
        Output: ``[q_dot, q_ddot]``.

    Returns
    -------
    float
        The cable's tension, T_w (N).
    """
    m, mL, g, Tw = p[I_M], p[I_ML], p[I_G], p[I_WINCH_FORCE]
    r, rd = y[R], y[_V + R]
    vx, vy, vz = y[_V], y[_V + 1], y[_V + 2]
    ad, bd = y[_V + ALPHA], y[_V + BETA]
    ca, sa = math.cos(y[ALPHA]), math.sin(y[ALPHA])
    cb, sb = math.cos(y[BETA]), math.sin(y[BETA])
    cf, sf = math.cos(y[PHI]), math.sin(y[PHI])
    ct, st = math.cos(y[THETA]), math.sin(y[THETA])
    Rm = rotation_sc(cf, sf, ct, st, math.cos(y[PSI]), math.sin(y[PSI]))
    wx, wy, wz = d[D_WIND], d[D_WIND + 1], d[D_WIND + 2]
    kl = p[I_KL]
    Fx = u[0] * Rm[2] - kl * (vx - wx) + d[D_FORCE_QUADROTOR]
    Fy = u[0] * Rm[5] - kl * (vy - wy) + d[D_FORCE_QUADROTOR + 1]
    Fz = u[0] * Rm[8] - kl * (vz - wz) - m * g + d[D_FORCE_QUADROTOR + 2]
    if p[I_KL2] > 0.0:  # the quadrotor's quadratic drag on its airspeed
        k = p[I_KL2] * math.sqrt((vx - wx) ** 2 + (vy - wy) ** 2 + (vz - wz) ** 2)
        Fx -= k * (vx - wx)
        Fy -= k * (vy - wy)
        Fz -= k * (vz - wz)
    nx, ny, nz = cable_direction_sc(ca, sa, cb, sb)
    Jn = cable_jacobian_sc(ca, sa, cb, sb)
    ndx = Jn[0] * ad + Jn[3] * bd
    ndy = Jn[1] * ad + Jn[4] * bd
    ndz = Jn[2] * ad + Jn[5] * bd
    Gx, Gy, Gz = d[D_FORCE_LOAD], d[D_FORCE_LOAD + 1], d[D_FORCE_LOAD + 2]
    if p[I_CDL] > 0.0:  # the load's drag, v_L = v - r_d n - r n_d
        sx = vx - rd * nx - r * ndx - wx
        sy = vy - rd * ny - r * ndy - wy
        sz = vz - rd * nz - r * ndz - wz
        k = p[I_CDL] * math.sqrt(sx * sx + sy * sy + sz * sz)
        Gx -= k * sx
        Gy -= k * sy
        Gz -= k * sz
    # m a = F - T_w n; m_L a_L = T_w n + G - m_L g e3; b = a - 2 r_d n_d - a_L
    bx = (Fx - Tw * nx) / m - 2.0 * rd * ndx - (Tw * nx + Gx) / mL
    by = (Fy - Tw * ny) / m - 2.0 * rd * ndy - (Tw * ny + Gy) / mL
    bz = (Fz - Tw * nz) / m - 2.0 * rd * ndz - (Tw * nz + Gz) / mL + g
    rdd = nx * bx + ny * by + nz * bz + r * (ndx * ndx + ndy * ndy + ndz * ndz)
    h = cable_curvature_sc(ca, sa, cb, sb, ad, bd)
    ex, ey, ez = bx / r - h[0], by / r - h[1], bz / r - h[2]
    eta = attitude_accelerations(cf, sf, ct, st, y[_V + PHI], y[_V + THETA], y[_V + PSI],
                                 u[1], u[2], u[3], p[I_JX], p[I_JY], p[I_JZ], p[I_KR])
    for i in range(N_Q_WINCH):
        dy[i] = y[_V + i]
    dy[_V] = (Fx - Tw * nx) / m
    dy[_V + 1] = (Fy - Tw * ny) / m
    dy[_V + 2] = (Fz - Tw * nz) / m
    dy[_V + PHI] = eta[0]
    dy[_V + THETA] = eta[1]
    dy[_V + PSI] = eta[2]
    dy[_V + ALPHA] = Jn[0] * ex + Jn[1] * ey + Jn[2] * ez
    dy[_V + BETA] = (Jn[3] * ex + Jn[4] * ey + Jn[5] * ez) / (ca * ca)
    dy[_V + R] = rdd
    return Tw


@njit(cache=True, error_model="numpy")
def lagrange_winch_derivative(t: float, y: np.ndarray, u: tuple, d: tuple, p: np.ndarray,
                              dy: np.ndarray) -> float:
    """State derivative of the 9-DOF system from the generated Lagrange model (the kernel).

    ``M(q) q_dd = B(q) U + D - V - G + E(q) d + C(q) T_w``; the drags join the row's
    forces as in :func:`slungload.models.lagrange.lagrange_derivative`. Arguments and
    return as for :func:`ne_winch_derivative`.

    Parameters
    ----------
    t : float
        Time (s); the model is autonomous.
    y : ndarray, shape (18,)
        State ``[q, q_dot]`` (m, rad).
    u : tuple of 4 float
        Thrust (N) and body torques (N m).
    d : tuple of N_D float
        External-input row.
    p : ndarray, shape (N_PARAM_ARRAY + 1,)
        Parameter array with the winch's pull last.
    dy : ndarray, shape (18,)
        Output: ``[q_dot, q_ddot]``.

    Returns
    -------
    float
        The cable's tension, T_w (N).
    """
    q = y[:N_Q_WINCH]
    qd = y[N_Q_WINCH:N_STATE_WINCH]
    U = np.empty(4)
    for i in range(4):
        U[i] = u[i]
    dv = np.empty(N_D)
    for i in range(N_D):
        dv[i] = d[i]
    E = gen.external_input_matrix(q, p)
    if p[I_CDL] > 0.0:  # the load's drag joins the force on it (E holds J_L^T there)
        JL = np.ascontiguousarray(E[:, D_FORCE_LOAD:D_FORCE_LOAD + 3].T)
        rel = JL @ np.ascontiguousarray(qd) - dv[D_WIND:D_WIND + 3]
        dv[D_FORCE_LOAD:D_FORCE_LOAD + 3] -= p[I_CDL] * np.sqrt(np.sum(rel * rel)) * rel
    if p[I_KL2] > 0.0:  # the quadrotor's quadratic drag joins the force on it
        rel = qd[0:3] - dv[D_WIND:D_WIND + 3]
        dv[D_FORCE_QUADROTOR:D_FORCE_QUADROTOR + 3] -= (
            p[I_KL2] * np.sqrt(np.sum(rel * rel)) * rel)
    rhs = (gen.input_matrix(q, p) @ U + gen.friction_terms(q, qd, p)
           - gen.velocity_terms(q, qd, p) - gen.gravity_terms(q, p) + E @ dv
           + gen.cable_input(q, p) * p[I_WINCH_FORCE])
    qdd = np.linalg.solve(gen.mass_matrix(q, p), rhs)
    for i in range(N_Q_WINCH):
        dy[i] = qd[i]
        dy[N_Q_WINCH + i] = qdd[i]
    return p[I_WINCH_FORCE]


@njit(cache=True, error_model="numpy")
def winch_load(y: np.ndarray, out: np.ndarray) -> None:
    """The load's position ``p - r n`` and velocity ``v - r_d n - r n_d`` of a winch state.

    Parameters
    ----------
    y : ndarray, shape (18,)
        A winch state.
    out : ndarray, shape (>= 6,)
        Output: position (m) and velocity (m/s), world frame.
    """
    cable_end(y, y[R], y[_V + R], _V, out)


def _inputs(q: object, qd: object, U: object, d: object) -> tuple:
    q = check.as_vector("q", q, N_Q_WINCH)
    qd = check.as_vector("qd", qd, N_Q_WINCH)
    U = check.as_vector("U", U, 4)
    d = np.zeros(N_D) if d is None else check.as_vector("d", d, N_D)
    if not q[R] > 0.0:
        raise ValueError(f"q[8] = r = {float(q[R])!r}: the cable length must be > 0 (m)")
    return q, qd, U, d


def _accelerations(kernel: object, params: Params, q: object, qd: object, U: object,
                   T_w: float, d: object) -> np.ndarray:
    q, qd, U, d = _inputs(q, qd, U, d)
    p = winch_params(params, check.real("T_w", T_w, "N"))
    y = np.concatenate([q, qd])
    dy = np.empty(N_STATE_WINCH)
    kernel(0.0, y, tuple(float(x) for x in U), tuple(float(x) for x in d), p, dy)
    return dy[N_Q_WINCH:]


def ne_winch_accelerations(params: Params, q: object, qd: object, U: object,
                           T_w: float, d: object = None) -> np.ndarray:
    """Generalized accelerations of the 9-DOF system, Newton-Euler (see the module).

    Parameters
    ----------
    params : Params
        The plant (its ``cable_length`` is not used: r is ``q[8]``).
    q, qd : array_like, shape (9,)
        Coordinates ``[x, y, z, phi, theta, psi, alpha, beta, r]`` (m, rad, m) and rates.
    U : array_like, shape (4,)
        Thrust (N) and body torques (N m).
    T_w : float
        The winch's pull on the cable, its tension (N).
    d : array_like, shape (N_D,), optional
        External-input row (:mod:`slungload.environment.base`); default calm.

    Returns
    -------
    ndarray, shape (9,)
        ``q_dd`` (m/s^2, rad/s^2, m/s^2).
    """
    return _accelerations(ne_winch_derivative, params, q, qd, U, T_w, d)


def lagrange_winch_accelerations(params: Params, q: object, qd: object, U: object,
                                 T_w: float, d: object = None) -> np.ndarray:
    """Generalized accelerations of the 9-DOF system from the generated Lagrange model.

    ``M(q) q_dd = B(q) U + D(q, q_d) - V(q, q_d) - G(q) + E(q) d + C(q) T_w``.

    Parameters
    ----------
    params, q, qd, U, T_w, d
        As for :func:`ne_winch_accelerations`.

    Returns
    -------
    ndarray, shape (9,)
        ``q_dd`` (m/s^2, rad/s^2, m/s^2).
    """
    return _accelerations(lagrange_winch_derivative, params, q, qd, U, T_w, d)


def winch_energy(params: Params, q: object, qd: object) -> float:
    """Kinetic plus potential energy of the 9-DOF system (J), from the Lagrangian.

    Parameters
    ----------
    params : Params
        The plant.
    q, qd : array_like, shape (9,)
        Coordinates and rates.

    Returns
    -------
    float
        ``T + V`` (J), potential zero with both bodies at z = 0.
    """
    q, qd, _, _ = _inputs(q, qd, np.zeros(4), None)
    p = params.to_array()
    return float(gen.kinetic_energy(q, qd, p) + gen.potential_energy(q, p))


class WinchModel(Model):
    """Base class of the 9-DOF models: the parameter array carries the winch's pull last.

    The simulator runs the winch's servo for a model of this class (and only for one):
    it writes the pull into ``p[I_WINCH_FORCE]`` at each control instant.

    Parameters
    ----------
    params : Params
        Physical parameters (``cable_length`` is only the initial length's default).
    """

    layout = WINCH_CABLE

    def __init__(self, params: Params) -> None:
        super().__init__(params)
        self.p = winch_params(self.params)

    def load_position(self, q: np.ndarray) -> np.ndarray:
        """Position of the load, ``p - r n`` with r the ninth coordinate (m).

        Parameters
        ----------
        q : array_like, shape (9,)
            Generalized coordinates (m, rad, m).

        Returns
        -------
        ndarray, shape (3,)
            World-frame position of the load (m).
        """
        q = check.as_vector("q", q, N_Q_WINCH)
        out = np.empty(6)
        winch_load(np.concatenate([q, np.zeros(N_Q_WINCH)]), out)
        return out[:3]


class NewtonEulerWinchModel(WinchModel):
    """The Newton-Euler model of the 9-DOF system, the cable length a coordinate.

    Parameters
    ----------
    params : Params
        Physical parameters (``cable_length`` is only the initial length's default).

    Attributes
    ----------
    params : Params
        The parameter set.
    p : ndarray
        The parameter array with the winch's pull last (:func:`winch_params`).
    """

    name = "newton_euler_winch"
    derivative = staticmethod(ne_winch_derivative)


class LagrangeWinchModel(WinchModel):
    """The Lagrange model of the 9-DOF system (SymPy-derived, r free).

    Parameters
    ----------
    params : Params
        Physical parameters (``cable_length`` is only the initial length's default).

    Attributes
    ----------
    params : Params
        The parameter set.
    p : ndarray
        The parameter array with the winch's pull last (:func:`winch_params`).
    """

    name = "lagrange_winch"
    derivative = staticmethod(lagrange_winch_derivative)
