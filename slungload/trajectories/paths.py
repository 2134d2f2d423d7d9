"""Constant-speed paths made of straight segments and horizontal circular arcs.

:class:`PiecewisePath` is the shared engine: it flies joined :class:`LineSegment` and
:class:`ArcSegment` pieces in order at constant speed, from rest and back to rest.
The paper's two anti-swing test paths only build its segments:

- :class:`LineCurveLine` -- line, quarter circle, line at constant speed (Figure 15).
- :class:`Square` -- a closed polygon at constant speed (Figures 18 and 19).

Units SI (m, s, rad), world frame, z up.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from slungload import validation as check
from slungload.trajectories.base import (
    Reference,
    TrajectoryError,
    _chunked,
    _Described,
    _moving,
    _vec3,
)

__all__ = ["LineSegment", "ArcSegment", "Segment", "PiecewisePath", "LineCurveLine", "Square"]

#: Largest gap (m) allowed between the end of one segment and the start of the next.
_JOIN_TOL = 1e-9


@dataclass(frozen=True)
class LineSegment:
    """A straight segment from ``start`` to ``end`` (m).

    Parameters
    ----------
    start, end : array_like, shape (3,)
        End points (m), world frame.
    """

    start: np.ndarray
    end: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", _vec3("LineSegment start", self.start, "m"))
        object.__setattr__(self, "end", _vec3("LineSegment end", self.end, "m"))

    @property
    def length(self) -> float:
        """Length of the segment.

        Returns
        -------
        float
            ``|end - start|`` (m).
        """
        return float(np.linalg.norm(self.end - self.start))


@dataclass(frozen=True)
class ArcSegment:
    """A horizontal circular arc.

    The point at angle ``a`` is ``center + radius [cos a, sin a, 0]``; the arc runs from
    ``a = start_angle`` to ``a = start_angle + sweep``.

    Parameters
    ----------
    center : array_like, shape (3,)
        Centre (m); its z is the arc's altitude.
    radius : float
        Radius (m), > 0.
    start_angle : float
        Angle of the first point from +x (rad).
    sweep : float
        Signed angle swept (rad), non-zero; positive is counter-clockwise seen from above.
    """

    center: np.ndarray
    radius: float
    start_angle: float
    sweep: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", _vec3("ArcSegment center", self.center, "m"))
        radius = check.positive("ArcSegment radius", self.radius, "m", error=TrajectoryError)
        object.__setattr__(self, "radius", radius)
        start_angle = check.real("ArcSegment start_angle", self.start_angle, "rad",
                                 error=TrajectoryError)
        object.__setattr__(self, "start_angle", start_angle)
        sweep = check.real("ArcSegment sweep", self.sweep, "rad", error=TrajectoryError)
        if sweep == 0.0:
            raise TrajectoryError(f"ArcSegment sweep = {self.sweep!r}: must be non-zero (rad)")
        object.__setattr__(self, "sweep", sweep)

    def _point(self, angle: float) -> np.ndarray:
        return self.center + self.radius * np.array([math.cos(angle), math.sin(angle), 0.0])

    @property
    def start(self) -> np.ndarray:
        """First point of the arc.

        Returns
        -------
        ndarray, shape (3,)
            ``center + radius [cos start_angle, sin start_angle, 0]`` (m).
        """
        return self._point(self.start_angle)

    @property
    def end(self) -> np.ndarray:
        """Last point of the arc.

        Returns
        -------
        ndarray, shape (3,)
            The point at angle ``start_angle + sweep`` (m).
        """
        return self._point(self.start_angle + self.sweep)

    @property
    def length(self) -> float:
        """Length of the arc.

        Returns
        -------
        float
            ``radius |sweep|`` (m).
        """
        return self.radius * abs(self.sweep)


Segment = LineSegment | ArcSegment


class PiecewisePath(_Described):
    """A path of joined straight segments and arcs, flown at constant speed.

    From rest at the first segment's start, the reference jumps to ``speed`` at t = 0,
    follows the segments in order by arc length ``s = speed t`` and stops at the last
    segment's end at ``rest_time = length / speed``, where it holds for ``hold`` s.
    The velocity is ``speed`` times the unit tangent; the acceleration is the centripetal
    ``speed^2 / radius`` on arcs and 0 on straight segments. Velocity steps (at t = 0, at
    the end and at corners between segments that are not tangent) have no finite
    acceleration and report 0.

    Parameters
    ----------
    segments : sequence of LineSegment or ArcSegment
        The pieces in order; each must start where the previous one ends (within 1e-9 m).
        Pieces of zero length are dropped.
    speed : float
        Speed along the path (m/s), > 0.
    hold : float
        Time (s) to hold the end point after reaching it, >= 0; :attr:`duration` is
        ``rest_time + hold``.

    Notes
    -----
    Evaluation is vectorised: the sample's segment is found with ``np.searchsorted`` on the
    cumulative lengths, then every sample is evaluated with per-segment parameter arrays.
    At a junction (a sample exactly at the cumulative length) the later segment is used.
    """

    def __init__(self, segments: Sequence[Segment], speed: float, hold: float = 0.0) -> None:
        segs = list(segments)
        if not segs or not all(isinstance(s, LineSegment | ArcSegment) for s in segs):
            raise TrajectoryError(
                f"segments = {check.show(segments)}: must be a non-empty sequence of LineSegment "
                "or ArcSegment"
            )
        for i in range(1, len(segs)):
            gap = float(np.linalg.norm(segs[i].start - segs[i - 1].end))
            if gap > _JOIN_TOL:
                raise TrajectoryError(
                    f"segments[{i}]: starts {gap:.3g} m away from the end of segments[{i - 1}]"
                    "; segments must join"
                )
        self.speed = check.positive("speed", speed, "m/s", error=TrajectoryError)
        self.hold = check.nonnegative("hold", hold, "s", error=TrajectoryError)
        self._start_point = segs[0].start.copy()
        self._end_point = segs[-1].end.copy()
        segs = [s for s in segs if s.length > 0.0]
        if not segs:
            raise TrajectoryError("segments: the path has zero length")
        self.segments: tuple[Segment, ...] = tuple(segs)

        n = len(segs)
        lengths = np.array([s.length for s in segs])
        self._cum = np.concatenate([[0.0], np.cumsum(lengths)])
        self.length = float(self._cum[-1])
        self.rest_time = self.length / self.speed
        self.duration = self.rest_time + self.hold

        # Per-segment parameters; lines use p0 + d s, arcs use centre/radius/angle/sign.
        self._is_arc = np.array([isinstance(s, ArcSegment) for s in segs])
        self._p0 = np.zeros((n, 3))
        self._dir = np.zeros((n, 3))
        self._center = np.zeros((n, 3))
        self._radius = np.ones(n)
        self._angle0 = np.zeros(n)
        self._sign = np.ones(n)
        for i, s in enumerate(segs):
            if isinstance(s, LineSegment):
                self._p0[i] = s.start
                self._dir[i] = (s.end - s.start) / s.length
            else:
                self._center[i] = s.center
                self._radius[i] = s.radius
                self._angle0[i] = s.start_angle
                self._sign[i] = math.copysign(1.0, s.sweep)
        self._args = dict(segments=list(self.segments), speed=self.speed, hold=self.hold)

    @property
    def end(self) -> np.ndarray:
        """Last point of the path, held from :attr:`rest_time` on.

        Returns
        -------
        ndarray, shape (3,)
            A copy of the last segment's end (m).
        """
        return self._end_point.copy()

    def _evaluate(self, t: np.ndarray) -> Reference:
        return _chunked(t, self._fill)  # filled in place, a chunk of instants at a time

    def _fill(self, t: np.ndarray, ref: Reference, rows: slice) -> None:
        """Position (m), velocity (m/s) and acceleration (m/s^2) at the times t (s), into
        the rows ``rows`` of ref's arrays, sample by sample (:func:`_chunked`)."""
        n_seg = len(self.segments)
        v = self.speed
        s = v * np.clip(t, 0.0, self.rest_time)
        # Guard against s exceeding the length by rounding (speed * (length / speed)).
        s = np.minimum(s, self.length)
        idx = np.clip(np.searchsorted(self._cum, s, side="right") - 1, 0, n_seg - 1)
        ds = s - self._cum[idx]
        arc = self._is_arc[idx]

        # Straight pieces.
        d = self._dir[idx]
        pos_line = self._p0[idx] + d * ds[:, None]

        # Arcs.
        r = self._radius[idx]
        sign = self._sign[idx]
        ang = self._angle0[idx] + sign * ds / r
        ca, sa = np.cos(ang), np.sin(ang)
        radial = np.column_stack([ca, sa, np.zeros_like(ca)])
        pos_arc = self._center[idx] + r[:, None] * radial
        tangent_arc = sign[:, None] * np.column_stack([-sa, ca, np.zeros_like(ca)])

        ref.pos[rows] = np.where(arc[:, None], pos_arc, pos_line)
        tangent = np.where(arc[:, None], tangent_arc, d)
        moving = _moving(t, 0.0, self.rest_time)[:, None]
        ref.vel[rows] = np.where(moving, v * tangent, 0.0)
        ref.acc[rows] = np.where(moving & arc[:, None], -(v * v / r)[:, None] * radial, 0.0)


class LineCurveLine(PiecewisePath):
    """Line, quarter circle, line at constant speed: the paper's anti-swing test path.

    From rest at ``start``: ``first_leg`` m along +x, a quarter circle of ``radius`` m
    turning left towards +y (centre at ``start + (first_leg, radius, 0)``, so the tangent
    is continuous), then ``second_leg`` m along +y, all at ``speed``; then the end point
    ``start + (first_leg + radius, radius + second_leg, 0)`` is held for ``hold`` s.
    The defaults give a 6 + pi/2 m path ending at (4, 4, 3).

    Parameters
    ----------
    start : array_like, shape (3,)
        Starting point (m).
    first_leg : float
        Length of the first straight leg, along +x (m), >= 0.
    radius : float
        Radius of the quarter circle (m), > 0.
    second_leg : float
        Length of the second straight leg, along +y (m), >= 0.
    speed : float
        Speed along the path (m/s), > 0.
    hold : float
        Time to hold the end point (s), >= 0.

    Notes
    -----
    The path is not smoothed, as in the paper: the velocity steps from 0 to ``speed`` at
    t = 0 and back to 0 at :attr:`rest_time` (= length / speed), and the acceleration
    steps between 0 on the lines and ``speed^2 / radius`` on the arc. :attr:`duration` is
    ``rest_time + hold``.
    """

    def __init__(
        self,
        start: Sequence[float] = (0.0, 0.0, 3.0),
        first_leg: float = 3.0,
        radius: float = 1.0,
        second_leg: float = 3.0,
        speed: float = 0.5,
        hold: float = 15.0,
    ) -> None:
        p0 = _vec3("start", start, "m")
        l1 = check.nonnegative("first_leg", first_leg, "m", error=TrajectoryError)
        r = check.positive("radius", radius, "m", error=TrajectoryError)
        l2 = check.nonnegative("second_leg", second_leg, "m", error=TrajectoryError)
        p1 = p0 + np.array([l1, 0.0, 0.0])
        center = p0 + np.array([l1, r, 0.0])
        arc = ArcSegment(center=center, radius=r, start_angle=-0.5 * math.pi,
                         sweep=0.5 * math.pi)
        # Build the arc's end exactly rather than from cos/sin rounding.
        p2 = p0 + np.array([l1 + r, r, 0.0])
        p3 = p2 + np.array([0.0, l2, 0.0])
        super().__init__([LineSegment(p0, p1), arc, LineSegment(p2, p3)], speed, hold)
        self.start_point = p0
        self.first_leg, self.radius, self.second_leg = l1, r, l2
        self._args = dict(start=p0, first_leg=l1, radius=r, second_leg=l2,
                          speed=self.speed, hold=self.hold)


class Square(PiecewisePath):
    """Closed polygon at constant speed: the paper's square path.

    Visits the ``corners`` in order at altitude ``z`` and returns to the first, at
    ``speed`` along each side, then holds the first corner for ``hold`` s. The defaults
    are a 3 m square, 6 s per side, :attr:`rest_time` 24 s.

    Parameters
    ----------
    corners : array_like, shape (K, 2)
        Horizontal corner positions (x, y) (m), K >= 2, consecutive corners distinct
        (including the last and the first).
    z : float
        Altitude (m).
    speed : float
        Speed along the sides (m/s), > 0.
    hold : float
        Time to hold the first corner after the loop (s), >= 0.

    Notes
    -----
    The velocity jumps at every corner (the path is not differentiable there) and at the
    start and end; the acceleration is 0 everywhere.
    """

    def __init__(
        self,
        corners: Sequence[Sequence[float]] = ((0.0, 0.0), (3.0, 0.0), (3.0, 3.0), (0.0, 3.0)),
        z: float = 3.0,
        speed: float = 0.5,
        hold: float = 15.0,
    ) -> None:
        c = check.array("corners", corners, (None, 2), "a (K, 2) array of corners (x, y) in m",
                        error=TrajectoryError)
        if c.shape[0] < 2:
            raise TrajectoryError(f"corners = {check.show(corners)}: need at least 2 corners")
        zz = check.real("z", z, "m", error=TrajectoryError)
        pts = np.column_stack([c, np.full(c.shape[0], zz)])
        loop = np.vstack([pts, pts[:1]])
        for i in range(c.shape[0]):
            if np.array_equal(loop[i], loop[i + 1]):
                j = (i + 1) % c.shape[0]
                raise TrajectoryError(
                    f"corners = {check.show(corners)}: corners {i} and {j} coincide; consecutive "
                    "corners must differ"
                )
        segs = [LineSegment(loop[i], loop[i + 1]) for i in range(c.shape[0])]
        super().__init__(segs, speed, hold)
        self.corners = c
        self.z = zz
        self._args = dict(corners=c, z=zz, speed=self.speed, hold=self.hold)


