"""The scenario file's schema: its sections, keys, types and ranges, and a JSON Schema of it.

A scenario file (:mod:`slungload.scenario`) is read in two steps. First the whole TOML
document is checked against the tables below (pydantic in strict mode): no unknown section
or key, a number where a number belongs (an integer or a float; never a boolean or a
string), finite, within the range the field allows. Then each section is built by its
owner (:class:`~slungload.params.Params`, the trajectory, the gains, the shaper), which
checks what depends on the kind (a trajectory's own arguments, a controller's gains).

The first problem found is reported on one line naming the file, the section, the key,
the value (cut to 80 characters) and what is allowed::

    circle.toml: [params] cable_length = true: must be a number (m)

:func:`json_schema` gives the same rules as a JSON Schema (``docs/scenario.schema.json``),
which editors that read JSON Schema for TOML (Taplo, "Even Better TOML") use to check a
scenario as it is typed.
"""

from __future__ import annotations

import json
import math
from dataclasses import fields
from typing import Annotated, Any, get_args

from pydantic import BaseModel, ConfigDict, Field, ValidationError, create_model
from pydantic.fields import FieldInfo

from slungload import validation as check
from slungload.control import registry as controllers
from slungload.environment.turbulence import ALTITUDE_RANGE
from slungload.models import registry as models
from slungload.params import RANGES, UNITS, Params
from slungload.shaping.registry import KINDS as SHAPER_KINDS
from slungload.sim.limits import (
    INITIAL_ANGLE_MAX,
    MAX_CONTROL_RATE,
    MAX_SUBSTEPS,
    MIN_CONTROL_RATE,
)
from slungload.trajectories import TRAJECTORIES

__all__ = ["ScenarioFile", "SchemaError", "validate", "json_schema"]


#: What a scenario's name may be: it begins the default output folder's name (``out/NAME_...``).
NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.\-]{0,63}$"


class SchemaError(ValueError):
    """A scenario document breaks the schema; the message is one line."""


def _num(unit: str, doc: str, default: Any = None, **bounds: float) -> Any:
    """A number (or numbers) field: its default, description, unit and bounds."""
    return Field(default, description=f"{doc} ({unit})" if unit else doc,
                 json_schema_extra={"unit": unit} if unit else None, **bounds)


class _Table(BaseModel):
    model_config = ConfigDict(strict=True, extra="forbid", allow_inf_nan=False)


class ScenarioTable(_Table):
    """``[scenario]``: name, description, timing and the plant model."""

    name: str | None = Field(None, pattern=NAME_PATTERN, description=(
        "Name of the run (default the file's stem); it names the default output folder, so "
        "letters, digits, '_', '-' and '.', at most 64, starting with a letter or a digit"))
    description: str = Field("", description="One line on what the scenario shows")
    duration: float | None = _num("s", "Simulated time; default the trajectory's own", gt=0)
    control_rate: float = Field(
        1000.0, ge=MIN_CONTROL_RATE, le=MAX_CONTROL_RATE, description="Control rate (Hz)",
        json_schema_extra={"unit": "Hz", "why": {
            "low": "slower, the tuned loops go unstable (slungload.sim.limits)",
            "high": "faster is beyond any flight controller; use substeps "
                    "(slungload.sim.limits)"}})
    substeps: Annotated[int, Field(ge=1, le=MAX_SUBSTEPS,
                                   description="RK4 steps per control period")] = 1
    model: str = Field("newton_euler", description="Plant model: one of "
                       + ", ".join(models.MODELS) + " (case, spaces and hyphens aside)")


def _params_table() -> type[_Table]:
    specs: dict[str, Any] = {}
    for f in fields(Params):
        if f.name.startswith("load_"):  # the [load] section's
            continue
        if f.name == "inertia":
            low, high = RANGES["inertia"]
            specs[f.name] = (
                list[Annotated[float, Field(ge=low, le=high)]] | None,
                _num("kg m^2", "Principal moments of inertia [Jx, Jy, Jz]", min_length=3,
                     max_length=3))
            continue
        low, high = RANGES[f.name]
        specs[f.name] = (float | None, _num(UNITS[f.name], f.name, ge=low, le=high))
    model = create_model("ParamsTable", __base__=_Table, **specs)
    model.__doc__ = "``[params]``: overrides of Params.sadr2014 (SI units)."
    return model


ParamsTable = _params_table()

class InitialTable(_Table):
    """``[initial]``: the start, at rest."""

    position: list[float] | None = _num("m", "Quadrotor position [x, y, z]; default the "
                                        "trajectory's start", min_length=3, max_length=3)
    yaw: float | None = _num("rad", "Initial yaw")
    alpha: float | None = _num("rad", "Initial cable angle alpha (y-z plane), at rest",
                               gt=-INITIAL_ANGLE_MAX, lt=INITIAL_ANGLE_MAX)
    beta: float | None = _num("rad", "Initial cable angle beta (x-z plane), at rest",
                              gt=-INITIAL_ANGLE_MAX, lt=INITIAL_ANGLE_MAX)


class TrajectoryTable(BaseModel):
    """``[trajectory]``: ``kind`` and that kind's own arguments (checked by the kind)."""

    model_config = ConfigDict(strict=True, extra="allow", allow_inf_nan=False)
    kind: str = Field(description="One of " + ", ".join(TRAJECTORIES))


class ControllerTable(_Table):
    """``[controller]``: the kind, its gains and what it believes of the plant."""

    kind: str = Field(description="One of " + ", ".join(controllers.CONTROLLERS))
    gains: str | dict[str, Any] = Field(
        "tuned", description="A preset name (tuned, paper) or a table of gain values "
                             "(checked by the controller's gains class)")
    model: ParamsTable | None = Field(  # type: ignore[valid-type]
        None, description="[controller.model]: the controller's own model of the plant, as "
                          "[params] keys overriding the plant's [params] (default: none, the "
                          "controller knows the plant); a shaper is designed for it too")


class ShaperTable(_Table):
    """``[shaper]``: an input shaper for the reference."""

    kind: str = Field(description="none or one of " + ", ".join(SHAPER_KINDS)
                      + "; options allowed as in ei(v_tol=0.02)")
    damping: float = _num("", "Design damping ratio", 0.0, ge=0.0, lt=1.0)
    frequency: float | None = _num("rad/s", "Design frequency; default sqrt(g / r)", gt=0.0)


class LoadTable(_Table):
    """``[load]``: the load's aerodynamics (a sphere; its mass is ``[params] m_load``)."""

    drag_coefficient: float = _num("", "Drag coefficient C_d; 0, the paper's assumption "
                                   "(viii), is no drag", 0.0,
                                   ge=RANGES["load_drag_coefficient"][0],
                                   le=RANGES["load_drag_coefficient"][1])
    diameter: float = _num("m", "Diameter, for the frontal area", 0.1,
                           ge=RANGES["load_diameter"][0], le=RANGES["load_diameter"][1])


class CableTable(_Table):
    """``[cable]``: the cable model and the restitution of its jerks."""

    model: str = Field("hybrid", description=(
        "hybrid (a cable that would go slack does, and jerks taut again) or taut (the run "
        "stops with the slack_cable event)"))
    restitution: float = _num("", "Newton's restitution of the jerk that ends a slack "
                              "phase; 0 is inelastic", 0.0, ge=0.0, le=1.0)


class WinchTable(_Table):
    """``[winch]``: a winch on the cable, a length reference or a force, and its limits."""

    reference: list[Annotated[list[float], Field(min_length=2, max_length=2)]] | None = Field(
        None, min_length=1, description=(
            "[[t0, r0], [t1, r1], ...]: times (s, increasing) and cable lengths (m), smooth "
            "between points"))
    force: list[Annotated[list[float], Field(min_length=2, max_length=2)]] | None = Field(
        None, min_length=1, description=(
            "[[t0, T0], ...]: times (s, increasing) and the cable's tension (N), linear "
            "between points; instead of reference"))
    max_rate: float = _num("m/s", "Fastest pay-out or haul-in", 1.0, gt=0.0)
    max_force: float = _num("N", "Largest pull", 20.0, gt=0.0)
    position_gain: float = _num("1/s", "Servo's length gain k_r", 4.0, gt=0.0)
    rate_gain: float = _num("1/s", "Servo's rate gain k_v", 20.0, gt=0.0)
    initial_length: float | None = _num("m", "With force: the length at t = 0; default "
                                        "[params] cable_length", gt=0.0)


def _vec3(unit: str, doc: str, **bounds: float) -> Any:
    """An optional field of three numbers, each within the bounds."""
    return (list[Annotated[float, Field(**bounds)]] | None,
            _num(unit, f"{doc}: three numbers", None, min_length=3, max_length=3))


#: The keys of each wind kind, beside ``kind`` (what the JSON Schema checks per kind; the
#: reader refuses a key of another kind).
WIND_KEYS = {
    "constant": ("velocity",),
    "gust": ("amplitude", "start", "length"),
    "dryden": ("intensity", "altitude", "sigma", "scale_length", "airspeed", "heading_deg",
               "heading", "seed"),
}
#: The keys a wind kind needs.
WIND_REQUIRED = {"constant": ("velocity",), "gust": ("amplitude",)}

WindTable = create_model(
    "WindTable", __base__=_Table,
    kind=(str, Field(description=(
        "constant (velocity), gust (amplitude, start, length) or dryden (intensity, "
        "altitude or sigma, scale_length, airspeed; heading_deg, seed)"))),
    velocity=_vec3("m/s", "Constant wind: air velocity [vx, vy, vz], world frame"),
    amplitude=_vec3("m/s", "Gust: peak air velocity [ax, ay, az], world frame (a vector)"),
    start=(float | None, _num("s", "Gust: when it begins", None, ge=0.0)),
    length=(float | None, _num("s", "Gust: how long it lasts", None, gt=0.0)),
    intensity=(str | None, Field(None, description="Dryden: light, moderate or severe "
                                                   "(the low-altitude model)")),
    altitude=(float | None, _num("m", "Dryden: height above ground", None,
                                 ge=ALTITUDE_RANGE[0], le=ALTITUDE_RANGE[1])),
    sigma=_vec3("m/s", "Dryden: intensities (sigma_u, sigma_v, sigma_w), with scale_length "
                       "and airspeed instead of intensity", ge=0.0),
    scale_length=_vec3("m", "Dryden: scale lengths (L_u, L_v, L_w)", gt=0.0),
    airspeed=(float | None, _num("m/s", "Dryden: the speed carrying the turbulence past",
                                 None, gt=0.0)),
    heading_deg=(float | None, _num("deg", "Dryden: direction of u, from x towards y", None)),
    heading=(float | None, _num("deg", "Dryden: deprecated name of heading_deg", None)),
    seed=(int | None, Field(None, ge=0, description=(
        "Dryden: the generator's seed, an integer >= 0"))),
)
WindTable.__doc__ = ("A wind: ``kind`` (``constant``, ``gust``, ``dryden``) and its keys, "
                     "their shapes and ranges; the reader checks which belong to the kind.")


def _wind_kinds_schema() -> list[dict]:
    """JSON Schema ``if kind is K then only K's keys`` for each wind kind (for editors)."""
    out = []
    for kind, keys in WIND_KEYS.items():
        then: dict = {"properties": {k: True for k in ("kind", *keys)},
                      "additionalProperties": False}
        if kind in WIND_REQUIRED:
            then["required"] = list(WIND_REQUIRED[kind])
        out.append({"if": {"properties": {"kind": {"const": kind}}, "required": ["kind"]},
                    "then": then})
    return out


class EnvironmentTable(_Table):
    """``[environment]``: the wind, one table or several (``[[environment.wind]]``)."""

    wind: WindTable | list[WindTable] | None = Field(
        None, description="Uniform wind (m/s): a table, or an array of tables whose winds add")


class DisturbanceTable(_Table):
    """``[[disturbance]]``: an impact, an impulse or a force pulse on the load or quadrotor."""

    at: float = _num("s", "When", 0.0, ge=0.0)
    target: str = Field("load", description="load or quadrotor")
    impulse: Annotated[list[float], Field(min_length=3, max_length=3, description=(
        "Impulse [Ix, Iy, Iz] (N s), world frame"))] | None = None
    force: Annotated[list[float], Field(min_length=3, max_length=3, description=(
        "Force [Fx, Fy, Fz] (N), world frame, for duration"))] | None = None
    duration: float | None = _num("s", "How long the force lasts", gt=0.0)


class ScenarioFile(_Table):
    """A whole scenario file, one attribute per section.

    Parameters
    ----------
    scenario : ScenarioTable
        ``[scenario]``: name, description, duration (s), control_rate (Hz), substeps, model.
    params : ParamsTable
        ``[params]``: overrides of :meth:`~slungload.Params.sadr2014` (SI units).
    initial : InitialTable
        ``[initial]``: position (m), yaw, alpha, beta (rad), at rest.
    trajectory : TrajectoryTable
        ``[trajectory]``: ``kind`` and its arguments.
    controller : ControllerTable
        ``[controller]``: ``kind`` and ``gains``.
    shaper : ShaperTable or None
        ``[shaper]``: ``kind``, ``damping``, ``frequency`` (rad/s).
    load : LoadTable
        ``[load]``: ``drag_coefficient``, ``diameter`` (m).
    cable : CableTable
        ``[cable]``: ``model`` (``hybrid``, ``taut``), ``restitution``.
    winch : WinchTable or None
        ``[winch]``: ``reference`` ([t, r] pairs, s and m) or ``force`` ([t, T], s and N),
        ``max_rate`` (m/s), ``max_force`` (N), ``position_gain``, ``rate_gain`` (1/s),
        ``initial_length`` (m).
    environment : EnvironmentTable
        ``[environment]``: ``wind``, one table or an array of them.
    disturbance : list of DisturbanceTable
        ``[[disturbance]]``: impacts, each ``at`` (s), ``target``, and ``impulse`` (N s) or
        ``force`` (N) with ``duration`` (s).
    """

    model_config = ConfigDict(strict=True, extra="forbid", allow_inf_nan=False,
                              title="slungload scenario")
    scenario: ScenarioTable = Field(default_factory=ScenarioTable)
    params: ParamsTable = Field(default_factory=ParamsTable)  # type: ignore[valid-type]
    initial: InitialTable = Field(default_factory=InitialTable)
    trajectory: TrajectoryTable
    controller: ControllerTable
    shaper: ShaperTable | None = None
    load: LoadTable = Field(default_factory=LoadTable)
    cable: CableTable = Field(default_factory=CableTable)
    winch: WinchTable | None = None
    environment: EnvironmentTable = Field(default_factory=EnvironmentTable)
    disturbance: list[DisturbanceTable] = Field(default_factory=list)


#: What each kind of pydantic error says is allowed.
_WANTS = {
    "float_type": "a number", "int_type": "an integer", "string_type": "a string",
    "bool_type": "true or false", "list_type": "an array", "dict_type": "a table",
    "model_type": "a table", "model_attributes_type": "a table",
    "finite_number": "a finite number",
    "string_pattern_mismatch": "letters, digits, '_', '-' or '.' (at most 64, starting "
                               "with a letter or a digit: it names the output folder)",
}


#: The pydantic errors of a range check, whose message may carry the range's reason.
_RANGE_ERRORS = ("greater_than", "greater_than_equal", "less_than", "less_than_equal")


def validate(data: dict, src: str) -> ScenarioFile:
    """Check a parsed TOML document against the schema.

    Parameters
    ----------
    data : dict
        The document as :func:`tomllib.loads` gives it.
    src : str
        The file's name, for the message.

    Returns
    -------
    ScenarioFile
        The validated tables.

    Raises
    ------
    SchemaError
        On the first problem, one line: file, section, key, value, what is allowed.
    """
    try:
        return ScenarioFile.model_validate(data)
    except ValidationError as exc:
        raise SchemaError(f"{src}: {_message(exc.errors(include_url=False), data)}") from None


#: The tags pydantic puts in an error's location for a branch of a union, and the type of
#: document value each branch reads: ``wind`` is a table or an array of tables.
_UNION_TAGS = {"WindTable": dict, "list[WindTable]": list}


def _same_branch(loc: tuple, data: Any) -> bool:
    """Whether an error's location follows the union branch that the document takes."""
    node = data
    for part in loc:
        if isinstance(part, str) and part in _UNION_TAGS and not (
                isinstance(node, dict) and part in node):
            if not isinstance(node, _UNION_TAGS[part]):
                return False
            continue
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
        else:
            return True
    return True


def _untagged(error: dict) -> dict:
    """The error with the union branches' tags taken out of its location."""
    loc = tuple(p for p in error["loc"] if not (isinstance(p, str) and p in _UNION_TAGS))
    return {**error, "loc": loc}


def _message(errors: list[dict], data: dict) -> str:
    errors = [_untagged(e) for e in errors if _same_branch(e["loc"], data)] or [
        _untagged(e) for e in errors]
    # an unknown key first: a misspelt key also makes the key it meant "missing"
    first = next((e for e in errors if e["type"] == "extra_forbidden"), errors[0])
    path, value = _data_path(first["loc"], data)
    same = [e for e in errors if _data_path(e["loc"], data)[0] == path]
    label = _label(path)
    kind = first["type"]
    if kind == "extra_forbidden":
        if len(path) == 1:
            return (f"unknown section [{check.show(path[0], 40)[1:-1]}]; allowed are "
                    + ", ".join(f"[{s}]" for s in ScenarioFile.model_fields))
        table = _table_of(path[:-1])
        allowed = ", ".join(table.model_fields) if table is not None else ""
        return (f"{_section(path[:-1], table=True)[0]} unknown key {check.show(path[-1], 40)}"
                + (f"; allowed are {allowed}" if allowed else ""))
    if kind == "missing":
        if len(path) < len(first["loc"]) and len(first["loc"]) == 1:
            return f"missing section [{first['loc'][0]}]"
        return f"{_section(path, table=True)[0]} missing key {first['loc'][len(path)]!r}"
    unit = _unit(path)
    if kind == "float_type" and check.is_number(value) and not math.isfinite(
            _safe_float(value)):
        want = "a number that fits a float (|x| < 1.8e308)"
    elif kind in _RANGE_ERRORS:
        want = _bounds(path, unit)
        unit = ""
    elif kind in ("too_short", "too_long"):
        ctx = first["ctx"]
        if path and path[0] == "winch":  # arrays of [t, value] pairs
            want = ("a [t, value] pair of 2 numbers" if isinstance(path[-1], int)
                    else "an array of [t, value] pairs, at least one")
        else:
            n = ctx.get("min_length", ctx.get("max_length"))
            want = "three numbers" if n == 3 else f"an array of {n} numbers"
    elif kind == "list_type" and _length(path) == 3:
        want = "three numbers"
    else:
        wants = []
        for e in same:
            w = _WANTS.get(e["type"], e["msg"].lower())
            if w and w not in wants:
                wants.append(w)
        want = " or ".join(wants)
    if len(path) == 1:
        return f"[{path[0]}] must be {want}"
    why = _extra(path).get("why") if kind in _RANGE_ERRORS else None  # the range's reason
    if isinstance(why, dict):  # a reason for each side of the range
        why = why["low"] if kind.startswith("greater") else why["high"]
    return (f"{label} = {_toml(value)}: must be {want}{f' ({unit})' if unit else ''}"
            + (f": {why}" if why else ""))


def _safe_float(value: Any) -> float:
    try:
        return float(value)
    except OverflowError:
        return math.inf


def _data_path(loc: tuple, data: Any) -> tuple[tuple, Any]:
    """The part of a pydantic location that exists in the document, and the value there."""
    path: list = []
    node = data
    for part in loc:
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
        else:
            break
        path.append(part)
    return tuple(path), node


def _section(path: tuple, table: bool = False) -> tuple[str, tuple]:
    """The section a path lies in, as a TOML header (``[controller.model]``), and the rest.

    ``table``: the path names a table itself (its last key is part of the header).
    """
    n = 1
    while (n < len(path) - (0 if table else 1) and isinstance(path[n], str)
           and _table_of(path[:n + 1]) is not None):
        n += 1  # a table within the section: [controller.model]
    return "[" + ".".join(str(p) for p in path[:n]) + "]", path[n:]


def _label(path: tuple) -> str:
    if not path:
        return "the document"
    head, parts = _section(path)
    rest = ""
    for part in parts:
        rest += f"[{part}]" if isinstance(part, int) else (f".{part}" if rest else f" {part}")
    return head + rest


def _table_of(path: tuple) -> type[BaseModel] | None:
    table: type[BaseModel] | None = ScenarioFile
    for part in (p for p in path if not isinstance(p, int)):  # an array's tables: its own
        field = table.model_fields.get(part) if table is not None else None
        if field is None:
            return None
        ann = field.annotation
        cands = [a for a in getattr(ann, "__args__", (ann,))
                 if isinstance(a, type) and issubclass(a, BaseModel)]
        table = cands[0] if cands else None
    return table


def _field(path: tuple) -> Any:
    keys = [p for p in path if not isinstance(p, int)]  # [[arrays]] of tables: their keys
    n = len(_section(tuple(keys))[0][1:-1].split("."))  # the keys naming the section
    table = _table_of(tuple(keys[:n]))
    if table is None or len(keys) <= n:
        return None
    return table.model_fields.get(keys[n])


def _extra(path: tuple) -> dict:
    field = _field(path)
    extra = getattr(field, "json_schema_extra", None) if field is not None else None
    return extra if isinstance(extra, dict) else {}


def _length(path: tuple) -> int | None:
    """The length a field's array must have, if its minimum and maximum agree."""
    field = _field(path)
    lengths = {getattr(m, a) for m in getattr(field, "metadata", []) if field is not None
               for a in ("min_length", "max_length") if getattr(m, a, None) is not None}
    return lengths.pop() if len(lengths) == 1 else None


def _bound_metadata(field: Any) -> list:
    """The range constraints of a field: its own, else its elements' (an array's items)."""
    if field is None:
        return []
    own = [m for m in field.metadata if any(hasattr(m, a) for a in ("gt", "ge", "lt", "le"))]
    if own:
        return own
    found: list = []

    def walk(tp: Any) -> None:
        for arg in get_args(tp):
            if isinstance(arg, FieldInfo):
                found.extend(arg.metadata)
            else:
                walk(arg)
        found.extend(m for m in getattr(tp, "__metadata__", ()) if not isinstance(m, type))

    walk(field.annotation)
    return [m for m in found if any(hasattr(m, a) for a in ("gt", "ge", "lt", "le"))]


def _unit(path: tuple) -> str:
    return str(_extra(path).get("unit", ""))


def _bounds(path: tuple, unit: str) -> str:
    """What a range-checked field allows, written as :func:`validation.in_range` writes it."""
    field = _field(path)
    low = high = None
    low_open = high_open = False
    for m in _bound_metadata(field):
        for attr in ("gt", "ge", "lt", "le"):
            v = getattr(m, attr, None)
            if v is None:
                continue
            if attr in ("gt", "ge"):
                low, low_open = v, attr == "gt"
            else:
                high, high_open = v, attr == "lt"
    if path[:2] == ("params", "inertia"):
        low, high = RANGES["inertia"]
    u = f" ({unit})" if unit else ""
    if low is not None and high is not None:
        return (f"in {'(' if low_open else '['}{low:.10g}, {high:.10g}"
                f"{')' if high_open else ']'}{u}")
    if low is not None:
        return f"{'>' if low_open else '>='} {low:.10g}{u}"
    if high is not None:
        return f"{'<' if high_open else '<='} {high:.10g}{u}"
    return "in range" + u


def _toml(value: Any) -> str:
    """A value as TOML writes it (``true``, not ``True``), cut for a message."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    if isinstance(value, str):
        return check.show(json.dumps(value))[1:-1]
    return check.show(value)


def json_schema() -> str:
    """The scenario file's JSON Schema, as text (the content of ``docs/scenario.schema.json``).

    Returns
    -------
    str
        Indented JSON, ending in a newline.
    """
    schema = ScenarioFile.model_json_schema()
    schema["$defs"]["WindTable"]["allOf"] = _wind_kinds_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["description"] = ("A slungload scenario file (TOML). Generated by "
                             "`python -m slungload.schema`; see docs/scenarios.md.")
    return json.dumps(schema, indent=2) + "\n"


if __name__ == "__main__":  # pragma: no cover
    import sys

    path = "docs/scenario.schema.json"
    if sys.argv[1:] == ["--check"]:
        with open(path, encoding="utf-8") as fh:
            ok = fh.read() == json_schema()
        print(f"{path}: {'up to date' if ok else 'out of date; run python -m slungload.schema'}")
        sys.exit(0 if ok else 1)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(json_schema())
    print(f"wrote {path}")
