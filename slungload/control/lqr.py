"""The linear-quadratic regulator about hover, ``lqr`` (beyond the paper).

Design. The controller's own model of the plant (the Newton-Euler equations,
:mod:`slungload.models.newton_euler`) is linearised at a hover by central differences of
its compiled derivative: ``dy/dt = A dy + B du``, with ``dy`` the 16 states' deviation
from the hover and ``du`` the thrust's deviation from the hover thrust ``(m + m_L) g``
and the three torques. It is augmented with the integral of the position error,
``d(xi)/dt = dp`` (three states, switched off by ``integral = false``), which trims a
thrust or a force the model does not know (a wrong load mass, a steady wind). The
weights follow Bryson's rule: ``Q = diag(1 / x_max^2)``, ``R = diag(1 / u_max^2)``, with
``x_max`` and ``u_max`` the largest deviation one would accept of each state and input
(the ``*_scale`` fields of :class:`LQRGains`). The gain is
``K = R^-1 B^T P`` with ``P`` from the continuous algebraic Riccati equation
(:func:`scipy.linalg.solve_continuous_are`). It is a continuous-time design; flown at the
control rate (1 kHz in the built-in scenarios) the sampled loop differs little, and
``slungload modes`` checks the sampled closed loop itself.

Law. ``u = u_ff - K [y - y_d, xi]``, where ``y_d`` is the quasi-static equilibrium of the
reference: the reference's position and velocity, and the body z axis and the cable both
along the specific force ``s = a_d + g e3`` the reference asks for (a quadrotor and load
accelerating together at ``a_d`` hang so, drag neglected), so that the roll and the
cable's alpha are ``-asin(s_y / |s|)`` and the pitch and beta ``atan2(s_x, s_z)``; their
rates are those of the direction ``s / |s|``, differenced over the control period and
bounded by ``ref_rate_limit`` (the paper's paths have steps in acceleration); the yaw
and its rate are the reference's. The feed-forward is the thrust ``(m + m_L) |s|`` and
no torque.

The gain is computed at yaw 0; the hover is the same up to a turn about the vertical, so
the horizontal errors (position, velocity, integral), the cable's direction and the
equilibrium are expressed in the frame turned by the reference's yaw (at yaw 0 that frame
is the world's and nothing is turned); the rates are the world vectors' rates seen in
that frame (the frame's own turn, at the yaw rate, is left out). The integrals are kept
in the world frame, so that a steady push stays steady while the yaw turns, and turned
into the heading frame for the gain; each is bounded by ``integral_limit`` (m s,
anti-windup: a bound on the integral itself, where the other controllers bound its
contribution), and the position error fed to the gain by ``position_error_limit``, so a
reference far away (a takeoff, a step) does not demand a tilt the linearisation knows
nothing of.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from slungload import validation as check
from slungload._jit import njit
from slungload.control.base import CompiledLoopController
from slungload.control.gains import GainError, Gains
from slungload.control.model_based import cable_motion, carried_direction, clamp, wrap_angle
from slungload.environment.base import ZERO_ROW
from slungload.frames import cable_chart_rates
from slungload.models.newton_euler import ne_derivative
from slungload.models.state import (
    ALPHA,
    ALPHA_DOT,
    BETA,
    BETA_DOT,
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
from slungload.params import I_G, I_M, I_ML, Params
from slungload.rotors import max_thrust
from slungload.trajectories.base import R_POS, R_VEL, R_YAW, R_YAW_RATE

__all__ = ["LQRGains", "LQRController", "lqr_update", "hover_linearisation", "lqr_gain",
           "N_AUG"]

#: The augmented state: the 16 plant states, then the three position integrals.
N_AUG = N_STATE + 3
# Layout of LQRGains.to_array: the 4 x N_AUG gain row by row, then the settings.
G_K = 0
G_INTEGRAL_LIMIT = 4 * N_AUG
G_POSITION_LIMIT, G_REF_RATE_LIMIT, G_U1_MAX = G_INTEGRAL_LIMIT + 1, G_INTEGRAL_LIMIT + 2, \
    G_INTEGRAL_LIMIT + 3
# Layout of the memory: the integrals (world frame), the previous carried direction, a flag.
C_INT_X, C_INT_Y, C_INT_Z, C_U, C_PRIMED = 0, 1, 2, 3, 6


@njit(cache=True, error_model="numpy", inline="always")
def _heading(cp: float, sp: float, x: float, y: float) -> tuple:
    """A world-frame horizontal vector in the frame turned by the reference's yaw."""
    return cp * x + sp * y, -sp * x + cp * y


@njit(cache=True, error_model="numpy", inline="always")
def lqr_update(t: float, y: np.ndarray, ref: np.ndarray, gains: np.ndarray,
               cstate: np.ndarray, pm: np.ndarray, dt: float, U: np.ndarray) -> None:
    """One step of the LQR (compiled).

    Parameters
    ----------
    t : float
        Time (s).
    y : ndarray, shape (16,)
        Measured state.
    ref : ndarray, shape (12,)
        Packed reference sample.
    gains : ndarray
        Layout of :meth:`LQRGains.to_array`: the gain ``K`` (4 x 19, row by row), the
        integral bound (m s), the position-error bound (m), the equilibrium rate bound
        (rad/s) and the largest thrust (N).
    cstate : ndarray, shape (7,)
        The position integrals (m s, world frame), the previous carried direction
        (:func:`~slungload.control.model_based.carried_direction`, unit) and a flag.
        Mutated.
    pm : ndarray
        The controller's model parameters (masses and g).
    dt : float
        Control period (s).
    U : ndarray, shape (4,)
        Output command: thrust (N) and body torques (N m).
    """
    g = pm[I_G]
    psi_d = ref[R_YAW]
    cp, sp = math.cos(psi_d), math.sin(psi_d)
    # the equilibrium of the reference: body z and cable along s = a_d + g e3, and its
    # rate (the world direction's, differenced, bounded, then seen in the heading frame)
    ux, uy, uz, s = carried_direction(ref, g)
    udx = udy = udz = 0.0
    if cstate[C_PRIMED] > 0.5 and dt > 0.0:
        lim = gains[G_REF_RATE_LIMIT]
        udx = clamp((ux - cstate[C_U]) / dt, lim)
        udy = clamp((uy - cstate[C_U + 1]) / dt, lim)
        udz = clamp((uz - cstate[C_U + 2]) / dt, lim)
    cstate[C_U], cstate[C_U + 1], cstate[C_U + 2] = ux, uy, uz
    cstate[C_PRIMED] = 1.0
    hx, hy = _heading(cp, sp, ux, uy)
    roll_eq = -math.asin(min(1.0, max(-1.0, hy)))
    pitch_eq = math.atan2(hx, uz)
    hdx, hdy = _heading(cp, sp, udx, udy)
    roll_rate, pitch_rate = cable_chart_rates(roll_eq, pitch_eq, hdx, hdy, udz)
    # the cable's angles, and their rates, in the heading frame
    alpha, beta = y[ALPHA], y[BETA]
    alpha_dot, beta_dot = y[ALPHA_DOT], y[BETA_DOT]
    if psi_d != 0.0:
        nx, ny, nz, ndx, ndy, ndz = cable_motion(y)
        ndx, ndy = _heading(cp, sp, ndx, ndy)
        nx, ny = _heading(cp, sp, nx, ny)
        alpha = -math.asin(min(1.0, max(-1.0, ny)))
        beta = math.atan2(nx, nz)
        alpha_dot, beta_dot = cable_chart_rates(alpha, beta, ndx, ndy, ndz)
    # the deviation from the equilibrium, in the order of the state; the integrals are
    # kept in the world frame (a steady push stays steady while the yaw turns)
    lim = gains[G_POSITION_LIMIT]
    wx = clamp(y[X] - ref[R_POS], lim)
    wy = clamp(y[Y] - ref[R_POS + 1], lim)
    ez = clamp(y[Z] - ref[R_POS + 2], lim)
    ilim = gains[G_INTEGRAL_LIMIT]
    cstate[C_INT_X] = clamp(cstate[C_INT_X] + wx * dt, ilim)
    cstate[C_INT_Y] = clamp(cstate[C_INT_Y] + wy * dt, ilim)
    cstate[C_INT_Z] = clamp(cstate[C_INT_Z] + ez * dt, ilim)
    ex, ey = _heading(cp, sp, wx, wy)
    ix, iy = _heading(cp, sp, cstate[C_INT_X], cstate[C_INT_Y])
    evx, evy = _heading(cp, sp, y[VX] - ref[R_VEL], y[VY] - ref[R_VEL + 1])
    evz = y[VZ] - ref[R_VEL + 2]
    e = (ex, ey, ez,
         y[PHI] - roll_eq, y[THETA] - pitch_eq, wrap_angle(y[PSI] - psi_d),
         alpha - roll_eq, wrap_angle(beta - pitch_eq),
         evx, evy, evz,
         y[PHI_DOT] - roll_rate, y[THETA_DOT] - pitch_rate, y[PSI_DOT] - ref[R_YAW_RATE],
         alpha_dot - roll_rate, beta_dot - pitch_rate,
         ix, iy, cstate[C_INT_Z])
    thrust_ff = (pm[I_M] + pm[I_ML]) * s
    for i in range(4):
        acc = 0.0
        row = G_K + i * N_AUG
        for j in range(N_AUG):
            acc += gains[row + j] * e[j]
        U[i] = -acc
    U[0] = min(max(U[0] + thrust_ff, 0.0), gains[G_U1_MAX])


def hover_linearisation(params: Params, eps: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """The controller's model linearised at a hover (central differences).

    Parameters
    ----------
    params : Params
        The model of the plant.
    eps : float
        Difference step, in the units of each state (m, rad, m/s, rad/s) and input (N,
        N m).

    Returns
    -------
    A : ndarray, shape (16, 16)
        ``d(dy/dt) / dy`` at the hover (1/s and the states' ratios).
    B : ndarray, shape (16, 4)
        ``d(dy/dt) / du`` for the thrust (N) and the torques (N m).
    """
    h = check.positive("eps", eps)
    p = params.to_array()
    u0 = np.array([(params.m + params.m_load) * params.g, 0.0, 0.0, 0.0])
    y0 = np.zeros(N_STATE)

    def f(y: np.ndarray, u: np.ndarray) -> np.ndarray:
        dy = np.empty(N_STATE)
        ne_derivative(0.0, y, (u[0], u[1], u[2], u[3]), ZERO_ROW, p, dy)
        return dy

    A = np.empty((N_STATE, N_STATE))
    for j in range(N_STATE):
        d = np.zeros(N_STATE)
        d[j] = h
        A[:, j] = (f(y0 + d, u0) - f(y0 - d, u0)) / (2.0 * h)
    B = np.empty((N_STATE, 4))
    for j in range(4):
        d = np.zeros(4)
        d[j] = h
        B[:, j] = (f(y0, u0 + d) - f(y0, u0 - d)) / (2.0 * h)
    return A, B


@functools.lru_cache(maxsize=64)
def _gain_cached(params: Params, q: tuple, r: tuple, integral: bool) -> np.ndarray:
    A, B = hover_linearisation(params)
    n = N_STATE
    Aa = np.zeros((N_AUG, N_AUG))
    Aa[:n, :n] = A
    Aa[n:, 0:3] = np.eye(3)  # the integrals of the position error
    Ba = np.zeros((N_AUG, 4))
    Ba[:n] = B
    Q = np.diag(q)
    if not integral:  # the integrals are left out of the design (and their gain is 0)
        Aa, Ba, Q = Aa[:n, :n], Ba[:n], Q[:n, :n]
    R = np.diag(r)
    P = scipy.linalg.solve_continuous_are(Aa, Ba, Q, R)
    K = np.linalg.solve(R, Ba.T @ P)
    if not integral:
        K = np.hstack([K, np.zeros((4, 3))])
    K.setflags(write=False)
    return K


def lqr_gain(params: Params, gains: LQRGains | None = None) -> np.ndarray:
    """The LQR gain for a model of the plant and the weights of ``gains``.

    Parameters
    ----------
    params : Params
        The controller's model of the plant.
    gains : LQRGains, optional
        The weights (Bryson's rule); default the ``tuned`` preset.

    Returns
    -------
    ndarray, shape (4, 19)
        ``K``: thrust (N) and torques (N m) per unit of each state's deviation from the
        equilibrium (``[q, q_dot]`` in SI and rad), then of the position integrals (m s);
        read-only (cached).

    Raises
    ------
    GainError
        If the Riccati equation has no stabilising solution for those weights.
    """
    gains = LQRGains() if gains is None else gains
    try:
        return _gain_cached(params, tuple(gains.state_weights()),
                            tuple(gains.input_weights()), gains.integral)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise GainError(f"lqr weights: the Riccati equation has no stabilising solution "
                        f"({exc})") from None


_SCALES = ("position_scale", "velocity_scale", "attitude_scale_deg", "rate_scale_deg",
           "swing_scale_deg", "swing_rate_scale_deg", "integral_scale", "thrust_scale",
           "torque_scale")


@dataclass
class LQRGains(Gains):
    """Weights and limits of the LQR, by Bryson's rule: the largest deviation accepted.

    Each ``*_scale`` is the deviation of one state or input that costs as much as any
    other's scale: the weight is ``1 / scale^2``. All are > 0.

    Parameters
    ----------
    position_scale : float or 3 floats
        Position error (m), x, y, z.
    velocity_scale : float or 3 floats
        Velocity error (m/s), x, y, z.
    attitude_scale_deg : float or 3 floats
        Roll, pitch and yaw error (deg).
    rate_scale_deg : float or 3 floats
        Roll, pitch and yaw rate error (deg/s).
    swing_scale_deg : float
        Cable angle (alpha and beta) from its equilibrium (deg).
    swing_rate_scale_deg : float
        Cable angle rates (deg/s).
    integral_scale : float or 3 floats
        Integral of the position error (m s), x, y, z.
    thrust_scale : float
        Thrust from its feed-forward (N).
    torque_scale : float or 3 floats
        Body torques (N m), roll, pitch, yaw.
    integral : bool
        Integrate the position error (true, default) or not.
    integral_limit : float
        Bound on each position integral (m s), anti-windup.
    position_error_limit : float
        Bound on each position error component fed to the gain (m).
    ref_rate_limit : float
        Bound on the equilibrium angles' rates (rad/s), differenced over the control
        period; 0 leaves them out.
    """

    position_scale: tuple[float, float, float] | float = (0.1, 0.1, 0.05)
    velocity_scale: tuple[float, float, float] | float = 0.5
    attitude_scale_deg: tuple[float, float, float] | float = (20.0, 20.0, 5.0)
    rate_scale_deg: tuple[float, float, float] | float = 200.0
    swing_scale_deg: float = 2.0
    swing_rate_scale_deg: float = 20.0
    integral_scale: tuple[float, float, float] | float = 0.1
    thrust_scale: float = 2.0
    torque_scale: tuple[float, float, float] | float = 0.05
    integral: bool = True
    integral_limit: float = 2.0
    position_error_limit: float = 2.0
    ref_rate_limit: float = 2.0

    TRIPLES = ("position_scale", "velocity_scale", "attitude_scale_deg", "rate_scale_deg",
               "integral_scale", "torque_scale")
    PRESETS = {"tuned": {}}

    def __post_init__(self) -> None:
        super().__post_init__()
        for name in _SCALES:
            v = getattr(self, name)
            for i, x in enumerate(v if isinstance(v, tuple) else (v,)):
                if not x > 0.0:
                    label = name if not isinstance(v, tuple) else f"{name}[{i}]"
                    raise GainError(f"{label} = {x!r}: a Bryson scale must be > 0")
        if not self.position_error_limit > 0.0:
            raise GainError(f"position_error_limit = {self.position_error_limit!r}: "
                            "must be > 0 (m)")

    def state_weights(self) -> np.ndarray:
        """The diagonal of Q: ``1 / scale^2`` for the 19 augmented states.

        Returns
        -------
        ndarray, shape (19,)
            In the order of the state ``[q, q_dot]``, then the three integrals; units the
            inverse squares of the states'.
        """
        deg = math.pi / 180.0
        scales = [*self.position_scale, *(a * deg for a in self.attitude_scale_deg),
                  self.swing_scale_deg * deg, self.swing_scale_deg * deg,
                  *self.velocity_scale, *(a * deg for a in self.rate_scale_deg),
                  self.swing_rate_scale_deg * deg, self.swing_rate_scale_deg * deg,
                  *self.integral_scale]
        return 1.0 / np.square(scales)

    def input_weights(self) -> np.ndarray:
        """The diagonal of R: ``1 / scale^2`` for the thrust and the three torques.

        Returns
        -------
        ndarray, shape (4,)
            1/N^2, then 1/(N m)^2.
        """
        return 1.0 / np.square([self.thrust_scale, *self.torque_scale])

    def to_array(self, params: Params) -> np.ndarray:
        """The array :func:`lqr_update` reads (indices ``G_*`` of this module).

        Parameters
        ----------
        params : Params
            The controller's model of the plant (linearised for the gain; its thrust
            limit).

        Returns
        -------
        ndarray, shape (80,)
            The gain :func:`lqr_gain` row by row, then ``integral_limit`` (m s),
            ``position_error_limit`` (m), ``ref_rate_limit`` (rad/s) and the largest
            thrust (N).
        """
        K = lqr_gain(params, self)
        return np.concatenate([K.ravel(), [self.integral_limit, self.position_error_limit,
                                           self.ref_rate_limit, max_thrust(params)]])


class LQRController(CompiledLoopController):
    """The LQR about hover, with the position's integral and the reference's equilibrium.

    Parameters
    ----------
    params : Params
        The controller's model of the plant (linearised for the gain).
    gains : LQRGains or str, optional
        Weights and limits, or the preset ``"tuned"`` (default).
    dt : float
        Control period (s); :func:`slungload.simulate` sets it.
    """

    name = "lqr"
    gains_class = LQRGains
    state_size = 7  # integrals x, y, z; the previous carried direction; a flag
    step = staticmethod(lqr_update)

    @classmethod
    def memory(cls, gains: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
        """The integrals (when their gain is not zero); the equilibrium's memory is held.

        At a hover the reference's acceleration is 0, so the previous carried direction is
        straight up whatever the state: held there (primed), out of the linearisation.

        Parameters
        ----------
        gains : ndarray
            The gains array (:meth:`LQRGains.to_array`).

        Returns
        -------
        c0 : ndarray, shape (7,)
            The memory at hover.
        index : ndarray of int64
            The integrals the linearisation carries.
        names : tuple of str
            Their names.
        """
        c0 = np.zeros(cls.state_size)
        c0[C_U + 2] = 1.0
        c0[C_PRIMED] = 1.0
        K = gains[G_K:G_K + 4 * N_AUG].reshape(4, N_AUG)
        on = bool(np.any(K[:, N_STATE:] != 0.0))
        idx = [C_INT_X, C_INT_Y, C_INT_Z] if on else []
        return c0, np.array(idx, dtype=np.int64), ("int_x", "int_y", "int_z")[:len(idx)]
