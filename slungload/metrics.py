"""A run's metrics, gathered from its samples window after window: the one place they are
computed.

:meth:`slungload.SimResult.metrics` is the accumulator fed the whole run at once; a long
run flown window after window (:class:`slungload.sim.flight.Flight`) feeds it each
window's samples as they come, so that its metrics need no more memory than a window.
Every metric is a sum, an extreme, a last value or the time of a last crossing, so it
can be gathered in pieces:

- the RMS values are ``sqrt(S / N)`` of the sums of squares ``S`` over the ``N`` samples;
  a window's sum is numpy's (pairwise), and the sums of the windows are added in order.
  Fed in one piece, that is ``numpy.mean`` exactly (``mean`` is the same sum divided by
  N), so a run flown whole has the metrics it always had, bit for bit; fed in several,
  the RMS values can differ in the last bits (a test bounds them to 1e-12 relative);
- the extremes and last values are the same whatever the windows, bit for bit;
- the times after a last crossing (``reach_time_s``, ``swing_settle_time_s``) remember
  whether the last sample of a window crossed, and take the next window's first instant
  if it did.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from slungload import validation as check
from slungload.models.state import PHI, THETA

__all__ = ["MetricsAccumulator", "SETTLED_SWING_DEG"]

#: Swing (deg) below which the load counts as settled, for ``swing_settle_time_s``.
SETTLED_SWING_DEG = 1.0
_EPS = 1e-12  # s: instants this close to a window's start count as inside it


def _row_squares(a: np.ndarray) -> np.ndarray:
    """The sum of squares of each row of three, ``(a0**2 + a1**2) + a2**2``: numpy's
    ``np.sum(a**2, axis=1)`` (and ``np.linalg.norm(a, axis=1)**2`` before its root) bit
    for bit, for numpy adds a row of three in order, but without its slow pass over
    short rows."""
    return a[:, 0] * a[:, 0] + a[:, 1] * a[:, 1] + a[:, 2] * a[:, 2]


class _LastCrossing:
    """The instant after the last sample where a condition held (see the module)."""

    def __init__(self) -> None:
        self.seen = False  # the condition held at some sample
        self.pending = False  # ... at the last sample fed, so the next instant is wanted
        self.after: float | None = None

    def add(self, t: np.ndarray, holds: np.ndarray) -> None:
        if self.pending and t.size:
            self.after, self.pending = float(t[0]), False
        idx = np.nonzero(holds)[0]
        if idx.size:
            self.seen = True
            if idx[-1] + 1 < t.size:
                self.after, self.pending = float(t[idx[-1] + 1]), False
            else:
                self.after, self.pending = None, True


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

    Examples
    --------
    >>> import slungload as sl
    >>> from slungload.sim import prepare_flight
    >>> acc = MetricsAccumulator()
    >>> for piece in prepare_flight(controller="mba", duration=3.0).windows(1000):
    ...     _ = acc.add(piece)
    >>> acc.result()["completed"]
    True
    """

    def __init__(self, reach_tolerance: float = 0.05, settle_time: float = 5.0) -> None:
        self.reach_tolerance = check.positive("reach_tolerance", reach_tolerance, "m")
        self.settle_time = check.nonnegative("settle_time", settle_time, "s")
        self.n = 0
        self._sums = dict.fromkeys(("err", "swing", "load", "thrust", "torque"), 0.0)
        self._max = dict.fromkeys(("err", "swing", "tilt", "rest", "settled"), -math.inf)
        self._seen = {"rest": False, "settled": False}
        self._min_tension = math.inf
        self._final_err = math.nan
        self._reach = _LastCrossing()
        self._unsettled = _LastCrossing()
        self._last: Any = None
        self._t_end: float | None = None  # the last sample's time (s)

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
        t = piece.t
        err = np.sqrt(_row_squares(piece.position_error))
        sw = piece.swing_deg
        phi, theta = piece.state[:, PHI], piece.state[:, THETA]
        tilt = np.degrees(np.arccos(np.clip(np.cos(phi) * np.cos(theta), -1.0, 1.0)))
        self._last = piece
        if not t.size:
            return self
        self.n += t.size
        self._t_end = float(t[-1])
        below = piece.ref_pos.copy()
        below[:, 2] -= piece.params.cable_length
        U = piece.U
        sums = self._sums
        sums["err"] += np.sum(err**2)
        sums["swing"] += np.sum(sw**2)
        sums["load"] += np.sum(_row_squares(piece.load_position - below))
        sums["thrust"] += np.sum((U[:, 0] - piece.params.hover_thrust) ** 2)
        sums["torque"] += np.sum(_row_squares(U[:, 1:]))
        mx = self._max
        mx["err"] = np.maximum(mx["err"], err.max())  # np.maximum keeps a NaN, as max() does
        mx["swing"] = np.maximum(mx["swing"], sw.max())
        mx["tilt"] = np.maximum(mx["tilt"], tilt.max())
        self._min_tension = np.minimum(self._min_tension, piece.tension.min())
        self._final_err = err[-1]
        for name, start in (("rest", piece.rest_time),
                            ("settled", piece.rest_time + self.settle_time)):
            inside = t >= start - _EPS
            if inside.any():
                self._seen[name] = True
                mx[name] = np.maximum(mx[name], sw[inside].max())
        self._reach.add(t, err >= self.reach_tolerance)
        start = max(piece.rest_time, piece.disturbed_until)
        self._unsettled.add(t, (t >= start - _EPS) & (sw >= SETTLED_SWING_DEG))
        return self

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
        last = self._last
        if last is None:
            raise ValueError("metrics: no samples were given (add() a piece of the run first)")
        n, sums, mx = self.n, self._sums, self._max
        t_end = self._t_end  # a last piece may hold no sample (an event at its start)
        windows = {}
        for name, start in (("rest", last.rest_time),
                            ("settled", last.rest_time + self.settle_time)):
            long_enough = t_end is not None and t_end - start >= last.swing_period - _EPS
            windows[name] = _f(mx[name]) if self._seen[name] and long_enough else None
        reach = (0.0 if not self._reach.seen else
                 None if self._reach.pending else self._reach.after)

        def rms(key: str) -> float | None:
            return _f(np.sqrt(sums[key] / n)) if n else None

        return {
            "rms_position_error_m": rms("err"),
            "max_position_error_m": _f(mx["err"]) if n else None,
            "final_position_error_m": _f(self._final_err) if n else None,
            "max_swing_deg": _f(mx["swing"]) if n else None,
            "residual_swing_deg": windows["rest"],
            "residual_swing_settled_deg": windows["settled"],
            "rms_swing_deg": rms("swing"),
            "reach_time_s": reach,
            "reach_tolerance_m": self.reach_tolerance,
            "max_tilt_deg": _f(mx["tilt"]) if n else None,
            "min_tension_N": _f(self._min_tension) if n else None,
            "slack_time_s": last.slack_time,
            "slack_phases": last.slack_phases,
            "cable": last.cable,
            "duration_s": _f(t_end) if n else 0.0,
            "rest_time_s": _f(last.rest_time) if math.isfinite(last.rest_time) else None,
            "completed": last.completed,
            "event": None if last.event is None else last.event.to_dict(),
            "model": last.model,
            "controller": last.controller,
            "rms_load_position_error_m": rms("load"),
            "swing_settle_time_s": self._settle_time(t_end) if n else None,
            "rms_thrust_change_N": rms("thrust"),
            "rms_torque_Nm": rms("torque"),
        }

    def _settle_time(self, t_end: float) -> float | None:
        last = self._last
        start = max(last.rest_time, last.disturbed_until)
        if not math.isfinite(start) or t_end < start - _EPS:
            return None
        if not last.completed:
            return None  # stopped by an event: what came after is unknown
        crossing = self._unsettled
        settled = (start if not crossing.seen else
                   math.inf if crossing.pending else crossing.after)
        if t_end - settled < last.swing_period - _EPS:
            return None  # not seen calm for a whole pendulum period (a swing passes 0 too)
        return _f(max(0.0, settled - start))


def _f(x: float) -> float | None:
    """A finite number as a float, else None (JSON has no NaN or infinity)."""
    x = float(x)
    return x if math.isfinite(x) else None
