"""Rotor aerodynamics (paper eq. 1) and the mixer between rotor speeds and inputs (eq. 7).

"+" layout at arm length l: rotor 1 on +x_body, 2 on -y_body, 3 on -x_body, 4 on +y_body.
``T_i = k_T w_i^2`` and ``Q_i = k_Q w_i^2`` with the constants of :class:`Params`;
``U1 = sum T_i``, ``U2 = l (T4 - T2)``, ``U3 = l (T3 - T1)``, ``U4 = -Q1 + Q2 - Q3 + Q4``.
The rotor speed limits act on the squared speeds, which is where a real actuator
saturates; :func:`saturate_inputs` is what the simulator applies to every command.
"""

from __future__ import annotations

import numpy as np

from slungload._jit import njit
from slungload.params import I_ARM, I_KQ, I_KT, I_WMAX, I_WMIN, Params
from slungload.validation import as_vector

__all__ = [
    "inputs_from_rotor_speeds",
    "rotor_speeds_from_inputs",
    "rotor_speeds_of_rows",
    "saturate_inputs",
    "mixer_matrix",
    "max_thrust",
    "saturate_tuple",
]


@njit(cache=True, error_model="numpy")
def _inputs_from_squares(s1: float, s2: float, s3: float, s4: float, p: np.ndarray) -> tuple:
    kT, kQ, l = p[I_KT], p[I_KQ], p[I_ARM]
    return (
        kT * (s1 + s2 + s3 + s4),
        l * kT * (s4 - s2),
        l * kT * (s3 - s1),
        kQ * (-s1 + s2 - s3 + s4),
    )


@njit(cache=True, error_model="numpy")
def _squares_from_inputs(U1: float, U2: float, U3: float, U4: float, p: np.ndarray) -> tuple:
    kT, kQ, l = p[I_KT], p[I_KQ], p[I_ARM]
    even = 0.5 * (U1 / kT + U4 / kQ)  # s2 + s4
    odd = 0.5 * (U1 / kT - U4 / kQ)  # s1 + s3
    d24 = U2 / (l * kT)  # s4 - s2
    d13 = U3 / (l * kT)  # s3 - s1
    return (0.5 * (odd - d13), 0.5 * (even - d24), 0.5 * (odd + d13), 0.5 * (even + d24))


@njit(cache=True, error_model="numpy")
def saturate_tuple(U1: float, U2: float, U3: float, U4: float, p: np.ndarray) -> tuple:
    """The inputs the rotors actually produce for a command, allocation-free.

    Each squared rotor speed is clipped to ``[w_min^2, w_max^2]``.

    Parameters
    ----------
    U1, U2, U3, U4 : float
        Commanded thrust (N) and body torques (N m).
    p : ndarray
        Parameter array (``Params.to_array()``).

    Returns
    -------
    tuple of 4 floats
        Achieved ``(U1, U2, U3, U4)``.
    """
    lo = p[I_WMIN] * p[I_WMIN]
    hi = p[I_WMAX] * p[I_WMAX]
    s1, s2, s3, s4 = _squares_from_inputs(U1, U2, U3, U4, p)
    s1 = min(max(s1, lo), hi)
    s2 = min(max(s2, lo), hi)
    s3 = min(max(s3, lo), hi)
    s4 = min(max(s4, lo), hi)
    return _inputs_from_squares(s1, s2, s3, s4, p)


def _as_params_array(params: Params | np.ndarray) -> np.ndarray:
    return params.to_array() if isinstance(params, Params) else np.asarray(params, dtype=float)


def inputs_from_rotor_speeds(w: np.ndarray, params: Params) -> np.ndarray:
    """Inputs U from the four rotor speeds (eqs. 1, 6, 7), no limits applied.

    Parameters
    ----------
    w : array_like, shape (4,)
        Rotor speeds (rad/s); the sign is ignored (thrust grows with w^2).
    params : Params

    Returns
    -------
    ndarray, shape (4,)
        ``[U1 (N), U2, U3, U4 (N m)]``.
    """
    w = as_vector("rotor speeds", w, 4)
    s = w * w
    return np.array(_inputs_from_squares(s[0], s[1], s[2], s[3], _as_params_array(params)))


def rotor_speeds_from_inputs(U: np.ndarray, params: Params, *, clip: bool = True) -> np.ndarray:
    """Rotor speeds that produce the inputs U (inverse mixer).

    Parameters
    ----------
    U : array_like, shape (4,)
        Thrust (N) and body torques (N m).
    params : Params
    clip : bool
        Clip the squared speeds to the rotor limits (default). Without clipping a command
        that needs a negative squared speed raises ValueError.

    Returns
    -------
    ndarray, shape (4,)
        Rotor speeds (rad/s), non-negative.
    """
    U = as_vector("U", U, 4)
    p = _as_params_array(params)
    s = np.array(_squares_from_inputs(U[0], U[1], U[2], U[3], p))
    if clip:
        s = np.clip(s, p[I_WMIN] ** 2, p[I_WMAX] ** 2)
    elif np.any(s < 0.0):
        i = int(np.argmin(s))
        raise ValueError(
            f"U = {U.tolist()}: needs a negative squared speed for rotor {i + 1} "
            f"({s[i]:.4g} rad^2/s^2); rotors only push"
        )
    return np.sqrt(s)


def rotor_speeds_of_rows(U: np.ndarray, params: Params) -> np.ndarray:
    """Rotor speeds of many commands at once: :func:`rotor_speeds_from_inputs` row by row.

    The same closed-form inverse mixer (the compiled kernel's own formula, run by numpy
    on whole columns), the squared speeds clipped to the rotor limits; each row's speeds
    depend on that row alone, however many rows are given.

    Parameters
    ----------
    U : array_like, shape (N, 4)
        Thrusts (N) and body torques (N m), one command a row.
    params : Params
        The plant (its rotor constants and limits).

    Returns
    -------
    ndarray, shape (N, 4)
        Rotor speeds (rad/s), non-negative.
    """
    U = np.asarray(U, dtype=float).reshape(-1, 4)
    p = _as_params_array(params)
    s = np.column_stack(_squares_from_inputs.py_func(U[:, 0], U[:, 1], U[:, 2], U[:, 3], p))
    return np.sqrt(np.clip(s, p[I_WMIN] ** 2, p[I_WMAX] ** 2))


def saturate_inputs(U: np.ndarray, params: Params) -> np.ndarray:
    """The inputs the rotors actually deliver for a command U (rotor limits applied).

    Parameters
    ----------
    U : array_like, shape (4,)
        Commanded thrust (N) and body torques (N m).
    params : Params

    Returns
    -------
    ndarray, shape (4,)
    """
    U = as_vector("U", U, 4)
    return np.array(saturate_tuple(U[0], U[1], U[2], U[3], _as_params_array(params)))


def mixer_matrix(params: Params) -> np.ndarray:
    """The 4x4 matrix A with ``U = A [w1^2, w2^2, w3^2, w4^2]``.

    Parameters
    ----------
    params : Params

    Returns
    -------
    ndarray, shape (4, 4)
        Units N s^2 (row 1) and N m s^2 (rows 2 to 4).
    """
    p = _as_params_array(params)
    cols = [
        _inputs_from_squares(*(1.0 * (i == j) for i in range(4)), p) for j in range(4)
    ]
    return np.array(cols).T


def max_thrust(params: Params) -> float:
    """Largest total thrust the rotors can give, ``4 k_T w_max^2`` (N).

    Parameters
    ----------
    params : Params
        The plant's parameters (``k_T`` and ``rotor_speed_max``).

    Returns
    -------
    float
        Total thrust of the four rotors at ``rotor_speed_max`` (N).
    """
    return 4.0 * params.k_T * params.rotor_speed_max**2

