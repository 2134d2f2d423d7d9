"""Template of a compiled controller: copy this file, rename, change what is marked CHANGE.

The example is a plain cascaded PD with gravity compensation, no model of the load: the
position loop gives a desired acceleration, a small-angle map turns it into roll and pitch
set-points, and an attitude PD gives the torques (scaled by the inertia). It flies, but it
is no better than the PID; it is here to show the shape of a controller module
(:mod:`slungload.control.base` has the contract):

1. a gains dataclass deriving from :class:`~slungload.control.gains.Gains`, with
   presets and ``to_array`` laid out by module-level ``G_*`` indices;
2. the compiled update ``update(t, y, ref, gains, cstate, pm, dt, U)``, reading the state
   by the named indices of :mod:`slungload.models.state` and the reference by the ``R_*``
   indices of :mod:`slungload.trajectories.base`;
3. the controller class (``name``, ``gains_class``, ``state_size``, ``step``).

To make it selectable by name and compiled into the loop, add one line to
:data:`slungload.control.registry.CONTROLLERS` and run ``python -m slungload.sim.dispatch``.
Unregistered (as here), it still works: the simulator calls its compiled update from
Python once per control period.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from slungload._jit import njit
from slungload.control.base import CompiledLoopController
from slungload.control.gains import Gains
from slungload.models.state import PHI, PHI_DOT, PSI, PSI_DOT, THETA, THETA_DOT, VX, X
from slungload.params import I_G, I_JX, I_JY, I_JZ, I_M, I_ML, Params
from slungload.rotors import max_thrust
from slungload.trajectories.base import R_ACC, R_POS, R_VEL, R_YAW, R_YAW_RATE

__all__ = ["TemplateGains", "TemplateController", "template_update"]  # CHANGE: your names

# CHANGE: the layout of your gains array (to_array below and the update read it).
G_KP_POS, G_KD_POS, G_KP_ATT, G_KD_ATT, G_MAX_TILT, G_U1_MAX = 0, 3, 6, 9, 12, 13


@dataclass
class TemplateGains(Gains):  # CHANGE: your gains class's name
    """Gains of the template controller.

    Parameters
    ----------
    kp_pos, kd_pos : float or 3 floats
        Position gains (1/s^2, 1/s) for x, y, z.
    kp_att, kd_att : float or 3 floats
        Attitude gains (1/s^2, 1/s) for roll, pitch, yaw.
    max_tilt_deg : float
        Largest commanded tilt (deg), in (0, 90).
    """

    # CHANGE: your gains, with units in the docstring; defaults are the "tuned" preset.
    kp_pos: tuple[float, float, float] | float = 4.0
    kd_pos: tuple[float, float, float] | float = 4.0
    kp_att: tuple[float, float, float] | float = 900.0
    kd_att: tuple[float, float, float] | float = 60.0
    max_tilt_deg: float = 35.0

    TRIPLES = ("kp_pos", "kd_pos", "kp_att", "kd_att")
    PRESETS = {"tuned": {}}

    def to_array(self, params: Params) -> np.ndarray:
        """The array :func:`template_update` reads (indices ``G_*`` of this module).

        Parameters
        ----------
        params : Params
            The controller's model of the plant (for the thrust limit).

        Returns
        -------
        ndarray, shape (14,)
            Gains, the tilt limit (rad) and the largest thrust (N).
        """
        return np.array([*self.kp_pos, *self.kd_pos, *self.kp_att, *self.kd_att,
                         math.radians(self.max_tilt_deg), max_thrust(params)])


# CHANGE: your update's name (the generated dispatch imports it by that name)
@njit(cache=True, error_model="numpy", inline="always")
def template_update(t: float, y: np.ndarray, ref: np.ndarray, gains: np.ndarray,
                    cstate: np.ndarray, pm: np.ndarray, dt: float, U: np.ndarray) -> None:
    """One step of the template controller (compiled).

    Parameters
    ----------
    t : float
        Time (s).
    y : ndarray, shape (16,)
        Measured state.
    ref : ndarray, shape (12,)
        Packed reference sample.
    gains : ndarray
        Layout of :meth:`TemplateGains.to_array`.
    cstate : ndarray, shape (1,)
        Memory; unused here.
    pm : ndarray
        The controller's model parameters (masses, inertia, g).
    dt : float
        Control period (s).
    U : ndarray, shape (4,)
        Output command: thrust (N) and body torques (N m).
    """
    # CHANGE: your control law. Read y by name (y[X + i], y[VX + i], ...), never by number.
    g = pm[I_G]
    a = np.empty(3)
    for i in range(3):
        a[i] = (ref[R_ACC + i] + gains[G_KP_POS + i] * (ref[R_POS + i] - y[X + i])
                + gains[G_KD_POS + i] * (ref[R_VEL + i] - y[VX + i]))
    psi_d = ref[R_YAW]
    cp, sp = math.cos(psi_d), math.sin(psi_d)
    phi_d = (a[0] * sp - a[1] * cp) / g
    theta_d = (a[0] * cp + a[1] * sp) / g
    tilt = math.sqrt(phi_d * phi_d + theta_d * theta_d)
    if tilt > gains[G_MAX_TILT]:
        phi_d *= gains[G_MAX_TILT] / tilt
        theta_d *= gains[G_MAX_TILT] / tilt
    U1 = (pm[I_M] + pm[I_ML]) * (g + a[2]) / (math.cos(y[PHI]) * math.cos(y[THETA]))
    U[0] = min(max(U1, 0.0), gains[G_U1_MAX])
    U[1] = pm[I_JX] * (gains[G_KP_ATT] * (phi_d - y[PHI]) - gains[G_KD_ATT] * y[PHI_DOT])
    U[2] = pm[I_JY] * (gains[G_KP_ATT + 1] * (theta_d - y[THETA])
                       - gains[G_KD_ATT + 1] * y[THETA_DOT])
    U[3] = pm[I_JZ] * (gains[G_KP_ATT + 2] * (psi_d - y[PSI])
                       + gains[G_KD_ATT + 2] * (ref[R_YAW_RATE] - y[PSI_DOT]))


class TemplateController(CompiledLoopController):  # CHANGE: the class the registry names
    """The template controller: cascaded PD with gravity compensation (see the module).

    Parameters
    ----------
    params : Params
        The controller's model of the plant.
    gains : TemplateGains or str, optional
        Gains, or the preset name ``"tuned"``.
    dt : float
        Control period (s); :func:`slungload.simulate` sets it.
    """

    name = "template"  # CHANGE: the registry key (checked when the registry loads)
    gains_class = TemplateGains
    state_size = 1  # CHANGE: the length of your memory (integrators, previous values)
    step = staticmethod(template_update)
