"""Template of a disturbance: copy this file, rename the class, change what is marked.

This example is a constant force on the load (N, world frame) between two times: what a
steady push (or, made short, a knock) looks like as external-input rows. It is not
registered; to use yours, add one line to :mod:`slungload.environment.registry`.
"""

from __future__ import annotations

import numpy as np

from slungload import validation as check
from slungload.environment.base import D_FORCE_LOAD, N_D, Disturbance

__all__ = ["ConstantLoadForce"]


class ConstantLoadForce(Disturbance):
    """A constant force on the load from ``start`` for ``length`` seconds.

    Parameters
    ----------
    force : array_like, shape (3,)
        The force (N), world frame.
    start : float
        When it starts (s), >= 0.
    length : float
        How long it lasts (s), > 0.
    """

    name = "constant_load_force"  # CHANGE: the name a scenario file will use

    def __init__(self, force: np.ndarray, start: float = 0.0, length: float = 1.0) -> None:
        # CHANGE: your parameters, each checked by slungload.validation (units in messages)
        self.force = check.as_vector("force", force, 3)
        self.start = check.nonnegative("start", start, "s")
        self.length = check.positive("length", length, "s")

    def sample(self, t: np.ndarray) -> np.ndarray:
        """The rows this disturbance adds at the control instants.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Control instants (s): the run's, or a window of them (``t[0]`` past 0).

        Returns
        -------
        ndarray, shape (N, N_D)
            The force in the load's block, zeros elsewhere.
        """
        t = np.asarray(t, dtype=float)
        rows = np.zeros((t.shape[0], N_D))
        on = (t >= self.start) & (t < self.start + self.length)  # CHANGE: your time law
        rows[on, D_FORCE_LOAD:D_FORCE_LOAD + 3] = self.force
        return rows
