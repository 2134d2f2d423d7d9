"""Smooth paths through given waypoints, at rest at both ends: the quintic spline
(:class:`Waypoints`, minimum jerk) and the septic one (:class:`MinimumSnap`).

Both are interpolating splines with knots at the waypoints' times and the first
derivatives clamped to zero at both ends, built by scipy's ``make_interp_spline``. An
interpolating spline of odd degree ``2m - 1`` with simple knots at the data and its first
``m - 1`` derivatives given at both ends is, of every curve with a square-integrable m-th
derivative through the same points with the same end derivatives, the one that
minimises the integral of its m-th derivative squared (for cubics, m = 2, Holladay's
theorem; the general degree is Schoenberg's; de Boor, *A Practical Guide to Splines*):
degree 5 minimises the jerk's, degree 7 the snap's. So the minimum-snap path of Mellinger
and Kumar (ICRA 2011), for given times, is the clamped septic spline, solved here with no
optimiser.

Units SI (m, s, rad), world frame, z up.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from slungload import validation as check
from slungload.trajectories.base import (
    Reference,
    TrajectoryError,
    _chunked,
    _Described,
    _moving,
)

__all__ = ["Waypoints", "MinimumSnap"]


class Waypoints(_Described):
    """Smooth path through waypoints: a quintic spline (minimum jerk), at rest at both ends.

    Passes through ``points[k]`` at ``times[k]`` with continuous position, velocity and
    acceleration (an interpolating quintic B-spline, scipy's ``make_interp_spline`` with
    ``k = 5``), with zero velocity and acceleration at the first and last waypoint, so it
    joins the rest before ``times[0]`` and after ``times[-1]`` with no step at all.

    Parameters
    ----------
    points : array_like, shape (K, 3)
        Waypoints (m), K >= 2, finite.
    times : array_like, shape (K,)
        Times (s) at which they are reached: finite, ``times[0] >= 0``, strictly
        increasing.
    yaw : None, float or array_like, shape (K,)
        Desired yaw (rad): None for 0, a number for a constant, or one value per waypoint,
        interpolated by the same kind of spline (as given: not wrapped, so pass unwrapped
        angles for the shortest turn).
    hold : float
        Time to hold the last waypoint (s), >= 0; :attr:`duration` is
        ``times[-1] + hold``.

    Notes
    -----
    :attr:`rest_time` is ``times[-1]``. Before ``times[0]`` the first waypoint is held.
    A quintic spline can overshoot between widely spaced or unevenly timed waypoints;
    space the times in proportion to the distances.
    """

    #: The spline's degree, and the derivatives clamped to zero at both ends.
    DEGREE = 5
    CLAMPED: tuple[int, ...] = (1, 2)

    def __init__(
        self,
        points: Any,
        times: Any,
        yaw: None | float | Sequence[float] = None,
        hold: float = 15.0,
    ) -> None:
        p = check.array("points", points, (None, 3), "a (K, 3) array of waypoints in m",
                        error=TrajectoryError)
        k = p.shape[0]
        if k < 2:
            raise TrajectoryError(f"points = {check.show(points)}: need at least 2 waypoints")
        tt = check.array("times", times, (None,), f"{k} times in s, one per waypoint",
                         error=TrajectoryError)
        if tt.shape != (k,):
            raise TrajectoryError(
                f"times = {check.show(times)}: must have one time per waypoint ({k}), "
                f"got {tt.shape[0]}"
            )
        if np.any(np.diff(tt) <= 0.0):
            raise TrajectoryError(f"times = {check.show(times)}: must be strictly increasing")
        if tt[0] < 0.0:
            raise TrajectoryError(f"times = {check.show(times)}: must start at t >= 0 s")
        self.points = p
        self.times = tt
        self.hold = check.nonnegative("hold", hold, "s", error=TrajectoryError)
        self.rest_time = float(tt[-1])
        self.duration = self.rest_time + self.hold

        self._yaw_const: float | None
        self._yaw_spline: Any
        if yaw is None:
            self._yaw_const, self._yaw_spline, self.yaw = 0.0, None, None
        elif np.ndim(yaw) == 0:
            self._yaw_const = check.real("yaw", yaw, "rad", error=TrajectoryError)
            self._yaw_spline, self.yaw = None, self._yaw_const
        else:
            y = check.array("yaw", yaw, (k,), f"None, a number or {k} angles in rad",
                            error=TrajectoryError)
            self._yaw_const, self.yaw = None, y
            self._yaw_spline = self._spline(tt, y, 0.0)

        self._spline_pos = self._spline(tt, p, np.zeros(3))
        self._args = dict(points=p, times=tt, yaw=self.yaw, hold=self.hold)

    def _spline(self, t: np.ndarray, y: np.ndarray, zero: float | np.ndarray) -> Any:
        """Interpolating spline of :attr:`DEGREE`, the :attr:`CLAMPED` derivatives zero
        at both ends."""
        bc = [(d, zero) for d in self.CLAMPED]
        from scipy.interpolate import make_interp_spline  # not at import: it costs 0.25 s

        return make_interp_spline(t, y, k=self.DEGREE, bc_type=(bc, bc))

    def derivative(self, t: Any, order: int) -> np.ndarray:
        """The position's derivative of an order, at times t.

        Parameters
        ----------
        t : array_like, shape (N,)
            Times (s).
        order : int
            0 for the position (m), 1 velocity (m/s), 2 acceleration (m/s^2), 3 jerk
            (m/s^3), 4 snap (m/s^4), ... up to the spline's degree.

        Returns
        -------
        ndarray, shape (N, 3)
            World frame; outside ``[times[0], times[-1]]`` the path is at rest, so every
            derivative of order >= 1 is 0 there.
        """
        order = check.integer("order", order, 0, error=TrajectoryError)
        if order > self.DEGREE:
            raise TrajectoryError(f"order = {order}: the spline has degree {self.DEGREE}")
        tt = np.atleast_1d(np.asarray(t, dtype=float))
        t0, t1 = float(self.times[0]), self.rest_time
        tc = np.clip(tt, t0, t1)
        if order == 0:
            return self._spline_pos(tc)
        moving = _moving(tt, t0, t1)
        return np.where(moving[:, None], self._spline_pos(tc, order), 0.0)

    def _evaluate(self, t: np.ndarray) -> Reference:
        return _chunked(t, self._fill)  # filled in place, a chunk of instants at a time

    def _fill(self, t: np.ndarray, ref: Reference, rows: slice) -> None:
        """The samples at the times t (s) into the rows ``rows`` of ref's arrays, sample
        by sample (:func:`_chunked`)."""
        t0, t1 = float(self.times[0]), self.rest_time
        tc = np.clip(t, t0, t1)
        moving = _moving(t, t0, t1)
        spl = self._spline_pos
        ref.pos[rows] = spl(tc)
        ref.vel[rows] = np.where(moving[:, None], spl(tc, 1), 0.0)
        ref.acc[rows] = np.where(moving[:, None], spl(tc, 2), 0.0)
        if self._yaw_spline is None:
            ref.yaw[rows] = self._yaw_const
            return
        ys = self._yaw_spline
        ref.yaw[rows] = ys(tc)
        ref.yaw_rate[rows] = np.where(moving, ys(tc, 1), 0.0)
        ref.yaw_acc[rows] = np.where(moving, ys(tc, 2), 0.0)




class MinimumSnap(Waypoints):
    """Minimum-snap path through waypoints, at rest at both ends (a clamped septic spline).

    Passes through ``points[k]`` at ``times[k]`` and, of every such path starting and
    ending at rest with zero jerk, has the least integral of the snap squared
    (Mellinger and Kumar 2011; see the module for why the clamped septic spline is it).
    Position and its first six derivatives are continuous, the snap too
    (:meth:`derivative` gives it: ``derivative(t, 4)``); velocity, acceleration and jerk
    are 0 at the first and last waypoint. The simulator's packed reference carries the
    position, velocity and acceleration; a controller that differences the acceleration
    (the geometric load controller does, for its cable direction's rate) finds no step
    to difference.

    Parameters
    ----------
    points : array_like, shape (K, 3)
        Waypoints (m), K >= 2, finite.
    times : array_like, shape (K,)
        Times (s) at which they are reached: finite, ``times[0] >= 0``, strictly
        increasing.
    yaw : None, float or array_like, shape (K,)
        Desired yaw (rad), as :class:`Waypoints` (a per-waypoint yaw is a minimum-snap
        spline too).
    hold : float
        Time to hold the last waypoint (s), >= 0.

    Notes
    -----
    The snap at the two ends is not zero: the path starts with a step of the snap
    (of the fourth derivative), as every minimum-snap path at rest does. Like every
    interpolating spline it can overshoot between widely spaced or unevenly timed
    waypoints; space the times in proportion to the distances.
    """

    DEGREE = 7
    CLAMPED = (1, 2, 3)
