"""Lagrange model of the quadrotor with a cable-suspended load (paper section 2.2.3).

The equations of motion

``M(q) qdd + V(q, qd) + G(q) = B(q) U + D(q, qd)``

were derived symbolically from the Lagrangian by
:mod:`slungload.models.lagrange_derivation`; the numba code that evaluates them lives in
:mod:`slungload.models._lagrange_generated` (generated, shipped with the package, so SymPy
is not needed here). ``q = [x, y, z, phi, theta, psi, alpha, beta]`` (m, rad) follows
CONVENTIONS.md; ``U = [U1, U2, U3, U4]`` is the thrust (N) and the body torques (N m).

The system is underactuated: 8 coordinates, 4 inputs. :func:`lagrange_inverse_dynamics`
therefore returns the least-squares input and the part of the required generalized force
that no input can produce.
"""

from __future__ import annotations

import numpy as np

from slungload._jit import njit
from slungload.environment.base import D_FORCE_LOAD, D_FORCE_QUADROTOR, D_WIND, N_D
from slungload.frames import cable_direction, cable_direction_dot
from slungload.models._lagrange_generated import (
    external_input_matrix,
    friction_terms,
    gravity_terms,
    input_matrix,
    kinetic_energy,
    mass_matrix,
    potential_energy,
    velocity_terms,
)
from slungload.models.base import Model
from slungload.models.state import ALPHA, BETA, N_Q, N_STATE, TAUT_CABLE
from slungload.params import I_CDL, I_G, I_KL2, I_ML, I_R
from slungload.validation import as_vector

__all__ = [
    "LagrangeModel",
    "lagrange_accelerations",
    "lagrange_inverse_dynamics",
    "lagrange_cable_tension",
    "lagrange_derivative",
    "lagrange_energy",
    "N_Q",
    "N_U",
]

#: Number of inputs.
N_U = 4


@njit(cache=True, error_model="numpy")
def lagrange_accelerations(q: np.ndarray, qd: np.ndarray, U: np.ndarray,
                           p: np.ndarray) -> np.ndarray:
    """Forward dynamics: solve ``M qdd = B U + D - V - G`` for ``qdd``.

    Parameters
    ----------
    q : ndarray, shape (8,)
        Generalized coordinates (m, rad).
    qd : ndarray, shape (8,)
        Their rates (m/s, rad/s).
    U : ndarray, shape (4,)
        Thrust (N) and body torques about x, y, z (N m).
    p : ndarray
        Parameter array, ``Params.to_array()``.

    Returns
    -------
    ndarray, shape (8,)
        Generalized accelerations (m/s^2, rad/s^2).
    """
    return np.linalg.solve(mass_matrix(q, p), _generalized_force(q, qd, U, p))


@njit(cache=True, error_model="numpy")
def _generalized_force(q: np.ndarray, qd: np.ndarray, U: np.ndarray,
                       p: np.ndarray) -> np.ndarray:
    """``B U + D - V - G`` (N for x, y, z; N m for the angles): all but the environment's."""
    return (input_matrix(q, p) @ U + friction_terms(q, qd, p)
            - velocity_terms(q, qd, p) - gravity_terms(q, p))


@njit(cache=True, error_model="numpy")
def lagrange_cable_tension(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
                           p: np.ndarray) -> float:
    """Cable tension implied by a motion (N); negative if the cable would have to push.

    The tension is not a Lagrange variable (the constraint is built into the coordinates);
    it follows from the load's Newton equation ``m_load p_L_dd = T n - m_load g e3`` with
    ``p_L = p - r n``. Since ``n . dn/dalpha = n . dn/dbeta = 0``, ``n . n_dd = -|n_dot|^2``
    and ``T = m_load (n . p_dd + r |n_dot|^2 + g n_z)``.

    Parameters
    ----------
    q, qd, qdd : ndarray, shape (8,)
        Coordinates (m, rad), rates (m/s, rad/s) and accelerations (m/s^2, rad/s^2).
    p : ndarray
        Parameter array, ``Params.to_array()``.

    Returns
    -------
    float
        Tension (N).
    """
    n = cable_direction(q[ALPHA], q[BETA])
    nd = cable_direction_dot(q[ALPHA], q[BETA], qd[ALPHA], qd[BETA])
    n_pdd = n[0] * qdd[0] + n[1] * qdd[1] + n[2] * qdd[2]
    nd2 = nd[0] * nd[0] + nd[1] * nd[1] + nd[2] * nd[2]
    return p[I_ML] * (n_pdd + p[I_R] * nd2 + p[I_G] * n[2])


@njit(cache=True, error_model="numpy")
def lagrange_derivative(t: float, y: np.ndarray, u: tuple, d: tuple,
                        p: np.ndarray, dy: np.ndarray) -> float:
    """State derivative ``[qd, qdd]`` of the Lagrange model, written into ``dy`` (the kernel).

    The calling convention of every model kernel (:mod:`slungload.models.base`). Compiled
    once and called, not inlined into the simulator's loop: inlining it at each of the
    loop's call sites makes the loop's first compile much longer, while the call costs
    little beside the model's linear solve.

    Parameters
    ----------
    t : float
        Time (s); the model is autonomous.
    y : ndarray, shape (16,)
        State ``[q, qd]`` (m, rad; m/s, rad/s).
    u : tuple of 4 float
        Thrust (N) and body torques (N m).
    d : tuple of N_D float
        External-input row (:mod:`slungload.environment.base`): wind (m/s, acting through
        the quadrotor's drag ``k_l``), forces on the quadrotor and on the load (N).
    p : ndarray
        Parameter array, ``Params.to_array()``.
    dy : ndarray, shape (16,)
        Output: ``[qd, qdd]``.

    Returns
    -------
    float
        Cable tension (N), see :func:`lagrange_cable_tension`.
    """
    q = y[:N_Q]
    qd = y[N_Q:N_STATE]
    U = np.empty(4)
    for i in range(4):
        U[i] = u[i]
    calm = p[I_CDL] == 0.0 and p[I_KL2] == 0.0
    for i in range(N_D):
        calm = calm and d[i] == 0.0
    if calm:  # the paper's system: exactly as without an environment
        qdd = lagrange_accelerations(q, qd, U, p)
        tension = lagrange_cable_tension(q, qd, qdd, p)
    else:
        dv = np.empty(N_D)
        for i in range(N_D):
            dv[i] = d[i]
        E = external_input_matrix(q, p)
        if p[I_CDL] > 0.0:  # the load's drag joins the force on it
            JL = np.ascontiguousarray(E[:, D_FORCE_LOAD:D_FORCE_LOAD + 3].T)  # E holds J_L^T
            vL = JL @ np.ascontiguousarray(qd)
            rel = vL - dv[D_WIND:D_WIND + 3]
            dv[D_FORCE_LOAD:D_FORCE_LOAD + 3] -= p[I_CDL] * np.sqrt(np.sum(rel * rel)) * rel
        if p[I_KL2] > 0.0:  # the quadrotor's quadratic drag joins the force on it
            rel = qd[0:3] - dv[D_WIND:D_WIND + 3]
            dv[D_FORCE_QUADROTOR:D_FORCE_QUADROTOR + 3] -= (
                p[I_KL2] * np.sqrt(np.sum(rel * rel)) * rel)
        # M qdd = B U + D - V - G + E d
        qdd = np.linalg.solve(mass_matrix(q, p), _generalized_force(q, qd, U, p) + E @ dv)
        n = cable_direction(q[ALPHA], q[BETA])
        # the load's Newton equation with the external force F_L on it (see the tension)
        tension = (lagrange_cable_tension(q, qd, qdd, p)
                   - (n[0] * dv[D_FORCE_LOAD] + n[1] * dv[D_FORCE_LOAD + 1]
                      + n[2] * dv[D_FORCE_LOAD + 2]))
    for i in range(N_Q):
        dy[i] = qd[i]
        dy[N_Q + i] = qdd[i]
    return tension


@njit(cache=True, error_model="numpy")
def lagrange_inverse_dynamics(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
                              p: np.ndarray) -> tuple[np.ndarray, float]:
    """Inverse dynamics: the inputs that best produce ``qdd`` (least squares).

    Solves ``B U = M qdd + V + G - D`` as ``U = (B^T B)^-1 B^T rhs``. ``B`` has full column
    rank away from theta = +-90 deg.

    Parameters
    ----------
    q, qd, qdd : ndarray, shape (8,)
        Coordinates (m, rad), rates (m/s, rad/s), desired accelerations (m/s^2, rad/s^2).
    p : ndarray
        Parameter array, ``Params.to_array()``.

    Returns
    -------
    U : ndarray, shape (4,)
        Thrust (N) and body torques (N m).
    residual : float
        Euclidean norm of ``rhs - B U``, the generalized force that the inputs cannot
        produce (mixed units: N for x, y, z and N m for the angles). Zero, up to rounding,
        exactly when ``qdd`` is feasible for the underactuated system.
    """
    B = input_matrix(q, p)
    rhs = (mass_matrix(q, p) @ qdd + velocity_terms(q, qd, p) + gravity_terms(q, p)
           - friction_terms(q, qd, p))
    Bt = np.ascontiguousarray(B.T)
    U = np.linalg.solve(Bt @ B, Bt @ rhs)
    residual = np.sqrt(np.sum((rhs - B @ U) ** 2))
    return U, residual


@njit(cache=True, error_model="numpy")
def lagrange_energy(q: np.ndarray, qd: np.ndarray, p: np.ndarray) -> tuple[float, float]:
    """Kinetic and potential energy of the system (J).

    Parameters
    ----------
    q, qd : ndarray, shape (8,)
        Coordinates (m, rad) and rates (m/s, rad/s).
    p : ndarray
        Parameter array, ``Params.to_array()``.

    Returns
    -------
    kinetic, potential : float
        ``T`` and ``V`` (J); the potential is zero with both bodies at z = 0.
    """
    return kinetic_energy(q, qd, p), potential_energy(q, p)


class LagrangeModel(Model):
    """The Lagrange model bound to a parameter set, with validated inputs.

    Every method takes numpy arrays (lists are converted): ``q``, ``qd``, ``qdd`` of shape
    (8,) and ``U`` of shape (4,), all finite; anything else raises ``ValueError`` naming the
    argument. :meth:`accelerations` and :meth:`cable_tension` come from :class:`Model`.

    Parameters
    ----------
    params : Params
        Physical parameters.

    Attributes
    ----------
    params : Params
        The parameter set.
    p : ndarray
        ``params.to_array()``, read by the compiled functions.
    """

    name = "lagrange"
    winch_model = "lagrange_winch"
    layout = TAUT_CABLE
    derivative = staticmethod(lagrange_derivative)

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """Mass matrix ``M(q)``.

        Parameters
        ----------
        q : array_like, shape (8,)
            Coordinates (m, rad).

        Returns
        -------
        ndarray, shape (8, 8)
            Symmetric positive definite away from theta, alpha = +-90 deg (kg in the
            translational block, kg m in the cable coupling, kg m^2 for the angles).
        """
        return mass_matrix(as_vector("q", q, N_Q), self.p)

    def velocity_terms(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Coriolis and centripetal terms ``V(q, qd)``.

        Parameters
        ----------
        q : array_like, shape (8,)
            Coordinates (m, rad).
        qd : array_like, shape (8,)
            Rates (m/s, rad/s).

        Returns
        -------
        ndarray, shape (8,)
            N for x, y, z; N m for the angles.
        """
        return velocity_terms(as_vector("q", q, N_Q), as_vector("qd", qd, N_Q), self.p)

    def gravity_terms(self, q: np.ndarray) -> np.ndarray:
        """Gravity terms ``G(q)``, the gradient of the potential energy.

        Parameters
        ----------
        q : array_like, shape (8,)
            Coordinates (m, rad).

        Returns
        -------
        ndarray, shape (8,)
            N for x, y, z; N m for the angles.
        """
        return gravity_terms(as_vector("q", q, N_Q), self.p)

    def input_matrix(self, q: np.ndarray) -> np.ndarray:
        """Input matrix ``B(q)``: the generalized force of ``U`` is ``B U``.

        Parameters
        ----------
        q : array_like, shape (8,)
            Coordinates (m, rad).

        Returns
        -------
        ndarray, shape (8, 4)
            Dimensionless in the thrust column rows x, y, z and the torque columns'
            attitude rows; zero rows for alpha and beta.
        """
        return input_matrix(as_vector("q", q, N_Q), self.p)

    def friction_terms(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Generalized aerodynamic friction force ``D(q, qd)``.

        Parameters
        ----------
        q : array_like, shape (8,)
            Coordinates (m, rad).
        qd : array_like, shape (8,)
            Rates (m/s, rad/s).

        Returns
        -------
        ndarray, shape (8,)
            N for x, y, z; N m for the angles; zero for alpha and beta.
        """
        return friction_terms(as_vector("q", q, N_Q), as_vector("qd", qd, N_Q), self.p)

    def generalized_force(self, q: np.ndarray, qd: np.ndarray, U: np.ndarray) -> np.ndarray:
        """Total generalized force ``B U + D`` (right-hand side of the equations of motion).

        Parameters
        ----------
        q : array_like, shape (8,)
            Coordinates (m, rad).
        qd : array_like, shape (8,)
            Rates (m/s, rad/s).
        U : array_like, shape (4,)
            Thrust (N) and body torques (N m).

        Returns
        -------
        ndarray, shape (8,)
            N for x, y, z; N m for the angles.
        """
        q = as_vector("q", q, N_Q)
        qd = as_vector("qd", qd, N_Q)
        U = as_vector("U", U, N_U)
        return input_matrix(q, self.p) @ U + friction_terms(q, qd, self.p)

    def inverse_dynamics(self, q: np.ndarray, qd: np.ndarray,
                         qdd: np.ndarray) -> tuple[np.ndarray, float]:
        """Least-squares inputs for desired accelerations (see :func:`lagrange_inverse_dynamics`).

        Parameters
        ----------
        q : array_like, shape (8,)
            Coordinates (m, rad).
        qd : array_like, shape (8,)
            Rates (m/s, rad/s).
        qdd : array_like, shape (8,)
            Desired accelerations (m/s^2, rad/s^2).

        Returns
        -------
        U : ndarray, shape (4,)
            Thrust (N) and body torques (N m).
        residual : float
            Norm of the generalized force the inputs cannot produce (N and N m mixed);
            about zero when ``qdd`` is feasible.
        """
        U, residual = lagrange_inverse_dynamics(
            as_vector("q", q, N_Q), as_vector("qd", qd, N_Q), as_vector("qdd", qdd, N_Q),
            self.p)
        return U, float(residual)

    def energy(self, q: np.ndarray, qd: np.ndarray) -> tuple[float, float]:
        """Kinetic and potential energy.

        Parameters
        ----------
        q : array_like, shape (8,)
            Coordinates (m, rad).
        qd : array_like, shape (8,)
            Rates (m/s, rad/s).

        Returns
        -------
        kinetic, potential : float
            J; the potential is zero with both bodies at z = 0.
        """
        T, V = lagrange_energy(as_vector("q", q, N_Q), as_vector("qd", qd, N_Q), self.p)
        return float(T), float(V)
