"""The pieces of one control period, compiled, shared by the simulator and the analysis.

A control period at ``t_k = k dt``: :func:`check_state` (finite, away from the
coordinates' singularities), the controller's command (compiled through
:func:`slungload.sim._dispatch.controller_update`, or from Python), :func:`actuate` (rotor
limits, the derivative at the period's start and the tension check), then :func:`hold`
(RK4 over the period with the command and the external-input row held). A hybrid cable's
period is :func:`slungload.sim.hybrid.hold_hybrid`, from the same RK4 step.
"""

from __future__ import annotations

import math

import numpy as np

from slungload._jit import njit
from slungload.events import EV_CABLE, EV_NONFINITE, EV_PITCH, EV_SLACK, EVENT_NONE
from slungload.models.state import ALPHA, THETA
from slungload.rotors import saturate_tuple
from slungload.sim._dispatch import model_derivative
from slungload.trig import sincos

__all__ = ["SURE", "sin_reaches", "check_state", "saturate_into", "actuate", "rk4_stage",
           "rk4_combine", "rk4_step", "hold", "work_arrays"]


#: Below ``lim (1 - SURE)`` a sine of :func:`slungload.trig.sincos` is surely below lim in
#: the C library's too (for ``|x| <=`` :data:`~slungload.trig.MEDIUM` they differ by an
#: ulp at most, beyond it they are the same; 1e-12 is thousands of ulps): the events' tests
#: of a singularity take the call only near their limit (:func:`sin_reaches`, and the
#: batched loop's screening, :mod:`slungload.sim.lanes`).
SURE = 1e-12


@njit(cache=True, error_model="numpy", inline="always")
def sin_reaches(x: float, lim: float) -> bool:
    """Whether ``|sin x| >= lim`` with the C library's sine: the test of every event and
    mode switch at a coordinate singularity.

    The branch-free sine (:func:`slungload.trig.sincos`, no call: cheaper than the C
    library's) answers for an angle whose sine is below ``lim (1 - SURE)`` (:data:`SURE`); only an
    angle that near the limit, or beyond it, takes the C library's, so the answer is the
    C library's in every case.

    Parameters
    ----------
    x : float
        An angle (rad).
    lim : float
        The threshold (unitless, > 0).

    Returns
    -------
    bool
        False for a NaN angle, as ``abs(math.sin(x)) >= lim`` is.
    """
    if abs(sincos(x)[0]) < lim * (1.0 - SURE):
        return False
    return abs(math.sin(x)) >= lim


@njit(cache=True, error_model="numpy")
def check_state(y: np.ndarray, lim_theta: float, lim_alpha: float) -> int:
    """The event code of a state: non-finite, or too near a singularity; 0 if fine.

    Parameters
    ----------
    y : ndarray, shape (n,)
        The state.
    lim_theta, lim_alpha : float
        ``|sin(theta)|`` and ``|sin(alpha)|`` at or above which the pitch or the cable
        angle counts as singular (unitless).

    Returns
    -------
    int
        An event code of :mod:`slungload.events`.
    """
    for i in range(y.shape[0]):
        if not math.isfinite(y[i]):
            return EV_NONFINITE
    if sin_reaches(y[THETA], lim_theta):
        return EV_PITCH
    if sin_reaches(y[ALPHA], lim_alpha):
        return EV_CABLE
    return EVENT_NONE


@njit(cache=True, error_model="numpy", inline="always")
def saturate_into(Uc: np.ndarray, p: np.ndarray, Ua: np.ndarray) -> None:
    """The command the rotors deliver (their speed limits), written into Ua.

    Parameters
    ----------
    Uc : ndarray, shape (4,)
        Commanded thrust (N) and torques (N m).
    p : ndarray
        The plant's parameter array.
    Ua : ndarray, shape (4,)
        Output: the delivered command.
    """
    a = saturate_tuple(Uc[0], Uc[1], Uc[2], Uc[3], p)
    for i in range(4):
        Ua[i] = a[i]


@njit(cache=True, error_model="numpy", inline="always")
def actuate(model: int, t: float, y: np.ndarray, Uc: np.ndarray, d: tuple,
            p: np.ndarray, Ua: np.ndarray, dy: np.ndarray) -> tuple:
    """Rotor limits on the command, then the derivative at y and the tension check.

    Parameters
    ----------
    model : int
        The model's code in the dispatch.
    t : float
        Time (s).
    y : ndarray, shape (n,)
        State at the period's start.
    Uc : ndarray, shape (4,)
        The controller's command (N, N m).
    d : tuple of N_D float
        External-input row (:func:`slungload.environment.base.row_at`).
    p : ndarray
        The plant's parameter array.
    Ua : ndarray, shape (4,)
        Output: the delivered command.
    dy : ndarray, shape (n,)
        Output: the derivative at y under Ua (the first RK4 stage of :func:`hold`).

    Returns
    -------
    tuple (int, float)
        The event code (slack cable, non-finite tension, or 0) and the tension (N).
    """
    saturate_into(Uc, p, Ua)
    T = model_derivative(model, t, y, (Ua[0], Ua[1], Ua[2], Ua[3]), d, p, dy)
    if not math.isfinite(T):
        return EV_NONFINITE, T
    if T < 0.0:
        return EV_SLACK, T
    return EVENT_NONE, T


@njit(cache=True, error_model="numpy", inline="always")
def rk4_stage(tmp: np.ndarray, y: np.ndarray, a: float, k: np.ndarray, n: int) -> None:
    """An RK4 stage state: ``tmp = y + a k`` over the first n entries.

    Parameters
    ----------
    tmp : ndarray
        Output.
    y : ndarray
        The state.
    a : float
        The stage's step (s): h / 2 or h.
    k : ndarray
        A stage's derivative.
    n : int
        How many entries.
    """
    for i in range(n):
        tmp[i] = y[i] + a * k[i]


@njit(cache=True, error_model="numpy", inline="always")
def rk4_combine(y: np.ndarray, h: float, work: tuple, n: int) -> None:
    """The RK4 update ``y += h / 6 (k1 + 2 k2 + 2 k3 + k4)`` over the first n entries.

    Parameters
    ----------
    y : ndarray
        The state, advanced in place.
    h : float
        Step length (s).
    work : tuple of ndarray
        k1, k2, k3, k4 first (:func:`work_arrays`).
    n : int
        How many entries.
    """
    k1, k2, k3, k4 = work[0], work[1], work[2], work[3]
    for i in range(n):
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@njit(cache=True, error_model="numpy")
def rk4_step(model: int, t: float, y: np.ndarray, u: tuple, d: tuple, p: np.ndarray,
             h: float, work: tuple) -> None:
    """One classical RK4 step of length h of the model's kernel on y, u and d held.

    The first stage's derivative must be in ``work[0]`` already (the caller computes it,
    and checks the tension it returns): three kernel calls here, not four. Compiled once
    per model and called, not inlined into the loops, which keeps the loop's compile short
    (numba's typing of inlined code is most of a compile).

    Parameters
    ----------
    model : int
        The model's code in the dispatch.
    t : float
        Time (s) at the step's start.
    y : ndarray
        State, advanced in place.
    u : tuple of 4 float
        Delivered command (N, N m).
    d : tuple of N_D float
        External-input row.
    p : ndarray
        The plant's parameter array.
    h : float
        Step length (s).
    work : tuple of 6 ndarray
        Scratch arrays (:func:`work_arrays`), at least as long as y; ``work[0]`` holds
        the derivative at y.
    """
    k1, k2, k3, tmp = work[0], work[1], work[2], work[4]
    n = y.shape[0]
    # the stages written out (a loop over them is slower: docs/performance.md)
    rk4_stage(tmp, y, 0.5 * h, k1, n)
    model_derivative(model, t + 0.5 * h, tmp, u, d, p, k2)
    rk4_stage(tmp, y, 0.5 * h, k2, n)
    model_derivative(model, t + 0.5 * h, tmp, u, d, p, k3)
    rk4_stage(tmp, y, h, k3, n)
    model_derivative(model, t + h, tmp, u, d, p, work[3])
    rk4_combine(y, h, work, n)


@njit(cache=True, error_model="numpy", inline="always")
def hold(model: int, t: float, y: np.ndarray, Ua: np.ndarray, d: tuple, p: np.ndarray,
         h: float, nsub: int, work: tuple, k1_ready: bool) -> None:
    """Integrate y in place over ``nsub`` RK4 steps of length h, Ua and d held.

    Parameters
    ----------
    model : int
        The model's code in the dispatch.
    t : float
        Time (s) at the start.
    y : ndarray, shape (n,)
        State, advanced in place.
    Ua : ndarray, shape (4,)
        Delivered command (N, N m).
    d : tuple of N_D float
        External-input row (:func:`slungload.environment.base.row_at`).
    p : ndarray
        The plant's parameter array.
    h : float
        Step length (s).
    nsub : int
        Number of steps.
    work : tuple of 6 ndarray, each shape (>= n,)
        Scratch arrays (:func:`work_arrays`): k1, k2, k3, k4 and a stage state.
    k1_ready : bool
        ``work[0]`` already holds the derivative at y (:func:`actuate` computed it), which saves
        one evaluation per control period.
    """
    u = (Ua[0], Ua[1], Ua[2], Ua[3])  # by value: cheaper than an array in a call
    for j in range(nsub):
        if j > 0 or not k1_ready:
            model_derivative(model, t + j * h, y, u, d, p, work[0])
        rk4_step(model, t + j * h, y, u, d, p, h, work)


@njit(cache=True, error_model="numpy")
def work_arrays(n: int) -> tuple:
    """Scratch arrays for :func:`hold`: the four RK4 stages, a stage state and a spare.

    Parameters
    ----------
    n : int
        Length of the longest state they serve (a hybrid cable's free state is longer
        than the taut one).

    Returns
    -------
    tuple of 6 ndarray, each shape (n,)
        Uninitialised float64 arrays (a tuple, so that compiled code indexes it for free):
        k1, k2, k3, k4, the stage state, and a spare (the state saved before a slack step,
        the load's position when recording).
    """
    return (np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n))
