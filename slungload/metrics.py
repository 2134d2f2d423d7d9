"""A run's metrics, gathered sample by sample: the one place they are computed.

:meth:`slungload.SimResult.metrics` is the accumulator fed the whole run at once; a long
run flown window after window (:class:`slungload.sim.flight.Flight`) feeds it each
window's samples as they come, so that its metrics need no more memory than a window; the
lanes of a study (:mod:`slungload.sim.lanes`) feed it each instant as it is flown, with no
record at all. All three go through one compiled function, :func:`accumulate` (through
:func:`add_sample` for a run's array, as rows of a buffer for the lanes), so a run's
metrics are the same bit for bit however it was flown and cut. Every metric is a sum, an
extreme, a last value or the time of a last crossing, so it is gathered as the samples
come:

- the RMS values are ``sqrt(S / N)`` of the sums of squares ``S`` over the ``N`` samples;
  each sum is compensated (Neumaier's variant of Kahan's summation), so it is the exact
  sum to about one rounding whatever the run's length (numpy's pairwise sum errs by up to
  about ``log2(N)`` roundings);
- the extremes keep a NaN, as numpy's ``max`` does; a NaN or an infinity is reported as
  None (JSON has neither). The swing and tilt are this module's (below), not numpy's
  ``arccos`` of numpy's ``cos``: their extremes may differ from the largest of
  :attr:`~slungload.SimResult.swing_deg` in the last bits (an arccosine near zero
  magnifies an ulp of its argument);
- the times after a last crossing (``reach_time_s``, ``swing_settle_time_s``) are the
  instant of the sample that follows the last one where the condition held.

Per sample, with ``c = cos`` (:func:`slungload.trig.sincos`) and ``acos``
:func:`slungload.trig.acos` (fdlibm's, within an ulp of the C library's, branch-free so
that the lanes gather it as vector code):
position error ``|p - p_d|``; swing ``acos(c(alpha) c(beta))``; tilt ``acos(c(phi)
c(theta))`` (both clipped to [-1, 1] first, in degrees); the load's distance from the
point one cable length below ``p_d``; the delivered thrust's departure from hover and the
torque's magnitude.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from slungload import validation as check
from slungload._jit import njit
from slungload.models.state import ALPHA, BETA, PHI, THETA, X, Y, Z
from slungload.trajectories.base import R_POS
from slungload.trig import acos, sincos

__all__ = ["MetricsAccumulator", "SETTLED_SWING_DEG", "accumulate", "add_sample",
           "add_samples", "new_sums", "N_SUMS"]

#: Swing (deg) below which the load counts as settled, for ``swing_settle_time_s``.
SETTLED_SWING_DEG = 1.0
_EPS = 1e-12  # s: instants this close to a window's start count as inside it
_DEG = 180.0 / math.pi

# Layout of the accumulator's array (new_sums): the sums and their compensations ...
S_ERR, S_SWING, S_LOAD, S_THRUST, S_TORQUE = 0, 2, 4, 6, 8
S_N = 10  # samples taken
# ... the extremes, the last values, what was seen ...
S_MAX_ERR, S_MAX_SWING, S_MAX_TILT, S_MAX_REST, S_MAX_SETTLED = 11, 12, 13, 14, 15
S_SEEN_REST, S_SEEN_SETTLED, S_MIN_TENSION, S_FINAL_ERR, S_T_END = 16, 17, 18, 19, 20
# ... the two last crossings (seen, pending, the instant after) ...
S_REACH, S_UNSETTLED = 21, 24
# ... and the run's constants
S_TOL, S_REST_FROM, S_SETTLED_FROM, S_CALM_FROM, S_CABLE, S_HOVER = 27, 28, 29, 30, 31, 32
#: Length of the accumulator's array.
N_SUMS = 33


def new_sums(reach_tolerance: float, rest_time: float, settle_time: float,
             disturbed_until: float, cable_length: float, hover_thrust: float) -> np.ndarray:
    """An empty accumulator for :func:`add_sample`.

    Parameters
    ----------
    reach_tolerance : float
        Position error (m) below which the quadrotor counts as on the path.
    rest_time : float
        When the reference comes to rest (s; inf if never).
    settle_time : float
        Time allowed after that for the vehicle to settle (s).
    disturbed_until : float
        End of the last transient disturbance (s).
    cable_length : float
        The nominal cable length (m): the load's reference hangs that far below p_d.
    hover_thrust : float
        The plant's hover thrust ``(m + m_L) g`` (N).

    Returns
    -------
    ndarray, shape (N_SUMS,)
    """
    m = np.zeros(N_SUMS)
    m[S_MAX_ERR:S_MAX_SETTLED + 1] = -math.inf
    m[S_MIN_TENSION] = math.inf
    m[S_FINAL_ERR] = m[S_T_END] = math.nan
    m[S_TOL], m[S_CABLE], m[S_HOVER] = reach_tolerance, cable_length, hover_thrust
    m[S_REST_FROM] = rest_time - _EPS
    m[S_SETTLED_FROM] = rest_time + settle_time - _EPS
    m[S_CALM_FROM] = max(rest_time, disturbed_until) - _EPS
    return m


# The accumulator is read at m[o + st * S] for each entry S: o = 0, st = 1 for one run's
# array (add_sample); the lanes' buffer keeps it in rows, o = row * lanes + lane and
# st = lanes (slungload.sim.lanes). Every update is a select on ``take``, with no branch,
# so that a loop over lanes vectorises it; a sample not taken leaves m as it was.


@njit(cache=True, error_model="numpy", inline="always")
def _sum(m: np.ndarray, a: int, b: int, x: float, take: bool) -> None:
    """Add x to the compensated sum at m[a] (its compensation at m[b])."""
    s = m[a]
    t = s + x
    c = (s - t) + x if abs(s) >= abs(x) else (x - t) + s
    m[b] = m[b] + c if take else m[b]
    m[a] = t if take else s


@njit(cache=True, error_model="numpy", inline="always")
def _max(m: np.ndarray, a: int, x: float, take: bool) -> None:
    """m[a] = max(m[a], x), a NaN kept once seen (numpy's maximum)."""
    old = m[a]
    m[a] = x if take and old == old and not x <= old else old


@njit(cache=True, error_model="numpy", inline="always")
def _crossing(m: np.ndarray, a: int, st: int, t: float, holds: bool, take: bool) -> None:
    """The last crossing at m[a], m[a + st], m[a + 2 st] (seen, pending, instant after)
    after sample t."""
    seen, pending, after = m[a], m[a + st], m[a + 2 * st]
    m[a] = 1.0 if take and holds else seen
    m[a + st] = (1.0 if holds else 0.0) if take else pending
    m[a + 2 * st] = t if take and not holds and pending != 0.0 else after


@njit(cache=True, error_model="numpy", inline="always")
def _angle_deg(c: float) -> float:
    """acos(c) in degrees (:func:`slungload.trig.acos`), c clipped to [-1, 1] first (a
    NaN kept)."""
    c = 1.0 if c > 1.0 else (-1.0 if c < -1.0 else c)
    return acos(c) * _DEG


@njit(cache=True, error_model="numpy", inline="always")
def accumulate(m: np.ndarray, o: int, st: int, take: bool, t: float, p: tuple, pd: tuple,
               cos4: tuple, load: tuple, U: tuple, tension: float) -> None:
    """Take one sample into the accumulator at ``m[o + st * S]`` (see the module), if
    take: the one body of :func:`add_sample` and of the lanes' metrics.

    Parameters
    ----------
    m : ndarray
        Holds the accumulator (:func:`new_sums`' entries at ``o + st * S``), updated.
    o, st : int
        Where its first entry is, and the stride between entries.
    take : bool
        Whether the sample is taken (False: m as it was).
    t : float
        The sample's time (s).
    p, pd : tuple of 3 float
        The quadrotor's position and the desired one (m).
    cos4 : tuple of 4 float
        ``cos`` of alpha, beta, phi and theta (unitless).
    load : tuple of 3 float
        The load's position (m).
    U : tuple of 4 float
        The delivered command (N, N m).
    tension : float
        The cable's tension (N).
    """
    ex, ey, ez = p[0] - pd[0], p[1] - pd[1], p[2] - pd[2]
    e2 = ex * ex + ey * ey + ez * ez
    err = math.sqrt(e2)
    sw = _angle_deg(cos4[0] * cos4[1])
    tilt = _angle_deg(cos4[2] * cos4[3])
    dx, dy = load[0] - pd[0], load[1] - pd[1]
    dz = load[2] - (pd[2] - m[o + st * S_CABLE])
    du = U[0] - m[o + st * S_HOVER]
    _sum(m, o + st * S_ERR, o + st * (S_ERR + 1), e2, take)
    _sum(m, o + st * S_SWING, o + st * (S_SWING + 1), sw * sw, take)
    _sum(m, o + st * S_LOAD, o + st * (S_LOAD + 1), dx * dx + dy * dy + dz * dz, take)
    _sum(m, o + st * S_THRUST, o + st * (S_THRUST + 1), du * du, take)
    _sum(m, o + st * S_TORQUE, o + st * (S_TORQUE + 1),
         U[1] * U[1] + U[2] * U[2] + U[3] * U[3], take)
    n = m[o + st * S_N]
    m[o + st * S_N] = n + 1.0 if take else n
    _max(m, o + st * S_MAX_ERR, err, take)
    _max(m, o + st * S_MAX_SWING, sw, take)
    _max(m, o + st * S_MAX_TILT, tilt, take)
    low = m[o + st * S_MIN_TENSION]
    m[o + st * S_MIN_TENSION] = (tension if take and low == low and not tension >= low
                                 else low)
    fe, te = m[o + st * S_FINAL_ERR], m[o + st * S_T_END]
    m[o + st * S_FINAL_ERR] = err if take else fe
    m[o + st * S_T_END] = t if take else te
    rest = take and t >= m[o + st * S_REST_FROM]
    seen = m[o + st * S_SEEN_REST]
    m[o + st * S_SEEN_REST] = 1.0 if rest else seen
    _max(m, o + st * S_MAX_REST, sw, rest)
    settled = take and t >= m[o + st * S_SETTLED_FROM]
    seen = m[o + st * S_SEEN_SETTLED]
    m[o + st * S_SEEN_SETTLED] = 1.0 if settled else seen
    _max(m, o + st * S_MAX_SETTLED, sw, settled)
    _crossing(m, o + st * S_REACH, st, t, err >= m[o + st * S_TOL], take)
    _crossing(m, o + st * S_UNSETTLED, st, t,
              t >= m[o + st * S_CALM_FROM] and sw >= SETTLED_SWING_DEG, take)


@njit(cache=True, error_model="numpy", inline="always")
def add_sample(m: np.ndarray, t: float, y: np.ndarray, ref: np.ndarray, rp: int,
               U: np.ndarray, up: int, tension: float, lx: float, ly: float,
               lz: float) -> None:
    """Take one sample into the accumulator m (:func:`new_sums`).

    Parameters
    ----------
    m : ndarray, shape (N_SUMS,)
        The accumulator, updated.
    t : float
        The sample's time (s).
    y : ndarray
        Its state (the 8-DOF layout first).
    ref : ndarray
        The desired position at ``ref[rp:rp + 3]`` (m).
    rp : int
        Where it starts.
    U : ndarray
        The delivered command ``[U1, U2, U3, U4]`` at ``U[up:up + 4]`` (N, N m).
    up : int
        Where it starts.
    tension : float
        The cable's tension (N).
    lx, ly, lz : float
        The load's position (m).
    """
    accumulate(m, 0, 1, True, t, (y[X], y[Y], y[Z]), (ref[rp], ref[rp + 1], ref[rp + 2]),
               (sincos(y[ALPHA])[1], sincos(y[BETA])[1], sincos(y[PHI])[1],
                sincos(y[THETA])[1]), (lx, ly, lz),
               (U[up], U[up + 1], U[up + 2], U[up + 3]), tension)


@njit(cache=True, error_model="numpy")
def add_samples(m: np.ndarray, t: np.ndarray, y: np.ndarray, ref: np.ndarray, rp: int,
                U: np.ndarray, tension: np.ndarray, load: np.ndarray) -> None:
    """Take samples into the accumulator m, in order (:func:`add_sample` each).

    Parameters
    ----------
    m : ndarray, shape (N_SUMS,)
        The accumulator, updated.
    t : ndarray, shape (N,)
        The samples' times (s).
    y : ndarray, shape (N, n)
        Their states.
    ref : ndarray, shape (N, >= rp + 3)
        Their packed reference samples, the desired position at columns ``rp:rp + 3``.
    rp : int
        Where it starts.
    U : ndarray, shape (N, 4)
        Their delivered commands (N, N m).
    tension : ndarray, shape (N,)
        The cable's tension (N).
    load : ndarray, shape (N, >= 3)
        The load's position (m) in the first three columns.
    """
    for j in range(t.shape[0]):
        add_sample(m, t[j], y[j], ref[j], rp, U[j], 0, tension[j], load[j, 0], load[j, 1],
                   load[j, 2])


class MetricsAccumulator:
    """The metrics of :meth:`slungload.SimResult.metrics`, gathered from consecutive pieces
    of a run.

    Parameters
    ----------
    reach_tolerance : float
        Position error (m) below which the quadrotor counts as on the path, for
        ``reach_time_s``; > 0.
    settle_time : float
        Time (s) allowed after the reference comes to rest for the vehicle to settle,
        for ``residual_swing_settled_deg``; >= 0.

    Attributes
    ----------
    sums : ndarray, shape (N_SUMS,), or None
        What was gathered (:func:`new_sums`; None before the first piece). The batched
        loop (:mod:`slungload.sim.lanes`) fills it as a lane flies, then adds the rest.

    Examples
    --------
    >>> import slungload as sl
    >>> acc = MetricsAccumulator()
    >>> for piece in sl.windows(sl.flight_spec(controller="mba", duration=3.0), 1000):
    ...     _ = acc.add(piece)
    >>> acc.result()["completed"]
    True
    """

    def __init__(self, reach_tolerance: float = 0.05, settle_time: float = 5.0) -> None:
        self.reach_tolerance = check.positive("reach_tolerance", reach_tolerance, "m")
        self.settle_time = check.nonnegative("settle_time", settle_time, "s")
        self.sums: np.ndarray | None = None  # made at the first piece (its constants)
        self._last: Any = None

    def add(self, piece: Any) -> MetricsAccumulator:
        """Take the next piece of the run.

        Parameters
        ----------
        piece : SimResult
            The samples that follow those already taken (a window of
            :meth:`slungload.sim.flight.Flight.windows`, or a whole run); its scalars
            (the cable's counts, the event) are the run's so far.

        Returns
        -------
        MetricsAccumulator
            Itself.
        """
        if self.sums is None:
            self.sums = self.start(piece)
        self._last = piece
        if piece.t.size:
            add_samples(self.sums, piece.t, piece.state, piece.reference, R_POS, piece.U,
                        piece.tension, _load_for_error(piece))
        return self

    def start(self, piece: Any) -> np.ndarray:
        """An empty accumulator with the run's constants (:func:`new_sums`).

        Parameters
        ----------
        piece : SimResult
            A piece of the run (any: they share the constants).

        Returns
        -------
        ndarray, shape (N_SUMS,)
        """
        p = piece.params
        return new_sums(self.reach_tolerance, piece.rest_time, self.settle_time,
                        piece.disturbed_until, p.cable_length, p.hover_thrust)

    def result(self) -> dict:
        """The metrics of the pieces taken: the keys and meanings of
        :meth:`slungload.SimResult.metrics`.

        Returns
        -------
        dict
            metrics.json's numbers (None where a metric does not apply).

        Raises
        ------
        ValueError
            If no piece was taken.
        """
        last, m = self._last, self.sums
        if last is None or m is None:
            raise ValueError("metrics: no samples were given (add() a piece of the run first)")
        n = int(m[S_N])
        t_end = float(m[S_T_END]) if n else None  # a last piece may hold no sample
        windows = {}
        for name, seen, mx, start in (
                ("rest", S_SEEN_REST, S_MAX_REST, last.rest_time),
                ("settled", S_SEEN_SETTLED, S_MAX_SETTLED, last.rest_time + self.settle_time)):
            long_enough = t_end is not None and t_end - start >= last.swing_period - _EPS
            windows[name] = _f(m[mx]) if m[seen] and long_enough else None
        reach = (None if not n or not last.completed  # an event: what came after is unknown
                 else 0.0 if not m[S_REACH] else None if m[S_REACH + 1]
                 else float(m[S_REACH + 2]))


        def rms(at: int) -> float | None:
            return _f(math.sqrt((m[at] + m[at + 1]) / n)) if n else None

        def value(at: int) -> float | None:
            return _f(m[at]) if n else None

        return {
            "rms_position_error_m": rms(S_ERR),
            "max_position_error_m": value(S_MAX_ERR),
            "final_position_error_m": value(S_FINAL_ERR),
            "max_swing_deg": value(S_MAX_SWING),
            "residual_swing_deg": windows["rest"],
            "residual_swing_settled_deg": windows["settled"],
            "rms_swing_deg": rms(S_SWING),
            "reach_time_s": reach,
            "reach_tolerance_m": self.reach_tolerance,
            "max_tilt_deg": value(S_MAX_TILT),
            "min_tension_N": value(S_MIN_TENSION),
            "slack_time_s": last.slack_time,
            "slack_phases": last.slack_phases,
            "cable": last.cable,
            "duration_s": _f(t_end) if n else 0.0,
            "rest_time_s": _f(last.rest_time) if math.isfinite(last.rest_time) else None,
            "completed": last.completed,
            "event": None if last.event is None else last.event.to_dict(),
            "model": last.model,
            "controller": last.controller,
            "rms_load_position_error_m": rms(S_LOAD),
            "swing_settle_time_s": self._settle_time(t_end) if n else None,
            "rms_thrust_change_N": rms(S_THRUST),
            "rms_torque_Nm": rms(S_TORQUE),
        }

    def _settle_time(self, t_end: float) -> float | None:
        last, m = self._last, self.sums
        start = max(last.rest_time, last.disturbed_until)
        if not math.isfinite(start) or t_end < start - _EPS:
            return None
        if not last.completed:
            return None  # stopped by an event: what came after is unknown
        settled = (start if not m[S_UNSETTLED] else
                   math.inf if m[S_UNSETTLED + 1] else float(m[S_UNSETTLED + 2]))
        if t_end - settled < last.swing_period - _EPS:
            return None  # not seen calm for a whole pendulum period (a swing passes 0 too)
        return _f(max(0.0, settled - start))


def _f(x: float) -> float | None:
    """A finite number as a float, else None (JSON has no NaN or infinity)."""
    x = float(x)
    return x if math.isfinite(x) else None


def _load_for_error(piece: Any) -> np.ndarray:
    """The load's positions (N, 3) (m) as the load position error reads them.

    The error is measured from the point one cable length below the reference. With a
    winch that length is the winch's reference length r_ref, not the nominal one the
    accumulator holds: the load is moved up by ``r_ref - cable_length``, which measures it
    from ``r_ref`` below the reference (where r_ref is NaN, a force input, from the
    nominal length).
    """
    load = piece.load_position
    r_ref = getattr(piece, "cable_reference", None)
    if r_ref is None:
        return load
    shift = np.where(np.isfinite(r_ref), r_ref - piece.params.cable_length, 0.0)
    out = np.array(load, dtype=float)
    out[:, 2] += shift
    return out
