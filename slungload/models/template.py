"""Template of a plant model: copy this file, rename, change what is marked CHANGE.

The example is the quadrotor carrying its load *held rigidly* below it: the load moves
with the vehicle (the cable angles keep their rates, zero for a hanging load), so the
translation is that of one body of mass ``m + m_L`` and the rotation is the quadrotor's
own (Euler's equation, shared with :mod:`slungload.models.newton_euler`). It is a
correct model of that simpler system, not of the swinging load; it is here to show the
shape of a model module (:mod:`slungload.models.base` has the contract):

1. the compiled kernel ``derivative(t, y, u, d, p, dy) -> tension``;
2. the model class (``name``, ``layout``, ``derivative``).

To fly it by name, add one line to :data:`slungload.models.registry.MODELS` and run
``python -m slungload.sim.dispatch``.
"""

from __future__ import annotations

import math

import numpy as np

from slungload._jit import njit
from slungload.frames import cable_direction_sc, rotation_sc
from slungload.models.base import Model
from slungload.models.newton_euler import attitude_accelerations
from slungload.models.state import (
    ALPHA,
    BETA,
    N_Q,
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
from slungload.params import I_G, I_JX, I_JY, I_JZ, I_KL, I_KR, I_M, I_ML

__all__ = ["RigidLoadModel", "rigid_load_derivative"]  # CHANGE: your names


@njit(cache=True, error_model="numpy", inline="always")
def rigid_load_derivative(t: float, y: np.ndarray, u: tuple, d: tuple,
                          p: np.ndarray, dy: np.ndarray) -> float:
    """State derivative of the quadrotor with its load held rigidly (the model kernel).

    Parameters
    ----------
    t : float
        Time (s); the model is autonomous.
    y : ndarray, shape (16,)
        State ``[q, q_dot]`` (SI units, rad).
    u : tuple of 4 float
        Thrust (N) and body torques (N m) actually applied.
    d : tuple of N_D float
        External-input row; not modelled here.
    p : ndarray
        Parameter array (``Params.to_array()``).
    dy : ndarray, shape (16,)
        Output: ``[q_dot, q_ddot]``.

    Returns
    -------
    float
        The force the cable carries along itself (N): ``m_L n . (a + g e3)``.
    """
    # CHANGE: your equations of motion. Read y by name, write every entry of dy.
    m, mL, g, kl = p[I_M], p[I_ML], p[I_G], p[I_KL]
    cf, sf = math.cos(y[PHI]), math.sin(y[PHI])
    ct, st = math.cos(y[THETA]), math.sin(y[THETA])
    R = rotation_sc(cf, sf, ct, st, math.cos(y[PSI]), math.sin(y[PSI]))
    mt = m + mL
    ax = (u[0] * R[2] - kl * y[VX]) / mt
    ay = (u[0] * R[5] - kl * y[VY]) / mt
    az = (u[0] * R[8] - kl * y[VZ]) / mt - g
    phidd, thetadd, psidd = attitude_accelerations(cf, sf, ct, st, y[PHI_DOT], y[THETA_DOT],
                                                   y[PSI_DOT], u[1], u[2], u[3], p[I_JX],
                                                   p[I_JY], p[I_JZ], p[I_KR])
    for i in range(N_Q):
        dy[i] = y[N_Q + i]
    dy[VX], dy[VY], dy[VZ] = ax, ay, az
    dy[PHI_DOT], dy[THETA_DOT], dy[PSI_DOT] = phidd, thetadd, psidd
    dy[N_Q + ALPHA] = 0.0  # the load is held: its cable angles do not accelerate
    dy[N_Q + BETA] = 0.0
    ca, sa = math.cos(y[ALPHA]), math.sin(y[ALPHA])
    cb, sb = math.cos(y[BETA]), math.sin(y[BETA])
    nx, ny, nz = cable_direction_sc(ca, sa, cb, sb)
    return mL * (nx * ax + ny * ay + nz * (az + g))


class RigidLoadModel(Model):  # CHANGE: the class the registry names
    """The quadrotor with its load held rigidly below it (the template model).

    Parameters
    ----------
    params : Params
        Physical parameters.
    """

    name = "rigid_load"  # CHANGE: the registry key (checked when the registry loads)
    layout = TAUT_CABLE  # CHANGE: your state layout (slungload.models.state.StateLayout)
    derivative = staticmethod(rigid_load_derivative)
