"""The defects found by trying the project as a new user would, one test each.

Each case is from the reliability issue's list. The contract (docs/conventions.md): bad
input gets one line naming the field and what is allowed, exit status 2 (``ValueError`` in
Python) and nothing written; a run completes or stops on a named event with its files
written.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from conftest import assert_one_error_line, cli

import slungload as sl
from slungload.control import registry
from slungload.scenario import ScenarioError, load_scenario, run_scenario
from slungload.sim.limits import (
    INITIAL_ANGLE_MAX,
    MAX_SUBSTEPS,
    MIN_CONTROL_RATE,
    available_memory,
)

HOVER = """\
[scenario]
name = "h"
duration = 0.2

[params]
{params}

[initial]
{initial}

[trajectory]
kind = "hover"
position = [0.0, 0.0, 2.0]
{trajectory}

[controller]
kind = "{controller}"
{gains}
"""


def hover_toml(params: str = "", initial: str = "", trajectory: str = "", gains: str = "",
               controller: str = "mba") -> str:
    return HOVER.format(params=params, initial=initial, trajectory=trajectory, gains=gains,
                        controller=controller)


def refused(tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str,
            *needles: str) -> str:
    """Run a scenario text; it must be refused in one line and write nothing."""
    path = tmp_path / "s.toml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    rc, stdout, err = cli(["run", str(path), "--out", str(out)], capsys)
    line = assert_one_error_line(rc, stdout, err, *needles)
    assert not out.exists()
    assert len(line) < 400
    with pytest.raises(ValueError):
        load_scenario(path)
    return line


# ------------------------------------------------------------------ numbers are numbers
@pytest.mark.parametrize(("field", "value"), [
    ("cable_length", "true"), ("cable_length", '"1.5"'), ("m_load", '"0.3"'),
    ("m", "[0.65]"), ("g", "{ value = 9.8 }"),
])
def test_a_number_field_takes_only_a_number(tmp_path, capsys, field, value):
    refused(tmp_path, capsys, hover_toml(params=f"{field} = {value}"),
            f"[params] {field} = ", "must be a number")


def test_a_trajectory_number_refuses_a_string(tmp_path, capsys):
    text = hover_toml().replace('kind = "hover"\nposition = [0.0, 0.0, 2.0]',
                                'kind = "linear"\nspeed = "0.8"')
    refused(tmp_path, capsys, text, "[trajectory]", "speed")


@pytest.mark.parametrize("value", [True, "1.5", None, [1.0], 1 + 0j])
def test_params_refuse_non_numbers_in_python(value):
    with pytest.raises(sl.ParamError, match=r"^cable_length = .*: must be a real number"):
        sl.Params.sadr2014(cable_length=value)


def test_an_integer_beyond_the_float_range_is_refused(tmp_path, capsys):
    huge = "1" + "0" * 400  # TOML integers have no size limit
    for text, needle in [
        (hover_toml(params=f"m = {huge}"), "[params] m = 1000"),
        (hover_toml(initial=f"yaw = {huge}"), "[initial] yaw = 1000"),
        (hover_toml().replace("duration = 0.2", f"duration = {huge}"), "[scenario] duration"),
        (hover_toml(gains=f"gains = {{ kp_att = {huge} }}"), "kp_att = 1000"),
        (hover_toml(params=f"inertia = [0.0075, 0.0075, {huge}]"), "[params] inertia[2]"),
    ]:
        line = refused(tmp_path, capsys, text, needle)
        assert "float" in line
    with pytest.raises(sl.ParamError, match="too large for a float"):
        sl.Params.sadr2014(m=10**400)


@pytest.mark.parametrize(("text", "needles"), [
    (hover_toml(gains='gains = { torque_scaled = "no" }', controller="pid"),
     ("torque_scaled", "true or false")),
    (hover_toml(gains="gains = { torque_scaled = [] }", controller="pid"),
     ("torque_scaled", "true or false")),
    (hover_toml(gains="gains = { kp_att = true }"), ("kp_att = True", "number")),
    (hover_toml(params='inertia = [1.0, "2", 3.0]'), ("[params] inertia[1]", "a number")),
    (hover_toml(params='inertia = ["a", "b", "c"]'), ("[params] inertia[0]", "a number")),
    (hover_toml(initial="yaw = nan"), ("[initial] yaw = nan", "finite")),
])
def test_nonsense_is_not_silently_accepted(tmp_path, capsys, text, needles):
    line = refused(tmp_path, capsys, text, *needles)
    assert "could not convert" not in line and "index" not in line


@pytest.mark.parametrize("kwargs", [
    {"dt": "0.001"}, {"duration": "10"}, {"substeps": True}, {"duration": True},
])
def test_simulate_refuses_strings_and_booleans(params, kwargs):
    args = {"model": params, "controller": [params.hover_thrust, 0, 0, 0], "duration": 0.1}
    args.update(kwargs)
    name = next(iter(kwargs))
    with pytest.raises(ValueError, match=rf"^{name} = "):
        sl.simulate(**args)


def test_gain_switches_take_only_booleans():
    assert registry.make_gains("pid", {"torque_scaled": False}).torque_scaled is False
    for bad in ("no", [], 1, None):
        with pytest.raises(ValueError, match="torque_scaled = .*: must be true or false"):
            registry.make_gains("pid", {"torque_scaled": bad})


# ------------------------------------------------------------------ the Python API
def test_run_scenario_takes_a_plain_function(params):
    hover = np.array([params.hover_thrust, 0.0, 0.0, 0.0])
    res = run_scenario("hover", controller=lambda t, state, ref: hover, duration=0.5)
    assert res.completed and res.controller == "function"
    # the load hangs under a quadrotor held by its weight's thrust: nothing moves
    np.testing.assert_allclose(res.state[:, 2], 2.0, atol=1e-9)


def test_run_scenario_names_what_a_controller_may_be():
    from slungload.control.registry import CONTROLLERS

    names = ", ".join(CONTROLLERS)  # every registered one, in order
    assert names.startswith("mba, pid")
    with pytest.raises(ScenarioError, match=rf"controller = 5: allowed are a name \({names}\), "
                                            "a Controller, a function"):
        run_scenario("hover", controller=5)
    with pytest.raises(ScenarioError, match=rf"^controller = 'lqr2': allowed are {names}"):
        run_scenario("hover", controller="lqr2")


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"scenario": 123}, r"^scenario = 123: expected a built-in name"),
    ({"scenario": "hover", "shaper": {"damping": 0.1}}, r"^shaper = .*missing 'kind'"),
    ({"scenario": "hover", "gains": 5}, r"gains = 5"),
    ({"scenario": "hover", "duration": "1"}, r"^duration = '1': must be a real number"),
    ({"scenario": "hover", "model": 3}, r"^model = 3: allowed are"),
])
def test_run_scenario_raises_value_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        run_scenario(**kwargs)


# ------------------------------------------------------------------ ranges and limits
def test_a_control_rate_too_low_is_refused_with_the_reason(tmp_path, capsys):
    text = hover_toml().replace("duration = 0.2", "duration = 1.0\ncontrol_rate = 3.0")
    refused(tmp_path, capsys, text, "[scenario] control_rate = 3.0", "must be in [50, 100000] (Hz)",
            "slower, the tuned loops go unstable")


@pytest.mark.parametrize(("dt", "stable"), [(1.0 / MIN_CONTROL_RATE, True),
                                            (2.0 / MIN_CONTROL_RATE, False)])
def test_the_control_rate_limit_is_where_the_tuned_loops_stop_being_stable(params, dt, stable):
    """The reason for MIN_CONTROL_RATE: the linearised sampled closed loop (tuned PID) at
    hover is stable at 50 Hz and unstable at 25 Hz."""
    from slungload.analysis import closed_loop_modes

    ctrl = registry.make_controller("pid", params, "tuned", dt=dt)
    modes = closed_loop_modes(params, ctrl, dt=dt)
    assert modes.is_asymptotically_stable is stable


def test_initial_cable_angles_are_checked_with_their_range(tmp_path, capsys):
    line = refused(tmp_path, capsys, hover_toml(initial="alpha = 2.0"),
                   "[initial] alpha = 2.0", f"{INITIAL_ANGLE_MAX:.10g}) (rad)")
    assert "slack" not in line
    refused(tmp_path, capsys, hover_toml(initial="beta = -1.5"), "[initial] beta = -1.5")
    res = run_scenario(_write(tmp_path, hover_toml(initial="beta = 1.4")))
    assert res.completed  # 80 deg is inside the range and flies
    # each angle inside, but together a swing of 89.6 deg: the load nearly level
    with pytest.raises(ScenarioError, match=r"the swing arccos\(cos alpha cos beta\) = 89.56 deg "
                                            "must be < 85 deg"):
        run_scenario(_write(tmp_path, hover_toml(initial="alpha = 1.4835\nbeta = -1.4835")))


def test_substeps_have_a_cap(tmp_path, capsys, params):
    text = hover_toml().replace("duration = 0.2", "duration = 0.2\nsubsteps = 10000000")
    refused(tmp_path, capsys, text, "[scenario] substeps = 10000000",
            f"must be in [1, {MAX_SUBSTEPS}]")
    with pytest.raises(ValueError, match="substeps = 10000000: must be at most 1000"):
        sl.simulate(params, [params.hover_thrust, 0, 0, 0], None, 0.01, substeps=10**7)


def test_a_run_too_long_for_the_machine_is_refused_up_front(tmp_path, capsys):
    rc, out, err = cli(["run", "hover", "--duration", "1e9", "--out", str(tmp_path / "o")],
                       capsys)
    assert_one_error_line(rc, out, err, "duration = 1e+09", "GB")
    rc, out, err = cli(["run", "hover", "--duration", "2e5", "--sample-rate", "1000",
                        "--out", str(tmp_path / "o")], capsys)
    # 2e8 samples: about 60 GB of arrays, and a 170 GB trajectory.csv at 1 kHz
    assert_one_error_line(rc, out, err, "duration = 2", "GB")
    assert not (tmp_path / "o").exists()
    p = sl.Params.sadr2014()
    with pytest.raises(ValueError, match=r"duration = 1e\+09 s: 1e\+12 control periods .* "
                                         "exceed the limit of 1e\\+09 RK4 steps"):
        sl.simulate(p, [p.hover_thrust, 0, 0, 0], None, 1e9)
    avail = available_memory()
    if avail is not None and avail < 100e9:  # past the RK4-step limit on bigger machines
        duration = 2.0 * avail / (8.0 * (13 + 26)) * 1e-3  # twice the memory, at 1 kHz
        with pytest.raises(ValueError, match=r"s: the run would need .* GiB of memory and "):
            sl.simulate(p, [p.hover_thrust, 0, 0, 0], None, duration)


def test_parameters_beyond_their_ranges_are_refused(tmp_path, capsys):
    """Absurd magnitudes that would overflow or underflow the derived constants."""
    for field, value in (("prop_radius", 1e-300), ("rotor_speed_max", 1e300), ("C_T", 1e-320),
                         ("g", 1e308), ("cable_length", 1e-300)):
        low, high = sl.params.RANGES[field]
        with pytest.raises(sl.ParamError, match=rf"^{field} = .*: must be in \[{low:g}, "):
            sl.Params.sadr2014(**{field: value})
        refused(tmp_path, capsys, hover_toml(params=f"{field} = {value!r}"),
                f"[params] {field} = ", f"must be in [{low:.10g}, {high:.10g}]")


def test_a_weight_the_rotors_cannot_lift_names_the_masses():
    with pytest.raises(sl.ParamError, match=r"not the weight .* lighten m \(650.0 kg\)"):
        sl.Params.sadr2014(m=650)  # grams typed as kilograms


def test_model_names_in_a_file_are_loose(tmp_path, capsys):
    text = hover_toml().replace('duration = 0.2', 'duration = 0.2\nmodel = "Lagrange"')
    assert load_scenario(_write(tmp_path, text)).model == "lagrange"
    refused(tmp_path, capsys, text.replace("Lagrange", "euler"),
            '[scenario] model = \'euler\': allowed are newton_euler, lagrange')


def test_scenario_names_cannot_leave_the_output_folder(tmp_path, capsys):
    for name in ("../escape", "/abs", "a\\nb", "x" * 65):
        text = hover_toml().replace('name = "h"', f'name = "{name}"')
        refused(tmp_path, capsys, text, "[scenario] name = ", "it names the output folder")


# ------------------------------------------------------------------ files and messages
def test_deeply_nested_arrays_are_refused(tmp_path, capsys):
    text = hover_toml(params="inertia = " + "[" * 5000 + "]" * 5000)
    refused(tmp_path, capsys, text, "s.toml")


def test_a_huge_unknown_key_is_not_echoed_whole(tmp_path, capsys):
    key = "k" * 10_000_000
    line = refused(tmp_path, capsys, hover_toml(params=f"{key} = 1"), "[params] unknown key")
    assert len(line) < 400


def test_a_byte_order_mark_is_fine(tmp_path):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + hover_toml().encode("utf-8"))
    assert run_scenario(path).completed


def test_a_folder_or_a_missing_file_as_the_scenario(tmp_path, capsys):
    (tmp_path / "dir.toml").mkdir()
    rc, out, err = cli(["run", str(tmp_path / "dir.toml")], capsys)
    assert_one_error_line(rc, out, err, "is a folder")
    rc, out, err = cli(["run", str(tmp_path / "nope.toml")], capsys)
    assert_one_error_line(rc, out, err, "not found")


def test_shaper_errors_name_the_file_and_section(tmp_path, capsys):
    text = hover_toml() + '\n[shaper]\nkind = "zvdx"\n'
    refused(tmp_path, capsys, text, "s.toml: [shaper]", "'zvdx' is unknown", "known kinds")


def test_names_are_taken_as_a_user_types_them(tmp_path, capsys):
    rc, out, err = cli(["shaper", "2-hump ei", "--cable-length", "1", "--json"], capsys)
    assert rc == 0, err
    ei2 = json.loads(out)
    rc, out, _ = cli(["shaper", "ei2", "--cable-length", "1", "--json"], capsys)
    assert json.loads(out) == ei2
    assert load_scenario("line-curve-line").name == "line_curve_line"
    assert load_scenario("Line Curve Line").source == "line_curve_line"
    rc, out, err = cli(["run", "hover", "--controller", "PID", "--duration", "0.1",
                        "--out", str(tmp_path / "o")], capsys)
    assert rc == 0, err


def test_a_run_whose_metrics_cannot_be_written_leaves_nothing(tmp_path, capsys):
    out = tmp_path / "o"
    (out / "metrics.json").mkdir(parents=True)
    rc, stdout, err = cli(["run", "hover", "--duration", "0.1", "--out", str(out)], capsys)
    assert_one_error_line(rc, stdout, err, "metrics.json")
    assert sorted(p.name for p in out.iterdir()) == ["metrics.json"]


def test_write_files_is_all_or_nothing(tmp_path):
    from slungload.results import write_atomic, write_files

    def fail(path: Path) -> None:
        raise OSError("disk full")

    out = tmp_path / "a" / "b"
    with pytest.raises(OSError, match="disk full"):
        write_files(out, {"one.txt": lambda p: write_atomic(p, "1"), "two.txt": fail})
    assert not (tmp_path / "a").exists()  # the folders it created are gone too
    written = write_files(out, {"one.txt": lambda p: write_atomic(p, "1")})
    assert [p.read_text() for p in written] == ["1"]
    assert sorted(p.name for p in out.iterdir()) == ["one.txt"]


def test_verify_leaves_no_figure_when_its_json_cannot_be_written(tmp_path, capsys):
    out = tmp_path / "v"
    (out / "verify.json").mkdir(parents=True)
    rc, stdout, err = cli(["verify", "--case", "hover", "--duration", "0.05", "--out", str(out)],
                          capsys)
    assert rc == 2, err
    assert sorted(p.name for p in out.iterdir()) == ["verify.json"]


# ------------------------------------------------------------------ metrics agree
def test_residual_swing_is_null_when_the_reference_never_rests_before_the_end():
    res = run_scenario("circle", duration=40.0)
    m = res.metrics()
    assert m["rest_time_s"] == pytest.approx(40.0)
    assert m["residual_swing_deg"] is None
    assert m["residual_swing_settled_deg"] is None
    sq = run_scenario("square").metrics()  # rests 15 s, more than a swing period
    assert sq["residual_swing_deg"] is not None and sq["residual_swing_deg"] > 0


def test_the_printed_summary_agrees_with_metrics_json(tmp_path, capsys):
    path = _write(tmp_path, hover_toml().replace('kind = "hover"\nposition = [0.0, 0.0, 2.0]',
                                                 'kind = "linear"\nduration = 2.0')
                  .replace('kind = "mba"', 'kind = "pid"\ngains = "paper"')
                  .replace("duration = 0.2", "duration = 2.0")
                  .replace("[initial]\n", "[initial]\nposition = [0.0, 0.0, 2.0]\n")
                  + '[cable]\nmodel = "taut"\n')
    out = tmp_path / "o"
    rc, stdout, err = cli(["run", str(path), "--out", str(out)], capsys)
    assert rc == 1  # Table 1's PID gains lose the load on this path
    m = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
    ev = m["event"]
    assert ev["name"] == "slack_cable"
    assert f"stopped at t = {ev['time_s']:.4g} s (slack_cable)" in stdout
    assert f"last sample at {m['duration_s']:.3f} s" in stdout
    assert f"RMS position error {m['rms_position_error_m']:.4g} m" in stdout
    assert f"max swing {m['max_swing_deg']:.3g} deg" in stdout
    assert m["duration_s"] < ev["time_s"] <= m["duration_s"] + 1e-3 + 1e-12


def test_an_event_in_the_first_control_period_gives_consistent_metrics(params):
    x0 = sl.initial_state(params, [0.0, 0.0, 2.0])
    x0[6] = math.radians(88.0)  # inside the 5 deg singularity margin of alpha
    res = sl.simulate(params, [params.hover_thrust, 0, 0, 0], None, 1.0, x0=x0)
    m = res.metrics()
    assert m["completed"] is False and m["event"]["name"] == "cable_angle_singularity"
    assert m["event"]["time_s"] == 0.0
    n = res.t.size
    if n == 0:
        assert m["duration_s"] == 0.0 and m["rms_position_error_m"] is None
    else:
        assert m["duration_s"] == res.t[-1] <= m["event"]["time_s"]


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "w.toml"
    path.write_text(text, encoding="utf-8")
    return path
