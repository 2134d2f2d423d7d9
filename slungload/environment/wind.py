"""Wind: a constant wind and the 1-cosine discrete gust, uniform in space.

The wind is the air's velocity in the world frame (m/s), the same everywhere around the
vehicle and the load (their distance, a cable's length, is small beside the scale of a gust
or of turbulence). It acts through drag on the airspeed, ``v - w``: on the quadrotor with
the paper's linear factor ``k_l`` (eq. 5's friction, read as acting on the airspeed).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from slungload import validation as check
from slungload.environment.base import D_WIND, N_D, Disturbance

__all__ = ["ConstantWind", "Gust", "still_load_warning"]


class ConstantWind(Disturbance):
    """A steady, uniform wind.

    Parameters
    ----------
    velocity : array_like, shape (3,)
        Air velocity in the world frame (m/s).
    """

    name = "constant"

    def __init__(self, velocity: object = (0.0, 0.0, 0.0)) -> None:
        self.velocity = check.as_vector("velocity", velocity, 3)

    @property
    def blows(self) -> bool:
        """Whether the velocity is not zero."""
        return bool(np.any(self.velocity != 0.0))

    def sample(self, t: np.ndarray) -> np.ndarray:
        """The wind at every control instant.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Control instants (s).

        Returns
        -------
        ndarray, shape (N, N_D)
            ``velocity`` (m/s) in the wind columns, zeros elsewhere.
        """
        rows = np.zeros((np.size(t), N_D))
        rows[:, D_WIND:D_WIND + 3] = self.velocity
        return rows


class Gust(Disturbance):
    """The 1-cosine discrete gust (MIL-F-8785C, section 3.7.4).

    ``w(t) = A / 2 (1 - cos(2 pi (t - start) / length))`` for ``start <= t <= start +
    length``, zero before and after: it rises smoothly from rest to the amplitude ``A`` at
    mid-length and falls back.

    Parameters
    ----------
    amplitude : array_like, shape (3,)
        Peak air velocity, world frame (m/s).
    start : float
        When the gust begins (s), >= 0.
    length : float
        How long it lasts (s), > 0.
    """

    name = "gust"

    @property
    def transient_until(self) -> float:
        """The gust's end, ``start + length`` (s)."""
        return self.start + self.length

    def __init__(self, amplitude: object, start: float = 0.0, length: float = 1.0) -> None:
        try:
            self.amplitude = check.as_vector("amplitude", amplitude, 3)
        except ValueError as exc:
            if "expected" not in str(exc):  # three numbers, not all finite: said as it is
                raise
            raise ValueError(f"amplitude = {check.show(amplitude)}: must be three numbers "
                             "[ax, ay, az] (m/s), the peak air velocity in the world "
                             "frame") from None
        self.start = check.nonnegative("start", start, "s")
        self.length = check.positive("length", length, "s")

    @property
    def blows(self) -> bool:
        """Whether the amplitude is not zero."""
        return bool(np.any(self.amplitude != 0.0))

    def sample(self, t: np.ndarray) -> np.ndarray:
        """The gust at every control instant.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Control instants (s).

        Returns
        -------
        ndarray, shape (N, N_D)
            The gust's air velocity (m/s) in the wind columns, zeros elsewhere.
        """
        t = np.asarray(t, dtype=float)
        phase = (t - self.start) / self.length
        inside = (phase >= 0.0) & (phase <= 1.0)
        shape = np.where(inside, 0.5 * (1.0 - np.cos(2.0 * np.pi * phase)), 0.0)
        rows = np.zeros((t.size, N_D))
        rows[:, D_WIND:D_WIND + 3] = shape[:, None] * self.amplitude
        return rows


def still_load_warning(disturbances: Sequence[Disturbance],
                       load_drag_coefficient: float) -> str | None:
    """What to warn of when a wind blows on a load that has no drag.

    The wind acts on the load only through its drag, ``-1/2 rho C_d A |v_L - w| (v_L -
    w)``; with ``C_d = 0`` (the paper's assumption viii, the default) the load does not
    feel it, and with the paper's ``k_l = 1e-14`` neither, all but, does the quadrotor.

    Parameters
    ----------
    disturbances : sequence of Disturbance
        The run's winds and impacts.
    load_drag_coefficient : float
        The load's drag coefficient C_d (``Params.load_drag_coefficient``).

    Returns
    -------
    str or None
        One line naming the field and what to give, or None if no wind blows or the load
        has drag.
    """
    winds = [d.name for d in disturbances if d.blows]
    if not winds or load_drag_coefficient != 0.0:
        return None
    return (f"wind ({', '.join(winds)}) on a load with no drag: load_drag_coefficient "
            "([load] drag_coefficient) = 0, the paper's assumption (viii), so the wind does "
            "not push the load; give it (a smooth sphere: 0.47) and load_diameter "
            "([load] diameter, m)")
