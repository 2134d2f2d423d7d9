"""The cable's modes over a control period: taut in the chart, taut off it, slack.

The state ``c`` (:mod:`slungload.models.slack`) is flown in one of three modes:

``MODE_CHART`` (0)
    Taut, by the model's own kernel in the (alpha, beta) chart: the paper's system.
``MODE_SLACK`` (1)
    Slack: both bodies in free flight (:func:`slungload.models.slack.free_derivative`).
``MODE_SPHERE`` (2)
    Taut, written without angles (:func:`slungload.models.slack.sphere_derivative`),
    where the chart is singular.

The switches, each at an RK4 step's start unless said otherwise:

- chart -> sphere when ``|sin alpha|`` reaches ``lim_alpha`` (the cable within the
  singularity margin of horizontal along y); sphere -> chart once ``|sin alpha|`` is back
  below ``2 lim_alpha**2 - 1`` (twice the margin away: a hysteresis, so that the mode
  does not chatter);
- taut -> slack, for a hybrid cable, when the tension is negative. It passes through
  zero continuously, and at zero both modes have the same accelerations, so taking the
  switch at the step's start costs an error of second order in the step;
- slack -> taut when the bodies end a step farther apart than r while moving apart: the
  instant they reached r is found within the step (the Illinois form of regula falsi,
  each trial the same RK4 step shortened, to 1e-13 r), the cable jerks taut there
  (:func:`slungload.models.slack.jerk`) and the rest of the step is flown in the mode it
  leaves. A rebound (restitution > 0) is logged as two switches at the same instant,
  taut then slack, and starts a new slack phase. A graze that begins and ends within
  one step (the bodies farther apart than r only inside it) is not seen: the distance
  it passes r by is at most ``a h^2 / 8`` (``a`` their relative acceleration along the
  cable; 1.3e-6 m for 10 m/s^2 at h = 1 ms), and the speed apart it would have jerked
  away at most ``a h / 2`` (5 mm/s).

A flight that stays in the chart is the taut model's float for float (the same RK4
steps, :func:`slungload.sim.kernels.rk4_step`). The record of the switches is ``hyb``
(:func:`hybrid_arrays`): the mode, the time spent slack, the number of taut/slack
switches and of slack phases, and the first :data:`SWITCH_LOG` switches' times and modes.
"""

from __future__ import annotations

import math

import numpy as np
from numba.core import types
from numba.extending import overload

from slungload._jit import njit
from slungload.models.slack import (
    N_FREE,
    chart,
    free_derivative,
    jerk,
    leave_sphere,
    onto_sphere,
    separation,
    sphere_derivative,
)
from slungload.models.state import ALPHA, N_STATE
from slungload.params import I_G, I_R
from slungload.sim._dispatch import model_derivative
from slungload.sim.kernels import rk4_combine, rk4_stage, rk4_step, sin_reaches

__all__ = ["CABLE_MODELS", "CABLE_TAUT", "CABLE_HYBRID", "SWITCH_LOG", "MODE_CHART",
           "MODE_SLACK", "MODE_SPHERE", "H_MODE", "H_SLACK_TIME", "H_SWITCHES", "H_PHASES",
           "hybrid_arrays", "hold_hybrid", "free_step", "go_slack", "sphere_step",
           "sphere_tension"]

#: The cable models by name and code: ``taut`` stops a run whose cable would go slack
#: (the ``slack_cable`` event); ``hybrid`` lets it.
CABLE_TAUT = 0
CABLE_HYBRID = 1
CABLE_MODELS = {"taut": CABLE_TAUT, "hybrid": CABLE_HYBRID}
#: The modes (see the module).
MODE_CHART, MODE_SLACK, MODE_SPHERE = 0, 1, 2
#: How many switches the record keeps the times of (the count is always exact).
SWITCH_LOG = 100_000
#: Entries of the hybrid record's head: the mode, the time spent slack (s), the number of
#: taut/slack switches, the number of slack phases.
H_MODE, H_SLACK_TIME, H_SWITCHES, H_PHASES = range(4)
_TOL = 1e-13  # the crossing of the sphere, relative to r
_MAX_ITER = 60
_MAX_SEGMENTS = 64  # pieces of one step: past them, no more switches within it


def hybrid_arrays() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The hybrid record of a run, empty: its head, and the switch times and modes.

    Returns
    -------
    tuple of ndarray
        ``head`` (4,), indexed by :data:`H_MODE`, :data:`H_SLACK_TIME`,
        :data:`H_SWITCHES`, :data:`H_PHASES`; the switch times (s, :data:`SWITCH_LOG`);
        the state each switch entered (1 taut, 0 slack; int8).
    """
    return np.zeros(4), np.empty(SWITCH_LOG), np.empty(SWITCH_LOG, dtype=np.int8)


@njit(cache=True, error_model="numpy", inline="always")
def _log(hyb: tuple, t: float, taut: bool) -> None:
    head, times, modes = hyb
    i = int(head[H_SWITCHES])
    if i < times.shape[0]:
        times[i] = t
        modes[i] = 1 if taut else 0
    head[H_SWITCHES] = i + 1
    if not taut:
        head[H_PHASES] += 1.0


@njit(cache=True, error_model="numpy")
def go_slack(c: np.ndarray, p: np.ndarray, t: float, hyb: tuple) -> None:
    """The cable goes slack at t (from either taut mode).

    Parameters
    ----------
    c : ndarray, shape (N_FREE,)
        The state; from the chart, the load's position and velocity are written.
    p : ndarray
        Parameter array.
    t : float
        Time (s).
    hyb : tuple
        The hybrid record (:func:`hybrid_arrays`).
    """
    if hyb[0][H_MODE] == MODE_CHART:
        leave_sphere(c, p[I_R])
    hyb[0][H_MODE] = MODE_SLACK
    _log(hyb, t, False)


@njit(cache=True, error_model="numpy", inline="always")
def _taut_mode(c: np.ndarray, lim_alpha: float) -> float:
    """The taut mode of a state on the sphere, its chart entries written."""
    return MODE_SPHERE if abs(math.sin(c[ALPHA])) >= lim_alpha else MODE_CHART


def _free_derivative(taut: bool, t: float, c: np.ndarray, u: tuple, d: tuple,
                     p: np.ndarray, dc: np.ndarray) -> None:
    """The free state's derivative into dc: taut off the chart, or slack (compiled code
    only: an overload, which compiles only the one a literal ``taut`` names)."""
    raise TypeError("_free_derivative is called from compiled code")


@overload(_free_derivative, prefer_literal=True)
def _free_derivative_compiled(taut, t, c, u, d, p, dc):
    if isinstance(taut, types.BooleanLiteral):
        kernel = sphere_derivative if taut.literal_value else free_derivative
        return lambda taut, t, c, u, d, p, dc: kernel(t, c, u, d, p, dc)

    def either(taut, t, c, u, d, p, dc):
        if taut:
            sphere_derivative(t, c, u, d, p, dc)
        else:
            free_derivative(t, c, u, d, p, dc)
    return either


@njit(cache=True, error_model="numpy")
def _rk4_free(t: float, c: np.ndarray, u: tuple, d: tuple, p: np.ndarray, h: float,
              taut: bool, work: tuple) -> None:
    """One RK4 step of length h on the free state: free flight, or taut off the chart."""
    k1, k2, k3, k4, tmp = work[0], work[1], work[2], work[3], work[4]
    _free_derivative(taut, t, c, u, d, p, k1)
    rk4_stage(tmp, c, 0.5 * h, k1, N_FREE)
    _free_derivative(taut, t + 0.5 * h, tmp, u, d, p, k2)
    rk4_stage(tmp, c, 0.5 * h, k2, N_FREE)
    _free_derivative(taut, t + 0.5 * h, tmp, u, d, p, k3)
    rk4_stage(tmp, c, h, k3, N_FREE)
    _free_derivative(taut, t + h, tmp, u, d, p, k4)
    rk4_combine(c, h, work, N_FREE)


@njit(cache=True, error_model="numpy")
def sphere_tension(t: float, c: np.ndarray, u: tuple, d: tuple, p: np.ndarray,
                   dc: np.ndarray) -> float:
    """The tension (N) of a taut free state off the chart; its derivative into dc.

    :func:`slungload.models.slack.sphere_derivative` behind a call: the modes off the
    chart are compiled once, not inlined into every loop (which would cost compile time
    and nothing at run time, where they are rare).

    Parameters
    ----------
    t : float
        Time (s).
    c : ndarray, shape (N_FREE,)
        The free state, taut.
    u : tuple of 4 float
        Delivered command (N, N m).
    d : tuple of N_D float
        External-input row.
    p : ndarray
        Parameter array.
    dc : ndarray, shape (N_FREE,)
        Output: the derivative.

    Returns
    -------
    float
        The tension (N); negative if the cable could not stay taut.
    """
    return sphere_derivative(t, c, u, d, p, dc)


@njit(cache=True, error_model="numpy")
def sphere_step(t: float, c: np.ndarray, u: tuple, d: tuple, p: np.ndarray, h: float,
                work: tuple) -> float:
    """One RK4 step of the taut cable off the chart, back onto the sphere; ``|sin alpha|``.

    Parameters
    ----------
    t : float
        Time (s) at the start.
    c : ndarray, shape (N_FREE,)
        The free state, advanced in place, its chart entries written.
    u, d, p
        Delivered command, external-input row and parameter array.
    h : float
        Step length (s).
    work : tuple of 6 ndarray, each shape (N_FREE,)
        Scratch arrays.

    Returns
    -------
    float
        ``|sin alpha|`` after the step, for the choice of the next mode.
    """
    _rk4_free(t, c, u, d, p, h, True, work)
    onto_sphere(c, p)
    chart(c)
    return abs(math.sin(c[ALPHA]))


@njit(cache=True, error_model="numpy")
def free_step(t: float, c: np.ndarray, u: tuple, d: tuple, p: np.ndarray, h: float,
              e: float, v_end: float, lim_alpha: float, work: tuple, hyb: tuple) -> float:
    """Fly a slack cable's state free for up to h, to the jerk if it comes first.

    Parameters
    ----------
    t : float
        Time (s) at the start.
    c : ndarray, shape (N_FREE,)
        The free state, advanced in place.
    u, d, p
        Delivered command, external-input row and parameter array.
    h : float
        Step length (s).
    e : float
        Restitution of the jerk.
    v_end : float
        Rebound speed (m/s) below which a jerk leaves the cable taut.
    lim_alpha : float
        ``|sin alpha|`` from which a taut cable is flown off the chart.
    work : tuple of 6 ndarray, each shape (N_FREE,)
        Scratch arrays.
    hyb : tuple
        The hybrid record, updated (slack time; the switch and mode if the cable goes
        taut).

    Returns
    -------
    float
        The time flown (s): h, or less if the cable reached its length (the jerk is
        applied there, and the mode is whatever it left).
    """
    r = p[I_R]
    old = work[5]
    for i in range(N_FREE):
        old[i] = c[i]
    g_old, v_old = separation(old)
    g_old -= r
    _rk4_free(t, c, u, d, p, h, False, work)
    dist, v_r = separation(c)
    if not (dist > r and v_r > 0.0):
        chart(c)
        hyb[0][H_SLACK_TIME] += h
        return h
    # the cable reached its length within the step: find when, moving apart
    s = 0.0
    if not (g_old >= 0.0 and v_old > 0.0):  # else it is at the length already: jerk now
        lo, g_lo, hi, g_hi = 0.0, min(g_old, -_TOL * r), 1.0, dist - r
        side = 0
        for _ in range(_MAX_ITER):
            s = (lo * g_hi - hi * g_lo) / (g_hi - g_lo)
            for i in range(N_FREE):
                c[i] = old[i]
            _rk4_free(t, c, u, d, p, s * h, False, work)
            g, v_r = separation(c)
            g -= r
            if abs(g) <= _TOL * r and v_r > 0.0:
                break
            if g > 0.0 and v_r > 0.0:
                hi, g_hi = s, g
                if side == 1:
                    g_lo *= 0.5
                side = 1
            else:  # inside, or at the length coming together (a rebound's start)
                lo, g_lo = s, min(g, -_TOL * r)
                if side == -1:
                    g_hi *= 0.5
                side = -1
    else:
        for i in range(N_FREE):
            c[i] = old[i]
    if not separation(c)[1] > 0.0:  # no outward crossing found: fly the step through
        for i in range(N_FREE):
            c[i] = old[i]
        _rk4_free(t, c, u, d, p, h, False, work)
        chart(c)
        hyb[0][H_SLACK_TIME] += h
        return h
    hyb[0][H_SLACK_TIME] += s * h
    _log(hyb, t + s * h, True)
    if jerk(c, p, e, v_end):
        hyb[0][H_MODE] = _taut_mode(c, lim_alpha)
    else:  # a rebound: taut for an instant, then slack again
        _log(hyb, t + s * h, False)
    return s * h


@njit(cache=True, error_model="numpy", inline="always")
def hold_hybrid(model: int, t: float, y: np.ndarray, c: np.ndarray, Ua: np.ndarray,
                d: tuple, p: np.ndarray, h: float, nsub: int, work: tuple, k1_ready: bool,
                cable: int, e: float, lim_alpha: float, hyb: tuple) -> None:
    """Integrate the state over ``nsub`` RK4 steps of length h, switching modes.

    Parameters
    ----------
    model : int
        The model's code in the dispatch.
    t : float
        Time (s) at the start.
    y : ndarray, shape (n,)
        The model's state: the first n entries of c (a view). Only the taut-cable
        layout (n = N_STATE) leaves the chart or goes slack; another model is flown by
        its own kernel throughout.
    c : ndarray, shape (n + 6,)
        The state (chart mode: y; otherwise all N_FREE entries), advanced in place.
    Ua : ndarray, shape (4,)
        Delivered command (N, N m).
    d : tuple of N_D float
        External-input row.
    p : ndarray
        The plant's parameter array.
    h : float
        Step length (s).
    nsub : int
        Number of steps.
    work : tuple of 6 ndarray, each shape (N_FREE,)
        Scratch arrays (:func:`slungload.sim.kernels.work_arrays`).
    k1_ready : bool
        ``work[0]`` holds the derivative at the start, in the current mode (a taut one).
    cable : int
        The cable model's code: only a hybrid cable goes slack here (a taut one is
        checked at the control instants, by the loop).
    e : float
        Restitution of the jerk, in [0, 1].
    lim_alpha : float
        ``|sin alpha|`` from which a taut cable is flown off the chart.
    hyb : tuple
        The hybrid record (:func:`hybrid_arrays`), updated.
    """
    u = (Ua[0], Ua[1], Ua[2], Ua[3])
    back = 2.0 * lim_alpha * lim_alpha - 1.0  # sin(90 deg - twice the margin)
    v_end = p[I_G] * h  # what gravity gives in one step: slower rebounds end taut
    chart_free = y.shape[0] == N_STATE  # the free state extends the taut-cable layout
    j = 0
    tj = t
    left = h  # what remains of step j
    ready = k1_ready
    segments = 0  # pieces of step j: past _MAX_SEGMENTS, no more switches within it
    while j < nsub:
        more = segments < _MAX_SEGMENTS
        segments += 1
        mode = hyb[0][H_MODE]
        if mode == MODE_CHART:
            if chart_free and sin_reaches(y[ALPHA], lim_alpha) and more:
                leave_sphere(c, p[I_R])
                hyb[0][H_MODE] = MODE_SPHERE
                ready = False
                continue
            if not ready:
                T = model_derivative(model, tj, y, u, d, p, work[0])
                if chart_free and cable == CABLE_HYBRID and T < 0.0 and more:
                    go_slack(c, p, tj, hyb)
                    continue
            rk4_step(model, tj, y, u, d, p, left, work)
            used = left
        elif mode == MODE_SPHERE:
            if not ready:
                T = sphere_tension(tj, c, u, d, p, work[0])
                if cable == CABLE_HYBRID and T < 0.0 and more:
                    go_slack(c, p, tj, hyb)
                    continue
            if sphere_step(tj, c, u, d, p, left, work) < back:
                hyb[0][H_MODE] = MODE_CHART
            used = left
        else:  # slack; a rebound past the limit is taken as inelastic
            used = free_step(tj, c, u, d, p, left, e if more else 0.0, v_end, lim_alpha, work,
                             hyb)
        ready = False
        if used < left:
            tj += used
            left -= used
        else:
            j += 1
            tj = t + j * h
            left = h
            segments = 0
