"""Desired paths of the quadrotor: the paper's manoeuvres and a general waypoint path.

Every class here is a :class:`~slungload.trajectories.base.Trajectory`: it evaluates on a
whole array of times at once (no Python loop over samples). All quantities are SI (m, s,
rad) in the world frame, z up. Outside its active interval a trajectory is at rest: before
t = 0 it holds its initial point, from ``rest_time`` on it holds its final point, with
zero velocity and acceleration (input shaping evaluates a trajectory at negative and
shifted times, so this matters).

The paper's manoeuvres:

- :class:`Hover` -- a constant point (Section 2.2.4, z = 2 m).
- :class:`TakeOff` -- the vertical take-off of eq. 18, z(t) = -0.002 t^3 + 0.03 t^2 + 2.
- :class:`Linear` -- the ramp of eq. 29, x = y = 0.2 t + 1, z = 3.
- :class:`Circle` -- the circular path of Figure 10.
- :class:`LineCurveLine` -- line, quarter circle, line at constant speed (Figure 15).
- :class:`Square` -- a closed polygon at constant speed (Figures 18 and 19).

and :class:`Waypoints`, a smooth (C4) quintic spline through given points, at rest at both
ends (minimum jerk), and :class:`MinimumSnap`, the septic one (C6, minimum snap).
:class:`PiecewisePath` is the shared engine of the constant-speed paths made of straight
segments (:class:`LineSegment`) and horizontal circular arcs (:class:`ArcSegment`);
:class:`LineCurveLine` and :class:`Square` only build its segments.

:func:`make_trajectory` builds one by name from keyword arguments (as read from a scenario
file); :data:`TRAJECTORIES` maps the names to the classes.

The modules:

- :mod:`~slungload.trajectories.base` -- :class:`Reference`, :class:`Trajectory`,
  :class:`TrajectoryError` and the contract a new trajectory must meet.
- :mod:`~slungload.trajectories.simple` -- hover, take-off, linear ramp, circle.
- :mod:`~slungload.trajectories.paths` -- segments, the piecewise engine, line-curve-line,
  square.
- :mod:`~slungload.trajectories.waypoints` -- the waypoint splines.
- :mod:`~slungload.trajectories.registry` -- the names scenario files use, and the factory.
- :mod:`~slungload.trajectories.template` -- a working example to copy for a new one.
- :mod:`~slungload.trajectories.memo` -- :class:`~slungload.trajectories.memo.Remembered`,
  a trajectory that keeps its last samplings, for the runs of a study that share one.
"""

from __future__ import annotations

from slungload.trajectories.base import Reference, Trajectory, TrajectoryError
from slungload.trajectories.paths import (
    ArcSegment,
    LineCurveLine,
    LineSegment,
    PiecewisePath,
    Square,
)
from slungload.trajectories.paths import Segment as Segment  # the type, not in __all__
from slungload.trajectories.registry import TRAJECTORIES, make_trajectory
from slungload.trajectories.simple import (
    TAKEOFF_A2,
    TAKEOFF_A3,
    TAKEOFF_CLIMB_TIME,
    Circle,
    Hover,
    Linear,
    TakeOff,
)
from slungload.trajectories.waypoints import MinimumSnap, Waypoints

__all__ = [
    "TrajectoryError",
    "Hover",
    "TakeOff",
    "Linear",
    "Circle",
    "LineSegment",
    "ArcSegment",
    "PiecewisePath",
    "LineCurveLine",
    "Square",
    "Waypoints",
    "MinimumSnap",
    "TRAJECTORIES",
    "make_trajectory",
    "TAKEOFF_A3",
    "TAKEOFF_A2",
    "TAKEOFF_CLIMB_TIME",
    "Reference",
    "Trajectory",
]
