"""Shaping a reference trajectory with an input shaper (paper eqs. 40 to 42).

The shaper acts on the part of the reference that swings the load: the horizontal position
and the yaw, with their rates and accelerations (paper eq. 41). Convolving with the impulse
train ``G(s) = sum A_i exp(-t_i s)`` (eq. 40) gives, in the time domain (eq. 42)::

    X*(t) = sum_i A_i X(t - t_i)

Convolution is linear and commutes with differentiation, so the shaped velocity and
acceleration are the same weighted sums of the unshaped ones: the shaped reference stays
consistent. Altitude (z and its derivatives) is passed through unshaped, at time t.
"""

from __future__ import annotations

import numpy as np

from slungload.shaping.base import Shaper
from slungload.trajectories import Reference, Trajectory

__all__ = ["ShapedTrajectory", "shape"]


class ShapedTrajectory(Trajectory):
    """A trajectory convolved with an input shaper in x, y and yaw.

    Parameters
    ----------
    base : Trajectory
        The unshaped reference. Before its start it must hold its initial point (the
        contract of :mod:`slungload.trajectories.base`), since the shaped reference samples
        it up to ``shaper.duration`` seconds in the past. Its yaw must be continuous
        (unwrapped): the weighted sum of angles either side of a +-pi wrap would be wrong.
    shaper : Shaper
        The impulse train (times in s, amplitudes summing to 1).

    Attributes
    ----------
    base : Trajectory
        The unshaped reference.
    shaper : Shaper
        The shaper.
    rest_time : float
        ``base.rest_time + shaper.duration`` (s): the shaped reference is at rest after it.
    duration : float
        ``base.duration + shaper.duration`` (s).

    Notes
    -----
    With amplitudes summing to 1, a reference at rest is unchanged and the shaped reference
    ends where the unshaped one ends, ``shaper.duration`` seconds later.
    """

    def __init__(self, base: Trajectory, shaper: Shaper) -> None:
        if not isinstance(base, Trajectory):
            raise TypeError(f"base: expected a Trajectory, got {type(base).__name__}")
        if not isinstance(shaper, Shaper):
            raise TypeError(f"shaper: expected a Shaper, got {type(shaper).__name__}")
        self.base = base
        self.shaper = shaper
        self.rest_time = float(base.rest_time) + shaper.duration
        self.duration = float(base.duration) + shaper.duration

    def _evaluate(self, t: np.ndarray) -> Reference:
        now = self.base.evaluate(t)
        pos = np.array(now.pos, dtype=float, copy=True)
        vel = np.array(now.vel, dtype=float, copy=True)
        acc = np.array(now.acc, dtype=float, copy=True)
        pos[:, :2] = 0.0
        vel[:, :2] = 0.0
        acc[:, :2] = 0.0
        yaw = np.zeros_like(t)
        yaw_rate = np.zeros_like(t)
        yaw_acc = np.zeros_like(t)
        for t_i, a_i in zip(self.shaper.times, self.shaper.amplitudes, strict=True):
            past = now if t_i == 0.0 else self.base.evaluate(t - t_i)
            pos[:, :2] += a_i * past.pos[:, :2]
            vel[:, :2] += a_i * past.vel[:, :2]
            acc[:, :2] += a_i * past.acc[:, :2]
            yaw += a_i * past.yaw
            yaw_rate += a_i * past.yaw_rate
            yaw_acc += a_i * past.yaw_acc
        return Reference(t=t, pos=pos, vel=vel, acc=acc, yaw=yaw, yaw_rate=yaw_rate,
                         yaw_acc=yaw_acc)

    def __repr__(self) -> str:
        return (f"ShapedTrajectory({self.base!r}, {self.shaper.kind} at "
                f"{self.shaper.frequency:.4g} rad/s, {self.shaper.n_impulses} impulses)")


def shape(trajectory: Trajectory, shaper: Shaper | None) -> Trajectory:
    """Shape a reference trajectory, or pass it through.

    Parameters
    ----------
    trajectory : Trajectory
        The unshaped reference.
    shaper : Shaper or None
        The input shaper; ``None`` returns ``trajectory`` itself, unchanged.

    Returns
    -------
    Trajectory
        A :class:`ShapedTrajectory` (x, y and yaw convolved with the impulse train, z as
        given), or ``trajectory`` when ``shaper`` is None.
    """
    if shaper is None:
        return trajectory
    return ShapedTrajectory(trajectory, shaper)
