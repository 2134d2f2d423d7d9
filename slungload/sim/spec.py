"""A flight described: :class:`FlightSpec`, and :func:`flight_spec`, which checks and builds one.

A :class:`FlightSpec` is everything that fixes one flight, checked once, in SI units: the
plant (its model and parameters), the controller (which carries its own model of the
plant), the reference, the disturbances, the cable and the winch, the initial state, the
timing and what is recorded. It is frozen: flying it changes none of its fields, and the
same spec flown twice gives the same flight, float for float (the controller is reset
at the start of each). :func:`slungload.sim.engine.fly` flies one or many; the builders of
the package (:func:`slungload.simulate`, :func:`slungload.scenario_spec`, the studies)
make specs and hand them to it.

Bad input is refused here, when the spec is built, with a ``ValueError`` naming the
argument and what is allowed, so that a spec that exists can be flown.
"""

from __future__ import annotations

import copy
import math
import sys
import types
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from slungload import validation as check
from slungload.control.base import Controller
from slungload.control.registry import as_controller, make_controller
from slungload.environment.base import Disturbance
from slungload.environment.wind import still_load_warning
from slungload.models.base import Model
from slungload.models.newton_euler import NewtonEulerModel
from slungload.models.registry import model_class, model_code
from slungload.models.state import N_STATE, PSI, R
from slungload.models.winch import WinchModel
from slungload.models.winch_servo import MIN_LENGTH, Winch
from slungload.params import Params
from slungload.sim.dispatch import require_current
from slungload.sim.hybrid import CABLE_MODELS
from slungload.sim.limits import MAX_RK4_STEPS, MAX_SUBSTEPS, SINGULARITY_MARGIN_DEG
from slungload.trajectories import Hover, Trajectory
from slungload.validation import as_vector

__all__ = ["FlightSpec", "flight_spec", "initial_state"]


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


@dataclass(frozen=True, eq=False)
class FlightSpec:
    """One flight, checked and frozen (made by :func:`flight_spec`; SI units).

    Made otherwise (``dataclasses.replace(spec, ...)``, the constructor), a spec checks
    its invariants itself (types, shapes, ranges) and refuses one that breaks them with
    a ``ValueError``; its ``x0`` is kept as a read-only copy and its ``info`` as a
    read-only copy of its own. Specs compare by identity.

    Parameters
    ----------
    model : Model
        The plant: a registered model and its parameters (the 9-DOF counterpart when a
        winch is fitted).
    controller : Controller
        The controller, with its own model of the plant; reset at the start of every flight
        of this spec.
    reference : Trajectory
        The desired path.
    duration : float
        Simulated time (s) as given; the flight covers ``n_steps`` control periods, the
        duration rounded to whole periods.
    x0 : ndarray
        The initial state, in the model's layout (read-only).
    dt : float
        Control period (s).
    substeps : int
        RK4 steps per control period.
    singularity_margin_deg : float
        Margin from the pitch's singularity at which the run stops (deg).
    record_every : int
        Keep every ``record_every``-th control instant (and the last).
    disturbances : tuple of Disturbance
        What pushes from outside; empty for a calm run.
    cable : str
        The cable model, ``"hybrid"`` or ``"taut"``.
    restitution : float
        Restitution of a slack cable's jerk, in [0, 1].
    winch : Winch or None
        The winch of a 9-DOF run.
    info : mapping
        What the result's ``info`` starts with (a scenario's name, its shaper and gains).
    """

    model: Model
    controller: Controller
    reference: Trajectory
    duration: float
    x0: np.ndarray
    dt: float
    substeps: int = 1
    singularity_margin_deg: float = SINGULARITY_MARGIN_DEG
    record_every: int = 1
    disturbances: tuple[Disturbance, ...] = ()
    cable: str = "hybrid"
    restitution: float = 0.0
    winch: Winch | None = None
    info: Mapping = field(default_factory=lambda: types.MappingProxyType({}))

    def __post_init__(self) -> None:
        _invariants(self)
        # (the frozen dataclass's own fields, normalised once: the standard idiom)
        if self.x0.flags.writeable or self.x0.dtype != np.float64:
            object.__setattr__(self, "x0", _frozen(self.x0))
        object.__setattr__(self, "info", types.MappingProxyType(copy.deepcopy(dict(self.info))))

    @property
    def n_steps(self) -> int:
        """Control periods of the flight; instants ``0 .. n_steps``."""
        return int(round(self.duration / self.dt))

    @property
    def every(self) -> int:
        """The recording stride, at most ``n_steps + 1``."""
        return min(self.record_every, self.n_steps + 1)

    @property
    def lim(self) -> float:
        """``|sin(angle)|`` at which an angle is within the singularity margin of 90 deg."""
        return math.cos(math.radians(self.singularity_margin_deg))

    @property
    def cable_code(self) -> int:
        """The cable model's code in the compiled loop."""
        return CABLE_MODELS[self.cable]

    @property
    def model_code(self) -> int:
        """The model's code in the compiled dispatch (its registry position)."""
        return model_code(self.model)


def _invariants(spec: FlightSpec) -> None:
    """Refuse a spec whose fields break what :func:`flight_spec` guarantees."""
    def bad(name: str, what: str) -> ValueError:
        return ValueError(f"FlightSpec.{name}: {what}")

    for name, kind in (("model", Model), ("controller", Controller),
                       ("reference", Trajectory)):
        if not isinstance(getattr(spec, name), kind):
            raise bad(name, f"expected a {kind.__name__}, got "
                            f"{type(getattr(spec, name)).__name__}")
    for name in ("duration", "dt"):
        value = getattr(spec, name)
        if not (check.is_number(value) and math.isfinite(value) and value > 0.0):
            raise bad(name, f"{check.show(value)}; must be a finite number > 0 (s)")
    if spec.n_steps < 1:
        raise bad("duration", f"{spec.duration!r} s covers no control period of "
                              f"dt = {spec.dt!r} s")
    for name, top in (("substeps", MAX_SUBSTEPS), ("record_every", None)):
        value = getattr(spec, name)
        if (not isinstance(value, int | np.integer) or isinstance(value, bool) or value < 1
                or (top is not None and value > top)):
            raise bad(name, f"{check.show(value)}; must be an integer >= 1"
                            + (f" and <= {top}" if top is not None else ""))
    if not 0.0 < spec.singularity_margin_deg < 90.0:
        raise bad("singularity_margin_deg", f"{check.show(spec.singularity_margin_deg)}; "
                                            "must be in (0, 90) deg")
    if spec.cable not in CABLE_MODELS:
        raise bad("cable", f"{check.show(spec.cable)}; allowed are "
                           + ", ".join(map(repr, CABLE_MODELS)))
    if not 0.0 <= spec.restitution <= 1.0:
        raise bad("restitution", f"{check.show(spec.restitution)}; must be in [0, 1]")
    n = spec.model.layout.size
    if np.shape(spec.x0) != (n,):
        raise bad("x0", f"shape {np.shape(spec.x0)}; the model {spec.model.name!r} has {n} "
                        "states")
    if not isinstance(spec.disturbances, tuple) or not all(
            isinstance(x, Disturbance) for x in spec.disturbances):
        raise bad("disturbances", "must be a tuple of Disturbance")
    if isinstance(spec.model, WinchModel) != isinstance(spec.winch, Winch):
        raise bad("winch", "a Winch with a 9-DOF model (the cable length free), None "
                           "with any other")


def _items(disturbances: object) -> tuple[Disturbance, ...]:
    """The disturbances as a tuple (empty for None), checked."""
    if disturbances is None:
        return ()
    items = [disturbances] if isinstance(disturbances, Disturbance) else disturbances
    if not isinstance(items, list | tuple) or not all(
            isinstance(x, Disturbance) for x in items):
        raise ValueError(f"disturbances = {check.show(disturbances)}: expected a Disturbance "
                         "or a list of them (slungload.environment)")
    return tuple(items)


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


def _callers_level() -> int:
    """The ``stacklevel`` of a warning given here that names the first caller outside the
    package (the user's line, however many builders of the package called in between)."""
    frame, level = sys._getframe(1), 1
    while frame is not None and frame.f_globals.get("__name__", "").startswith("slungload"):
        frame, level = frame.f_back, level + 1
    return level


def _frozen(a: np.ndarray) -> np.ndarray:
    """A read-only contiguous float copy."""
    out = np.array(a, dtype=float, order="C")
    out.setflags(write=False)
    return out


def flight_spec(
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
    info: Mapping | None = None,
) -> FlightSpec:
    """A flight's inputs checked, as a :class:`FlightSpec` to fly (:func:`~slungload.fly`).

    Parameters
    ----------
    model, controller, reference, duration, x0, dt, substeps, singularity_margin_deg, \
record_every, disturbances, cable, restitution, winch
        As :func:`slungload.simulate` takes them (``duration`` and ``dt`` in s,
        ``singularity_margin_deg`` in deg); ``simulate(...)`` is ``fly(flight_spec(...))``.
    info : mapping, optional
        What the result's ``info`` starts with.

    Returns
    -------
    FlightSpec
        The flight, not flown.

    Raises
    ------
    ValueError
        On bad input, naming the argument and what is allowed.

    Examples
    --------
    >>> import slungload as sl
    >>> spec = sl.flight_spec(controller="mba", duration=2.0)
    >>> spec.n_steps, spec.dt
    (2000, 0.001)
    """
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
    restitution = check.in_range("restitution", restitution, 0.0, 1.0)
    if (cable == "hybrid" and mdl.layout.size != N_STATE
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
    winch_run = isinstance(mdl, WinchModel)
    if x0 is not None:  # a 9-DOF model may start from the taut cable's 16 states
        x0 = as_vector("x0", x0, N_STATE if winch_run and np.size(x0) == N_STATE else n_state)
    if reference is None:
        pos0 = (0.0, 0.0, 2.0) if x0 is None else x0[:3]
        reference = Hover(position=pos0, duration=duration)
    if not isinstance(reference, Trajectory):
        raise ValueError(f"reference: expected a Trajectory, got {type(reference).__name__}")
    start = reference.evaluate(np.zeros(1))  # (a reference that cannot be sampled: here)
    y0 = initial_state(mdl.params, start.pos[0], start.yaw[0]) if x0 is None else x0
    if winch_run and y0.size == N_STATE:
        # a taut-cable start for the 9-DOF model: r and its rate after q and q_dot
        r0 = mdl.params.cable_length if winch is None else winch.initial_length(
            mdl.params.cable_length)
        y0 = np.concatenate([y0[:8], [r0], y0[8:], [0.0]])
    if winch_run:
        if not y0[R] >= MIN_LENGTH:
            raise ValueError(f"the initial cable length r = {float(y0[R])!r} m (x0[{R}], the "
                             "winch's first length, or the plant's cable_length): must be "
                             f">= {MIN_LENGTH} m for a winch")
        if winch is None:  # a 9-DOF model on its own holds its initial length
            winch = Winch(reference=[[0.0, float(y0[R])]])
        winch.check_period(dt)
    else:
        winch = None
    items = _items(disturbances)
    still = still_load_warning(items, mdl.params.load_drag_coefficient)
    if still is not None:
        warnings.warn(still, check.InputWarning, stacklevel=_callers_level())
    ctrl.set_control_period(dt)  # (a controller that cannot fly at this period: here)
    return FlightSpec(model=mdl, controller=ctrl, reference=reference,
                      duration=duration,
                      x0=_frozen(y0), dt=dt, substeps=substeps,
                      singularity_margin_deg=margin, record_every=every,
                      disturbances=items, cable=cable, restitution=restitution, winch=winch,
                      info=dict(info or {}))
