"""The cascaded PID controller the paper compares the model-based one with (Table 1).

Position PID, per axis, on the error ``e = p_d - p``: ``a = Kp e + Ki int(e) + Kd e_dot``,
a desired acceleration (m/s^2) with no model and no feed-forward. Small-angle mapping to
set-points: ``phi_d = (a_x s_psi - a_y c_psi) / g``, ``theta_d = (a_x c_psi + a_y s_psi) / g``
(scaled together so that ``sqrt(phi_d^2 + theta_d^2)`` stays below the tilt limit),
``U1 = (m + m_L)(g + a_z) / (c_phi c_theta)``.

Attitude PID, per angle: ``Kp e + Ki int(e) + Kd e_dot``, either an angular acceleration
multiplied by the inertia (``torque_scaled``) or the torque itself.

Anti-windup: each integrator's contribution ``Ki int(e)`` is clamped to a bound, and the
integrator stops accumulating in the direction that would push it past the bound.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from slungload._jit import njit
from slungload.control.base import CompiledLoopController
from slungload.control.gains import Gains
from slungload.control.model_based import wrap_angle
from slungload.models.state import PHI, PHI_DOT, PSI, PSI_DOT, THETA, THETA_DOT, VX, VY, VZ, X, Y, Z
from slungload.params import I_G, I_JX, I_JY, I_JZ, I_M, I_ML, Params
from slungload.rotors import max_thrust
from slungload.trajectories.base import R_POS, R_VEL, R_YAW, R_YAW_RATE

# Layout of PIDGains.to_array (three entries for the per-axis gains).
G_KP_POS, G_KI_POS, G_KD_POS, G_KP_ATT, G_KI_ATT, G_KD_ATT = 0, 3, 6, 9, 12, 15  # Kp, Ki, Kd blocks
G_MAX_TILT, G_I_LIMIT_POS, G_I_LIMIT_ATT, G_TORQUE_SCALED, G_U1_MAX = 18, 19, 20, 21, 22
# Layout of the memory cstate: the integrators.
C_INT_X, C_INT_Y, C_INT_Z, C_INT_PHI, C_INT_THETA, C_INT_PSI = range(6)

__all__ = ["PIDController", "PIDGains", "pid_update"]


@njit(cache=True, error_model="numpy")
def _pid_axis(e: float, edot: float, gains: np.ndarray, kp_index: int, axis: int,
              cstate: np.ndarray, i: int, limit: float, dt: float) -> float:
    """One axis of a PID: gains at ``kp_index + axis`` (Kp), +3 (Ki), +6 (Kd)."""
    kp = gains[kp_index + axis]
    ki = gains[kp_index + 3 + axis]
    kd = gains[kp_index + 6 + axis]
    if ki > 0.0:
        cand = cstate[i] + e * dt
        if abs(ki * cand) <= limit or abs(cand) < abs(cstate[i]):
            cstate[i] = cand
        else:
            cstate[i] = math.copysign(limit / ki, cand)
    return kp * e + ki * cstate[i] + kd * edot


@njit(cache=True, error_model="numpy", inline="always")
def pid_update(t: float, y: np.ndarray, ref: np.ndarray, gains: np.ndarray,
               cstate: np.ndarray, pm: np.ndarray, dt: float, U: np.ndarray) -> None:
    """One step of the cascaded PID controller (compiled).

    Parameters
    ----------
    t : float
        Time (s).
    y : ndarray, shape (16,)
        Measured state.
    ref : ndarray, shape (12,)
        Packed reference sample.
    gains : ndarray
        Layout of :meth:`PIDGains.to_array`.
    cstate : ndarray, shape (6,)
        Integrators: position x, y, z, then roll, pitch, yaw. Mutated.
    pm : ndarray
        The controller's model parameters (masses, inertia and g are used).
    dt : float
        Control period (s).
    U : ndarray, shape (4,)
        Output command.
    """
    m, mL, g = pm[I_M], pm[I_ML], pm[I_G]
    lim_p, lim_a = gains[G_I_LIMIT_POS], gains[G_I_LIMIT_ATT]
    ax = _pid_axis(ref[R_POS] - y[X], ref[R_VEL] - y[VX], gains, G_KP_POS, 0, cstate, C_INT_X,
                   lim_p, dt)
    ay = _pid_axis(ref[R_POS + 1] - y[Y], ref[R_VEL + 1] - y[VY], gains, G_KP_POS, 1, cstate,
                   C_INT_Y, lim_p, dt)
    az = _pid_axis(ref[R_POS + 2] - y[Z], ref[R_VEL + 2] - y[VZ], gains, G_KP_POS, 2, cstate,
                   C_INT_Z, lim_p, dt)
    psi_d = ref[R_YAW]
    cp, sp = math.cos(psi_d), math.sin(psi_d)
    tilt = gains[G_MAX_TILT]
    phi_d = (ax * sp - ay * cp) / g
    theta_d = (ax * cp + ay * sp) / g
    norm = math.sqrt(phi_d * phi_d + theta_d * theta_d)
    if norm > tilt:  # limit the combined tilt, keeping its direction
        phi_d *= tilt / norm
        theta_d *= tilt / norm
    phi, theta = y[PHI], y[THETA]
    U1 = (m + mL) * (g + az) / (math.cos(phi) * math.cos(theta))
    U[0] = min(max(U1, 0.0), gains[G_U1_MAX])
    a_phi = _pid_axis(wrap_angle(phi_d - phi), -y[PHI_DOT], gains, G_KP_ATT, 0, cstate,
                      C_INT_PHI, lim_a, dt)
    a_theta = _pid_axis(wrap_angle(theta_d - theta), -y[THETA_DOT], gains, G_KP_ATT, 1, cstate,
                        C_INT_THETA, lim_a, dt)
    a_psi = _pid_axis(wrap_angle(psi_d - y[PSI]), ref[R_YAW_RATE] - y[PSI_DOT], gains, G_KP_ATT, 2,
                      cstate, C_INT_PSI, lim_a, dt)
    if gains[G_TORQUE_SCALED] > 0.5:
        U[1] = pm[I_JX] * a_phi
        U[2] = pm[I_JY] * a_theta
        U[3] = pm[I_JZ] * a_psi
    else:
        U[1] = a_phi
        U[2] = a_theta
        U[3] = a_psi


@dataclass
class PIDGains(Gains):
    """Gains of the cascaded PID controller.

    The position PID gives a desired acceleration (m/s^2) per axis; the attitude PID gives
    a desired angular acceleration (rad/s^2), multiplied by the inertia into a torque.

    Parameters
    ----------
    kp_pos, ki_pos, kd_pos : float or 3 floats
        Position gains for x, y, z (1/s^2, 1/s^3, 1/s).
    kp_att, ki_att, kd_att : float or 3 floats
        Attitude gains for roll, pitch, yaw (1/s^2, 1/s^3, 1/s).
    max_tilt_deg : float
        Largest commanded tilt (deg).
    i_limit_pos : float
        Anti-windup bound on each position integrator's contribution (m/s^2).
    i_limit_att : float
        Anti-windup bound on each attitude integrator's contribution (rad/s^2).
    torque_scaled : bool
        If True (default) the attitude PID output is an angular acceleration multiplied
        by the inertia; if False it is the torque itself (N m/rad), as a Simulink model
        without inertia scaling would use.
    """

    kp_pos: tuple[float, float, float] | float = (6.0, 6.0, 9.0)
    ki_pos: tuple[float, float, float] | float = (1.0, 1.0, 1.5)
    kd_pos: tuple[float, float, float] | float = (5.0, 5.0, 6.0)
    kp_att: tuple[float, float, float] | float = 900.0
    ki_att: tuple[float, float, float] | float = 0.0
    kd_att: tuple[float, float, float] | float = 60.0
    max_tilt_deg: float = 35.0
    i_limit_pos: float = 3.0
    i_limit_att: float = 50.0
    torque_scaled: bool = True

    TRIPLES = ("kp_pos", "ki_pos", "kd_pos", "kp_att", "ki_att", "kd_att")
    PRESETS = {
        "tuned": {},
        # Table 1's PID gains; they fly only as a torque PID (docs/paper.md, choice 10)
        "paper": dict(kp_pos=(50.0, 50.0, 40.0), ki_pos=(8.0, 8.0, 20.0),
                      kd_pos=(8.0, 8.0, 14.0), kp_att=80.0, ki_att=10.0,
                      kd_att=(8.0, 8.0, 6.0), torque_scaled=False),
    }

    def to_array(self, params: Params) -> np.ndarray:
        """The array :func:`pid_update` reads (indices ``G_*`` of this module).

        Parameters
        ----------
        params : Params
            The controller's model of the plant (for the thrust limit).

        Returns
        -------
        ndarray, shape (23,)
            Gains, the tilt limit (rad), the anti-windup bounds, the torque-scaling flag
            and the largest thrust (N).
        """
        return np.array([
            *self.kp_pos, *self.ki_pos, *self.kd_pos,
            *self.kp_att, *self.ki_att, *self.kd_att,
            math.radians(self.max_tilt_deg),
            self.i_limit_pos, self.i_limit_att,
            1.0 if self.torque_scaled else 0.0,
            max_thrust(params),
        ])


class PIDController(CompiledLoopController):
    """Cascaded position and attitude PID with anti-windup.

    Parameters
    ----------
    params : Params
        Masses, inertia and g the controller assumes.
    gains : PIDGains or str, optional
        Gains, or a preset name: ``"tuned"`` (default) or ``"paper"`` (Table 1).
    dt : float
        Control period (s) the integrators assume; :func:`slungload.simulate` sets it.
    """

    name = "pid"
    gains_class = PIDGains
    state_size = 6  # integrators: x, y, z, roll, pitch, yaw
    step = staticmethod(pid_update)

    @classmethod
    def memory(cls, gains: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
        """The integrators whose gain is not zero (fixed point 0 at hover).

        Parameters
        ----------
        gains : ndarray
            The gains array (:meth:`PIDGains.to_array`).

        Returns
        -------
        c0 : ndarray, shape (6,)
            Zeros: no error and no force to trim at hover.
        index : ndarray of int64
            The integrators the linearisation carries.
        names : tuple of str
            Their names.
        """
        labels = ("int_x", "int_y", "int_z", "int_phi", "int_theta", "int_psi")
        ki = (G_KI_POS, G_KI_POS + 1, G_KI_POS + 2, G_KI_ATT, G_KI_ATT + 1, G_KI_ATT + 2)
        idx = [i for i in range(6) if gains[ki[i]] > 0.0]
        return (np.zeros(cls.state_size), np.array(idx, dtype=np.int64),
                tuple(labels[i] for i in idx))
