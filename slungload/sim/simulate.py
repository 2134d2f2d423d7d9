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
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from slungload import validation as check
from slungload.control.base import Controller, ReferenceSample
from slungload.control.registry import as_controller, compiled_form, make_controller
from slungload.environment.base import N_D, Disturbance, zero_rows
from slungload.events import EVENT_NONE, event_from_code
from slungload.models.base import Model
from slungload.models.newton_euler import NewtonEulerModel
from slungload.models.registry import model_class, model_code
from slungload.models.state import N_STATE, PSI, R
from slungload.models.winch import WinchModel
from slungload.models.winch_servo import MIN_LENGTH, NO_WINCH, Winch
from slungload.params import Params
from slungload.results import SimResult
from slungload.sim.dispatch import require_current
from slungload.sim.hybrid import (
    CABLE_MODELS,
    H_PHASES,
    H_SLACK_TIME,
    H_SWITCHES,
    MODE_SLACK,
    SWITCH_LOG,
    hybrid_arrays,
)
from slungload.sim.limits import (
    MAX_POSITION,
    MAX_RK4_STEPS,
    MAX_SUBSTEPS,
    SINGULARITY_MARGIN_DEG,
    check_memory,
)
from slungload.sim.loop import fill_chart_loads, loop_arrays, run_compiled, run_python
from slungload.trajectories import Hover, Trajectory
from slungload.validation import as_vector

__all__ = ["simulate", "initial_state"]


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


def _rows(items: list[Disturbance], t: np.ndarray) -> np.ndarray:
    """The external-input rows of the run: the disturbances' sum, or, for a calm run, one
    row of zeros held (slungload.environment)."""
    rows = zero_rows(t.size) if items else zero_rows(1)
    for x in items:
        add = np.asarray(x.sample(t), dtype=float)
        if add.shape != rows.shape or not np.all(np.isfinite(add)):
            raise ValueError(f"disturbance {x.name!r}: sample() must give finite rows of shape "
                             f"{rows.shape}, got {add.shape}")
        rows += add
    return rows


def _bytes_needed(n_steps: int, n_out: int, n_state: int) -> float:
    """Bytes the run allocates: the time grid and packed reference at every control
    instant, and the recorded samples (state, two commands, tension, index, the load's
    position and velocity, cable mode) and the hybrid cable's switch log."""
    return 8.0 * ((n_steps + 1) * 13 + n_out * (n_state + 16.125) + 1.125 * SWITCH_LOG)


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
    n_out = n_steps // every + 2
    rows_bytes = 0.0 if disturbances is None else 16.0 * (n_steps + 1) * N_D  # rows, sample
    check_memory(f"duration = {duration:g} s",
                 _bytes_needed(n_steps, n_out, n_state) + rows_bytes,
                 "shorten the duration, lengthen dt or keep fewer samples (record_every)")
    winch_run = isinstance(mdl, WinchModel)
    if x0 is not None:  # a 9-DOF model may start from the taut cable's 16 states
        x0 = as_vector("x0", x0, N_STATE if winch_run and np.size(x0) == N_STATE else n_state)
    if reference is None:
        pos0 = (0.0, 0.0, 2.0) if x0 is None else x0[:3]
        reference = Hover(position=pos0, duration=duration)
    if not isinstance(reference, Trajectory):
        raise ValueError(f"reference: expected a Trajectory, got {type(reference).__name__}")
    t = np.arange(n_steps + 1) * dt
    ref = reference.evaluate(t)
    ref_packed = np.ascontiguousarray(ref.packed())
    far = np.flatnonzero(~(np.abs(ref.pos) <= MAX_POSITION).all(axis=1))
    if far.size:
        raise ValueError(f"reference: the position {check.show(ref.pos[far[0]])} m at t = "
                         f"{t[far[0]]:g} s is beyond {MAX_POSITION:g} m from the origin on an "
                         "axis (the model is a flat, local world)")
    y0 = initial_state(mdl.params, ref.pos[0], ref.yaw[0]) if x0 is None else x0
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
        wref, wset = np.ascontiguousarray(winch.sample(t)), winch.settings()
    else:
        wref, wset = np.zeros((1, 3)), NO_WINCH.copy()
    mcode = model_code(mdl)
    items = _items(disturbances)
    d = _rows(items, t)
    out_k = np.empty(n_out, dtype=np.int64)
    out_y = np.empty((n_out, n_state))
    out_Uc = np.empty((n_out, 4))
    out_Ua = np.empty((n_out, 4))
    out_T = np.empty(n_out)
    out_L = np.empty((n_out, 6))
    out_mode = np.empty(n_out, dtype=np.int8)
    outs = (out_k, out_y, out_Uc, out_Ua, out_T, out_L, out_mode)
    hyb = hybrid_arrays()

    ctrl.set_control_period(dt)
    ctrl.reset()
    form = compiled_form(ctrl)
    if form is not None:
        code, comp = form
        n_rec, ev, k_end = run_compiled(
            mcode, y0, p, dt, n_steps, substeps, code, comp.gains, comp.state,
            comp.model_params, ref_packed, d, lim, lim, cable_code, restitution, wref, wset,
            hyb, every, outs, loop_arrays(n_state),
        )
    else:
        def command(k: int, tk: float, y: np.ndarray) -> np.ndarray:
            out = ctrl.update(tk, y, ReferenceSample(tk, ref_packed[k]))
            real = (out.dtype.kind in "iuf" if isinstance(out, np.ndarray)
                    else check.is_sequence(out) and all(check.is_number(u) for u in out))
            Uc = np.asarray(out, dtype=float) if real else None
            if Uc is None or Uc.shape != (4,):
                raise ValueError(
                    f"controller {ctrl.name!r}: update() at t = {tk:g} s returned "
                    f"{check.show(out)}; it must return 4 real numbers [U1..U4] (N, N m)"
                )
            return Uc

        n_rec, ev, k_end = run_python(command, mcode, y0, p, dt, n_steps, substeps, d, lim,
                                      cable_code, restitution, wref, wset, hyb, every, outs)
    fill_chart_loads(out_y[:n_rec], out_mode[:n_rec], mdl.params.cable_length, winch_run,
                     out_L[:n_rec])
    event = None
    if ev != EVENT_NONE:
        event = event_from_code(int(ev), float(k_end * dt))
    idx = out_k[:n_rec]
    head, switch_t, switch_taut = hyb
    n_switch = min(int(head[H_SWITCHES]), SWITCH_LOG)
    return SimResult(
        t=t[idx] if every > 1 else t[:n_rec],
        state=out_y[:n_rec],
        U_cmd=out_Uc[:n_rec],
        U=out_Ua[:n_rec],
        tension=out_T[:n_rec],
        reference=ref_packed[idx] if every > 1 else ref_packed[:n_rec],
        params=mdl.params,
        model=mdl.name,
        controller=ctrl.name,
        dt=dt,
        rest_time=float(reference.rest_time),
        disturbed_until=max((float(x.transient_until) for x in items), default=0.0),
        event=event,
        layout=mdl.layout,
        load=out_L[:n_rec],
        taut=out_mode[:n_rec] != MODE_SLACK,
        cable=cable,
        switch_t=switch_t[:n_switch].copy(),
        switch_taut=switch_taut[:n_switch].astype(bool),
        slack_time=float(head[H_SLACK_TIME]),
        slack_phases=int(head[H_PHASES]),
        switches=int(head[H_SWITCHES]),
    )
