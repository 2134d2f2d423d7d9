"""Template for a new trajectory: copy this file, rename, change the marked parts.

The class below is small, working and correct, but not registered: scenario files cannot
name it until you add it to :data:`slungload.trajectories.registry.TRAJECTORIES`. The
contract it meets is the numbered list in :mod:`slungload.trajectories.base`; the test
``test_template_meets_the_contract`` in ``tests/test_trajectories.py`` checks it, and is
the test to copy for your class.

To add a trajectory:

1. Copy this file to ``slungload/trajectories/<what_it_is>.py`` and rename the class.
2. Change the constructor arguments, their checks and :meth:`StraightMove._evaluate`
   (the places marked ``CHANGE``). Keep the rest of the structure.
3. Register it: one import and one line ``"name": Class`` in
   :mod:`slungload.trajectories.registry`; to make it public, also import it in
   ``slungload/trajectories/__init__.py`` and add it to ``__all__``.
4. Copy the contract test for it, with expected values worked out by hand.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from slungload import validation as check
from slungload.trajectories.base import (
    Reference,
    TrajectoryError,
    _Described,
    _moving,
    _reference,
    _vec3,
)

__all__ = ["StraightMove"]


class StraightMove(_Described):  # CHANGE: the name, and this docstring.
    """Rest-to-rest straight move with a minimum-jerk timing law.

    ``p(t) = start + (end - start) s(t / move_time)`` for ``0 <= t < move_time``, with
    ``s(u) = 10 u^3 - 15 u^4 + 6 u^5``: velocity and acceleration are zero at both ends,
    so the reference is C2 everywhere, including where it joins the rest before t = 0
    and after ``move_time``. The peak speed, at ``t = move_time / 2``, is
    ``15/8 |end - start| / move_time``. Yaw 0.

    Parameters
    ----------
    start : array_like, shape (3,)
        Starting point (m), world frame, held before t = 0.
    end : array_like, shape (3,)
        End point (m), world frame, held from ``move_time`` on.
    move_time : float
        Time (s) the move takes, > 0; also :attr:`rest_time`.
    hold : float
        Time (s) to hold ``end`` after arriving, >= 0; :attr:`duration` is
        ``move_time + hold``.
    """

    def __init__(
        self,
        start: Sequence[float] = (0.0, 0.0, 2.0),
        end: Sequence[float] = (1.0, 0.0, 2.0),
        move_time: float = 4.0,
        hold: float = 5.0,
    ) -> None:
        # CHANGE: check every argument with slungload.validation (error=TrajectoryError),
        # so that a bad one raises a one-line message naming it.
        self.start_point = _vec3("start", start, "m")
        self.end_point = _vec3("end", end, "m")
        self.move_time = check.positive("move_time", move_time, "s", error=TrajectoryError)
        self.hold = check.nonnegative("hold", hold, "s", error=TrajectoryError)
        # Required: when the reference stops moving, and how long a flight should last (s).
        self.rest_time = self.move_time
        self.duration = self.move_time + self.hold
        # For repr(): the constructor arguments, in signature order.
        self._args = dict(start=self.start_point, end=self.end_point,
                          move_time=self.move_time, hold=self.hold)

    def _evaluate(self, t: np.ndarray) -> Reference:
        # CHANGE: the formulas. ``t`` is a 1-D float array of finite times (s), possibly
        # negative or past rest_time. Work on whole arrays; no loop over samples.
        T = self.move_time
        u = np.clip(t, 0.0, T) / T  # clipping holds the end points outside [0, T]
        s = u**3 * (10.0 + u * (-15.0 + 6.0 * u))
        ds = 30.0 * u**2 * (1.0 - u) ** 2  # ds/du
        d2s = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u)  # d2s/du2
        # Outside the active interval velocity and acceleration must be exactly 0.
        moving = _moving(t, 0.0, T)[:, None]
        delta = self.end_point - self.start_point
        pos = self.start_point + s[:, None] * delta
        vel = np.where(moving, (ds / T)[:, None] * delta, 0.0)
        acc = np.where(moving, (d2s / T**2)[:, None] * delta, 0.0)
        # Yaw columns left out are zeros; pass yaw=, yaw_rate=, yaw_acc= to set them.
        return _reference(t, pos, vel, acc)
