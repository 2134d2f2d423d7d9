"""The simulator: fixed control period with zero-order hold, RK4 in between.

``simulate`` owns time. At every control instant ``t_k = k dt`` it

1. checks the state (finite, away from the Euler-angle and cable-angle singularities),
2. asks the controller for a command and applies the rotor limits to it (the actuator),
3. checks the cable's tension under that command: a hybrid cable (the default) whose
   tension would go negative goes slack, and the load flies free until the cable jerks
   taut again (:mod:`slungload.sim.hybrid`); a ``"taut"`` cable ends the run there with
   the ``slack_cable`` event,
4. records the sample, and
5. integrates the model over one control period with ``substeps`` RK4 steps, the command
   held constant.

An event (slack cable with the taut model, non-finite state, singularity) ends the run
cleanly: the result keeps every sample computed before it and names the event.

With a built-in controller (or an open-loop command) the whole loop is compiled: the
reference is sampled on the control grid beforehand, so no Python runs per step. A Python
controller is called once per control period, the integration between calls staying
compiled.

``simulate(...)`` is ``fly(flight_spec(...))``: :func:`~slungload.sim.spec.flight_spec`
checks the inputs into a :class:`~slungload.sim.spec.FlightSpec`, and the engine
(:func:`slungload.sim.engine.fly`) flies it whole, its arrays sized for all of it. A long
run is flown in flat memory window after window (:func:`slungload.sim.engine.windows`),
its windows the whole run's samples, float for float.
"""

from __future__ import annotations

import inspect
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

from slungload.control.base import Controller
from slungload.environment.base import Disturbance
from slungload.models.base import Model
from slungload.models.winch_servo import Winch
from slungload.params import Params
from slungload.results import SimResult
from slungload.sim.engine import fly
from slungload.sim.flight import Flight
from slungload.sim.limits import SINGULARITY_MARGIN_DEG
from slungload.sim.spec import flight_spec, initial_state
from slungload.trajectories import Trajectory

__all__ = ["simulate", "prepare_flight", "initial_state"]


def simulate(
    model: Model | Params | None = None,
    controller: Controller | object = None,
    reference: Trajectory | None = None,
    duration: float = 10.0,
    *,
    x0: np.ndarray | None = None,
    dt: float = 1e-3,
    substeps: int = 1,
    singularity_margin_deg: float = SINGULARITY_MARGIN_DEG,
    record_every: int = 1,
    disturbances: Sequence[Disturbance] | Disturbance | None = None,
    cable: str = "hybrid",
    restitution: float = 0.0,
    winch: Winch | None = None,
) -> SimResult:
    """Fly a controller along a reference.

    Parameters
    ----------
    model : Model or Params, optional
        The plant (a registered model such as :class:`~slungload.NewtonEulerModel`). A
        Params means the Newton-Euler model of it; default the paper's system.
    controller : Controller, str, callable or array_like (4,)
        The controller, a registered controller's name (``"mba"``, ``"pid"``: its tuned
        gains, on the plant's own parameters), a function ``f(t, state, ref) -> U`` or a
        constant command U (N, N m).
    reference : Trajectory, optional
        Desired path; default hovering at the initial position.
    duration : float
        Simulated time (s), > 0.
    x0 : array_like, shape (n,), optional
        Initial state ``[q, q_dot]``; default at rest at the reference's start, level, the
        load hanging. A 9-DOF model may also be given the 16 states of the taut cable:
        the winch's initial length (or the plant's) and a zero rate are put in.
    dt : float
        Control period (s), default 1 ms (1 kHz); commands are held over it.
    substeps : int
        RK4 steps per control period (>= 1).
    singularity_margin_deg : float
        The run stops when the pitch comes within this many degrees of +-90 deg, where
        the Euler angles are singular. Where the cable angle alpha does, the taut cable
        is flown without angles (:mod:`slungload.sim.hybrid`) until alpha is twice the
        margin away (for margins under 45 deg). The initial state must lie outside it.
    record_every : int
        Keep every ``record_every``-th control instant in the result (and the last one);
        1 (default) keeps all. Larger values save memory and time in Monte Carlo studies;
        the flight itself is the same, its metrics are computed on the kept samples.
    disturbances : Disturbance or sequence of Disturbance, optional
        What pushes from outside: wind, gusts, impacts (:mod:`slungload.environment`);
        their external-input rows add. Default none: a calm run.
    cable : {"hybrid", "taut"}
        The cable model. ``"hybrid"`` (default): a cable whose tension would go negative
        goes slack, the load flies free, and the cable jerks taut again when the bodies
        are its length apart (:mod:`slungload.sim.hybrid`); a flight that never goes
        slack is the taut model's bit for bit. ``"taut"``: the run stops with the
        ``slack_cable`` event instead.
    restitution : float
        Newton's restitution of the jerk that ends a slack phase, in [0, 1]; default 0
        (inelastic: the cable stays taut after it).
    winch : Winch, optional
        A winch paying the cable out and hauling it in
        (:class:`~slungload.models.winch_servo.Winch`): the plant becomes its 9-DOF
        counterpart (``newton_euler_winch``, ``lagrange_winch``; 18 states, the cable
        length ``r`` the ninth coordinate), started at the winch's initial length. A
        9-DOF model given no winch holds its initial length. The controller reads the
        8-DOF state, and its own model keeps its nominal length; the winch's cable does
        not go slack (see :mod:`slungload.models.winch_servo`).

    Returns
    -------
    SimResult
        Samples up to the end or the first event.

    Raises
    ------
    ValueError
        On bad input, naming it, or when the run's arrays would not fit in the memory
        available (then fly it window after window: :func:`slungload.windows`).

    See Also
    --------
    flight_spec : the same run described, to fly with :func:`slungload.fly`, or window
        after window in flat memory with :func:`slungload.windows`.
    """
    return fly(flight_spec(model, controller, reference, duration, x0=x0, dt=dt,
                           substeps=substeps, singularity_margin_deg=singularity_margin_deg,
                           record_every=record_every, disturbances=disturbances,
                           cable=cable, restitution=restitution, winch=winch))


_SIMULATE = inspect.signature(simulate)


def prepare_flight(*args: Any, **kwargs: Any) -> Flight:
    """A run's inputs checked, ready to fly whole or window after window (deprecated).

    .. deprecated:: 0.2.0
        Use :func:`slungload.flight_spec` and :func:`slungload.fly` or
        :func:`slungload.windows`; ``prepare_flight`` goes in the next release.

    It takes what :func:`simulate` takes, in the same places. ``simulate(...)`` is
    ``prepare_flight(...).run()``; :meth:`~slungload.sim.flight.Flight.windows` flies it
    window after window, each window's samples a :class:`~slungload.SimResult` of their
    own, so that memory stays flat however long the run.

    Parameters
    ----------
    *args, **kwargs
        :func:`simulate`'s parameters (``model``, ``controller``, ``reference``,
        ``duration`` in s, then keyword only ``x0``, ``dt`` in s, ``substeps``,
        ``singularity_margin_deg`` in deg, ``record_every``, ``disturbances``, ``cable``,
        ``restitution``, ``winch``).

    Returns
    -------
    Flight
        The run, not flown yet (:class:`slungload.sim.flight.Flight`); the controller
        reset for it.

    Raises
    ------
    ValueError
        On bad input, naming it.
    TypeError
        For an argument :func:`simulate` does not take.
    """
    warnings.warn("prepare_flight is deprecated and will be removed in the next release: "
                  "build the flight with slungload.flight_spec(...) and fly it with "
                  "slungload.fly(spec), or window after window with "
                  "slungload.windows(spec, size)", DeprecationWarning, stacklevel=2)
    _SIMULATE.bind(*args, **kwargs)  # simulate's own TypeError for what it does not take
    return Flight.from_spec(flight_spec(*args, **kwargs))
