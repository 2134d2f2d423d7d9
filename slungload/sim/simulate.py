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

``simulate`` flies the run whole, its arrays sized for all of it. A long run is flown in
flat memory window after window: :func:`prepare_flight` checks the same inputs and gives a
:class:`~slungload.sim.flight.Flight`, whose windows are the whole run's samples, float
for float.
"""

from __future__ import annotations

import inspect
import math
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

from slungload import validation as check
from slungload.control.base import Controller
from slungload.control.registry import as_controller, compiled_form, make_controller
from slungload.environment.base import Disturbance
from slungload.environment.wind import still_load_warning
from slungload.models.base import Model
from slungload.models.newton_euler import NewtonEulerModel
from slungload.models.registry import model_class, model_code
from slungload.models.state import N_STATE, PSI, R
from slungload.models.winch import WinchModel
from slungload.models.winch_servo import MIN_LENGTH, NO_WINCH, Winch
from slungload.params import Params
from slungload.results import SimResult
from slungload.sim.dispatch import require_current
from slungload.sim.flight import Flight
from slungload.sim.hybrid import CABLE_MODELS, hybrid_arrays
from slungload.sim.limits import MAX_RK4_STEPS, MAX_SUBSTEPS, SINGULARITY_MARGIN_DEG
from slungload.trajectories import Hover, Trajectory
from slungload.validation import as_vector

__all__ = ["simulate", "prepare_flight", "initial_state"]


def initial_state(params: Params, position: np.ndarray, yaw: float = 0.0) -> np.ndarray:
    """At rest at ``position`` (m) with the given yaw (rad), level, the load hanging.

    Parameters
    ----------
    params : Params
        The plant (its layout is the taut cable's, 16 states).
    position : array_like, shape (3,)
        Quadrotor position (m).
    yaw : float
        Yaw (rad).

    Returns
    -------
    ndarray, shape (16,)
        The state ``[q, q_dot]``.
    """
    y = np.zeros(N_STATE)
    y[:3] = as_vector("position", position, 3)
    y[PSI] = float(yaw)
    return y


def _items(disturbances: object) -> list[Disturbance]:
    """The disturbances as a list (empty for None), checked."""
    if disturbances is None:
        return []
    items = [disturbances] if isinstance(disturbances, Disturbance) else disturbances
    if not isinstance(items, list | tuple) or not all(
            isinstance(x, Disturbance) for x in items):
        raise ValueError(f"disturbances = {check.show(disturbances)}: expected a Disturbance "
                         "or a list of them (slungload.environment)")
    return list(items)


def _as_model(model: object) -> Model:
    if model is None:
        return NewtonEulerModel(Params.sadr2014())
    if isinstance(model, Model):
        return model
    if isinstance(model, Params):
        return NewtonEulerModel(model)
    raise ValueError(
        "model: expected a model (NewtonEulerModel, LagrangeModel, ...) or a Params "
        f"(Newton-Euler), got {type(model).__name__}"
    )


def _prepare(model: Model | Params | None, controller: Controller | object,
             reference: Trajectory | None, duration: float, *, x0: np.ndarray | None,
             dt: float, substeps: int, singularity_margin_deg: float, record_every: int,
             disturbances: Sequence[Disturbance] | Disturbance | None, cable: str,
             restitution: float, winch: Winch | None) -> Flight:
    """:func:`prepare_flight`, on :func:`simulate`'s arguments."""
    require_current()
    mdl = _as_model(model)
    if winch is not None and not isinstance(winch, Winch):
        raise ValueError(f"winch: expected a Winch (slungload.Winch), got "
                         f"{type(winch).__name__}")
    if winch is not None and mdl.layout.size == N_STATE:
        if mdl.winch_model is None:
            raise ValueError(f"winch: the model {mdl.name!r} has no 9-DOF counterpart with "
                             "the cable length free")
        mdl = model_class(mdl.winch_model)(mdl.params)
    cable = check.lookup("cable", cable, CABLE_MODELS)
    cable_code = CABLE_MODELS[cable]
    restitution = check.in_range("restitution", restitution, 0.0, 1.0)
    if (cable_code == CABLE_MODELS["hybrid"] and mdl.layout.size != N_STATE
            and not isinstance(mdl, WinchModel)):
        raise ValueError(f"cable = 'hybrid': the model {mdl.name!r} has {mdl.layout.size} "
                         f"states; the hybrid cable needs the taut-cable layout ({N_STATE})"
                         "; use cable = 'taut'")
    duration = check.positive("duration", duration, "s")
    dt = check.positive("dt", dt, "s")
    if isinstance(controller, str):  # a registered controller by name, on this plant
        controller = make_controller(controller, mdl.params, dt=dt)
    ctrl = as_controller(controller)
    n_state = mdl.layout.size
    substeps = check.integer("substeps", substeps, 1)
    if substeps > MAX_SUBSTEPS:
        raise ValueError(f"substeps = {check.show(substeps)}: must be at most {MAX_SUBSTEPS} "
                         "RK4 steps per control period (shorten dt instead)")
    every = check.integer("record_every", record_every, 1)
    margin = check.in_range("singularity_margin_deg", singularity_margin_deg, 0.0, 90.0, "deg",
                            low_open=True, high_open=True)
    n_steps = int(round(duration / dt))
    if n_steps < 1:
        raise ValueError(f"duration = {duration!r}: must cover at least one control period "
                         f"dt = {dt!r}")
    if n_steps * substeps > MAX_RK4_STEPS:
        raise ValueError(f"duration = {duration:g} s: {n_steps:.3g} control periods of "
                         f"{substeps} RK4 steps each exceed the limit of {MAX_RK4_STEPS:.0e} "
                         "RK4 steps per run; shorten the duration, lower substeps or "
                         "lengthen dt")
    every = min(every, n_steps + 1)  # beyond that it keeps the first and last samples alike
    winch_run = isinstance(mdl, WinchModel)
    if x0 is not None:  # a 9-DOF model may start from the taut cable's 16 states
        x0 = as_vector("x0", x0, N_STATE if winch_run and np.size(x0) == N_STATE else n_state)
    if reference is None:
        pos0 = (0.0, 0.0, 2.0) if x0 is None else x0[:3]
        reference = Hover(position=pos0, duration=duration)
    if not isinstance(reference, Trajectory):
        raise ValueError(f"reference: expected a Trajectory, got {type(reference).__name__}")
    start = reference.evaluate(np.zeros(1))
    y0 = initial_state(mdl.params, start.pos[0], start.yaw[0]) if x0 is None else x0
    if winch_run and y0.size == N_STATE:
        # a taut-cable start for the 9-DOF model: r and its rate after q and q_dot
        r0 = mdl.params.cable_length if winch is None else winch.initial_length(
            mdl.params.cable_length)
        y0 = np.concatenate([y0[:8], [r0], y0[8:], [0.0]])
    lim = math.cos(math.radians(margin))  # |sin(angle)| >= cos(margin) <=> within margin of 90
    p = mdl.p.copy()  # a winch's servo writes its pull into it
    if winch_run:
        if not y0[R] >= MIN_LENGTH:
            raise ValueError(f"the initial cable length r = {float(y0[R])!r} m (x0[{R}], the "
                             "winch's first length, or the plant's cable_length): must be "
                             f">= {MIN_LENGTH} m for a winch")
        if winch is None:  # a 9-DOF model on its own holds its initial length
            winch = Winch(reference=[[0.0, float(y0[R])]])
        winch.check_period(dt)
        wset = winch.settings()
    else:
        winch, wset = None, NO_WINCH.copy()
    items = _items(disturbances)
    still = still_load_warning(items, mdl.params.load_drag_coefficient)
    if still is not None:
        warnings.warn(still, check.InputWarning, stacklevel=3)
    ctrl.set_control_period(dt)
    ctrl.reset()
    return Flight(model=mdl, controller=ctrl, form=compiled_form(ctrl), reference=reference,
                  dt=dt, n_steps=n_steps, substeps=substeps, every=every, lim=lim,
                  cable=cable, cable_code=cable_code, restitution=restitution,
                  y0=np.ascontiguousarray(y0, dtype=float), p=p, winch=winch, wset=wset,
                  disturbances=items, model_code=model_code(mdl),
                  hyb=hybrid_arrays())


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
        available (then fly it window after window: :func:`prepare_flight`).

    See Also
    --------
    prepare_flight : the same run, to fly window after window in flat memory.
    """
    flight = _prepare(model, controller, reference, duration, x0=x0, dt=dt, substeps=substeps,
                      singularity_margin_deg=singularity_margin_deg,
                      record_every=record_every, disturbances=disturbances, cable=cable,
                      restitution=restitution, winch=winch)
    return flight.run()


_SIMULATE = inspect.signature(simulate)  # (made once: a study binds at every run)


def prepare_flight(*args: Any, **kwargs: Any) -> Flight:
    """A run's inputs checked, ready to fly whole or window after window.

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
    bound = _SIMULATE.bind(*args, **kwargs)
    bound.apply_defaults()
    named = dict(bound.arguments)
    return _prepare(named.pop("model"), named.pop("controller"), named.pop("reference"),
                    named.pop("duration"), **named)
