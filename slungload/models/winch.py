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

The external-input row ``d`` acts as in the 8-DOF models (wind through ``k_l``, forces on
the quadrotor and the load); the drags on the load and the quadrotor's quadratic drag are
not in these functions yet. The simulator does not fly the 9-DOF system yet: its state
layout, the winch's own loop and ``[winch]`` come with it.
"""

from __future__ import annotations

import numpy as np

from slungload import validation as check
from slungload.environment.base import D_FORCE_LOAD, D_FORCE_QUADROTOR, D_WIND, N_D
from slungload.frames import cable_curvature_tuple, cable_direction, cable_jacobian, rotation
from slungload.models import _lagrange_winch_generated as gen
from slungload.models.newton_euler import attitude_accelerations
from slungload.params import Params

__all__ = ["N_Q_WINCH", "ne_winch_accelerations", "lagrange_winch_accelerations",
           "winch_energy"]

#: Number of generalized coordinates with the winch.
N_Q_WINCH = 9


def _inputs(q: object, qd: object, U: object, d: object) -> tuple:
    q = check.as_vector("q", q, N_Q_WINCH)
    qd = check.as_vector("qd", qd, N_Q_WINCH)
    U = check.as_vector("U", U, 4)
    d = np.zeros(N_D) if d is None else check.as_vector("d", d, N_D)
    if not q[8] > 0.0:
        raise ValueError(f"q[8] = r = {float(q[8])!r}: the cable length must be > 0 (m)")
    return q, qd, U, d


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
    q, qd, U, d = _inputs(q, qd, U, d)
    T_w = check.real("T_w", T_w, "N")
    m, mL, g = params.m, params.m_load, params.g
    alpha, beta, r = q[6], q[7], q[8]
    ad, bd, rd = qd[6], qd[7], qd[8]
    R = rotation(q[3], q[4], q[5])
    n = cable_direction(alpha, beta)
    Jn = cable_jacobian(alpha, beta)
    nd = Jn[:, 0] * ad + Jn[:, 1] * bd
    F = (U[0] * R[:, 2] - params.k_l * (qd[:3] - d[D_WIND:D_WIND + 3])
         + d[D_FORCE_QUADROTOR:D_FORCE_QUADROTOR + 3] - m * g * np.array([0.0, 0.0, 1.0]))
    a = (F - T_w * n) / m
    a_load = (T_w * n + d[D_FORCE_LOAD:D_FORCE_LOAD + 3]) / mL - g * np.array([0.0, 0.0, 1.0])
    b = a - 2.0 * rd * nd - a_load
    rdd = n @ b + r * (nd @ nd)
    e = b / r - np.array(cable_curvature_tuple(alpha, beta, ad, bd))
    add = Jn[:, 0] @ e
    bdd = (Jn[:, 1] @ e) / np.cos(alpha) ** 2
    c, s = np.cos(q[3:5]), np.sin(q[3:5])
    eta = attitude_accelerations(c[0], s[0], c[1], s[1], qd[3], qd[4], qd[5], U[1], U[2],
                                 U[3], *params.inertia, params.k_r)
    return np.array([*a, *eta, add, bdd, rdd])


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
    q, qd, U, d = _inputs(q, qd, U, d)
    T_w = check.real("T_w", T_w, "N")
    p = params.to_array()
    rhs = (gen.input_matrix(q, p) @ U + gen.friction_terms(q, qd, p)
           - gen.velocity_terms(q, qd, p) - gen.gravity_terms(q, p)
           + gen.external_input_matrix(q, p) @ d + gen.cable_input(q, p) * T_w)
    return np.linalg.solve(gen.mass_matrix(q, p), rhs)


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
