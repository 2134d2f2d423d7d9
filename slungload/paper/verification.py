"""Model verification of the paper's section 2.2.4: Lagrange inverse, Newton-Euler forward.

The two models of the system were written independently
(:mod:`slungload.models.lagrange` derived symbolically from the Lagrangian,
:mod:`slungload.models.newton_euler` by hand in vector form). The paper checks them
against each other like this: take a desired path, solve the Lagrange model's inverse
dynamics for the rotor inputs that fly it, apply those inputs open loop to the
Newton-Euler model, and compare the path it flies with the desired one (figures 3 and 4).

Cases (:data:`CASES`):

``"hover"``
    Hover at z = 2 m, everything else zero (paper figure 3).
``"takeoff"``
    The vertical take-off of eq. 18, ``z = -0.002 t^3 + 0.03 t^2 + 2`` over 10 s, then at
    rest (paper figure 4).
``"replay"``
    Beyond the paper: the model-based controller flies the circle on the *Lagrange* model;
    the command it delivered is replayed open loop on the Newton-Euler model from the same
    initial state, and the two histories of all eight coordinates are compared. The paper's
    vertical paths leave attitude and swing at zero; this case exercises those terms.
``"winch"``
    Beyond the paper: the 9-DOF models (the cable length free). The model-based
    controller flies the circle on the Lagrange winch model while the winch pays out
    half a metre and hauls it back; the command and the winch's pull (held over each
    period) are replayed open loop on the Newton-Euler winch model, and all nine
    coordinates compared (r with the positions).
``"hybrid"``
    Beyond the paper: the hybrid taut/slack cable. The PID controller with the paper's
    Table 1 gains flies the linear path on the Lagrange model; its cable goes slack and
    jerks taut again. The command is replayed on the Newton-Euler model with the hybrid
    cable, and the coordinates, the load's position and the slack phases compared.

The ``slungload verify`` subcommand (:mod:`slungload.cli.verify`) runs the cases, prints
one line per case and, with ``--out``, writes figures 3 and 4 and ``verify.json``.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from slungload import validation as check
from slungload.control.model_based import ModelBasedController
from slungload.control.open_loop import OpenLoopSchedule
from slungload.control.pid import PIDController
from slungload.models.lagrange import LagrangeModel, lagrange_inverse_dynamics
from slungload.models.newton_euler import NewtonEulerModel
from slungload.models.state import PSI
from slungload.models.winch import LagrangeWinchModel, NewtonEulerWinchModel
from slungload.models.winch_servo import Winch
from slungload.params import Params, require_params
from slungload.results import SimResult, check_folder, write_atomic, write_files
from slungload.sim import simulate
from slungload.trajectories import Circle, Hover, Linear, TakeOff, Trajectory

__all__ = [
    "CASES",
    "DEFAULT_TOLERANCE",
    "RESIDUAL_TOLERANCE",
    "MAX_DURATION",
    "VerifyResult",
    "desired_path",
    "inverse_dynamics_schedule",
    "verify_case",
    "run_verification",
    "write_outputs",
    "check_case",
    "check_number",
    "check_out_dir",
    "FIG3_NAME",
    "FIG4_NAME",
    "JSON_NAME",
]

#: The verification cases, in the order they run by default.
CASES: tuple[str, ...] = ("hover", "takeoff", "replay", "winch", "hybrid")

#: Default largest allowed discrepancy: 1e-6 m for positions, 1e-6 rad for angles.
DEFAULT_TOLERANCE = 1e-6

#: Largest allowed inverse-dynamics residual (N for x, y, z; N m for the angles): the
#: desired path must be feasible for the underactuated system.
RESIDUAL_TOLERANCE = 1e-9

#: Longest duration (s) accepted, which bounds the memory of a run (16 floats per ms).
MAX_DURATION = 600.0

#: Altitude of the paper's hover and the start of its take-off (m).
HOVER_ALTITUDE = 2.0

#: Length of eq. 18's climb (s); the path is at rest after it.
TAKEOFF_TIME = 10.0

#: File names written by ``--out``.
FIG3_NAME = "fig03_hover_position.png"
FIG4_NAME = "fig04_takeoff_error.png"
JSON_NAME = "verify.json"

_POS = slice(0, 3)
_ANG = slice(3, 8)
_R = 8  # a winch model's cable length, compared with the positions


# ---------------------------------------------------------------------------- result
@dataclass(frozen=True, eq=False)
class VerifyResult:
    """Outcome of one verification case.

    Parameters
    ----------
    name : str
        The case, one of :data:`CASES`.
    t : ndarray, shape (N,)
        Control instants (s).
    desired : ndarray, shape (N, 8) or (N, 9)
        What the Newton-Euler model is compared with: the desired path ``q_d(t)`` for the
        paper's cases, the Lagrange model's closed-loop flight for the others
        (m for x, y, z and r; rad for the angles; 9 columns for ``"winch"``).
    ne : ndarray, shape (N, 8) or (N, 9)
        The Newton-Euler model's coordinates under the open-loop command (m, rad).
    U : ndarray, shape (N, 4)
        The command applied, one row per control period (N, N m).
    max_position_discrepancy_m : float
        Largest ``|p_NE - p_desired|`` (Euclidean norm of the position difference) over the
        run (m); with a winch, or the load's position in ``"hybrid"``, the largest of
        that and their differences.
    max_angle_discrepancy_rad : float
        Largest absolute difference of any of the five angles (attitude and cable) (rad).
    max_inverse_residual : float or None
        Largest inverse-dynamics residual over the run, the generalized force no input can
        produce (N and N m mixed); None for ``"replay"``, which uses no inverse dynamics.
    tolerance : float
        Allowed position discrepancy (m).
    angle_tolerance : float
        Allowed angle discrepancy (rad).
    passed : bool
        True when both discrepancies are within their tolerances, the residual is below
        :data:`RESIDUAL_TOLERANCE` and every run reached its end with no event.
    reference_label : str
        What ``desired`` is, for legends and reports.
    duration : float
        Simulated time (s).
    dt : float
        Control period (s).
    events : tuple of str
        Events that ended a run early (empty when none did).
    """

    name: str
    t: np.ndarray
    desired: np.ndarray
    ne: np.ndarray
    U: np.ndarray
    max_position_discrepancy_m: float
    max_angle_discrepancy_rad: float
    max_inverse_residual: float | None
    tolerance: float
    angle_tolerance: float
    passed: bool
    reference_label: str = "desired path"
    duration: float = 0.0
    dt: float = 1e-3
    events: tuple[str, ...] = field(default_factory=tuple)

    @property
    def position_discrepancy(self) -> np.ndarray:
        """``p_NE - p_desired`` at every instant, shape (N, 3) (m)."""
        return self.ne[:, _POS] - self.desired[:, _POS]

    @property
    def angle_discrepancy(self) -> np.ndarray:
        """Angle differences NE minus desired, shape (N, 5) (rad)."""
        return self.ne[:, _ANG] - self.desired[:, _ANG]

    def summary_line(self) -> str:
        """One line: the largest discrepancies, their tolerances and PASS or FAIL.

        Returns
        -------
        str
            The case name, the position (m) and angle (rad) discrepancies with their
            tolerances, the inverse-dynamics residual (``n/a`` for ``"replay"``), PASS or
            FAIL, and any events in brackets.
        """
        res = ("n/a" if self.max_inverse_residual is None
               else f"{self.max_inverse_residual:.2e}")
        line = (
            f"{self.name:<8s} position {self.max_position_discrepancy_m:.3e} m "
            f"(tol {self.tolerance:.1e})  angles {self.max_angle_discrepancy_rad:.3e} rad "
            f"(tol {self.angle_tolerance:.1e})  residual {res}  "
            f"{'PASS' if self.passed else 'FAIL'}"
        )
        if self.events:
            line += f"  [{'; '.join(self.events)}]"
        return line

    def to_dict(self) -> dict[str, Any]:
        """The scalar results as a JSON-ready dict (NaN and inf become None).

        Returns
        -------
        dict
            ``name``, ``passed``, ``max_position_discrepancy_m``,
            ``max_angle_discrepancy_rad``, ``final_position_discrepancy_m``,
            ``max_inverse_residual``, ``tolerance_m``, ``angle_tolerance_rad``,
            ``residual_tolerance``, ``reference``, ``duration_s``, ``dt_s``,
            ``n_samples`` and ``events``.
        """
        err = np.linalg.norm(self.position_discrepancy, axis=1)
        return {
            "name": self.name,
            "passed": bool(self.passed),
            "max_position_discrepancy_m": _json_float(self.max_position_discrepancy_m),
            "max_angle_discrepancy_rad": _json_float(self.max_angle_discrepancy_rad),
            "final_position_discrepancy_m": _json_float(err[-1]) if err.size else None,
            "max_inverse_residual": (None if self.max_inverse_residual is None
                                     else _json_float(self.max_inverse_residual)),
            "tolerance_m": self.tolerance,
            "angle_tolerance_rad": self.angle_tolerance,
            "residual_tolerance": RESIDUAL_TOLERANCE,
            "reference": self.reference_label,
            "duration_s": self.duration,
            "dt_s": self.dt,
            "n_samples": int(self.t.size),
            "events": list(self.events),
        }


def _json_float(x: float) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


# ---------------------------------------------------------------------------- checks
def check_number(name: str, value: object, *, allow_zero: bool, unit: str,
                  upper: float | None = None) -> float:
    """A finite number > 0 (or >= 0), at most ``upper``; ValueError naming it otherwise.

    Parameters
    ----------
    name : str
        The argument's name, for the message (e.g. ``"--duration"``).
    value : object
        The value to check.
    allow_zero : bool
        Whether 0 is allowed (``>= 0``) or not (``> 0``).
    unit : str
        Its unit, for the message (e.g. ``"s"``).
    upper : float, optional
        Largest allowed value (inclusive), in ``unit``; default no bound.

    Returns
    -------
    float
        ``float(value)``.
    """
    if upper is not None:
        return check.in_range(name, value, 0.0, upper, unit, low_open=not allow_zero)
    if allow_zero:
        return check.nonnegative(name, value, unit)
    return check.positive(name, value, unit)


def check_case(name: object) -> str:
    """The normalised name of a verification case; ValueError if it is not one.

    Parameters
    ----------
    name : object
        A case name of :data:`CASES`, in any letter case, surrounding spaces allowed.

    Returns
    -------
    str
        The name stripped and lower-cased.
    """
    return check.lookup("case", name, CASES)


def _check_params(name: str, params: object, default: Params | None = None) -> Params:
    if params is None:
        return default if default is not None else Params.sadr2014()
    return require_params(params, name)


# ---------------------------------------------------------------------------- the path
def desired_path(trajectory: Trajectory, t: np.ndarray) -> tuple[np.ndarray, np.ndarray,
                                                                  np.ndarray]:
    """The desired generalized path ``q_d(t)`` with its rates and accelerations.

    The position and the yaw come from the trajectory; roll, pitch and both cable angles
    are zero (level flight with the load hanging straight down).

    Parameters
    ----------
    trajectory : Trajectory
        Desired quadrotor path.
    t : ndarray, shape (N,)
        Times (s).

    Returns
    -------
    q, qd, qdd : ndarray, shape (N, 8)
        Coordinates (m, rad), rates (m/s, rad/s) and accelerations (m/s^2, rad/s^2).
    """
    ref = trajectory.evaluate(t)
    n = ref.t.shape[0]
    q = np.zeros((n, 8))
    qd = np.zeros((n, 8))
    qdd = np.zeros((n, 8))
    q[:, _POS], qd[:, _POS], qdd[:, _POS] = ref.pos, ref.vel, ref.acc
    q[:, PSI], qd[:, PSI], qdd[:, PSI] = ref.yaw, ref.yaw_rate, ref.yaw_acc
    return q, qd, qdd


def inverse_dynamics_schedule(model: LagrangeModel, trajectory: Trajectory, n_periods: int,
                              dt: float) -> tuple[np.ndarray, np.ndarray]:
    """The Lagrange model's command for each control period, at the periods' midpoints.

    Parameters
    ----------
    model : LagrangeModel
        The model whose inverse dynamics is solved.
    trajectory : Trajectory
        Desired quadrotor path (attitude and swing zero, see :func:`desired_path`).
    n_periods : int
        Number of rows (control periods 0 .. n_periods - 1).
    dt : float
        Control period (s); row k is evaluated at ``t_k + dt / 2 = (k + 1/2) dt``.

    Returns
    -------
    U : ndarray, shape (n_periods, 4)
        Thrust (N) and body torques (N m).
    residual : ndarray, shape (n_periods,)
        The inverse-dynamics residual of each row (N and N m mixed), ~0 for a feasible
        path.
    """
    t_mid = (np.arange(n_periods) + 0.5) * dt
    q, qd, qdd = desired_path(trajectory, t_mid)
    p = model.p
    U = np.empty((n_periods, 4))
    residual = np.empty(n_periods)
    for k in range(n_periods):
        U[k], residual[k] = lagrange_inverse_dynamics(q[k], qd[k], qdd[k], p)
    return U, residual


# ---------------------------------------------------------------------------- the cases
def _paper_trajectory(name: str, duration: float) -> Trajectory:
    if name == "hover":
        return Hover(position=(0.0, 0.0, HOVER_ALTITUDE), duration=duration)
    # Eq. 18 over its 10 s climb; beyond, the path is at rest at the top.
    return TakeOff(duration=TAKEOFF_TIME, z0=HOVER_ALTITUDE)


def _discrepancies(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    if a.shape[0] == 0:
        return math.nan, math.nan
    pos = float(np.max(np.linalg.norm(a[:, _POS] - b[:, _POS], axis=1)))
    if a.shape[1] > _R:  # the winch's cable length
        pos = max(pos, float(np.max(np.abs(a[:, _R] - b[:, _R]))))
    ang = float(np.max(np.abs(a[:, _ANG] - b[:, _ANG])))
    return pos, ang


def _events(*results: SimResult) -> tuple[str, ...]:
    return tuple(f"{r.model}: {r.event.message}" for r in results if r.event is not None)


def _within(value: float, tol: float) -> bool:
    return math.isfinite(value) and value <= tol


def verify_case(
    name: str,
    params: Params | None = None,
    duration: float = 10.0,
    dt: float = 1e-3,
    *,
    tolerance: float = DEFAULT_TOLERANCE,
    angle_tolerance: float | None = None,
    inverse_params: Params | None = None,
) -> VerifyResult:
    """Run one verification case: Lagrange inverse dynamics, Newton-Euler open loop.

    Paper cases (``"hover"``, ``"takeoff"``): the desired path ``q_d(t)`` (position from
    the trajectory, attitude and swing angles zero) and its rates and accelerations go
    through the Lagrange model's inverse dynamics once per control period; the resulting
    command schedule drives the Newton-Euler model open loop through
    :func:`slungload.simulate` with :class:`~slungload.OpenLoopSchedule`, from rest on the
    path; its coordinates are compared with ``q_d`` at the control instants.

    The simulator holds each command over its control period (zero-order hold). The
    inverse dynamics is therefore evaluated at the MIDPOINT ``t_k + dt/2`` of each period,
    not at ``t_k``: for eq. 18 (a cubic, so an acceleration linear in t, and a thrust
    affine in the acceleration) the midpoint value equals the period's mean, so the held
    command gives each period exactly the desired velocity change. What remains of the
    hold is the position term ``j dt^2 t / 12`` (jerk j = -0.012 m/s^3), about 1e-8 m after
    10 s at dt = 1 ms, well below the tolerance, so the comparison measures the agreement
    of the two models rather than the hold. (Sampling at ``t_k`` instead would leave a
    velocity bias ``j dt / 2`` and about 3e-4 m of position error after 10 s.) The
    midpoint is exact only if the period boundaries include the end of the climb
    (10 s a multiple of dt).

    The inverse-dynamics residual is checked as well: the path must be feasible for the
    underactuated system (residual below :data:`RESIDUAL_TOLERANCE`).

    Replay case (``"replay"``): :class:`~slungload.ModelBasedController` flies
    :class:`~slungload.trajectories.Circle` for ``duration`` on the Lagrange model; the
    command it delivered (``result.U``, after the rotor limits) is replayed open loop on
    the Newton-Euler model from the same initial state, and the two histories of all eight
    coordinates are compared (no inverse dynamics, so no residual).

    The ``"winch"`` and ``"hybrid"`` cases are replays too, of the 9-DOF models under a
    winch and of the hybrid cable through its slack phases (see the module).

    Parameters
    ----------
    name : str
        One of :data:`CASES`.
    params : Params, optional
        Parameters of the Newton-Euler model (and of the Lagrange side unless
        ``inverse_params`` is given); default :meth:`Params.sadr2014`.
    duration : float
        Simulated time (s), in (0, :data:`MAX_DURATION`]. The take-off path is eq. 18's
        10 s climb whatever the duration (at rest after it).
    dt : float
        Control period (s), > 0.
    tolerance : float
        Allowed position discrepancy (m), >= 0.
    angle_tolerance : float, optional
        Allowed angle discrepancy (rad), >= 0; default the same number as ``tolerance``.
    inverse_params : Params, optional
        Parameters of the Lagrange side (inverse dynamics, or the model flown in
        ``"replay"``); default ``params``. A deliberately different set shows that the
        check can fail.

    Returns
    -------
    VerifyResult

    Raises
    ------
    ValueError
        For an unknown case or an argument out of range (the message names it).
    """
    case = check_case(name)
    p_ne = _check_params("params", params)
    p_lag = _check_params("inverse_params", inverse_params, default=p_ne)
    duration = check_number("duration", duration, allow_zero=False, unit="s",
                             upper=MAX_DURATION)
    dt = check_number("dt", dt, allow_zero=False, unit="s", upper=duration)
    tol = check_number("tolerance", tolerance, allow_zero=True, unit="m")
    atol = tol if angle_tolerance is None else check_number(
        "angle_tolerance", angle_tolerance, allow_zero=True, unit="rad")
    if case in _REPLAYS:
        return _REPLAYS[case](p_ne, p_lag, duration, dt, tol, atol)

    ne = NewtonEulerModel(p_ne)
    lag = LagrangeModel(p_lag)
    traj = _paper_trajectory(case, duration)
    n_steps = int(round(duration / dt))
    U, residual = inverse_dynamics_schedule(lag, traj, n_steps + 1, dt)
    q0, qd0, _ = desired_path(traj, np.zeros(1))
    x0 = np.concatenate([q0[0], qd0[0]])
    res = simulate(ne, OpenLoopSchedule(U), traj, duration, x0=x0, dt=dt)
    q_des = desired_path(traj, res.t)[0]
    pos, ang = _discrepancies(res.q, q_des)
    # The last row only serves the simulator's final tension check (not integrated).
    max_res = float(np.max(residual[:n_steps]))
    events = _events(res)
    passed = (_within(pos, tol) and _within(ang, atol) and _within(max_res, RESIDUAL_TOLERANCE)
              and not events)
    return VerifyResult(
        name=case, t=res.t, desired=q_des, ne=res.q.copy(), U=res.U.copy(),
        max_position_discrepancy_m=pos, max_angle_discrepancy_rad=ang,
        max_inverse_residual=max_res, tolerance=tol, angle_tolerance=atol, passed=passed,
        reference_label="desired path", duration=duration, dt=dt, events=events,
    )


def _verify_replay(p_ne: Params, p_lag: Params, duration: float, dt: float, tol: float,
                   atol: float) -> VerifyResult:
    traj = Circle()
    flown = simulate(LagrangeModel(p_lag), ModelBasedController(p_lag), traj, duration,
                     dt=dt)
    replay = simulate(NewtonEulerModel(p_ne), OpenLoopSchedule(flown.U), traj, duration,
                      x0=flown.state[0], dt=dt)
    return _compare("replay", flown, replay, flown.q, replay.q, tol, atol, duration, dt,
                    "Lagrange model under the model-based controller")


def _verify_winch(p_ne: Params, p_lag: Params, duration: float, dt: float, tol: float,
                  atol: float) -> VerifyResult:
    traj = Circle()
    r0 = p_lag.cable_length
    winch = Winch(reference=[[0.1 * duration, r0], [0.45 * duration, r0 + 0.5],
                             [0.8 * duration, r0]])
    flown = simulate(LagrangeWinchModel(p_lag), ModelBasedController(p_lag), traj, duration,
                     dt=dt, winch=winch)
    pull = Winch(force=np.column_stack([flown.t, flown.tension]), initial_length=r0,
                 max_force=max(float(flown.tension.max()), 1.0))
    replay = simulate(NewtonEulerWinchModel(p_ne), OpenLoopSchedule(flown.U), traj, duration,
                      x0=flown.state[0], dt=dt, winch=pull)
    return _compare("winch", flown, replay, flown.q, replay.q, tol, atol, duration, dt,
                    "Lagrange winch model under the model-based controller and the winch")


def _verify_hybrid(p_ne: Params, p_lag: Params, duration: float, dt: float, tol: float,
                   atol: float) -> VerifyResult:
    traj = Linear()
    x0 = np.zeros(16)  # the paper's start: at rest at (0, 0, 2) m, the load hanging
    x0[2] = HOVER_ALTITUDE
    flown = simulate(LagrangeModel(p_lag), PIDController(p_lag, "paper", dt=dt), traj,
                     duration, x0=x0, dt=dt)
    replay = simulate(NewtonEulerModel(p_ne), OpenLoopSchedule(flown.U), traj, duration,
                      x0=flown.state[0], dt=dt)
    # the load's position, valid slack or taut, joins the coordinates
    a = np.hstack([flown.q, flown.load_position])
    b = np.hstack([replay.q, replay.load_position])
    m = min(flown.t.size, replay.t.size)
    events = () if replay.slack_phases == flown.slack_phases else (
        f"slack phases differ: {flown.slack_phases} on the Lagrange model, "
        f"{replay.slack_phases} on the Newton-Euler model",)
    if flown.slack_phases == 0:  # then the case would check nothing of the hybrid cable
        events += ("the flight never went slack: the case needs a duration past the first "
                   "slack phase (0.73 s)",)
    res = _compare("hybrid", flown, replay, a[:, :8], b[:, :8], tol, atol, duration, dt,
                   "Lagrange model, hybrid cable, under the paper's PID gains", events)
    load = float(np.max(np.linalg.norm(a[:m, 8:] - b[:m, 8:], axis=1))) if m else math.nan
    pos = max(res.max_position_discrepancy_m, load)
    return replace(res, max_position_discrepancy_m=pos, passed=res.passed and _within(pos, tol))


def _compare(name: str, flown: SimResult, replay: SimResult, a: np.ndarray,
             b: np.ndarray, tol: float, atol: float, duration: float, dt: float, label: str,
             extra_events: tuple[str, ...] = ()) -> VerifyResult:
    n = flown.t.size
    m = min(n, replay.t.size)
    pos, ang = _discrepancies(b[:m], a[:m])
    events = _events(flown, replay) + tuple(extra_events)
    passed = _within(pos, tol) and _within(ang, atol) and not events and m == n
    return VerifyResult(
        name=name, t=flown.t[:m], desired=a[:m].copy(), ne=b[:m].copy(),
        U=flown.U[:m].copy(), max_position_discrepancy_m=pos, max_angle_discrepancy_rad=ang,
        max_inverse_residual=None, tolerance=tol, angle_tolerance=atol, passed=passed,
        reference_label=label, duration=duration, dt=dt, events=events,
    )


_REPLAYS = {"replay": _verify_replay, "winch": _verify_winch, "hybrid": _verify_hybrid}


def run_verification(
    cases: Iterable[str] = CASES,
    params: Params | None = None,
    duration: float = 10.0,
    tolerance: float = DEFAULT_TOLERANCE,
    *,
    angle_tolerance: float | None = None,
    dt: float = 1e-3,
    inverse_params: Params | None = None,
) -> list[VerifyResult]:
    """Run several verification cases (see :func:`verify_case`).

    Parameters
    ----------
    cases : iterable of str
        Case names from :data:`CASES`; duplicates run once, in the order given.
    params : Params, optional
        Newton-Euler (and by default Lagrange) parameters; default the paper's.
    duration : float
        Simulated time of each case (s), in (0, :data:`MAX_DURATION`].
    tolerance : float
        Allowed position discrepancy (m), >= 0.
    angle_tolerance : float, optional
        Allowed angle discrepancy (rad), >= 0; default the same number as ``tolerance``.
    dt : float
        Control period (s), > 0.
    inverse_params : Params, optional
        Parameters of the Lagrange side; default ``params``.

    Returns
    -------
    list of VerifyResult
        One per case, in order.
    """
    if isinstance(cases, str):
        cases = (cases,)
    names = list(dict.fromkeys(check_case(c) for c in cases))
    if not names:
        raise ValueError(f"cases: at least one is needed; allowed are {', '.join(CASES)}")
    return [verify_case(c, params, duration, dt, tolerance=tolerance,
                        angle_tolerance=angle_tolerance, inverse_params=inverse_params)
            for c in names]


# ---------------------------------------------------------------------------- outputs
def write_outputs(results: Sequence[VerifyResult], out_dir: str | os.PathLike) -> list[Path]:
    """Write figure 3 (if hover ran), figure 4 (if take-off ran) and ``verify.json``.

    All files or none are written (:func:`slungload.results.write_files`): a failure
    leaves no file, half-written or whole, of this call.

    Parameters
    ----------
    results : sequence of VerifyResult
        The cases run.
    out_dir : path
        Output folder, created if missing.

    Returns
    -------
    list of Path
        The files written.
    """
    from slungload.report import figures as plots

    by_name = {r.name: r for r in results}
    writers: dict[str, Callable[[Path], object]] = {}
    if "hover" in by_name:
        writers[FIG3_NAME] = lambda p: plots.plot_hover_position(by_name["hover"], p)
    if "takeoff" in by_name:
        writers[FIG4_NAME] = lambda p: plots.plot_takeoff_error(by_name["takeoff"], p)
    doc = {
        "paper": "Sadr, Moosavian and Zarafshan 2014, section 2.2.4 (model verification)",
        "passed": all(r.passed for r in results),
        "cases": [r.to_dict() for r in results],
    }
    writers[JSON_NAME] = lambda p: write_atomic(p, json.dumps(doc, indent=2) + "\n")
    return write_files(out_dir, writers)


def check_out_dir(out_dir: str | os.PathLike) -> Path:
    """An output folder as a Path; ValueError if it exists and is not a directory.

    Does not create it (:func:`write_outputs` does).

    Parameters
    ----------
    out_dir : str or os.PathLike
        The folder given with ``--out``.

    Returns
    -------
    Path
        ``Path(out_dir)``.
    """
    return check_folder(out_dir, (FIG3_NAME, FIG4_NAME, JSON_NAME))
