"""The closed loop over a run: the compiled loop, and the loop for a Python controller.

Both loops check the initial state, then at every control instant ``k`` (``t_k = k dt``)
get the command and call :func:`finish_period` (rotor limits, tension check, recording,
integration over the period, the check of the state it reaches). They differ only in
where the command comes from.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numba import njit

from slungload.environment.base import row_at
from slungload.events import EV_NONFINITE, EVENT_NONE
from slungload.sim._dispatch import controller_update
from slungload.sim.kernels import actuate, check_state, hold, work_arrays

__all__ = ["run_compiled", "run_python", "finish_period"]


@njit(cache=True, error_model="numpy", inline="always")
def finish_period(model: int, k: int, n_steps: int, every: int, dt: float, nsub: int,
                  y: np.ndarray, Uc: np.ndarray, d: tuple, p: np.ndarray,
                  Ua: np.ndarray, work: tuple, lim_theta: float, lim_alpha: float,
                  j: int, out_k: np.ndarray, out_y: np.ndarray, out_Uc: np.ndarray,
                  out_Ua: np.ndarray, out_T: np.ndarray) -> tuple:
    """The rest of control period k once the command Uc is known.

    Applies the rotor limits, checks the tension, records the sample if ``k`` is a
    multiple of ``every`` (or the last), then, unless it is the last, integrates y over the
    period and checks the state it reaches (an event there belongs to instant k + 1).

    Parameters
    ----------
    model : int
        The model's code in the dispatch.
    k, n_steps, every : int
        This control instant, the last one, and the recording stride.
    dt : float
        Control period (s).
    nsub : int
        RK4 steps per period.
    y : ndarray, shape (n,)
        The state, advanced in place.
    Uc : ndarray, shape (4,)
        The controller's command (N, N m).
    d : tuple of N_D float
        External-input row of this period.
    p : ndarray
        The plant's parameter array.
    Ua : ndarray, shape (4,)
        Output: the delivered command.
    work : tuple of 5 ndarray
        Scratch arrays for the integrator (:func:`slungload.sim.kernels.work_arrays`).
    lim_theta, lim_alpha : float
        Singularity thresholds of :func:`slungload.sim.kernels.check_state`.
    j : int
        Number of samples recorded so far.
    out_k, out_y, out_Uc, out_Ua, out_T : ndarray
        The record: step index, state, commands and tension.

    Returns
    -------
    tuple (int, int, int)
        The event code (0 for none), the new number of samples and the instant the event
        belongs to (k, or k + 1 for the state the period reached).
    """
    t = k * dt
    ev, T = actuate(model, t, y, Uc, d, p, Ua, work[0])
    if ev != EVENT_NONE:
        return ev, j, k
    if k % every == 0 or k == n_steps:
        out_k[j] = k
        out_y[j] = y
        out_Uc[j] = Uc
        out_Ua[j] = Ua
        out_T[j] = T
        j += 1
    if k == n_steps:
        return EVENT_NONE, j, k
    hold(model, t, y, Ua, d, p, dt / nsub, nsub, work, True)
    return check_state(y, lim_theta, lim_alpha), j, k + 1


@njit(cache=True, error_model="numpy")
def run_compiled(model: int, y0: np.ndarray, p: np.ndarray, dt: float, n_steps: int,
                 nsub: int, kind: int, gains: np.ndarray, cstate: np.ndarray,
                 pm: np.ndarray, ref: np.ndarray, d: np.ndarray, lim_theta: float,
                 lim_alpha: float, every: int, out_k: np.ndarray, out_y: np.ndarray,
                 out_Uc: np.ndarray, out_Ua: np.ndarray, out_T: np.ndarray) -> tuple:
    """The whole closed loop in compiled code, with a compiled controller.

    Parameters
    ----------
    model : int
        The model's code in the dispatch.
    y0 : ndarray, shape (n,)
        Initial state.
    p : ndarray
        The plant's parameter array.
    dt : float
        Control period (s).
    n_steps : int
        Number of control periods; instants 0..n_steps are visited.
    nsub : int
        RK4 steps per period.
    kind : int
        The controller's code in the dispatch.
    gains, cstate, pm : ndarray
        The controller's gains, memory (mutated) and model parameters.
    ref : ndarray, shape (n_steps + 1, 12)
        The packed reference on the control grid.
    d : ndarray, shape (n_steps + 1, N_D) or (1, N_D)
        The external-input rows on the control grid, or one row held over the run.
    lim_theta, lim_alpha : float
        Singularity thresholds of :func:`slungload.sim.kernels.check_state`.
    every : int
        Record every ``every``-th instant (and the last).
    out_k, out_y, out_Uc, out_Ua, out_T : ndarray
        The record: step index, state, commands and tension.

    Returns
    -------
    tuple (int, int, int)
        Number of samples recorded, the event code (0 for none) and the step at which the
        run ended (``n_steps`` if it completed).
    """
    n = y0.shape[0]
    y = y0.copy()
    work = work_arrays(n)
    Uc = np.empty(4)
    Ua = np.empty(4)
    j = 0
    ev = check_state(y, lim_theta, lim_alpha)
    if ev != EVENT_NONE:
        return j, ev, 0
    for k in range(n_steps + 1):
        controller_update(kind, k * dt, y, ref[k], gains, cstate, pm, dt, Uc)
        ev, j, k_ev = finish_period(model, k, n_steps, every, dt, nsub, y, Uc, row_at(d, k),
                                    p, Ua, work, lim_theta, lim_alpha, j, out_k, out_y,
                                    out_Uc, out_Ua, out_T)
        if ev != EVENT_NONE:
            return j, ev, k_ev
    return j, EVENT_NONE, n_steps


def run_python(command: Callable[[int, float, np.ndarray], np.ndarray], model: int,
               y0: np.ndarray, p: np.ndarray, dt: float, n_steps: int, nsub: int,
               d: np.ndarray, lim: float, every: int, out_k: np.ndarray, out_y: np.ndarray,
               out_Uc: np.ndarray, out_Ua: np.ndarray, out_T: np.ndarray) -> tuple:
    """The closed loop with the command from Python, the rest compiled.

    Parameters
    ----------
    command : callable
        ``command(k, t, y) -> Uc``: the command (N, N m) at instant k, time t (s), state y
        (a copy); a non-finite command stops the run (``non_finite_state``).
    model, y0, p, dt, n_steps, nsub, d
        As for :func:`run_compiled` (``dt`` in s).
    lim : float
        Singularity threshold for both the pitch and the cable angle: ``lim_theta`` and
        ``lim_alpha`` of :func:`slungload.sim.kernels.check_state` (unitless).
    every, out_k, out_y, out_Uc, out_Ua, out_T
        As for :func:`run_compiled`.

    Returns
    -------
    tuple (int, int, int)
        As for :func:`run_compiled`.
    """
    y = y0.copy()
    work = work_arrays(y.shape[0])
    Ua = np.empty(4)
    j = 0
    ev = check_state(y, lim, lim)
    if ev != EVENT_NONE:
        return j, ev, 0
    for k in range(n_steps + 1):
        Uc = np.ascontiguousarray(command(k, k * dt, y.copy()), dtype=float)
        if not np.all(np.isfinite(Uc)):
            return j, EV_NONFINITE, k
        ev, j, k_ev = finish_period(model, k, n_steps, every, dt, nsub, y, Uc, row_at(d, k),
                                    p, Ua, work, lim, lim, j, out_k, out_y, out_Uc, out_Ua,
                                    out_T)
        if ev != EVENT_NONE:
            return j, ev, k_ev
    return j, EVENT_NONE, n_steps
