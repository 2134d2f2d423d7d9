"""The model contract: what a plant model must provide so the simulator can fly it.

A model is the equations of motion of the quadrotor and its load, written for the compiled
loop. To add one (copy :mod:`slungload.models.template`):

1. Write its **kernel**, a numba function
   (``@njit(cache=True, error_model="numpy", inline="always")``: inlined into the
   simulator's loop, which saves a call with array arguments at every RK4 stage)

   ``derivative(t, y, u, d, p, dy) -> float``

   - ``t``: time (s), float;
   - ``y``: the state, ndarray (n,), laid out as the model's :class:`StateLayout` says
     (``[q, q_dot]``, SI units and radians);
   - ``u``: the command the rotors deliver, a tuple of 4 floats: thrust along body z (N)
     and body torques (N m), already limited by the rotors, held over the control period;
   - ``d``: the external-input row, a tuple of ``N_D`` floats: wind velocity (m/s) and
     external forces (N), world frame, layout in :mod:`slungload.environment.base`;
     zeros in a calm run, and a model that models none of them ignores it (``u`` and
     ``d`` are tuples because the loop passes them by value, cheaper than arrays);
   - ``p``: the plant's parameter array, ``Params.to_array()`` (indices ``I_*`` of
     :mod:`slungload.params`);
   - ``dy``: output, ndarray (n,): the state's time derivative, written in place.

   It returns the cable tension (N); a negative value means the cable could not stay taut
   (the simulator then stops with a ``slack_cable`` event). It must not allocate in the
   hot path where it can avoid it, and must not raise: a state it cannot evaluate gives
   NaN, which the simulator reports as ``non_finite_state``.
2. Subclass :class:`Model` with the class attributes ``name`` (the registry key),
   ``layout`` (a :class:`StateLayout`) and ``derivative = staticmethod(kernel)``. The
   base class gives the constructor (``Model(params)``), :meth:`Model.accelerations`,
   :meth:`Model.cable_tension` and :meth:`Model.load_position` with validated inputs.
3. Add one line to :mod:`slungload.models.registry`, then regenerate the simulator's
   compiled dispatch: ``python -m slungload.sim.dispatch`` (a test fails while it is
   out of date).
4. Check it against physics, as the built-in models are: another model of the same
   system (accelerations to 1e-10 relative at random states), energy with no input and no
   friction, equilibria, linearised frequencies.

What the simulator guarantees: the kernel is called at the RK4 stages of each control
period with ``u`` and ``d`` held; between periods the state is checked for finite values
and for the coordinates' singularities (pitch and cable angle near +-90 deg); the
tension is checked once per period, at its start.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from slungload.environment.base import ZERO_ROW
from slungload.frames import cable_direction
from slungload.models.state import TAUT_CABLE, StateLayout
from slungload.params import Params, require_params
from slungload.validation import as_vector

__all__ = ["Model", "StateLayout"]


class Model:
    """Base class of plant models: parameters, state layout and the compiled kernel.

    Parameters
    ----------
    params : Params
        Physical parameters of the plant.

    Attributes
    ----------
    params : Params
        The parameter set.
    p : ndarray
        ``params.to_array()``, read by the compiled kernel.
    """

    #: Registry key, also the name results carry.
    name: str = "model"
    #: Names and units of the state.
    layout: StateLayout = TAUT_CABLE
    #: The compiled kernel ``derivative(t, y, u, d, p, dy) -> tension`` (see the contract).
    derivative: Callable
    #: Registry key of the same system with the cable length free (a winch), or None.
    winch_model: str | None = None

    def __init__(self, params: Params) -> None:
        self.params = require_params(params)
        self.p = params.to_array()

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.params!r})"

    def _evaluate(self, q: np.ndarray, qd: np.ndarray, U: np.ndarray) -> tuple[np.ndarray,
                                                                              float]:
        n = self.layout.n_q
        y = np.empty(2 * n)
        y[:n] = as_vector("q", q, n)
        y[n:] = as_vector("qd", qd, n)
        dy = np.empty(2 * n)
        u = tuple(float(x) for x in as_vector("U", U, 4))
        T = type(self).derivative(0.0, y, u, ZERO_ROW, self.p, dy)
        return dy[n:], float(T)

    def accelerations(self, q: np.ndarray, qd: np.ndarray, U: np.ndarray) -> np.ndarray:
        """Generalized accelerations for a state and inputs, in a calm environment.

        Parameters
        ----------
        q : array_like, shape (n_q,)
            Generalized coordinates, e.g. ``[x, y, z (m), phi, theta, psi, alpha, beta
            (rad)]``.
        qd : array_like, shape (n_q,)
            Their rates (m/s, rad/s).
        U : array_like, shape (4,)
            Thrust (N) and body torques (N m), applied as given (no rotor limits).

        Returns
        -------
        ndarray, shape (n_q,)
            ``q_ddot`` (m/s^2, rad/s^2).
        """
        return self._evaluate(q, qd, U)[0]

    def cable_tension(self, q: np.ndarray, qd: np.ndarray, U: np.ndarray) -> float:
        """Cable tension (N) for a state and inputs; >= 0 while the cable is taut.

        Parameters
        ----------
        q : array_like, shape (n_q,)
            Generalized coordinates (m, rad).
        qd : array_like, shape (n_q,)
            Their rates (m/s, rad/s).
        U : array_like, shape (4,)
            Thrust (N) and body torques (N m).

        Returns
        -------
        float
            Tension (N); negative if the cable could not stay taut.
        """
        return self._evaluate(q, qd, U)[1]

    def load_position(self, q: np.ndarray) -> np.ndarray:
        """Position of the load, ``p - r n`` (m).

        Parameters
        ----------
        q : array_like, shape (n_q,)
            Generalized coordinates (m, rad).

        Returns
        -------
        ndarray, shape (3,)
            World-frame position of the load (m).
        """
        q = as_vector("q", q, self.layout.n_q)
        ia, ib = self.layout.index("alpha"), self.layout.index("beta")
        return q[:3] - self.params.cable_length * cable_direction(q[ia], q[ib])
