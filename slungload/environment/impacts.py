"""Impacts: an impulse, or a force pulse, on the load or on the quadrotor.

An impulse ``I`` (N s) at time ``at`` is delivered as the force ``I / dt`` held over the
control period that contains ``at``, so that the momentum it gives is exactly ``I``
whatever the control rate (the row is held over a period, as the command is). A force
pulse is a force held over the control periods that start in ``[at, at + duration)``.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np

from slungload import validation as check
from slungload.environment.base import (
    D_FORCE_LOAD,
    D_FORCE_QUADROTOR,
    N_D,
    Disturbance,
    control_period,
)

__all__ = ["Impulse", "ForcePulse", "TARGETS"]

#: Where an impact may act, and the first column of its force in the row.
TARGETS = {"load": D_FORCE_LOAD, "quadrotor": D_FORCE_QUADROTOR}


class Impulse(Disturbance):
    """An impulse on the load or the quadrotor.

    Parameters
    ----------
    impulse : array_like, shape (3,)
        The impulse, world frame (N s).
    at : float
        When (s), >= 0.
    target : {"load", "quadrotor"}
        What it strikes.
    """

    name = "impulse"

    @property
    def transient_until(self) -> float:
        """The impulse's instant, ``at`` (s)."""
        return self.at

    def __init__(self, impulse: object, at: float = 0.0, target: str = "load") -> None:
        self.impulse = check.as_vector("impulse", impulse, 3)
        self.at = check.nonnegative("at", at, "s")
        self.target = check.lookup("target", target, TARGETS)

    def sample(self, t: np.ndarray) -> np.ndarray:
        """The force ``impulse / dt`` in the control period containing ``at``.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Control instants (s), evenly spaced.

        Returns
        -------
        ndarray, shape (N, N_D)
            The force (N) in the target's columns of one row, zeros elsewhere.
        """
        t = np.asarray(t, dtype=float)
        return self._rows(t, control_period(t, "an impact"))

    def stream(self, dt: float) -> Callable[[np.ndarray], np.ndarray]:
        """Its rows on the windows of a run (:meth:`Disturbance.stream`), divided by the
        run's own control period: a window's ``t[1] - t[0]`` can differ from it in the
        last bits.

        Parameters
        ----------
        dt : float
            The control period (s).

        Returns
        -------
        callable
            ``rows(t)`` for a window's instants ``t`` (s).
        """
        return functools.partial(self._rows, dt=dt)

    def _rows(self, t: np.ndarray, dt: float) -> np.ndarray:
        rows = np.zeros((t.size, N_D))
        k = int(np.floor(self.at / dt + 1e-9)) - int(round(t[0] / dt))  # a window's row
        if 0 <= k < t.size - 1:  # the last instant starts no period
            c = TARGETS[self.target]
            rows[k, c:c + 3] = self.impulse / dt
        return rows


class ForcePulse(Disturbance):
    """A constant force on the load or the quadrotor for a while.

    Parameters
    ----------
    force : array_like, shape (3,)
        The force, world frame (N).
    at : float
        When it starts (s), >= 0.
    duration : float
        How long it lasts (s), > 0; held over the control periods that start in
        ``[at, at + duration)``.
    target : {"load", "quadrotor"}
        What it pushes.
    """

    name = "force"

    @property
    def transient_until(self) -> float:
        """The force's end, ``at + duration`` (s)."""
        return self.at + self.duration

    def __init__(self, force: object, at: float = 0.0, duration: float = 0.1,
                 target: str = "load") -> None:
        self.force = check.as_vector("force", force, 3)
        self.at = check.nonnegative("at", at, "s")
        self.duration = check.positive("duration", duration, "s")
        self.target = check.lookup("target", target, TARGETS)

    def sample(self, t: np.ndarray) -> np.ndarray:
        """The force in the control periods of the pulse.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Control instants (s), evenly spaced.

        Returns
        -------
        ndarray, shape (N, N_D)
            The force (N) in the target's columns of those rows, zeros elsewhere.
        """
        t = np.asarray(t, dtype=float)
        control_period(t, "an impact")
        rows = np.zeros((t.size, N_D))
        on = (t >= self.at - 1e-12) & (t < self.at + self.duration - 1e-12)
        on[-1] = False
        c = TARGETS[self.target]
        rows[on, c:c + 3] = self.force
        return rows
