"""The closed-form poles of each loop of a controller as designed (each loop on its own)."""

from __future__ import annotations

import cmath
from collections.abc import Sequence

import numpy as np

from slungload.control.gains import Gains
from slungload.control.model_based import MBAGains
from slungload.control.pid import PIDGains
from slungload.control.registry import make_gains
from slungload.params import Params

__all__ = ["loop_poles"]


def _quadratic_roots(kd: float, kp: float) -> np.ndarray:
    d = cmath.sqrt(0.25 * kd * kd - kp)
    r = np.array([-0.5 * kd + d, -0.5 * kd - d])
    return r.real if np.all(r.imag == 0.0) else r


def _poly_roots(coeffs: Sequence[float]) -> np.ndarray:
    if len(coeffs) == 3:
        return _quadratic_roots(coeffs[1], coeffs[2])
    r = np.roots(coeffs)
    r = r[np.lexsort((-r.imag, -r.real))]
    return r.real if np.all(np.abs(r.imag) <= 1e-12 * np.abs(r)) else r


def loop_poles(gains: Gains | str, params: Params | None = None,
               controller: str | None = None) -> dict[str, list[np.ndarray]]:
    """The closed-form poles of each loop as designed (each loop on its own).

    - MBA: roots of ``s^2 + Kd s + Kp`` per axis; with a perfect model the position error
      and the attitude error obey exactly these (eqs. 24 and 28).
    - PID: roots of ``s^3 + Kd s^2 + Kp s + Ki`` per axis; for the position loop this
      assumes a perfect, instantaneous attitude and the load moving with the vehicle.
      For the attitude loop without inertia scaling the gains are torques, divided by
      the inertia of ``params``. A loop with ``Ki = 0`` is a PD: ``s^2 + Kd s + Kp``.

    Parameters
    ----------
    gains : MBAGains, PIDGains or str
        The gains; a preset name needs ``controller``.
    params : Params, optional
        For the inertia of an unscaled PID attitude loop; default the paper's.
    controller : str, optional
        The registered controller, with a preset name for ``gains``.

    Returns
    -------
    dict
        ``{"position": [x, y, z], "attitude": [roll, pitch, yaw]}``, each an array of
        roots (1/s), real if all are real, slowest first.
    """
    if isinstance(gains, str):
        if controller is None:
            raise ValueError("controller: with a preset name for gains, name the controller "
                             "('mba' or 'pid')")
        gains = make_gains(controller, gains)
    if isinstance(gains, MBAGains):
        return {
            "position": [_quadratic_roots(gains.kd_pos[i], gains.kp_pos[i]) for i in range(3)],
            "attitude": [_quadratic_roots(gains.kd_att[i], gains.kp_att[i]) for i in range(3)],
        }
    if isinstance(gains, PIDGains):
        p = params if params is not None else Params.sadr2014()

        def loop(kp: float, ki: float, kd: float, scale: float) -> np.ndarray:
            if ki > 0.0:
                return _poly_roots([1.0, kd / scale, kp / scale, ki / scale])
            return _quadratic_roots(kd / scale, kp / scale)

        att_scale = (1.0, 1.0, 1.0) if gains.torque_scaled else p.inertia
        return {
            "position": [loop(gains.kp_pos[i], gains.ki_pos[i], gains.kd_pos[i], 1.0)
                         for i in range(3)],
            "attitude": [loop(gains.kp_att[i], gains.ki_att[i], gains.kd_att[i],
                              att_scale[i]) for i in range(3)],
        }
    raise ValueError(f"gains: expected MBAGains, PIDGains or a preset name, got {gains!r}")
