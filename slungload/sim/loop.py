"""The closed loop over a run: the compiled loop, and the loop for a Python controller.

Both loops check the initial state, then at every control instant ``k`` (``t_k = k dt``)
get the command and call :func:`finish_period` (rotor limits, tension check, recording,
integration over the period, the check of the state it reaches). They differ only in
where the command comes from.

Both fly a **window** of the run, the instants ``k_first .. k_last``: the whole run is the
window ``0 .. n_steps``; a long run is flown window after window
(:class:`slungload.sim.flight.Flight`), each window given the reference and input rows of
its own instants (row ``k - k_first``) and a record of its own size, the state, the
controller's memory and the hybrid record carried from one window to the next in the
arrays the caller holds. The arithmetic is the same whatever the windows: a run flown in
windows is the run flown whole, float for float.

The state they carry is ``c``, of :data:`slungload.models.slack.N_FREE` entries: the
model's state in its first ``N_STATE``, and with a hybrid cable gone slack the load's
position and velocity after it (the controller and the record read the first
``N_STATE``). The record ``outs`` is the tuple ``(k, state, U_cmd, U, tension, load,
mode)``, ``load`` the load's position and velocity (written in the loop off the chart
only; :func:`fill_chart_loads` computes the others after the run, out of the hot loop),
``mode`` the cable's mode (int8); a hybrid cable's switches go into ``hyb``
(:func:`slungload.sim.hybrid.hybrid_arrays`).

A winch model (18 states, :mod:`slungload.models.winch`) has its servo's pull computed at
the start of each period (:func:`slungload.models.winch_servo.winch_force`) from the
reference rows ``wref`` and the settings ``wset`` (:data:`~slungload.models.winch_servo.
NO_WINCH` in a run without one), written into its parameter array and held. The
controller always sees the 8-DOF state ``[q, q_dot]`` of the taut cable
(:func:`controller_view`): with a winch, the cable length is the winch's business.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np
from numba.core import types
from numba.extending import overload

from slungload._jit import njit
from slungload.environment.base import row_at
from slungload.events import EV_LENGTH, EV_NONFINITE, EV_SLACK, EVENT_NONE
from slungload.models.registry import model_class
from slungload.models.slack import LOAD_X, N_FREE, leave_sphere, taut_load
from slungload.models.state import ALPHA, N_Q, N_Q_WINCH, N_STATE, R
from slungload.models.winch import I_WINCH_FORCE, winch_load
from slungload.models.winch_servo import MIN_LENGTH, W_MODE, W_NONE, winch_force
from slungload.params import I_R
from slungload.sim._dispatch import MODEL_NAMES, controller_update
from slungload.sim.borrow import borrowed
from slungload.sim.hybrid import (
    CABLE_HYBRID,
    H_MODE,
    MODE_CHART,
    MODE_SLACK,
    MODE_SPHERE,
    go_slack,
    hold_hybrid,
    sphere_tension,
)
from slungload.sim.kernels import actuate, check_state, saturate_into, sin_reaches, work_arrays

__all__ = ["run_compiled", "compiled_loop", "run_python", "finish_period", "controller_view",
           "fill_chart_loads", "loop_arrays"]


def loop_arrays(n: int) -> tuple:
    """The compiled loop's own arrays, made by its caller (who holds them for the run).

    Parameters
    ----------
    n : int
        The model's number of states.

    Returns
    -------
    tuple of ndarray
        The state ``c`` (``n + 6`` entries, zero: room for a slack load's position and
        velocity), the six scratch arrays of the integrator
        (:func:`slungload.sim.kernels.work_arrays`), the command, the delivered command,
        and the controller's view of the state (:func:`controller_view`).
    """
    m = n + N_FREE - N_STATE
    return (np.zeros(m), *work_arrays(m), np.empty(4), np.empty(4), np.empty(N_STATE))


@njit(cache=True, error_model="numpy", inline="always")
def controller_view(y: np.ndarray, yc: np.ndarray, winch: bool) -> None:
    """The state a controller reads: the 8-DOF ``[q, q_dot]``, copied into yc.

    Parameters
    ----------
    y : ndarray, shape (16,) or (18,)
        The model's state.
    yc : ndarray, shape (16,)
        Output.
    winch : bool
        y is a winch model's: its ninth coordinate and its rate are left out.
    """
    if winch:
        for i in range(N_Q):
            yc[i] = y[i]
            yc[N_Q + i] = y[N_Q_WINCH + i]
    else:
        for i in range(N_STATE):
            yc[i] = y[i]


@njit(cache=True, error_model="numpy", inline="always")
def _record(outs: tuple, j: int, k: int, y: np.ndarray, c: np.ndarray, Uc: np.ndarray,
            Ua: np.ndarray, T: float, mode: float) -> None:
    """Sample j of the record: element by element (no array views in the loop), the
    load's position only off the chart (:func:`fill_chart_loads` computes the others)."""
    out_k, out_y, out_Uc, out_Ua, out_T, out_L, out_mode = outs
    out_k[j] = k
    for i in range(y.shape[0]):
        out_y[j, i] = y[i]
    for i in range(4):
        out_Uc[j, i] = Uc[i]
        out_Ua[j, i] = Ua[i]
    out_T[j] = T
    out_mode[j] = int(mode)
    if mode != MODE_CHART:
        for i in range(6):
            out_L[j, i] = c[LOAD_X + i]


def fill_chart_loads(states: np.ndarray, modes: np.ndarray, r: float, winch: bool,
                     load: np.ndarray) -> None:
    """The load's position and velocity of the samples recorded in the chart.

    Parameters
    ----------
    states : ndarray, shape (N, n)
        The recorded states (16, or 18 with a winch).
    modes : ndarray, shape (N,)
        Each sample's cable mode (:data:`slungload.sim.hybrid.MODE_CHART` ...).
    r : float
        The cable's length (m), for the taut-cable layout.
    winch : bool
        The states are a winch model's (the length is their ninth coordinate).
    load : ndarray, shape (N, 6)
        The record's load positions (m) and velocities (m/s); the chart rows are written.
    """
    if winch:  # (two compiled functions: a flight compiles only its layout's formula)
        _fill_winch_loads(states, modes, load)
    else:
        _fill_taut_loads(states, modes, r, load)


@njit(cache=True, error_model="numpy")
def _fill_taut_loads(states: np.ndarray, modes: np.ndarray, r: float,
                     load: np.ndarray) -> None:
    """:func:`fill_chart_loads` for the taut-cable layout."""
    for j in range(states.shape[0]):
        if modes[j] == MODE_CHART:
            taut_load(states[j], r, load[j])


@njit(cache=True, error_model="numpy")
def _fill_winch_loads(states: np.ndarray, modes: np.ndarray, load: np.ndarray) -> None:
    """:func:`fill_chart_loads` for a winch model's layout."""
    for j in range(states.shape[0]):
        if modes[j] == MODE_CHART:
            winch_load(states[j], load[j])


def _winch_servo(model: int, t: float, y: np.ndarray, Uc: np.ndarray, d: tuple,
                 p: np.ndarray, Ua: np.ndarray, wrow: np.ndarray, wset: np.ndarray,
                 scratch: np.ndarray) -> None:
    """The winch servo's pull over the period, written into ``p`` (compiled code only).

    An overload: for a model's literal code whose layout has no cable length (no
    winch), nothing, so that such a flight compiles none of the servo's code.
    """
    raise TypeError("_winch_servo is called from compiled code")


@overload(_winch_servo, prefer_literal=True)
def _winch_servo_compiled(model, t, y, Uc, d, p, Ua, wrow, wset, scratch):
    if (isinstance(model, types.IntegerLiteral)
            and 0 <= model.literal_value < len(MODEL_NAMES)
            and model_class(MODEL_NAMES[model.literal_value]).layout.size == N_STATE):
        return lambda model, t, y, Uc, d, p, Ua, wrow, wset, scratch: None

    def servo(model, t, y, Uc, d, p, Ua, wrow, wset, scratch):
        if wset[W_MODE] != W_NONE:
            saturate_into(Uc, p, Ua)
            p[I_WINCH_FORCE] = winch_force(t, y, (Ua[0], Ua[1], Ua[2], Ua[3]), d, p, wrow,
                                           wset, scratch)
    return servo


@njit(cache=True, error_model="numpy")
def finish_period(model: int, k: int, k0: int, n_steps: int, every: int, dt: float,
                  nsub: int,
                  y: np.ndarray, c: np.ndarray, Uc: np.ndarray, d: tuple, p: np.ndarray,
                  Ua: np.ndarray, work: tuple, lim_theta: float, lim_alpha: float,
                  cable: int, e: float, wref: np.ndarray, wset: np.ndarray, hyb: tuple,
                  j: int, outs: tuple) -> tuple:
    """The rest of control period k once the command Uc is known.

    Applies the rotor limits, checks the tension (a taut cable whose tension would be
    negative stops the run, or goes slack if the cable is hybrid), records the sample if
    ``k`` is a multiple of ``every`` (or the last), then, unless it is the last,
    integrates the state over the period and checks the state it reaches (an event there
    belongs to instant k + 1).

    Parameters
    ----------
    model : int
        The model's code in the dispatch.
    k, k0, n_steps, every : int
        This control instant, the window's first (``wref``'s row 0), the run's last, and
        the recording stride.
    dt : float
        Control period (s).
    nsub : int
        RK4 steps per period.
    y : ndarray, shape (n,)
        The model's state, the first n entries of c (a view).
    c : ndarray, shape (n + 6,)
        The state (see the module), advanced in place.
    Uc : ndarray, shape (4,)
        The controller's command (N, N m).
    d : tuple of N_D float
        External-input row of this period.
    p : ndarray
        The plant's parameter array.
    Ua : ndarray, shape (4,)
        Output: the delivered command.
    work : tuple of 6 ndarray
        Scratch arrays for the integrator (:func:`slungload.sim.kernels.work_arrays`).
    lim_theta, lim_alpha : float
        Singularity thresholds of :func:`slungload.sim.kernels.check_state`.
    cable : int
        The cable model's code (:data:`slungload.sim.hybrid.CABLE_MODELS`).
    e : float
        The hybrid cable's restitution, in [0, 1].
    wref : ndarray, shape (K, 3) or (1, 3)
        The winch's reference rows of the window's instants from ``k0`` on
        (:meth:`slungload.models.winch_servo.Winch.sample`), or one row.
    wset : ndarray, shape (5,)
        The winch's settings (:meth:`slungload.models.winch_servo.Winch.settings`).
    hyb : tuple
        The hybrid record, updated.
    j : int
        Number of samples recorded so far.
    outs : tuple of 7 ndarray
        The record (see the module).

    Returns
    -------
    tuple (int, int, int)
        The event code (0 for none), the new number of samples and the instant the event
        belongs to (k, or k + 1 for the state the period reached).
    """
    t = k * dt
    _winch_servo(model, t, y, Uc, d, p, Ua, wref[min(k - k0, wref.shape[0] - 1)], wset,
                 work[0])  # the winch's pull, held over the period
    mode = hyb[0][H_MODE]
    T = 0.0
    ev = EVENT_NONE
    if mode == MODE_CHART:
        ev, T = actuate(model, t, y, Uc, d, p, Ua, work[0])
        if y.shape[0] != N_STATE and ev == EV_SLACK:
            return ev, j, k  # only the taut-cable layout can go slack
    else:
        saturate_into(Uc, p, Ua)
        if mode == MODE_SPHERE:
            T = sphere_tension(t, c, (Ua[0], Ua[1], Ua[2], Ua[3]), d, p, work[0])
            ev = EV_NONFINITE if not math.isfinite(T) else EV_SLACK if T < 0.0 else EVENT_NONE
    if ev == EV_SLACK and cable == CABLE_HYBRID:
        go_slack(c, p, t, hyb)
        mode = MODE_SLACK
        T = 0.0
        ev = EVENT_NONE
    if ev != EVENT_NONE:
        return ev, j, k
    if k % every == 0 or k == n_steps:
        _record(outs, j, k, y, c, Uc, Ua, T, mode)
        j += 1
    if k == n_steps:
        return EVENT_NONE, j, k
    hold_hybrid(model, t, y, c, Ua, d, p, dt / nsub, nsub, work, mode != MODE_SLACK, cable,
                e, lim_alpha, hyb)
    if y.shape[0] != N_STATE:  # another layout keeps to its chart: its singularity stops
        ev = check_state(y, lim_theta, lim_alpha)
        if ev == EVENT_NONE and wset[W_MODE] != W_NONE and not y[R] >= MIN_LENGTH:
            ev = EV_LENGTH  # the winch hauled the load up to the quadrotor
        return ev, j, k + 1
    if hyb[0][H_MODE] == MODE_CHART and sin_reaches(y[ALPHA], lim_alpha):
        leave_sphere(c, p[I_R])  # near the chart's singularity: off it, from the next period
        hyb[0][H_MODE] = MODE_SPHERE
    if hyb[0][H_MODE] != MODE_CHART:  # off the chart: the load's state is checked too
        return check_state(c, lim_theta, 2.0), j, k + 1
    return check_state(y, lim_theta, 2.0), j, k + 1


@njit(cache=True, error_model="numpy")
def run_compiled(model: int, y0: np.ndarray, p: np.ndarray, dt: float, n_steps: int,
                 k_first: int, k_last: int, nsub: int, kind: int, gains: np.ndarray,
                 cstate: np.ndarray, pm: np.ndarray, ref: np.ndarray, d: np.ndarray,
                 lim_theta: float, lim_alpha: float, cable: int, e: float, wref: np.ndarray,
                 wset: np.ndarray, hyb: tuple, every: int, outs: tuple, scratch: tuple) -> tuple:
    """The closed loop over a window of the run in compiled code, with a compiled
    controller.

    Every array it is given is used :func:`~slungload.sim.borrow.borrowed`, without
    reference counting, which the caller's holding them for the call makes safe. Called
    through :func:`compiled_loop`, it is compiled for one pair of model and controller
    (their codes compile-time constants), so that a flight compiles only its own kernels;
    called with codes known only when flying, it switches over every kernel.

    Parameters
    ----------
    model : int
        The model's code in the dispatch.
    y0 : ndarray, shape (n,)
        Initial state (the cable taut; n = N_STATE for a hybrid cable), put into the
        carried state when ``k_first`` is 0; a later window goes on from the state the
        last one left in ``scratch``.
    p : ndarray
        The plant's parameter array.
    dt : float
        Control period (s).
    n_steps : int
        Number of control periods of the run; instants 0..n_steps are visited.
    k_first, k_last : int
        The window's first and last instants (0 and n_steps for the whole run).
    nsub : int
        RK4 steps per period.
    kind : int
        The controller's code in the dispatch.
    gains, cstate, pm : ndarray
        The controller's gains, memory (mutated) and model parameters.
    ref : ndarray, shape (k_last - k_first + 1, 12)
        The packed reference at the window's instants.
    d : ndarray, shape (K, N_D), K > k_last - k_first, or (1, N_D)
        The external-input rows at the window's instants, or one row held over the run.
    lim_theta, lim_alpha : float
        Singularity thresholds of :func:`slungload.sim.kernels.check_state`.
    cable : int
        The cable model's code (:data:`slungload.sim.hybrid.CABLE_MODELS`).
    e : float
        The hybrid cable's restitution, in [0, 1].
    wref, wset : ndarray
        The winch's reference rows and settings (:func:`finish_period`).
    hyb : tuple
        The hybrid record (:func:`slungload.sim.hybrid.hybrid_arrays`), filled.
    every : int
        Record every ``every``-th instant (and the last).
    outs : tuple of 7 ndarray
        The window's record (see the module), filled from its row 0.
    scratch : tuple of 10 ndarray
        The loop's own arrays (:func:`loop_arrays`), carried from window to window.

    Returns
    -------
    tuple (int, int, int)
        Number of samples recorded in the window, the event code (0 for none) and the
        instant at which the run ended (``k_last`` if the window was flown through).
    """
    p, gains, cstate, pm, ref, d = (borrowed(p), borrowed(gains), borrowed(cstate),
                                    borrowed(pm), borrowed(ref), borrowed(d))
    wref, wset, hyb, outs = borrowed(wref), borrowed(wset), borrowed(hyb), borrowed(outs)
    n = y0.shape[0]
    c = borrowed(scratch[0])
    y = c[:n]
    work = borrowed((scratch[1], scratch[2], scratch[3], scratch[4], scratch[5], scratch[6]))
    Uc, Ua, yc = borrowed(scratch[7]), borrowed(scratch[8]), borrowed(scratch[9])
    j = np.intp(0)  # typed intp from the start: a literal 0 would compile finish_period twice
    if k_first == 0:
        for i in range(n):  # (a slice assignment would compile numba's shape-error message)
            c[i] = y0[i]
        ev = check_state(y, lim_theta, lim_alpha)
        if ev != EVENT_NONE:
            return j, ev, 0
    for k in range(k_first, k_last + 1):
        controller_view(y, yc, wset[W_MODE] != W_NONE)
        controller_update(kind, k * dt, yc, ref[k - k_first], gains, cstate, pm, dt, Uc)
        ev, j, k_ev = finish_period(model, k, k_first, n_steps, every, dt, nsub, y, c, Uc,
                                    row_at(d, k - k_first), p, Ua, work, lim_theta,
                                    lim_alpha, cable, e, wref, wset, hyb, j, outs)
        if ev != EVENT_NONE:
            return j, ev, k_ev
    return j, EVENT_NONE, k_last


@functools.cache
def compiled_loop(model: int, kind: int) -> Callable:
    """:func:`run_compiled` for one model and one compiled controller, their codes constants.

    Parameters
    ----------
    model : int
        The model's code in the dispatch.
    kind : int
        The controller's code in the dispatch.

    Returns
    -------
    callable
        ``loop(y0, p, dt, n_steps, k_first, k_last, nsub, gains, cstate, pm, ref, d,
        lim_theta, lim_alpha, cable, e, wref, wset, hyb, every, outs, scratch)``:
        :func:`run_compiled`'s arguments without the two codes, and what it returns.
        Compiled once per pair (its kernels once per model and per controller, for every
        pair), cached on disk.
    """

    @njit(cache=True, error_model="numpy")
    def loop(y0: np.ndarray, p: np.ndarray, dt: float, n_steps: int, k_first: int,
             k_last: int, nsub: int, gains: np.ndarray, cstate: np.ndarray, pm: np.ndarray,
             ref: np.ndarray, d: np.ndarray, lim_theta: float, lim_alpha: float, cable: int,
             e: float, wref: np.ndarray, wset: np.ndarray, hyb: tuple, every: int,
             outs: tuple, scratch: tuple) -> tuple:
        return run_compiled(model, y0, p, dt, n_steps, k_first, k_last, nsub, kind, gains,
                            cstate, pm, ref, d, lim_theta, lim_alpha, cable, e, wref, wset,
                            hyb, every, outs, scratch)

    return loop


@functools.cache
def _python_period(model: int) -> Callable:
    """:func:`finish_period` compiled for one model, its code a constant: a flight with a
    controller in Python compiles its own model's kernel only (cached, per model)."""

    @njit(cache=True, error_model="numpy")
    def period(k: int, k0: int, n_steps: int, every: int, dt: float, nsub: int,
               y: np.ndarray, c: np.ndarray, Uc: np.ndarray, d: tuple, p: np.ndarray,
               Ua: np.ndarray, work: tuple, lim_theta: float, lim_alpha: float, cable: int,
               e: float, wref: np.ndarray, wset: np.ndarray, hyb: tuple, j: int,
               outs: tuple) -> tuple:
        return finish_period(model, k, k0, n_steps, every, dt, nsub, y, c, Uc, d, p, Ua,
                             work, lim_theta, lim_alpha, cable, e, wref, wset, hyb, j, outs)

    return period


def run_python(command: Callable[[int, float, np.ndarray], np.ndarray], model: int,
               y0: np.ndarray, p: np.ndarray, dt: float, n_steps: int, k_first: int,
               k_last: int, nsub: int, d: np.ndarray, lim: float, cable: int, e: float,
               wref: np.ndarray, wset: np.ndarray, hyb: tuple, every: int, outs: tuple,
               scratch: tuple) -> tuple:
    """The closed loop over a window of the run with the command from Python, the rest
    compiled.

    Parameters
    ----------
    command : callable
        ``command(k, t, y) -> Uc``: the command (N, N m) at instant k, time t (s), state y
        (the 8-DOF state, :func:`controller_view`, a copy); a non-finite command stops the run
        (``non_finite_state``).
    model, y0, p, dt, n_steps, k_first, k_last, nsub, d
        As for :func:`run_compiled` (``dt`` in s).
    lim : float
        Singularity threshold for both the pitch and the cable angle: ``lim_theta`` and
        ``lim_alpha`` of :func:`slungload.sim.kernels.check_state` (unitless).
    cable, e, wref, wset, hyb, every, outs, scratch
        As for :func:`run_compiled`.

    Returns
    -------
    tuple (int, int, int)
        As for :func:`run_compiled`.
    """
    n = y0.shape[0]
    c = scratch[0]  # room for a slack load's position and velocity after the state
    y = c[:n]
    work = scratch[1:7]
    Ua = scratch[8]
    period = _python_period(model)
    j = 0
    if k_first == 0:
        c[:n] = y0
        ev = check_state(y, lim, lim)
        if ev != EVENT_NONE:
            return j, ev, 0
    for k in range(k_first, k_last + 1):
        yc = np.empty(N_STATE)
        controller_view(y, yc, wset[W_MODE] != W_NONE)
        Uc = np.ascontiguousarray(command(k, k * dt, yc), dtype=float)
        if not np.all(np.isfinite(Uc)):
            return j, EV_NONFINITE, k
        ev, j, k_ev = period(k, k_first, n_steps, every, dt, nsub, y, c, Uc,
                             row_at(d, k - k_first), p, Ua, work, lim, lim, cable, e, wref,
                             wset, hyb, j, outs)
        if ev != EVENT_NONE:
            return j, ev, k_ev
    return j, EVENT_NONE, k_last
