"""Hypothesis strategies and helpers for tests/test_fuzz.py.

Everything here is test support: a small TOML writer (the standard library only reads
TOML), mutations of the built-in scenario files, each tagged with the outcome the input
contract demands, and a runner that calls a function in a forked child with a time limit
and a memory cap, so that a hang or a runaway allocation is reported instead of stopping
the suite.

Expectations:

``REFUSE``
    Bad input: the only acceptable outcome is a one-line refusal (exit 2 or ValueError)
    with nothing written.
``ACCEPT``
    Valid input: the run must complete or stop on a named flight event.
``ANY``
    Odd but not clearly invalid (a huge or tiny magnitude): any of the three well-formed
    outcomes, but never a traceback, a hang or a partial file.
"""

from __future__ import annotations

import copy
import datetime as _dt
import io
import math
import os
import pickle
import re
import resource
import select
import signal
import time
import tomllib
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import resources
from typing import Any

from hypothesis import strategies as st

from slungload.schema import NAME_PATTERN

REFUSE, ACCEPT, ANY = "refuse", "accept", "any"


def combine(*expects: str) -> str:
    """The expectation of several changes at once: refuse wins, then any."""
    if REFUSE in expects:
        return REFUSE
    if ANY in expects:
        return ANY
    return ACCEPT


# ----------------------------------------------------------------------------- TOML writer
class Raw:
    """A TOML value written as given (datetimes and other literals)."""

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return f"Raw({self.text!r})"


_BARE = set("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-")


def toml_string(s: str) -> str:
    out = ['"']
    for ch in s:
        o = ord(ch)
        if ch == '"':
            out.append('\\"')
        elif ch == "\\":
            out.append("\\\\")
        elif o < 0x20 or o == 0x7F:
            out.append(f"\\u{o:04x}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def toml_key(k: str) -> str:
    return k if k and all(c in _BARE for c in k) else toml_string(k)


def toml_value(v: Any) -> str:
    if isinstance(v, Raw):
        return v.text
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return toml_string(v)
    if isinstance(v, _dt.datetime | _dt.date | _dt.time):
        return v.isoformat()
    if isinstance(v, list | tuple):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{toml_key(k)} = {toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"cannot write {type(v).__name__} as TOML")


def dump_toml(doc: dict) -> str:
    """A TOML document: top-level plain keys first, then one [section] per table."""
    lines = [f"{toml_key(k)} = {toml_value(v)}" for k, v in doc.items() if not isinstance(v, dict)]
    for k, v in doc.items():
        if isinstance(v, dict):
            lines.append(f"\n[{toml_key(k)}]")
            lines += [f"{toml_key(kk)} = {toml_value(vv)}" for kk, vv in v.items()]
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------- scenarios
def _load_builtins() -> dict[str, str]:
    files = resources.files("slungload.scenarios")
    return {p.name[:-5]: p.read_text(encoding="utf-8")
            for p in sorted(files.iterdir(), key=lambda p: p.name) if p.name.endswith(".toml")}


#: name -> TOML text of each built-in scenario (read only).
BUILTIN_TEXT: dict[str, str] = _load_builtins()
BUILTIN_DOC: dict[str, dict] = {k: tomllib.loads(v) for k, v in BUILTIN_TEXT.items()}
BUILTIN_NAMES = tuple(BUILTIN_TEXT)

SECTIONS = ("scenario", "params", "initial", "trajectory", "controller", "shaper")

# field kinds: "float" a number, "int" an integer, "vec3" three numbers, "gain" a number or
# three, "mat2"/"mat3" (K, 2)/(K, 3) arrays, "vecK" K numbers, "bool" a boolean
SCENARIO_FIELDS = {"duration": "float", "control_rate": "float", "substeps": "int"}
PARAM_FIELDS = {f: "float" for f in ("m", "m_load", "arm_length", "cable_length", "g", "k_l",
                                     "k_r", "C_T", "C_Q", "rho", "prop_radius",
                                     "rotor_speed_min", "rotor_speed_max")}
PARAM_FIELDS["inertia"] = "vec3"
INITIAL_FIELDS = {"position": "vec3", "yaw": "float", "alpha": "float", "beta": "float"}
TRAJ_FIELDS = {
    "hover": {"position": "vec3", "yaw": "float", "duration": "float"},
    "takeoff": {"duration": "float", "z0": "float"},
    "linear": {"duration": "float", "velocity": "vec3", "offset": "vec3"},
    "circle": {"radius": "float", "center": "vec3", "omega": "float", "duration": "float",
               "phase": "float"},
    "line_curve_line": {"start": "vec3", "first_leg": "float", "radius": "float",
                        "second_leg": "float", "speed": "float", "hold": "float"},
    "square": {"corners": "mat2", "z": "float", "speed": "float", "hold": "float"},
    "waypoints": {"points": "mat3", "times": "vec3", "yaw": "float", "hold": "float"},
}
#: a valid [trajectory] table of the one kind no built-in scenario uses
WAYPOINTS = {"kind": "waypoints", "points": [[0.0, 0.0, 2.0], [1.0, 0.0, 2.0], [1.0, 1.0, 2.5]],
             "times": [0.0, 2.0, 4.0], "hold": 1.0}
SHAPER_FIELDS = {"damping": "float", "frequency": "float"}
GAIN_FIELDS = {
    "mba": {"kp_pos": "gain", "kd_pos": "gain", "kp_att": "gain", "kd_att": "gain",
            "max_tilt_deg": "float", "setpoint_rate_limit": "float",
            "setpoint_accel_limit": "float"},
    "pid": {"kp_pos": "gain", "ki_pos": "gain", "kd_pos": "gain", "kp_att": "gain",
            "ki_att": "gain", "kd_att": "gain", "max_tilt_deg": "float",
            "i_limit_pos": "float", "i_limit_att": "float", "torque_scaled": "bool"},
}
STRING_FIELDS = {
    ("scenario", "name"): None, ("scenario", "description"): None,
    ("scenario", "model"): ("newton_euler", "lagrange"),
    ("controller", "kind"): ("mba", "pid"),
    ("controller", "gains"): ("tuned", "paper"),
    ("trajectory", "kind"): tuple(TRAJ_FIELDS),
    ("shaper", "kind"): ("zv", "mzv", "zvd", "zvdd", "zvddd", "ei", "ei2", "ei3"),
}
#: allowed keys of the sections whose keys the loader checks itself
SECTION_KEYS = {
    "scenario": ("name", "description", "duration", "control_rate", "substeps", "model"),
    "params": tuple(PARAM_FIELDS),
    "initial": tuple(INITIAL_FIELDS),
    "controller": ("kind", "gains"),
    "shaper": ("kind", "damping", "frequency"),
}

DATETIMES = (Raw("1979-05-27T07:32:00Z"), Raw("1979-05-27"), Raw("07:32:00"),
             Raw("1979-05-27T00:32:00.999999-07:00"))
BIG_INTS = (10**400, -(10**400))
#: odd but numeric values: any outcome is allowed, as long as it is well-formed
MAGNITUDES = (1e300, -1e300, 0, 0.0, -0.0, 1e-300, -1e-300, 5e-324, -1.0, 1e9, 2**63, 2**64)
INT_MAGNITUDES = (0, -1, 2**31, 2**62, 2**63, 2**64)


@dataclass
class Case:
    """A generated scenario file and what must become of it."""

    text: str | None  # TOML text (None: ``data`` holds raw bytes)
    expect: str
    why: str
    data: bytes | None = None
    notes: list[str] = field(default_factory=list)

    def bytes(self) -> bytes:
        return self.data if self.data is not None else self.text.encode("utf-8")

    def show(self, limit: int = 3000) -> str:
        t = self.text if self.text is not None else repr(self.data[:limit])
        return t if len(t) <= limit else t[:limit] + f"... [{len(t)} chars]"


# ----------------------------------------------------------------------------- values
def _short_text(min_size: int = 0, max_size: int = 12) -> st.SearchStrategy[str]:
    return st.text(st.characters(exclude_categories=("Cs",)), min_size=min_size,
                   max_size=max_size)


def long_strings() -> st.SearchStrategy[str]:
    """Strings long enough that echoing them whole breaks the 400-character line."""
    return st.builds(lambda n, c: c * n, st.integers(401, 6000), st.sampled_from("x9é\"{"))


def strings() -> st.SearchStrategy[str]:
    return st.one_of(
        _short_text(),
        st.sampled_from(["1.0", "1", "nan", "inf", "1e3", "", " ", "true", "0x10", "[1, 2, 3]"]),
        long_strings(),
    )


FINITE = st.floats(min_value=-10.0, max_value=10.0, allow_nan=False)


def wrong_scalar() -> st.SearchStrategy[Any]:
    """Not a number: booleans, strings, arrays, tables, datetimes."""
    return st.one_of(
        st.booleans(),
        strings(),
        st.lists(FINITE, max_size=3),
        st.lists(st.booleans(), min_size=1, max_size=3),
        st.dictionaries(st.sampled_from(["a", "value", "x"]), FINITE, max_size=2),
        st.sampled_from(DATETIMES),
    )


def nested(depth: int, leaf: Any = 1.0) -> Any:
    v: Any = leaf
    for _ in range(depth):
        v = [v]
    return v


def wrong_vector(n: int) -> st.SearchStrategy[Any]:
    """Not ``n`` numbers: wrong length, booleans or strings inside, deeper nesting, a table."""
    good = [1.0, 0.5, 2.0, 3.0, 4.0, 5.0][:n]

    def with_elem(pos: int, value: Any) -> list:
        v = list(good)
        v[pos % n] = value
        return v

    return st.one_of(
        st.integers(0, 7).filter(lambda k: k != n).map(lambda k: [1.0] * k),
        st.builds(with_elem, st.integers(0, n - 1),
                  st.one_of(st.booleans(), strings(), st.sampled_from(DATETIMES),
                            st.lists(FINITE, min_size=1, max_size=2),
                            st.just({"x": 1.0}))),
        st.lists(st.booleans(), min_size=n, max_size=n),
        st.lists(st.sampled_from(["0", "1.0", "2"]), min_size=n, max_size=n),
        st.integers(2, 40).map(lambda d: nested(d, good)),
        FINITE,
        st.booleans(),
        strings(),
        st.just({"x": 0.0, "y": 0.0, "z": 2.0}),
    )


def wrong_matrix(cols: int) -> st.SearchStrategy[Any]:
    base = [[0.0, 0.0, 3.0][:cols], [3.0, 0.0, 3.0][:cols], [3.0, 3.0, 3.0][:cols]]

    def elem(i: int, j: int, value: Any) -> list:
        m = copy.deepcopy(base)
        m[i % 3][j % cols] = value
        return m

    return st.one_of(
        st.builds(elem, st.integers(0, 2), st.integers(0, cols - 1),
                  st.one_of(st.booleans(), strings(), st.just(math.nan), st.just(math.inf))),
        st.integers(0, 5).filter(lambda k: k != cols).map(lambda k: [[1.0] * k, [2.0] * k]),
        st.just([[1.0, 2.0][: cols - 1] + [1.0], [1.0]]),  # ragged
        st.just([]),
        st.lists(FINITE, min_size=cols, max_size=cols),  # one level too shallow
        st.integers(2, 30).map(lambda d: nested(d, base)),
        FINITE,
        strings(),
        st.booleans(),
    )


def junk_elements(kind: str) -> st.SearchStrategy[Any]:
    """The right shape, but booleans or (numeric) strings where the numbers belong."""
    cols = {"vec3": 3, "mat2": 2, "mat3": 3}[kind]
    junk = st.one_of(st.booleans(), st.sampled_from(["0", "1.5", "2", "x", ""]))
    row = st.builds(lambda i, v: [v if j == i else float(j) for j in range(cols)],
                    st.integers(0, cols - 1), junk)
    all_junk = st.one_of(st.lists(st.booleans(), min_size=cols, max_size=cols),
                         st.lists(st.sampled_from(["0", "1", "2.5"]), min_size=cols,
                                  max_size=cols))
    if kind == "vec3":
        return st.one_of(row, all_junk)
    base = [[0.0, 0.0, 2.0][:cols], [1.0, 0.0, 2.0][:cols], [1.0, 1.0, 2.5][:cols]]
    return st.one_of(st.builds(lambda i, r: base[:i] + [r] + base[i + 1:], st.integers(0, 2), row),
                     all_junk.map(lambda r: [r, r, r]))


def nonfinite_for(kind: str) -> st.SearchStrategy[Any]:
    bad = st.sampled_from([math.nan, math.inf, -math.inf])
    if kind == "vec3":
        return st.builds(lambda i, v: [v if j == i else 1.0 for j in range(3)],
                         st.integers(0, 2), bad)
    if kind in ("mat2", "mat3"):
        cols = 2 if kind == "mat2" else 3
        return st.builds(lambda v: [[0.0] * cols, [v] + [1.0] * (cols - 1)], bad)
    return bad


def wrong_for(kind: str) -> st.SearchStrategy[Any]:
    """A value of the wrong type (or shape) for a field of this kind: must be refused."""
    if kind == "float":
        return st.one_of(wrong_scalar(), st.sampled_from(BIG_INTS))
    if kind == "int":
        return st.one_of(wrong_scalar(), st.sampled_from([1.0, 1.5, 2.0, -0.5]),
                         st.sampled_from(BIG_INTS))
    if kind == "gain":
        return st.one_of(
            st.booleans(), strings(), st.sampled_from(DATETIMES), st.sampled_from(BIG_INTS),
            st.just({"x": 1.0}),
            st.integers(0, 6).filter(lambda k: k != 3).map(lambda k: [1.0] * k),
            st.builds(lambda i, v: [v if j == i else 1.0 for j in range(3)],
                      st.integers(0, 2), st.one_of(st.booleans(), strings())),
            st.just([[1.0], [1.0], [1.0]]),
        )
    if kind == "bool":
        return st.one_of(strings(), st.just([True]), st.just({"x": True}))
    if kind == "vec3":
        return wrong_vector(3)
    if kind == "mat2":
        return wrong_matrix(2)
    if kind == "mat3":
        return wrong_matrix(3)
    raise AssertionError(kind)


def magnitude_for(kind: str) -> st.SearchStrategy[tuple[Any, str]]:
    """An absurd magnitude and its expectation (10**400 cannot be a float: refuse)."""
    if kind == "int":
        return st.one_of(st.sampled_from(INT_MAGNITUDES).map(lambda v: (v, ANY)),
                         st.sampled_from(BIG_INTS).map(lambda v: (v, REFUSE)))
    mags = st.one_of(st.sampled_from(MAGNITUDES).map(lambda v: (v, ANY)),
                     st.sampled_from(BIG_INTS).map(lambda v: (v, REFUSE)))
    if kind in ("float", "gain"):
        return mags
    if kind == "vec3":
        return st.builds(lambda i, m: ([m[0] if j == i else 1.0 for j in range(3)], m[1]),
                         st.integers(0, 2), mags)
    if kind in ("mat2", "mat3"):
        cols = 2 if kind == "mat2" else 3
        return st.builds(lambda m: ([[0.0] * cols, [m[0]] + [1.0] * (cols - 1)], m[1]), mags)
    if kind == "bool":
        return st.sampled_from([(0, ANY), (1, ANY)])
    raise AssertionError(kind)


# ----------------------------------------------------------------------------- mutations
def _fields(doc: dict) -> dict[str, list[tuple[tuple, str]]]:
    """The numeric fields a mutation may touch (present or not), by section."""
    kind = doc.get("trajectory", {}).get("kind")
    ckind = doc.get("controller", {}).get("kind", "mba")
    return {  # Hypothesis leans towards the first choices: the widest sections first
        "trajectory": [(("trajectory", k), t) for k, t in TRAJ_FIELDS[kind].items()],
        "gains": [(("controller", "gains", k), t) for k, t in GAIN_FIELDS[ckind].items()],
        "params": [(("params", k), t) for k, t in PARAM_FIELDS.items()],
        "initial": [(("initial", k), t) for k, t in INITIAL_FIELDS.items()],
        "scenario": [(("scenario", k), t) for k, t in SCENARIO_FIELDS.items()],
        "shaper": [(("shaper", k), t) for k, t in SHAPER_FIELDS.items()],
    }


@st.composite
def a_field(draw: st.DrawFn, doc: dict) -> tuple[tuple, str]:
    """A section first, then one of its fields, so that no section is starved."""
    by_section = _fields(doc)
    sec = draw(st.sampled_from(list(by_section)))
    return draw(st.sampled_from(by_section[sec]))


def set_path(doc: dict, path: tuple, value: Any) -> None:
    """Set a field, creating its section (and a [shaper] kind, a gains table) as needed."""
    sec = doc.setdefault(path[0], {})
    if path[0] == "shaper":
        sec.setdefault("kind", "zv")
    if len(path) == 3:  # controller.gains.<field>
        g = sec.get("gains")
        if not isinstance(g, dict):
            g = sec["gains"] = {}
        g[path[2]] = value
    else:
        sec[path[1]] = value


def _name(path: tuple) -> str:
    return f"[{path[0]}] " + ".".join(path[1:])


@st.composite
def base_doc(draw: st.DrawFn) -> tuple[str, dict]:
    name = draw(st.sampled_from(BUILTIN_NAMES))
    return name, copy.deepcopy(BUILTIN_DOC[name])


@st.composite
def mutated_scenario(draw: st.DrawFn) -> Case:
    """One built-in scenario with one mutation, tagged with the outcome it demands."""
    name, doc = draw(base_doc())
    if draw(st.integers(0, 3)) == 0:  # the PID controller's gains too
        doc["controller"] = {"kind": "pid", "gains": "tuned"}
    if draw(st.integers(0, 5)) == 0:  # and the waypoint spline
        doc["trajectory"] = copy.deepcopy(WAYPOINTS)
        doc.setdefault("initial", {})["position"] = [0.0, 0.0, 2.0]
        name += "+waypoints"
    op = draw(st.sampled_from([
        "valid", "wrong_type", "wrong_type", "wrong_type", "nonfinite", "magnitude",
        "magnitude", "vector_junk", "vector_junk", "string_field", "unknown_key",
        "unknown_section", "section_type", "delete", "plausible", "shaper",
    ]))
    expect, why = ACCEPT, f"{name}: unchanged"
    if op == "valid":
        pass
    elif op in ("wrong_type", "nonfinite", "magnitude"):
        path, kind = draw(a_field(doc))
        if op == "wrong_type":
            value, expect = draw(wrong_for(kind)), REFUSE
        elif op == "nonfinite":
            if kind == "bool":
                value = math.nan
            else:
                value = draw(nonfinite_for(kind))
            expect = REFUSE
        else:
            value, expect = draw(magnitude_for(kind))
        set_path(doc, path, value)
        why = f"{name}: {op} {_name(path)} = {toml_value(value)[:80]}"
    elif op == "vector_junk":
        vectors = [(p, k) for fields in _fields(doc).values() for p, k in fields
                   if k in ("vec3", "mat2", "mat3")]
        path, kind = draw(st.sampled_from(vectors))
        value = draw(junk_elements(kind))
        set_path(doc, path, value)
        expect, why = REFUSE, f"{name}: vector_junk {_name(path)} = {toml_value(value)[:80]}"
    elif op == "string_field":
        (sec, key), allowed = draw(st.sampled_from(sorted(STRING_FIELDS.items())))
        bad_type = draw(st.booleans())
        if bad_type:
            value = draw(st.one_of(FINITE, st.booleans(), st.lists(_short_text(), max_size=2),
                                   st.sampled_from(DATETIMES), st.sampled_from(BIG_INTS)))
            if key == "gains":  # a table is allowed there; a number, a boolean, ... not
                value = value if not isinstance(value, list) else 5
            expect = REFUSE
        else:
            value = draw(st.one_of(_short_text(0, 12), long_strings()))
            norm = value.strip().lower().replace("-", "_")
            if sec == "scenario" and key == "name":  # it names the output folder
                expect = ACCEPT if re.fullmatch(NAME_PATTERN, value) else REFUSE
            elif allowed is None:
                expect = ACCEPT if len(value) < 200 else ANY
            elif value in allowed or norm in allowed or any(norm.startswith(a) for a in allowed):
                expect = ANY
            else:
                expect = REFUSE
        if sec == "shaper":
            doc.setdefault("shaper", {})
        doc.setdefault(sec, {})[key] = value
        if sec == "controller" and key == "kind" and isinstance(value, str) and expect != REFUSE:
            expect = ANY
        why = f"{name}: string field [{sec}] {key} = {toml_value(value)[:80]}"
    elif op == "unknown_key":
        sec = draw(st.sampled_from(["scenario", "params", "initial", "trajectory", "controller",
                                    "shaper", "gains"]))
        allowed = (SECTION_KEYS.get(sec, ()) + ("kind",) +
                   tuple(TRAJ_FIELDS.get(doc["trajectory"].get("kind"), {})))
        if sec == "gains":
            allowed = tuple(GAIN_FIELDS["mba"]) + tuple(GAIN_FIELDS["pid"])
        key = draw(st.one_of(
            st.from_regex(r"[a-z_][a-z0-9_]{0,15}", fullmatch=True),
            _short_text(1, 10),
            st.sampled_from(["Duration", "duration ", "cable-length", "Kind", "__class__",
                             "points", "times", "inertia.x"]),
            long_strings(),
        ).filter(lambda k: k not in allowed))
        value = draw(st.one_of(FINITE, strings(), st.booleans()))
        if sec == "gains":
            doc["controller"]["gains"] = {key: value}
        else:
            if sec == "shaper":
                doc.setdefault("shaper", {"kind": "zv"})
            doc.setdefault(sec, {})[key] = value
        expect, why = REFUSE, f"{name}: unknown key {key[:60]!r} in [{sec}]"
    elif op == "unknown_section":
        key = draw(st.one_of(
            st.from_regex(r"[a-z_][a-z0-9_]{0,15}", fullmatch=True),
            _short_text(1, 10),
            st.sampled_from(["Scenario", "param", "controllers", "shapers", "initial ",
                             "trajectory.extra"]),
            long_strings(),
        ).filter(lambda k: k not in (*SECTIONS, "environment", "disturbance")))
        value = draw(st.one_of(st.just({"a": 1.0}), st.just({}), FINITE, strings(),
                               st.just([{"a": 1}])))
        doc[key] = value
        expect, why = REFUSE, f"{name}: unknown section or top-level key {key[:60]!r}"
    elif op == "section_type":
        sec = draw(st.sampled_from(SECTIONS))
        value = draw(st.one_of(FINITE, strings(), st.booleans(), st.lists(FINITE, max_size=3),
                               st.just([{"kind": "zv"}]), st.sampled_from(DATETIMES)))
        doc[sec] = value
        expect, why = REFUSE, f"{name}: [{sec}] replaced by {toml_value(value)[:60]}"
    elif op == "delete":
        what = draw(st.sampled_from(["trajectory", "controller", "trajectory.kind",
                                     "controller.kind", "shaper.kind"]))
        if what in ("trajectory", "controller"):
            del doc[what]
        elif what == "shaper.kind":
            doc["shaper"] = {"damping": 0.0}
        else:
            sec, key = what.split(".")
            doc[sec].pop(key, None)
        expect, why = REFUSE, f"{name}: {what} removed"
    elif op == "plausible":
        overrides = draw(st.dictionaries(
            st.sampled_from(["m", "m_load", "cable_length", "arm_length", "g"]),
            st.floats(0.1, 3.0), min_size=1, max_size=3))
        doc.setdefault("params", {}).update(overrides)
        expect, why = ANY, f"{name}: plausible [params] {overrides}"
    elif op == "shaper":
        kind = draw(st.sampled_from(["zv", "zvd", "mzv", "ei", "ei2", "ei3", "ZVD",
                                     "ei(v_tol=0.02)", "zvd(v_tol=0.1)", "ei(v_tol=nan)",
                                     "ei(v_tol=1)", "bogus", ""]))
        table: dict[str, Any] = {"kind": kind}
        expect = ACCEPT if kind in ("zv", "zvd", "mzv", "ei", "ei2", "ei3", "ZVD",
                                    "ei(v_tol=0.02)") else REFUSE
        if draw(st.booleans()):
            table["damping"] = draw(st.sampled_from([0.0, 0.05, 0.2]))
        if draw(st.booleans()):
            table["frequency"] = draw(st.sampled_from([1.0, 3.13, 10.0]))
        doc["shaper"] = table
        why = f"{name}: [shaper] {table}"
    text = dump_toml(doc)
    tomllib.loads(text)  # the writer itself must produce valid TOML
    return Case(text=text, expect=expect, why=why)


@st.composite
def corrupted_scenario(draw: st.DrawFn) -> Case:
    """A built-in file's text with a syntax-level change; refused when it no longer parses."""
    name = draw(st.sampled_from(BUILTIN_NAMES))
    text = BUILTIN_TEXT[name]
    op = draw(st.sampled_from(["insert", "delete", "truncate", "duplicate_line", "snippet",
                               "snippet", "bom", "bad_bytes", "crlf"]))
    pos = draw(st.integers(0, len(text)))
    if op == "insert":
        junk = draw(st.one_of(_short_text(1, 4),
                              st.sampled_from(list("[]{}=\"'#,.\n\\\t") + ["\x00", "\x7f"])))
        text = text[:pos] + junk + text[pos:]
    elif op == "delete":
        n = draw(st.integers(1, 6))
        text = text[:pos] + text[pos + n:]
    elif op == "truncate":
        text = text[:pos]
    elif op == "duplicate_line":
        lines = text.splitlines(keepends=True)
        i = draw(st.integers(0, len(lines) - 1))
        lines.insert(i, lines[i])
        text = "".join(lines)
    elif op == "snippet":
        snippet = draw(st.sampled_from([
            "[scenario\n", 'x = "unterminated\n', "= 1\n", "[[\n", "duration = = 1\n",
            "[scenario]\n[scenario]\n", "a.b = 1\na = 2\n", "key = 1979-13-45\n",
            "x = [1, 2\n", "x = {a = 1\n", "x = 1_\n", "x = 0xZZ\n", "x = 01\n",
            "x = .5\n", "x = 'a\nb'\n", "\ufeff", "x = \"\\q\"\n", "x = 1e\n",
        ]))
        line_starts = [0] + [i + 1 for i, c in enumerate(text) if c == "\n"]
        at = draw(st.sampled_from(line_starts))
        text = text[:at] + snippet + text[at:]
    elif op == "crlf":
        text = text.replace("\n", "\r\n")
    if op == "bom":
        return Case(text="\ufeff" + text, expect=ACCEPT, why=f"{name}: UTF-8 BOM before it",
                    data=b"\xef\xbb\xbf" + text.encode("utf-8"))
    if op == "bad_bytes":
        raw = draw(st.sampled_from([b"\xff\xfe", b"\xc3\x28", b"\x80", b"\xed\xa0\x80"]))
        enc = text.encode("utf-8")
        data = enc[:pos] + raw + enc[pos:]
        if draw(st.booleans()):
            data = text.encode("utf-16")
        return Case(text=None, data=data, expect=REFUSE, why=f"{name}: not UTF-8 ({op})")
    try:
        tomllib.loads(text.removeprefix("\ufeff"))  # a byte-order mark first is fine
    except (tomllib.TOMLDecodeError, ValueError):
        expect = REFUSE
    else:
        expect = ACCEPT if text == BUILTIN_TEXT[name] else ANY
    return Case(text=text, expect=expect, why=f"{name}: {op} at {pos}")


# ----------------------------------------------------------------------------- fork runner
@dataclass
class Outcome:
    """What a call in a forked child did."""

    value: Any = None  # what the function returned (pickled back)
    exc_type: str | None = None
    exc_mro: tuple[str, ...] = ()
    exc_msg: str = ""
    tb: str = ""
    hang: bool = False
    crash: str | None = None  # the child died without reporting (signal, OOM)
    seconds: float = 0.0

    def describe(self) -> str:
        if self.hang:
            return f"HANG (no result after {self.seconds:.1f} s)"
        if self.crash:
            return f"CRASH ({self.crash})"
        if self.exc_type:
            return f"{self.exc_type}: {self.exc_msg[:300]}"
        return f"returned {self.value!r}"[:400]


def _memory_cap(extra_bytes: int) -> None:
    try:
        with open("/proc/self/status") as fh:
            vm = next(int(line.split()[1]) * 1024 for line in fh if line.startswith("VmSize:"))
    except (OSError, StopIteration):
        return
    limit = vm + extra_bytes
    try:
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    except (ValueError, OSError):
        pass


def run_forked(fn: Callable[[], Any], timeout: float, cwd: str | None = None,
               memory: int = 3 << 30) -> Outcome:
    """Call ``fn()`` in a forked child (cwd ``cwd``, address space capped) with a time limit.

    The child inherits the parent's warm state (compiled code loaded), so a call costs a
    few milliseconds more than calling it directly, and a hang is killed after ``timeout``
    seconds instead of stopping the suite.
    """
    r, w = os.pipe()
    t0 = time.monotonic()
    pid = os.fork()
    if pid == 0:  # child
        code = 0
        try:
            os.close(r)
            if cwd is not None:
                os.chdir(cwd)
            _memory_cap(memory)
            try:
                out = Outcome(value=fn())
            except BaseException as exc:  # noqa: BLE001 - everything is reported
                out = Outcome(exc_type=type(exc).__name__,
                              exc_mro=tuple(c.__name__ for c in type(exc).__mro__),
                              exc_msg=str(exc)[:5000], tb=traceback.format_exc()[-5000:])
            try:
                payload = pickle.dumps(out)
            except Exception as exc:  # noqa: BLE001
                payload = pickle.dumps(Outcome(exc_type="PicklingError", exc_msg=str(exc)))
            with os.fdopen(w, "wb") as fh:
                fh.write(payload)
        except BaseException:  # noqa: BLE001
            code = 3
        finally:
            os._exit(code)
    os.close(w)
    buf = io.BytesIO()
    deadline = t0 + timeout
    hang = False
    with os.fdopen(r, "rb", buffering=0) as fh:
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                hang = True
                break
            ready, _, _ = select.select([fh], [], [], left)
            if not ready:
                continue
            chunk = fh.read(1 << 20)
            if not chunk:
                break
            buf.write(chunk)
    if hang:
        os.kill(pid, signal.SIGKILL)
    _, status = os.waitpid(pid, 0)
    seconds = time.monotonic() - t0
    if hang:
        return Outcome(hang=True, seconds=seconds)
    data = buf.getvalue()
    if not data:
        why = (f"signal {os.WTERMSIG(status)}" if os.WIFSIGNALED(status)
               else f"exit status {os.WEXITSTATUS(status)}")
        return Outcome(crash=why, seconds=seconds)
    out = pickle.loads(data)
    out.seconds = seconds
    return out


# ----------------------------------------------------------------------------- known traps
#: The scenario the traps are appended to: a hover, no [initial].
TRAP_BASE = """\
[scenario]
name = "trap"
[trajectory]
kind = "hover"
position = [0.0, 0.0, 2.0]
[controller]
kind = "mba"
"""

#: Input that was once accepted and did nothing, or something else than meant: (why,
#: TOML appended to :data:`TRAP_BASE`, expectation, the warning stderr must carry for an
#: accepted case or None).
TRAPS = (
    ("a wind on a load with no drag", '[environment]\nwind = { kind = "constant", '
     'velocity = [5.0, 0.0, 0.0] }\n', ACCEPT, "[load] drag_coefficient"),
    ("a wind on a load with drag", '[load]\ndrag_coefficient = 0.47\ndiameter = 0.2\n'
     '[environment]\nwind = { kind = "constant", velocity = [5.0, 0.0, 0.0] }\n', ACCEPT,
     None),
    ("a hybrid cable beside a winch", '[cable]\nmodel = "hybrid"\n[winch]\nreference = '
     '[[0.0, 1.0], [1.0, 1.2]]\n', REFUSE, None),
    ("a restitution beside a winch", '[cable]\nrestitution = 0.5\n[winch]\nreference = '
     '[[0.0, 1.0]]\n', REFUSE, None),
    ("yaw = 90 meant in degrees", "[initial]\nyaw = 90\n", ACCEPT, "[initial] yaw = 90 rad"),
    ("a gust's amplitude as one number", '[environment]\nwind = { kind = "gust", '
     'amplitude = 4.0 }\n', REFUSE, None),
    ("a misspelt wind key", '[environment]\nwind = { kind = "constant", sped = 3.0 }\n',
     REFUSE, None),
    ("a yaw in a wind", '[environment]\nwind = { kind = "dryden", yaw = 1.0 }\n', REFUSE,
     None),
    ("the deprecated heading", '[environment]\nwind = { kind = "dryden", heading = 30.0 }\n'
     '[load]\ndrag_coefficient = 0.47\n', ACCEPT, "heading is deprecated"),
    ("heading_deg", '[environment]\nwind = { kind = "dryden", heading_deg = 30.0 }\n'
     '[load]\ndrag_coefficient = 0.47\n', ACCEPT, None),
    ("a negative impulse time", '[[disturbance]]\nat = -1.0\nimpulse = [0.1, 0.0, 0.0]\n',
     REFUSE, None),
)

#: Command lines of the same kind: (why, argv, expectation).
CLI_TRAPS = (
    ("an empty --plot", ["shaper", "zvd", "--frequency", "3", "--plot", ""], REFUSE),
    ("an unknown --case", ["verify", "--case", "kik"], REFUSE),
    ("a blank --model", ["run", "hover", "--model", " ", "--duration", "0.05"], REFUSE),
)
