"""The environment contract: what pushes on the vehicle and the load from outside.

An environment gives, at every control instant, one **external-input row** ``d`` that the
simulator hands to the model's kernel together with the command (the model's contract is in
:mod:`slungload.models.base`), as a tuple of ``N_D`` floats (passed by value, which costs
the compiled loop less than an array). Its layout, every entry in the world frame, SI
units:

==========  ====================  ===================================================
indices     name                  meaning
==========  ====================  ===================================================
0, 1, 2     ``wind``              air velocity (m/s)
3, 4, 5     ``force_quadrotor``   external force on the quadrotor (N)
6, 7, 8     ``force_load``        external force on the load (N)
==========  ====================  ===================================================

A calm run's row is zero (:func:`zero_rows` ``(1)``, held over the whole run), and both
models then compute the paper's system bit for bit. The wind acts through the quadrotor's
drag on its airspeed, ``-k_l (v - w)`` (and ``-k_l2 |v - w| (v - w)`` if that factor is
set), and through the load's drag if it has one; the forces act at the quadrotor's centre
and at the load.

What a new
environment element (a disturbance) must do:

1. Subclass :class:`Disturbance` and implement :meth:`Disturbance.sample`: given the
   control instants ``t`` (s, shape (N,)), return an array (N, ``N_D``) that is *added* to
   the row (zeros where it has no effect). It is evaluated before the compiled loop
   starts (vectorised, no Python per step): once on the whole grid for a run flown
   whole, once per window for a long run flown window after window
   (:class:`slungload.sim.flight.Flight`). A window is the instants ``k_first .. k_last
   + 1`` of the grid (``t[0]`` need not be 0; the last is the next window's first, and
   its row is not used but in the run's last window); the rows of the other instants
   must be the ones the whole grid gets, which an element whose rows are a function of
   the instants alone does by itself.
2. Be deterministic for a given seed (a random element takes ``seed`` and draws from its
   own ``numpy.random.Generator``), so that a run can be repeated and a sweep resumed. An
   element with a memory (a random process, a filter) overrides
   :meth:`Disturbance.stream` so that its windows continue one realisation
   (:class:`slungload.environment.turbulence.DrydenStream`).
3. Hold each row over one control period, as the command is held: the simulator
   samples at ``t_k = k dt`` and integrates over ``[t_k, t_k + dt)`` with ``d_k``
   (:func:`row_at`; an array of one row is held over the whole run).
4. Say until when it acts as a transient, :attr:`Disturbance.transient_until` (s, a
   property to override): the end of a gust or a force, the instant of an impulse; 0 for
   a steady element (a constant wind, stationary turbulence), the default. One that ends
   after the run (or starts after it) leaves the swing's settle time unknown; that time is
   counted from the later of it and the reference's rest (:meth:`slungload.SimResult.metrics`).
5. Register in :mod:`slungload.environment.registry` (one line: name -> ``"module:Class"``); copy
   :mod:`slungload.environment.template` to start.

Wired: :func:`slungload.simulate` takes ``disturbances`` and sums their rows; the
built-in ones are in :mod:`~slungload.environment.wind`,
:mod:`~slungload.environment.turbulence` and :mod:`~slungload.environment.impacts`. A
scenario file's ``[environment]`` winds and ``[[disturbance]]`` impacts are built from the
registry by name.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from slungload._jit import njit

__all__ = ["Disturbance", "D_WIND", "D_FORCE_QUADROTOR", "D_FORCE_LOAD", "N_D", "D_NAMES",
           "zero_rows", "row_at", "ZERO_ROW", "control_period"]

#: First index of each block of the external-input row.
D_WIND = 0
D_FORCE_QUADROTOR = 3
D_FORCE_LOAD = 6
#: Width of the external-input row.
N_D = 9
#: The row of a calm run, as the tuple a model kernel takes.
ZERO_ROW = (0.0,) * N_D
#: Names of the row's entries, in order.
D_NAMES = ("wind_x", "wind_y", "wind_z", "force_quadrotor_x", "force_quadrotor_y",
           "force_quadrotor_z", "force_load_x", "force_load_y", "force_load_z")


class Disturbance:
    """Base class of environment elements (wind, gusts, impacts): see the module contract."""

    #: Short name, as a scenario file gives it.
    name: str = "disturbance"

    @property
    def transient_until(self) -> float:
        """Until when it acts as a transient (s): 0 for a steady element (the default)."""
        return 0.0

    @property
    def blows(self) -> bool:
        """Whether it moves the air (a wind that is not zero); False for an impact (the
        default)."""
        return False

    def sample(self, t: np.ndarray) -> np.ndarray:
        """This element's contribution to the external-input rows.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Control instants (s).

        Returns
        -------
        ndarray, shape (N, N_D)
            World-frame wind velocity (m/s) and forces (N), laid out as the module says.
        """
        raise NotImplementedError

    def stream(self, dt: float) -> Callable[[np.ndarray], np.ndarray]:
        """Its rows for a run flown window after window (see the module, item 1).

        Parameters
        ----------
        dt : float
            The control period (s).

        Returns
        -------
        callable
            ``rows(t)``, called on the run's windows in order (each ``t`` beginning at
            the previous one's last instant), giving each what the whole grid's
            :meth:`sample` gives at its instants. The default is :meth:`sample` itself,
            right for an element whose rows are a function of the instants alone; an
            element with a memory overrides it.
        """
        return self.sample


def control_period(t: np.ndarray, what: str) -> float:
    """The control period of the instants a disturbance is sampled on.

    Parameters
    ----------
    t : ndarray, shape (N,)
        Control instants (s).
    what : str
        The disturbance, for the message (``"an impact"``).

    Returns
    -------
    float
        ``t[1] - t[0]`` (s).

    Raises
    ------
    ValueError
        If there are fewer than two instants, or they are not evenly spaced and increasing.
    """
    if t.size < 2:
        raise ValueError(f"{what} needs the control grid: at least two instants")
    dt = float(t[1] - t[0])
    if not (dt > 0.0 and np.allclose(np.diff(t), dt, rtol=1e-6, atol=0.0)):
        raise ValueError(f"{what} needs an evenly spaced, increasing control grid")
    return dt


def zero_rows(n: int) -> np.ndarray:
    """The external-input rows of a calm run: zeros.

    Parameters
    ----------
    n : int
        Number of control instants.

    Returns
    -------
    ndarray, shape (n, N_D)
        Zeros.
    """
    return np.zeros((n, N_D))


@njit(cache=True, error_model="numpy")
def row_at(rows: np.ndarray, k: int) -> tuple:
    """The external-input row of control period k, as the tuple a model kernel takes.

    Parameters
    ----------
    rows : ndarray, shape (N, N_D) or (1, N_D)
        One row per control instant, or a single row held over the run.
    k : int
        The control period.

    Returns
    -------
    tuple of N_D float
        Wind velocity (m/s) and forces (N), world frame.
    """
    i = k if rows.shape[0] > 1 else 0
    return (rows[i, 0], rows[i, 1], rows[i, 2], rows[i, 3], rows[i, 4], rows[i, 5],
            rows[i, 6], rows[i, 7], rows[i, 8])
