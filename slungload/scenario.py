"""Scenarios: a case study as a TOML file (parameters, start, trajectory, controller, timing).

The paper's case studies ship as built-in scenarios (``slungload/scenarios/*.toml``); a
user's own TOML file works the same way. Sections and keys:

``[scenario]``
    ``name`` (str), ``description`` (str), ``duration`` (s, optional: default the
    trajectory's own, extended by the shaper's length), ``control_rate`` (Hz, default
    1000), ``substeps`` (RK4 steps per control period, default 1), ``model``
    (``"newton_euler"`` or ``"lagrange"``).
``[params]``
    Overrides of :meth:`slungload.Params.sadr2014` (any field, SI units).
``[initial]``
    ``position`` (m, 3 numbers; default the trajectory's start), ``yaw`` (rad; beyond a
    full turn it is flown with an :class:`~slungload.validation.InputWarning`), ``alpha``,
    ``beta`` (rad, cable angles): at rest.
``[trajectory]``
    ``kind`` (see :data:`slungload.trajectories.TRAJECTORIES`) and that kind's arguments.
``[controller]``
    ``kind`` (``"mba"`` or ``"pid"``), ``gains`` (a preset name, ``"tuned"`` or
    ``"paper"``, or a table of gain fields).
``[shaper]`` (optional)
    ``kind`` (a shaper name, options allowed: ``"ei(v_tol=0.02)"``), ``damping``,
    ``frequency`` (rad/s; default sqrt(g / r) from the cable length).
``[load]`` (optional)
    ``drag_coefficient`` (C_d, default 0: no drag, the paper's assumption) and
    ``diameter`` (m) of the load, a sphere.
``[cable]`` (optional)
    ``model``: ``"hybrid"`` (default: a cable that would go slack does, the load flies
    free, and the cable jerks taut again) or ``"taut"`` (the run stops with the
    ``slack_cable`` event); ``restitution`` of the jerk, in [0, 1] (default 0). Refused
    beside a ``[winch]``, whose cable never goes slack.
``[winch]`` (optional)
    A winch on the cable (:class:`slungload.Winch`; the plant becomes the 9-DOF model of
    the same name with ``_winch``): ``reference = [[t0, r0], [t1, r1], ...]`` (s, m;
    smooth between points) or ``force = [[t0, T0], ...]`` (s, N), ``max_rate`` (m/s),
    ``max_force`` (N), ``position_gain``, ``rate_gain`` (1/s), ``initial_length`` (m,
    with ``force``).
``[environment]`` (optional)
    ``wind``: a table ``{ kind = "constant", velocity = [...] }`` or ``{ kind = "gust",
    amplitude = [...], start = ..., length = ... }`` (m/s, three numbers each; s) or ``{
    kind = "dryden", intensity = "light", altitude = 10.0, heading_deg = 0.0, seed = 0 }``
    (turbulence; ``heading``, the old name of ``heading_deg``, works with a deprecation
    message), or several as ``[[environment.wind]]`` (they add). A wind on a load with no
    drag (``[load] drag_coefficient = 0``, the default) warns that it does not push it.

``[[disturbance]]`` (optional, any number)
    An impact: ``at`` (s), ``target`` (``"load"`` or ``"quadrotor"``), and ``impulse``
    (N s) or ``force`` (N) with ``duration`` (s).

Types and ranges are checked by the schema (:mod:`slungload.schema`, published as JSON
Schema in ``docs/scenario.schema.json``; ``docs/scenarios.md`` lists them with their
reasons), then each section by its owner. Every error is one line naming the file, the
section and the key.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
import tomllib
import warnings
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from slungload import schema
from slungload import validation as check
from slungload.control import registry as controllers
from slungload.control.base import Controller
from slungload.control.gains import GainError, Gains
from slungload.environment import Disturbance, make_disturbance
from slungload.models import registry as models
from slungload.models.state import ALPHA, BETA
from slungload.models.winch_servo import Winch
from slungload.params import ParamError, Params
from slungload.results import SimResult
from slungload.shaping.registry import KINDS as SHAPER_KINDS
from slungload.sim.engine import PENDING as ENGINE_PENDING
from slungload.sim.engine import fly, fly_each
from slungload.sim.flight import Flight
from slungload.sim.hybrid import CABLE_MODELS
from slungload.sim.limits import INITIAL_ANGLE_MAX, MAX_CONTROL_RATE, MIN_CONTROL_RATE
from slungload.sim.spec import FlightSpec, flight_spec, initial_state
from slungload.trajectories import Trajectory, make_trajectory

__all__ = [
    "Scenario",
    "ScenarioError",
    "load_scenario",
    "run_scenario",
    "scenario_spec",
    "scenario_flight",
    "run_scenarios",
    "build_disturbances",
    "scenario_text",
    "builtin_scenarios",
    "CONTROLLERS",
]

#: Runs :func:`run_scenarios` keeps waiting for others like them, at most (the engine's,
#: :data:`slungload.sim.engine.PENDING`).
PENDING = ENGINE_PENDING

#: Controller and model names a scenario may give (the registries').
CONTROLLERS = tuple(controllers.CONTROLLERS)
MODELS = tuple(models.MODELS)
SHAPER_TUNINGS = ("pendulum", "closed-loop")

class ScenarioError(ValueError):
    """A scenario file or argument is malformed; the message names the file and field."""


def builtin_scenarios() -> list[str]:
    """Names of the built-in scenarios.

    Returns
    -------
    list of str
        Sorted names of the TOML files shipped in ``slungload/scenarios`` (no suffix),
        each accepted by :func:`load_scenario`.
    """
    files = resources.files("slungload.scenarios")
    return sorted(p.name[:-5] for p in files.iterdir() if p.name.endswith(".toml"))


@dataclass
class Scenario:
    """A parsed, validated scenario.

    Parameters
    ----------
    name, description : str
        The ``[scenario]`` name (default the file's stem) and description.
    source : str
        Where it came from (a built-in name or a file path).
    params : Params
        The plant's parameters: :meth:`Params.sadr2014` with the ``[params]`` overrides.
    trajectory : Trajectory
        The reference trajectory built from the ``[trajectory]`` table.
    trajectory_spec : dict
        The ``[trajectory]`` table.
    controller : str
        A registered controller's name (``"mba"``, ``"pid"``, ``"swing_damping"``, ...).
    gains : str or dict
        Preset name or gain table.
    shaper : dict or None
        The ``[shaper]`` table.
    duration : float or None
        Simulated time (s); None for the trajectory's own.
    dt : float
        Control period (s), ``1 / control_rate``.
    substeps : int
        RK4 steps per control period.
    model : str
        Plant model, ``"newton_euler"`` or ``"lagrange"``.
    initial : dict
        The ``[initial]`` table: ``position`` (m), ``yaw``, ``alpha``, ``beta`` (rad).
    disturbances : list of Disturbance
        The ``[environment]`` winds and the ``[[disturbance]]`` impacts, built.
    environment_spec : dict
        Those tables as the file gives them (``environment``, ``disturbance``).
    cable : str
        The cable model, ``"hybrid"`` (default) or ``"taut"``.
    restitution : float
        Restitution of the cable's jerks, in [0, 1] (default 0).
    winch : Winch or None
        The ``[winch]``, built; None for a cable of fixed length.
    controller_params : Params
        What the controller believes of the plant, and what a shaper is designed for:
        ``params`` with the ``[controller.model]`` overrides (``params`` itself if none).
    """

    name: str
    description: str
    source: str
    params: Params
    trajectory: Trajectory
    trajectory_spec: dict
    controller: str
    gains: str | dict
    shaper: dict | None
    duration: float | None
    dt: float
    substeps: int
    model: str
    initial: dict = field(default_factory=dict)
    disturbances: list = field(default_factory=list)
    environment_spec: dict = field(default_factory=dict)
    cable: str = "hybrid"
    restitution: float = 0.0
    winch: Winch | None = None
    controller_params: Params | None = None

    def __post_init__(self) -> None:
        if self.controller_params is None:  # the controller knows the plant
            self.controller_params = self.params


def _err(src: str, msg: str) -> ScenarioError:
    return ScenarioError(f"{src}: {msg}")


def load_scenario(scenario: str | Path) -> Scenario:
    """Read and validate a scenario.

    Parameters
    ----------
    scenario : str or Path
        A built-in name (see :func:`builtin_scenarios`) or the path of a TOML file.

    Returns
    -------
    Scenario
    """
    text, src = _read(scenario)
    try:
        data = tomllib.loads(text.removeprefix("\ufeff"))  # a UTF-8 byte-order mark is fine
    except tomllib.TOMLDecodeError as exc:
        raise _err(src, f"malformed TOML: {exc}") from None
    except RecursionError:
        raise _err(src, "malformed TOML: arrays or tables nested too deeply") from None
    try:
        doc = schema.validate(data, src)
    except schema.SchemaError as exc:
        raise ScenarioError(str(exc)) from None
    meta = doc.scenario
    load = {f"load_{k}": v for k, v in data.get("load", {}).items()}
    try:
        params = Params.sadr2014(**data.get("params", {}), **load)
    except ParamError as exc:
        raise _err(src, f"[params] {exc}") from None
    believed = data["controller"].get("model")
    cparams = params
    if believed is not None:
        try:
            cparams = Params.sadr2014(**{**data.get("params", {}), **believed}, **load)
        except ParamError as exc:
            raise _err(src, f"[controller.model] {exc}") from None
    tspec = dict(data["trajectory"])
    kind = tspec.pop("kind")
    try:
        traj = make_trajectory(kind, **tspec)
    except ValueError as exc:
        raise _err(src, f"[trajectory] {exc}") from None
    ckind = check.lookup(f"{src}: [controller] kind", doc.controller.kind, CONTROLLERS,
                         error=ScenarioError)
    gains = data["controller"].get("gains", "tuned")
    _make_gains(ckind, gains, src)  # validate now
    shaper = data.get("shaper")
    if shaper is not None:
        _shaper_check(sc_src=src, table=shaper, params=cparams)
    if "winch" in data and data.get("cable"):
        raise _err(src, f"[cable] {', '.join(data['cable'])} beside a [winch]: a winch's "
                        "cable never goes slack (it pays out instead), so the cable model and "
                        "its restitution do not apply; remove them from [cable]")
    for label, value in (("[initial] yaw", data.get("initial", {}).get("yaw")),
                         ("[trajectory] yaw", tspec.get("yaw")),
                         ("[trajectory] start_angle", tspec.get("start_angle"))):
        _plausible_angle(f"{src}: {label}", value)
    dt = 1.0 / meta.control_rate
    if meta.duration is not None and meta.duration < dt:
        raise _err(src, f"[scenario] duration = {meta.duration:g}: must be at least one "
                        f"control period, 1 / control_rate = {dt:g} s")
    return Scenario(
        name=meta.name or Path(src).stem, description=meta.description,
        source=src, params=params, trajectory=traj, trajectory_spec=dict(data["trajectory"]),
        controller=ckind, gains=gains, shaper=shaper, duration=meta.duration,
        dt=dt, substeps=meta.substeps,
        model=check.lookup(f"{src}: [scenario] model", meta.model, MODELS, error=ScenarioError),
        initial=data.get("initial", {}), disturbances=_disturbances(src, data),
        environment_spec={k: data[k] for k in ("environment", "disturbance") if k in data},
        cable=check.lookup(f"{src}: [cable] model", doc.cable.model, CABLE_MODELS,
                           error=ScenarioError),
        restitution=doc.cable.restitution,
        winch=_winch(src, data.get("winch")),
        controller_params=cparams,
    )


#: Largest angle in radians that a scenario takes without a warning (rad): a full turn.
ANGLE_WARN = 2.0 * math.pi


def _plausible_angle(label: str, value: Any) -> None:
    """Warn of an angle in radians beyond a full turn (likely meant in degrees)."""
    if check.is_number(value) and abs(float(value)) > ANGLE_WARN:
        warnings.warn(f"{label} = {float(value):g} rad: beyond a full turn (2 pi = 6.283 rad); "
                      f"angles are in radians unless the name ends in _deg ({float(value):g} "
                      f"deg is {math.radians(float(value)):.6g} rad)", check.InputWarning,
                      stacklevel=3)


def _winch(src: str, table: dict | None) -> Winch | None:
    """The [winch] table, built and checked (the schema has checked its types)."""
    if table is None:
        return None
    try:
        return Winch(**table)
    except ValueError as exc:
        msg = str(exc)
        msg = msg.replace("winch: ", ": ", 1) if msg.startswith("winch: ") else \
            " " + msg.removeprefix("winch ")
        raise _err(src, f"[winch]{msg}") from None


#: The wind kinds an [environment] may give (the impacts are [[disturbance]] tables).
WIND_KINDS = ("constant", "gust", "dryden")


def build_disturbances(environment_spec: dict, src: str = "environment") -> list[Disturbance]:
    """The winds and impacts of a scenario's ``environment_spec``, built and checked.

    Parameters
    ----------
    environment_spec : dict
        ``{"environment": {"wind": ...}, "disturbance": [...]}`` as a scenario file gives
        them (:attr:`Scenario.environment_spec`), possibly changed.
    src : str
        What to name in an error message.

    Returns
    -------
    list of Disturbance

    Raises
    ------
    ScenarioError
        One line naming the table and the field.
    """
    return _disturbances(src, environment_spec)


def scenario_text(scenario: str | Path) -> str:
    """The TOML text of a built-in scenario or a scenario file.

    Parameters
    ----------
    scenario : str or Path
        A built-in name or a file's path.

    Returns
    -------
    str

    Raises
    ------
    ScenarioError
        If there is no such scenario or the file cannot be read.
    """
    return _read(scenario)[0]


def _disturbances(src: str, data: dict) -> list[Disturbance]:
    """The winds of [environment] and the impacts of [[disturbance]], built and checked."""
    out: list[Disturbance] = []
    winds = data.get("environment", {}).get("wind")
    many = isinstance(winds, list)
    for i, w in enumerate(winds if many else [] if winds is None else [winds]):
        label = "[environment] wind" + (f"[{i}]" if many else "")
        spec = dict(w)
        kind = check.lookup(f"{src}: {label} kind", spec.pop("kind"), WIND_KINDS,
                            error=ScenarioError)
        if "heading" in spec:
            if "heading_deg" in spec:
                raise _err(src, f"{label}: give heading_deg only (deg; heading is its "
                                "deprecated name)")
            warnings.warn(f"{src}: {label} heading is deprecated; write heading_deg (deg, the "
                          "same value): an angle's name ends in _deg when it is in degrees",
                          DeprecationWarning, stacklevel=2)
            spec["heading_deg"] = spec.pop("heading")
        try:
            out.append(make_disturbance(kind, **spec))
        except ValueError as exc:
            raise _err(src, f"{label}: {exc}") from None
    for i, table in enumerate(data.get("disturbance", [])):
        label = f"[[disturbance]] number {i + 1}"
        kinds = [k for k in ("impulse", "force") if k in table]
        if len(kinds) != 1:
            raise _err(src, f"{label}: give one of impulse (N s) or force (N, with duration)")
        if (kinds[0] == "force") != ("duration" in table):
            raise _err(src, f"{label}: a force needs a duration (s); an impulse has none")
        try:
            out.append(make_disturbance(kinds[0], **table))
        except ValueError as exc:
            raise _err(src, f"{label}: {exc}") from None
    return out


def _no_shaper(spec: Any) -> bool:
    """Whether a shaper spec says "no shaper" (``"none"``, any case)."""
    return isinstance(spec, str) and check.name_key(spec) == "none"


def _shaper_check(sc_src: str, table: dict, params: Params) -> None:
    """Design the [shaper] once now, so that a bad one is reported with the file's name."""
    if _no_shaper(table["kind"]):
        return
    try:
        _design(table["kind"], params, table.get("damping", 0.0), table.get("frequency"))
    except ValueError as exc:
        raise _err(sc_src, f"[shaper] {exc}") from None


#: Largest scenario file read (bytes); a scenario is a few hundred bytes.
MAX_FILE_BYTES = 1 << 24


def _read(scenario: str | Path) -> tuple[str, str]:
    if not isinstance(scenario, str | Path):
        raise ScenarioError(f"scenario = {check.show(scenario)}: expected a built-in name, "
                            "the path of a .toml file or a Scenario")
    names = builtin_scenarios()
    if isinstance(scenario, str) and check.name_key(scenario) in names:
        name = check.name_key(scenario)
        res = resources.files("slungload.scenarios").joinpath(f"{name}.toml")
        return res.read_text(encoding="utf-8"), name
    path = Path(scenario)
    shown = check.show(str(path), 240)
    if path.is_dir():
        raise ScenarioError(f"scenario file {shown}: is a folder, not a file")
    if path.suffix == ".toml" or path.exists():
        if not path.is_file():
            raise ScenarioError(f"scenario file {shown}: not found")
        try:
            size = path.stat().st_size
            if size > MAX_FILE_BYTES:
                raise ScenarioError(f"scenario file {shown}: {size} bytes; a scenario file is "
                                    f"at most {MAX_FILE_BYTES} bytes")
            return path.read_text(encoding="utf-8"), str(path)
        except (OSError, UnicodeDecodeError) as exc:
            raise ScenarioError(f"scenario file {shown}: cannot be read "
                                f"({check.show(str(exc))})") from None
    raise ScenarioError(
        f"scenario {shown}: unknown; built-in scenarios are "
        + ", ".join(names) + ", or give the path of a .toml file"
    )


def _make_gains(kind: str, gains: str | dict | Gains, src: str | None = None) -> Gains:
    try:
        return controllers.make_gains(kind, gains)
    except GainError as exc:
        if src is None:
            raise ScenarioError(str(exc)) from None
        raise _err(src, f"[controller] gains: {exc}") from None


def _scenario_spec(scenario: str | Path | Scenario, controller: str | Controller | None,
                     shaper: Any, *, params: Params | None, controller_params: Params | None,
                     gains: str | dict | Gains | None, duration: float | None,
                     model: str | None, shaper_tuning: str,
                     disturbances: list[Disturbance] | None, cable: str | None,
                     restitution: float | None,
                     winch: Winch | None) -> tuple[FlightSpec, bool]:
    """:func:`scenario_spec` on :func:`run_scenario`'s arguments, and whether the
    duration flown is the trajectory's own."""
    sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    p = sc.params if params is None else params
    pc = sc.controller_params if controller_params is None else controller_params
    for name, value in (("params", p), ("controller_params", pc)):
        if not isinstance(value, Params):
            raise ScenarioError(f"{name}: expected a slungload.Params, got "
                                f"{type(value).__name__}")
    if not MIN_CONTROL_RATE <= 1.0 / sc.dt <= MAX_CONTROL_RATE:
        raise ScenarioError(f"control_rate = {1.0 / sc.dt:g} Hz: must be in "
                            f"[{MIN_CONTROL_RATE:g}, {MAX_CONTROL_RATE:g}] Hz "
                            "(slungload.sim.limits says why)")
    mname = check.lookup("model", sc.model if model is None else model, MODELS,
                         error=ScenarioError)
    plant = models.model_class(mname)(p)

    gains_used: Any = None
    if isinstance(controller, Controller):
        ctrl = controller
    elif controller is None or isinstance(controller, str):
        ckind = sc.controller if controller is None else check.lookup(
            "controller", controller, CONTROLLERS, error=ScenarioError)
        if gains is not None:
            g = gains
        else:  # the scenario's gains belong to the scenario's controller
            g = sc.gains if ckind == sc.controller else "tuned"
        gobj = _make_gains(ckind, g)
        gains_used = gobj.as_dict()
        ctrl = controllers.controller_class(ckind)(pc, gobj, dt=sc.dt)
    elif callable(controller) or check.is_sequence(controller):
        ctrl = controllers.as_controller(controller)
    else:
        raise ScenarioError(f"controller = {check.show(controller)}: allowed are a name ("
                            + ", ".join(CONTROLLERS) + "), a Controller, a function "
                            "f(t, state, ref) -> U or a constant command [U1..U4]")
    if gains_used is None:
        for name, value in (("gains", gains), ("controller_params", controller_params)):
            if value is not None:
                raise ScenarioError(f"{name}: only for a controller given by name; a "
                                    "Controller instance or a function carries its own")

    shaper_tuning = check.lookup("shaper_tuning", shaper_tuning, SHAPER_TUNINGS,
                                 error=ScenarioError)
    mode = None
    if shaper_tuning == "closed-loop":
        from slungload.analysis import swing_mode

        mode = swing_mode(pc, ctrl, dt=sc.dt, model=mname)  # designed for the belief
    traj, shaper_obj = _shaped(sc, pc, shaper, mode)
    if duration is not None:
        dur = check.positive("duration", duration, "s", error=ScenarioError)
    else:
        dur = sc.duration if sc.duration is not None else traj.duration
    if not math.isfinite(dur):
        raise ScenarioError(f"scenario {check.show(sc.name)}: give a duration (the trajectory "
                            "has none)")
    start = traj.evaluate(0.0)
    pos0 = np.asarray(sc.initial.get("position", start.pos[0]), dtype=float)
    x0 = initial_state(p, pos0, float(sc.initial.get("yaw", start.yaw[0])))
    x0[ALPHA] = float(sc.initial.get("alpha", 0.0))
    x0[BETA] = float(sc.initial.get("beta", 0.0))
    swing = math.acos(min(1.0, math.cos(x0[ALPHA]) * math.cos(x0[BETA])))
    if swing >= INITIAL_ANGLE_MAX:
        raise ScenarioError(
            f"initial alpha, beta = {x0[ALPHA]:g}, {x0[BETA]:g} rad: the swing arccos(cos alpha "
            f"cos beta) = {math.degrees(swing):.4g} deg must be < "
            f"{math.degrees(INITIAL_ANGLE_MAX):g} deg (the load below the quadrotor)")
    if (sc.winch if winch is None else winch) is not None:
        given = [n for n, v in (("cable", cable), ("restitution", restitution)) if v is not None]
        if given:
            raise ScenarioError(f"{', '.join(given)} with a winch: a winch's cable never goes "
                                "slack (it pays out instead), so the cable model and its "
                                "restitution do not apply")
    try:
        dist = sc.disturbances if disturbances is None else disturbances
        spec = flight_spec(plant, ctrl, traj, dur, x0=x0, dt=sc.dt, substeps=sc.substeps,
                           disturbances=dist or None,
                           cable=sc.cable if cable is None else cable,
                           restitution=sc.restitution if restitution is None else restitution,
                           winch=sc.winch if winch is None else winch)
    except ValueError as exc:
        raise _own_duration(exc, duration is None and sc.duration is None) from None
    info = {
        "scenario": sc.name,
        "source": sc.source,
        "shaper": None if shaper_obj is None else shaper_obj.to_dict(),
        "shaper_tuning": None if shaper_obj is None else shaper_tuning,
        "identified_swing_mode": None if mode is None else
        {"frequency_rad_s": mode[0], "damping": mode[1]},
        "gains": gains_used,
        "params": p.as_dict(),
        "controller_params": pc.as_dict(),
        "trajectory": sc.trajectory_spec,
        "environment": sc.environment_spec.get("environment") if disturbances is None else
        [type(x).__name__ for x in disturbances],
        "disturbance": sc.environment_spec.get("disturbance") if disturbances is None
        else None,
        "winch": None if spec.winch is None else spec.winch.to_dict(),
    }
    return (dataclasses.replace(spec, info=MappingProxyType(info)),
            duration is None and sc.duration is None)


def _own_duration(exc: ValueError, own: bool) -> ValueError:
    """A duration error said of the trajectory's own duration when it is the one flown."""
    if own and str(exc).startswith("duration ="):
        return ScenarioError(f"the trajectory's own {exc}; give [scenario] duration or "
                             "--duration")
    return exc


def run_scenario(
    scenario: str | Path | Scenario,
    controller: str | Controller | None = None,
    shaper: Any = None,
    *,
    params: Params | None = None,
    controller_params: Params | None = None,
    gains: str | dict | Gains | None = None,
    duration: float | None = None,
    model: str | None = None,
    shaper_tuning: str = "pendulum",
    disturbances: list[Disturbance] | None = None,
    cable: str | None = None,
    restitution: float | None = None,
    winch: Winch | None = None,
) -> SimResult:
    """Fly a scenario.

    Parameters
    ----------
    scenario : str, Path or Scenario
        A built-in name (``"circle"``, ``"square"``, ...), a TOML path, or a loaded scenario.
    controller : str, Controller, callable or array_like (4,), optional
        A registered name (``"mba"``, ``"pid"``, see
        :data:`slungload.control.registry.CONTROLLERS`), a Controller instance, a
        function ``f(t, state, ref) -> U`` or a constant command ``[U1..U4]`` (N, N m), as
        :func:`~slungload.simulate` takes. Overrides the scenario's controller; anything
        but a name plugs in your own (and then carries its own gains).
    shaper : str, Shaper or None, optional
        Input shaper for the reference: a name with options (``"zvd"``,
        ``"ei(v_tol=0.02)"``, designed for sqrt(g / r) of the plant's cable length unless
        the scenario's [shaper] table says otherwise), a ready :class:`Shaper` (used as
        it is, e.g. deliberately mis-tuned), or ``"none"``. Default: the scenario's.
    params : Params, optional
        Overrides the scenario's plant parameters: the true plant only. The controller
        keeps its own model of the plant, and a shaper given by name is designed for it.
    controller_params : Params, optional
        What the controller believes of the plant (its model's parameters, and a shaper's
        design); default the scenario's (``[params]`` with the ``[controller.model]``
        overrides), whatever ``params`` says. Give the same as ``params`` for a controller
        that knows the plant it flies. Only for a controller given by name.
    gains : str, dict or Gains, optional
        Overrides the scenario's gains (preset name or gain values).
    duration : float, optional
        Simulated time (s); default the scenario's, else the (shaped) trajectory's.
    model : {"newton_euler", "lagrange"}, optional
        The plant model.
    shaper_tuning : {"pendulum", "closed-loop"}
        What a shaper given by name is designed for: ``"pendulum"``, sqrt(g / r) with no
        damping (eq. 33, the paper's choice; or the scenario's [shaper] frequency), or
        ``"closed-loop"``, the swing mode's frequency and damping identified from the
        closed loop (plant and this controller) linearised about hover
        (:func:`slungload.analysis.swing_mode`).
    disturbances : list of Disturbance, optional
        Replace the scenario's winds and impacts (:mod:`slungload.environment`); ``[]`` for
        a calm run. Default: the scenario's.
    cable : {"hybrid", "taut"}, optional
        The cable model (:func:`~slungload.simulate`); default the scenario's, hybrid
        unless its [cable] says otherwise.
    restitution : float, optional
        Restitution of the cable's jerks, in [0, 1]; default the scenario's (0).
    winch : Winch, optional
        A winch on the cable (:class:`~slungload.Winch`); default the scenario's
        ``[winch]``, if any.

    Returns
    -------
    SimResult
        With ``info`` holding the scenario name, the shaper and the gains used.
    """
    spec, own = _scenario_spec(
        scenario, controller, shaper, params=params, controller_params=controller_params,
        gains=gains, duration=duration, model=model, shaper_tuning=shaper_tuning,
        disturbances=disturbances, cable=cable, restitution=restitution, winch=winch)
    try:
        return fly(spec)
    except ValueError as exc:
        raise _own_duration(exc, own) from None


_RUN_SCENARIO = inspect.signature(run_scenario)  # (made once: a study binds at every run)


def run_scenarios(calls: Iterable[dict], metrics: bool = False,
                  ) -> Iterator[tuple[int, SimResult | dict | Exception]]:
    """:func:`run_scenario` on many sets of arguments, flown by the engine as it chooses
    (the runs that can, as the lanes of one loop: :func:`slungload.sim.engine.fly_each`).

    Each run's result is what ``run_scenario(**call)`` gives, float for float, or the
    exception it would raise: a bad run does not stop the others. With ``metrics``, each
    run's ``metrics()`` in its place, bit for bit, a lane's gathered as it is flown, with
    no record of its samples. The results come as they are flown, so that a caller who
    keeps only what it needs of each holds few runs at a time (at most
    :data:`slungload.sim.engine.PENDING` wait for others like them).

    Parameters
    ----------
    calls : iterable of dict
        Keyword arguments of :func:`run_scenario`, one dict per run (``scenario``
        included).
    metrics : bool
        Give each run's metrics (:meth:`~slungload.SimResult.metrics`, its default
        arguments) rather than its result.

    Yields
    ------
    tuple (int, SimResult or dict or Exception)
        The run's place in ``calls`` and its result (or metrics), or what it raised;
        every run once, in the order they are flown.
    """
    own: dict[int, bool] = {}

    def specs() -> Iterator[FlightSpec | Exception]:
        for i, call in enumerate(calls):
            try:
                try:
                    bound = _RUN_SCENARIO.bind(**call)
                except TypeError:
                    run_scenario(**call)  # raises run_scenario's own TypeError, at once
                    raise
                bound.apply_defaults()
                named = dict(bound.arguments)
                spec, own[i] = _scenario_spec(named.pop("scenario"), named.pop("controller"),
                                              named.pop("shaper"), **named)
            except Exception as exc:  # the run's own error, given back in its place
                yield exc
                continue
            yield spec

    for i, res in fly_each(specs(), metrics=metrics):
        own_duration = own.pop(i, False)
        yield i, _own_duration(res, own_duration) if isinstance(res, ValueError) else res


def scenario_spec(
    scenario: str | Path | Scenario,
    controller: str | Controller | None = None,
    shaper: Any = None,
    *,
    params: Params | None = None,
    controller_params: Params | None = None,
    gains: str | dict | Gains | None = None,
    duration: float | None = None,
    model: str | None = None,
    shaper_tuning: str = "pendulum",
    disturbances: list[Disturbance] | None = None,
    cable: str | None = None,
    restitution: float | None = None,
    winch: Winch | None = None,
) -> FlightSpec:
    """A scenario's flight, checked, as a :class:`~slungload.sim.spec.FlightSpec`.

    ``run_scenario(...)`` is ``fly(scenario_spec(...))``; :func:`slungload.windows` flies
    the spec window after window in flat memory.

    Parameters
    ----------
    scenario, controller, shaper, params, controller_params, gains, duration, model, \
shaper_tuning, disturbances, cable, restitution, winch
        As :func:`run_scenario` takes them (``duration`` in s).

    Returns
    -------
    FlightSpec
        The flight, its ``info`` what :attr:`SimResult.info` of :func:`run_scenario` holds:
        the scenario's name and source, the shaper, its tuning, the gains, the plant's and
        the controller's parameters, the trajectory, the ``[environment]`` table and the
        ``[[disturbance]]`` tables as the file gives them (``environment`` is the names of
        the disturbances' classes when ``disturbances`` replaces them, and
        ``disturbance`` None), and the winch's settings (``winch``, None without one).

    Raises
    ------
    ScenarioError, ValueError
        On bad input, naming it.

    Examples
    --------
    >>> import slungload as sl
    >>> spec = sl.scenario_spec("hover", duration=2.0)
    >>> spec.info["scenario"], spec.n_steps
    ('hover', 2000)
    """
    spec, _ = _scenario_spec(
        scenario, controller, shaper, params=params, controller_params=controller_params,
        gains=gains, duration=duration, model=model, shaper_tuning=shaper_tuning,
        disturbances=disturbances, cable=cable, restitution=restitution, winch=winch)
    return spec


def scenario_flight(*args: Any, **kwargs: Any) -> tuple[Flight, dict]:
    """A scenario's run, checked and ready to fly window after window (deprecated).

    .. deprecated:: 0.2.0
        Use :func:`scenario_spec` and :func:`slungload.fly` or :func:`slungload.windows`;
        ``scenario_flight`` goes in the next release.

    It takes what :func:`run_scenario` takes, in the same places; ``run_scenario(...)``
    is the flight flown whole, with the info put into its result.

    Parameters
    ----------
    *args, **kwargs
        :func:`run_scenario`'s parameters.

    Returns
    -------
    flight : Flight
        The run, not flown yet (:class:`slungload.sim.flight.Flight`: ``run()`` or
        ``windows()``).
    info : dict
        What :attr:`SimResult.info` of :func:`run_scenario` holds: the scenario's name
        and source, the shaper, its tuning, the gains, the plant's and the controller's
        parameters, the trajectory, the ``[environment]`` table and the
        ``[[disturbance]]`` tables as the file gives them (``environment`` is the names of
        the disturbances' classes when ``disturbances`` replaces them, and
        ``disturbance`` None), and the winch's settings (``winch``, None without one).

    Raises
    ------
    ScenarioError, ValueError
        On bad input, naming it.
    """
    warnings.warn("scenario_flight is deprecated and will be removed in the next release: "
                  "use slungload.scenario_spec(...) (its info is the spec's info) and fly "
                  "it with slungload.fly(spec) or slungload.windows(spec, size)",
                  DeprecationWarning, stacklevel=2)
    spec = scenario_spec(*args, **kwargs)
    return Flight.from_spec(spec), dict(spec.info)


def _shaped(sc: Scenario, p: Params, shaper: Any,
            mode: tuple[float, float] | None = None) -> tuple[Trajectory, Any]:
    spec = sc.shaper if shaper is None else shaper
    if isinstance(spec, dict) and _no_shaper(spec.get("kind")):
        spec = None
    if spec is None or _no_shaper(spec):
        return sc.trajectory, None
    from slungload.shaping.apply import shape
    from slungload.shaping.base import Shaper

    if isinstance(spec, Shaper):
        sh = spec
    elif isinstance(spec, str) and mode is not None:
        from slungload.shaping.registry import design_from_spec

        w, zeta = mode
        sh = design_from_spec(spec, frequency=w, damping=min(max(zeta, 0.0), 0.5))
    elif isinstance(spec, str):
        table = sc.shaper or {}
        sh = _design(spec, p, table.get("damping", 0.0), table.get("frequency"))
    elif isinstance(spec, dict):
        unknown = sorted(map(str, set(spec) - {"kind", "damping", "frequency"}))
        if unknown:
            raise ScenarioError(f"shaper = {check.show(spec)}: unknown key "
                                f"{', '.join(map(repr, unknown))}; a shaper table has a "
                                "'kind' and optionally 'damping' and 'frequency' (rad/s)")
        if "kind" not in spec:
            raise ScenarioError(f"shaper = {check.show(spec)}: missing 'kind' (none or a "
                                f"shaper: {', '.join(SHAPER_KINDS)}); 'damping' and "
                                "'frequency' (rad/s) are optional")
        sh = _design(spec["kind"], p, spec.get("damping", 0.0), spec.get("frequency"))
    else:
        raise ScenarioError(f"shaper = {check.show(spec)}: expected a shaper name, a table "
                            "with a 'kind', a Shaper or 'none'")
    return shape(sc.trajectory, sh), sh


def _design(kind: str, p: Params, damping: float, frequency: float | None) -> Any:
    from slungload.shaping.registry import design_from_spec

    if frequency is None:
        return design_from_spec(kind, cable_length=p.cable_length, damping=damping, g=p.g)
    return design_from_spec(kind, frequency=frequency, damping=damping)
