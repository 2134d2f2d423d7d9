"""The paper's simple manoeuvres: hover, vertical take-off, straight ramp and circle.

- :class:`Hover` -- a constant point (Section 2.2.4, z = 2 m).
- :class:`TakeOff` -- the vertical take-off of eq. 18, z(t) = -0.002 t^3 + 0.03 t^2 + 2.
- :class:`Linear` -- the ramp of eq. 29, x = y = 0.2 t + 1, z = 3.
- :class:`Circle` -- the circular path of Figure 10.

Each is a :class:`~slungload.trajectories.base.Trajectory` in SI units (m, s, rad), world
frame, z up, at rest outside its active interval.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from slungload import validation as check
from slungload.trajectories.base import (
    Reference,
    TrajectoryError,
    _blank,
    _Described,
    _moving,
    _reference,
    _vec3,
)

__all__ = ["Hover", "TakeOff", "Linear", "Circle", "TAKEOFF_A3", "TAKEOFF_A2",
           "TAKEOFF_CLIMB_TIME"]

#: Cubic coefficient of eq. 18 (m/s^3).
TAKEOFF_A3 = -0.002
#: Quadratic coefficient of eq. 18 (m/s^2).
TAKEOFF_A2 = 0.03
#: Time (s) at which eq. 18's climb ends with zero velocity: dz/dt = 0 at t = -2 a2 / (3 a3).
TAKEOFF_CLIMB_TIME = -2.0 * TAKEOFF_A2 / (3.0 * TAKEOFF_A3)


# ---------------------------------------------------------------------------- hover
class Hover(_Described):
    """Hold a constant position and yaw.

    Parameters
    ----------
    position : array_like, shape (3,)
        Position to hold (m), world frame. Default (0, 0, 2), the paper's hover at z = 2 m.
    yaw : float
        Yaw to hold (rad).
    duration : float
        Suggested flight duration (s), > 0.

    Notes
    -----
    The reference never moves: :attr:`rest_time` is 0 s.
    """

    def __init__(
        self,
        position: Sequence[float] = (0.0, 0.0, 2.0),
        yaw: float = 0.0,
        duration: float = 10.0,
    ) -> None:
        self.position = _vec3("position", position, "m")
        self.yaw = check.real("yaw", yaw, "rad", error=TrajectoryError)
        self.duration = check.positive("duration", duration, "s", error=TrajectoryError)
        self.rest_time = 0.0
        self._args = dict(position=self.position, yaw=self.yaw, duration=self.duration)

    def _evaluate(self, t: np.ndarray) -> Reference:
        n = t.shape[0]
        return _reference(
            t,
            np.tile(self.position, (n, 1)),
            np.zeros((n, 3)),
            np.zeros((n, 3)),
            yaw=np.full(n, self.yaw),
        )


# ---------------------------------------------------------------------------- take-off
class TakeOff(_Described):
    """Vertical take-off of the paper's eq. 18.

    ``z(t) = -0.002 t^3 + 0.03 t^2 + z0`` for ``0 <= t <= duration``, x = y = 0, yaw 0,
    and the end points held at rest outside. With the default 10 s the quadrotor climbs
    from z0 to z0 + 1 m, with zero velocity at both ends and the largest climb rate,
    0.15 m/s, at t = 5 s.

    Parameters
    ----------
    duration : float
        End of the climb (s), in (0, 10]. Eq. 18's velocity vanishes only at t = 0 and
        t = 10 s and the cubic descends after 10 s, so longer durations are refused; a
        shorter one stops the climb early, with a step of the velocity to zero at the end.
    z0 : float
        Starting altitude (m); the paper's value is 2 m (the constant of eq. 18).

    Notes
    -----
    :attr:`rest_time` and :attr:`duration` are both ``duration``. The coefficients are the
    paper's (:data:`TAKEOFF_A3`, :data:`TAKEOFF_A2`), not rescaled with ``duration``.
    The acceleration steps from 0 to 0.06 m/s^2 at t = 0 and from -0.06 m/s^2 to 0 at
    t = 10 s, as in the paper.
    """

    def __init__(self, duration: float = 10.0, z0: float = 2.0) -> None:
        d = check.positive("duration", duration, "s", error=TrajectoryError)
        if d > TAKEOFF_CLIMB_TIME + 1e-12:
            raise TrajectoryError(
                f"duration = {d!r}: must be in (0, {TAKEOFF_CLIMB_TIME:g}] s "
                f"(eq. 18 stops climbing at t = {TAKEOFF_CLIMB_TIME:g} s)"
            )
        self.duration = d
        self.rest_time = d
        self.z0 = check.real("z0", z0, "m", error=TrajectoryError)
        self._args = dict(duration=self.duration, z0=self.z0)

    def _evaluate(self, t: np.ndarray) -> Reference:
        a3, a2 = TAKEOFF_A3, TAKEOFF_A2
        n = t.shape[0]
        tc = np.clip(t, 0.0, self.duration)
        moving = _moving(t, 0.0, self.duration)
        pos = np.zeros((n, 3))
        vel = np.zeros((n, 3))
        acc = np.zeros((n, 3))
        pos[:, 2] = a3 * tc**3 + a2 * tc**2 + self.z0
        vel[:, 2] = np.where(moving, 3.0 * a3 * tc**2 + 2.0 * a2 * tc, 0.0)
        acc[:, 2] = np.where(moving, 6.0 * a3 * tc + 2.0 * a2, 0.0)
        return _reference(t, pos, vel, acc)


# ---------------------------------------------------------------------------- linear
class Linear(_Described):
    """Straight line at constant velocity, the paper's eq. 29.

    ``p(t) = offset + velocity t`` for ``0 <= t < duration``; by default
    x = 0.2 t + 1, y = 0.2 t + 1, z = 3 (m). Before t = 0 it holds ``offset`` at rest,
    from ``duration`` on it holds ``offset + velocity duration`` at rest.

    Parameters
    ----------
    duration : float
        Length of the ramp (s), > 0; also :attr:`rest_time` and :attr:`duration`.
    velocity : array_like, shape (3,)
        Constant velocity (m/s).
    offset : array_like, shape (3,)
        Position at t = 0 (m).

    Notes
    -----
    The velocity steps at t = 0 and at ``duration``; the acceleration is reported as 0
    everywhere (a step has no finite acceleration).
    """

    def __init__(
        self,
        duration: float = 20.0,
        velocity: Sequence[float] = (0.2, 0.2, 0.0),
        offset: Sequence[float] = (1.0, 1.0, 3.0),
    ) -> None:
        self.duration = check.positive("duration", duration, "s", error=TrajectoryError)
        self.rest_time = self.duration
        self.velocity = _vec3("velocity", velocity, "m/s")
        self.offset = _vec3("offset", offset, "m")
        self._args = dict(duration=self.duration, velocity=self.velocity, offset=self.offset)

    def _evaluate(self, t: np.ndarray) -> Reference:
        n = t.shape[0]
        tc = np.clip(t, 0.0, self.duration)
        pos = self.offset + tc[:, None] * self.velocity
        vel = np.where(_moving(t, 0.0, self.duration)[:, None], self.velocity, 0.0)
        return _reference(t, pos, vel, np.zeros((n, 3)))


# ---------------------------------------------------------------------------- circle
class Circle(_Described):
    """Horizontal circle at constant angular rate.

    ``p(t) = center + radius [cos(omega t + phase), sin(omega t + phase), 0]`` for
    ``0 <= t < duration``, with the analytic velocity (speed ``radius |omega|``) and
    centripetal acceleration (``radius omega^2``, towards the centre). Yaw 0.

    Parameters
    ----------
    radius : float
        Radius (m), > 0.
    center : array_like, shape (3,)
        Centre (m); its z is the flight altitude.
    omega : float
        Angular rate (rad/s), non-zero; positive is counter-clockwise seen from above.
    duration : float
        Time (s) the circle is flown, > 0.
    phase : float
        Angle (rad) of the starting point from +x; the defaults start at (2, 0, 3).

    Notes
    -----
    The circle never comes to rest by itself: it is stopped at ``duration`` (=
    :attr:`rest_time`), from when it holds the point reached then, with velocity and
    acceleration stepping to zero. Before t = 0 it holds the starting point at rest, so
    the velocity also steps at t = 0.
    """

    def __init__(
        self,
        radius: float = 2.0,
        center: Sequence[float] = (0.0, 0.0, 3.0),
        omega: float = 0.2,
        duration: float = 40.0,
        phase: float = 0.0,
    ) -> None:
        self.radius = check.positive("radius", radius, "m", error=TrajectoryError)
        self.center = _vec3("center", center, "m")
        self.omega = check.real("omega", omega, "rad/s", error=TrajectoryError)
        if self.omega == 0.0:
            raise TrajectoryError(f"omega = {self.omega!r}: must be non-zero (rad/s); use Hover")
        self.duration = check.positive("duration", duration, "s", error=TrajectoryError)
        self.rest_time = self.duration
        self.phase = check.real("phase", phase, "rad", error=TrajectoryError)
        self._args = dict(radius=self.radius, center=self.center, omega=self.omega,
                          duration=self.duration, phase=self.phase)

    def _evaluate(self, t: np.ndarray) -> Reference:
        r, w = self.radius, self.omega
        th = w * np.clip(t, 0.0, self.duration) + self.phase
        c, s = np.cos(th), np.sin(th)
        moving = _moving(t, 0.0, self.duration)
        ref = _blank(t)  # filled in place: the simulator flies it without a copy
        ref.pos[:, 0] = self.center[0] + r * c
        ref.pos[:, 1] = self.center[1] + r * s
        ref.pos[:, 2] = self.center[2]
        ref.vel[:, 0] = np.where(moving, -r * w * s, 0.0)
        ref.vel[:, 1] = np.where(moving, r * w * c, 0.0)
        ref.acc[:, 0] = np.where(moving, -r * w * w * c, 0.0)
        ref.acc[:, 1] = np.where(moving, -r * w * w * s, 0.0)
        return ref


