"""Scenarios and the ``slungload`` command line: built-in cases, user TOML files, bad input.

Expected values come from the scenario definitions and the paper (eq. 29 for the linear
path, the circle of figure 10, the line-curve-line of figure 15, the square of figure 18,
the ZVD shaper of eq. 39 with omega = sqrt(g / r)), and from CONVENTIONS.md's
command-line contract (exit status 2 and one line naming the field for bad input).
"""

from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path

import numpy as np
import pytest
from conftest import assert_one_error_line, cli

import slungload as sl
from slungload.cli import main
from slungload.scenario import ScenarioError, builtin_scenarios, load_scenario, run_scenario

G = 9.80665  # m/s^2, CONVENTIONS.md
CSV_HEAD = ("t", "x", "y", "z", "phi", "theta", "psi", "alpha", "beta")
CSV_REQUIRED = ("x_ref", "y_ref", "z_ref", "swing_deg")
METRIC_KEYS = ("rms_position_error_m", "max_position_error_m", "final_position_error_m",
               "max_swing_deg", "residual_swing_deg", "rms_swing_deg")
RATE = 1000.0  # Hz, the built-in scenarios' control rate
SAMPLE_RATE = 100.0  # Hz, the trajectory file's rows by default (CONVENTIONS.md)
RUN_FILES = ["columns.json", "metrics.json", "trajectory.csv"]

# A user's own scenario: hover at (1, 2, 3) m for 1 s with the PID controller.
USER_TOML = """\
[scenario]
name = "my_hover"
duration = 1.0

[trajectory]
kind = "hover"
position = [1.0, 2.0, 3.0]

[controller]
kind = "pid"
"""


def zvd_times(cable_length: float, g: float = G) -> np.ndarray:
    """Undamped ZVD impulse times (s): 0, T/2, T with T = 2 pi / sqrt(g / r) (eq. 39)."""
    period = 2.0 * math.pi / math.sqrt(g / cable_length)
    return np.array([0.0, 0.5 * period, period])


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    with open(path, encoding="utf-8") as fh:
        header = fh.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, data


# --------------------------------------------------------------------- 1. built-in scenarios
def test_builtin_scenarios_listed() -> None:
    assert sorted(builtin_scenarios()) == sorted(
        ["hover", "takeoff", "linear", "circle", "line_curve_line", "square", "kick",
         "gust", "turbulence", "smooth_square"])


@pytest.mark.parametrize("name", ["hover", "takeoff", "linear", "circle", "line_curve_line",
                                  "square"])
def test_builtin_scenario_loads(name: str) -> None:
    sc = load_scenario(name)
    assert sc.name == name
    assert sc.source == name
    assert sc.controller in ("mba", "pid")
    assert sc.dt == pytest.approx(1.0 / RATE)
    duration = sc.duration if sc.duration is not None else sc.trajectory.duration
    assert math.isfinite(duration) and duration > 0.0


def test_hover_and_takeoff_definitions() -> None:
    hover = load_scenario("hover").trajectory.evaluate(np.array([0.0, 5.0, 10.0]))
    np.testing.assert_allclose(hover.pos, [[0.0, 0.0, 2.0]] * 3, atol=1e-12)
    # Eq. 18: z = -0.002 t^3 + 0.03 t^2 + 2, from 2 m to 3 m in 10 s, at rest at both ends.
    to = load_scenario("takeoff").trajectory.evaluate(np.array([0.0, 5.0, 10.0, 15.0]))
    np.testing.assert_allclose(to.pos[:, 2], [2.0, -0.002 * 125 + 0.03 * 25 + 2.0, 3.0, 3.0],
                               atol=1e-12)
    np.testing.assert_allclose(to.vel[[0, 3], 2], [0.0, 0.0], atol=1e-12)


def test_linear_starts_at_rest_off_the_eq29_path() -> None:
    sc = load_scenario("linear")
    np.testing.assert_allclose(sc.initial["position"], [0.0, 0.0, 2.0])
    ref = sc.trajectory.evaluate(np.array([0.0, 5.0, 10.0]))
    # Eq. 29: x = y = 0.2 t + 1, z = 3.
    np.testing.assert_allclose(ref.pos, [[1.0, 1.0, 3.0], [2.0, 2.0, 3.0], [3.0, 3.0, 3.0]],
                               atol=1e-12)
    assert sc.duration == pytest.approx(20.0)
    # The flight itself starts at rest at the [initial] position, load hanging.
    res = run_scenario("linear", duration=0.01)
    np.testing.assert_allclose(res.q[0, :3], [0.0, 0.0, 2.0], atol=1e-12)
    np.testing.assert_allclose(res.q[0, 3:], 0.0, atol=1e-12)
    np.testing.assert_allclose(res.qd[0], 0.0, atol=1e-12)
    np.testing.assert_allclose(res.ref_pos[0], [1.0, 1.0, 3.0], atol=1e-12)


def test_circle_definition() -> None:
    sc = load_scenario("circle")
    assert sc.duration == pytest.approx(40.0)
    tr = sc.trajectory
    assert tr.radius == pytest.approx(2.0)
    assert tr.omega == pytest.approx(0.2)
    assert tr.duration == pytest.approx(40.0)
    np.testing.assert_allclose(sc.initial["position"], [2.0, 0.0, 3.0])
    t = np.linspace(0.0, 39.0, 40)
    ref = tr.evaluate(t)
    np.testing.assert_allclose(ref.pos[0], [2.0, 0.0, 3.0], atol=1e-12)
    # radius 2 about (0, 0, 3), 0.2 rad/s: angle 0.2 t, speed r omega = 0.4 m/s.
    np.testing.assert_allclose(np.hypot(ref.pos[:, 0], ref.pos[:, 1]), 2.0, atol=1e-12)
    np.testing.assert_allclose(ref.pos[:, 2], 3.0, atol=1e-12)
    np.testing.assert_allclose(np.arctan2(ref.pos[:, 1], ref.pos[:, 0]),
                               np.angle(np.exp(1j * 0.2 * t)), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(ref.vel[1:], axis=1), 0.4, atol=1e-12)
    quarter = tr.evaluate(np.array([0.5 * math.pi / 0.2]))
    np.testing.assert_allclose(quarter.pos[0], [0.0, 2.0, 3.0], atol=1e-12)


def test_line_curve_line_definition() -> None:
    tr = load_scenario("line_curve_line").trajectory
    length = 3.0 + 0.5 * math.pi * 1.0 + 3.0  # m: leg, quarter circle of radius 1, leg
    assert tr.rest_time == pytest.approx(length / 0.5)
    assert tr.duration == pytest.approx(length / 0.5 + 15.0)
    ref = tr.evaluate(np.array([0.0, 3.0 / 0.5, tr.rest_time, tr.duration]))
    np.testing.assert_allclose(ref.pos[0], [0.0, 0.0, 3.0], atol=1e-12)
    np.testing.assert_allclose(ref.pos[1], [3.0, 0.0, 3.0], atol=1e-9)  # end of first leg
    np.testing.assert_allclose(ref.pos[2:], [[4.0, 4.0, 3.0]] * 2, atol=1e-9)
    np.testing.assert_allclose(ref.vel[2:], 0.0, atol=1e-12)


def test_square_definition() -> None:
    tr = load_scenario("square").trajectory
    # Side 3 m at 0.5 m/s: 6 s per side, back at the first corner at 24 s.
    ref = tr.evaluate(np.array([0.0, 3.0, 6.0, 12.0, 18.0, 24.0, 30.0]))
    expected = [[0, 0, 3], [1.5, 0, 3], [3, 0, 3], [3, 3, 3], [0, 3, 3], [0, 0, 3], [0, 0, 3]]
    np.testing.assert_allclose(ref.pos, expected, atol=1e-9)
    assert tr.rest_time == pytest.approx(24.0)
    np.testing.assert_allclose(ref.vel[1], [0.5, 0.0, 0.0], atol=1e-12)


# --------------------------------------------------------------------- 2. slungload run
def test_run_circle_writes_csv_and_metrics(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "circle_run"
    rc, stdout, err = cli(["run", "circle", "--controller", "mba", "--out", str(out),
                           "--duration", "2"], capsys)
    assert rc == 0, err
    assert "Traceback" not in err
    assert sorted(os.listdir(out)) == RUN_FILES  # no temp files
    header, data = read_csv(out / "trajectory.csv")
    assert tuple(header[:len(CSV_HEAD)]) == CSV_HEAD
    for col in CSV_REQUIRED:
        assert col in header
    assert data.shape == (int(2.0 * SAMPLE_RATE) + 1, len(header))
    col = {name: data[:, i] for i, name in enumerate(header)}
    np.testing.assert_allclose(col["t"], np.arange(data.shape[0]) / SAMPLE_RATE, atol=1e-9)
    # The reference is the circle: x = 2 cos(0.2 t), y = 2 sin(0.2 t), z = 3.
    np.testing.assert_allclose(col["x_ref"], 2.0 * np.cos(0.2 * col["t"]), atol=1e-8)
    np.testing.assert_allclose(col["y_ref"], 2.0 * np.sin(0.2 * col["t"]), atol=1e-8)
    np.testing.assert_allclose(col["z_ref"], 3.0, atol=1e-8)
    np.testing.assert_allclose(col[CSV_HEAD[1]][0], 2.0, atol=1e-9)
    # swing_deg is arccos(cos(alpha) cos(beta)) in degrees.
    swing = np.degrees(np.arccos(np.clip(np.cos(col["alpha"]) * np.cos(col["beta"]), -1, 1)))
    np.testing.assert_allclose(col["swing_deg"], swing, atol=1e-6)

    metrics = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
    for key in METRIC_KEYS:
        assert key in metrics, key
    for key in ("rms_position_error_m", "max_position_error_m", "final_position_error_m",
                "max_swing_deg", "rms_swing_deg"):
        assert isinstance(metrics[key], float) and metrics[key] >= 0.0, key
    assert metrics["rms_position_error_m"] <= metrics["max_position_error_m"]
    assert metrics["max_swing_deg"] == pytest.approx(swing.max(), abs=1e-6)
    assert metrics["completed"] is True
    assert metrics["controller"] == "mba"
    assert metrics["scenario"] == "circle"


# --------------------------------------------------------------------- 3. a user's TOML file
def test_user_toml_through_run_scenario(tmp_path: Path) -> None:
    path = tmp_path / "my_hover.toml"
    path.write_text(USER_TOML, encoding="utf-8")
    res = run_scenario(path)
    assert res.controller == "pid"
    assert res.completed
    assert res.t.shape == (int(RATE) + 1,)
    assert res.t[-1] == pytest.approx(1.0)
    np.testing.assert_allclose(res.ref_pos, np.tile([1.0, 2.0, 3.0], (res.t.size, 1)))
    np.testing.assert_allclose(res.q[0, :3], [1.0, 2.0, 3.0], atol=1e-12)
    # Started at rest in the hover equilibrium, the PID holds the point.
    assert np.linalg.norm(res.position_error, axis=1).max() < 0.05
    # A str path works the same way.
    res2 = run_scenario(str(path))
    np.testing.assert_allclose(res2.state, res.state)


def test_user_toml_through_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "my_hover.toml"
    path.write_text(USER_TOML, encoding="utf-8")
    out = tmp_path / "out"
    rc, _, err = cli(["run", str(path), "--out", str(out)], capsys)
    assert rc == 0, err
    assert sorted(os.listdir(out)) == RUN_FILES
    header, data = read_csv(out / "trajectory.csv")
    assert data.shape[0] == int(SAMPLE_RATE) + 1
    col = {name: data[:, i] for i, name in enumerate(header)}
    np.testing.assert_allclose(np.column_stack([col["x_ref"], col["y_ref"], col["z_ref"]]),
                               np.tile([1.0, 2.0, 3.0], (data.shape[0], 1)), atol=1e-9)
    np.testing.assert_allclose([col["x"][0], col["y"][0], col["z"][0]], [1.0, 2.0, 3.0])
    metrics = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
    assert metrics["controller"] == "pid"
    assert metrics["scenario"] == "my_hover"
    assert metrics["completed"] is True
    assert metrics["max_position_error_m"] < 0.05


# --------------------------------------------------------------------- 4. bad input
_BASE = USER_TOML
_SYNTAX_LINE = _BASE.count("\n") + 1  # the bad line appended below
_BAD_TOML = {
    "missing_trajectory": ('[scenario]\nduration = 1.0\n\n[controller]\nkind = "pid"\n',
                           ("[trajectory]",)),
    "duration_string": (_BASE.replace("duration = 1.0", 'duration = "long"'),
                        ("duration", "long")),
    "radius_string": ('[trajectory]\nkind = "circle"\nradius = "two"\n\n'
                      '[controller]\nkind = "mba"\n', ("radius", "two")),
    "position_two_numbers": (_BASE + "\n[initial]\nposition = [1, 2]\n", ("position",)),
    "unknown_key": (_BASE.replace("duration = 1.0", "duration = 1.0\nspeeed = 2.0"),
                    ("speeed",)),
    "syntax_error": (_BASE + "x = = 3\n", ("TOML", f"line {_SYNTAX_LINE}")),
    "negative_gain": (_BASE + "gains = { kp_pos = -1.0 }\n", ("kp_pos",)),
    "negative_mass": (_BASE + "\n[params]\nm = -1\n", ("[params]", "m = -1")),
    "believed_unknown_key": (_BASE + "\n[controller.model]\nm_lod = 0.2\n",
                             ("[controller.model] unknown key 'm_lod'",)),
    "believed_negative_mass": (_BASE + "\n[controller.model]\nm_load = -1\n",
                               ("[controller.model] m_load = -1",)),
    "believed_rotors_too_weak": (_BASE + "\n[controller.model]\nrotor_speed_max = 10.0\n",
                                 ("[controller.model]", "rotor_speed_max")),
}


@pytest.mark.parametrize("case", sorted(_BAD_TOML))
def test_bad_toml_exit_2(case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text, needles = _BAD_TOML[case]
    path = tmp_path / f"{case}.toml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    rc, stdout, err = cli(["run", str(path), "--out", str(out)], capsys)
    line = assert_one_error_line(rc, stdout, err, *needles)
    assert line.startswith("slungload: error: ")
    assert path.name in line  # names the file too
    assert not out.exists()
    # The Python API refuses it too, with a ValueError naming the field.
    with pytest.raises(ValueError, match=re.escape(needles[0])):
        load_scenario(path)


@pytest.mark.parametrize(("argv", "needles"), [
    (["run", "no_such_scenario"], ("no_such_scenario", "scenario")),
    (["run", "circle", "--controller", "hal9000"], ("--controller", "hal9000")),
    (["run", "hover", "--cable-length", "0"],
     ("--cable-length = 0.0: must be in [0.0001, 10000] (m)",)),
    (["run", "hover", "--shaper", "foo"], ("shaper", "foo")),
    (["run", "hover", "--gains", "fast"], ("gains", "fast")),
    (["run", "hover", "--duration", "-1"], ("--duration = -1.0",)),
], ids=["unknown_scenario", "unknown_controller", "zero_cable", "unknown_shaper",
        "unknown_gains", "negative_duration"])
def test_bad_arguments_exit_2(argv: list[str], needles: tuple[str, ...], tmp_path: Path,
                              capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    rc, stdout, err = cli(argv + ["--out", str(out)], capsys)
    assert_one_error_line(rc, stdout, err, *needles)
    assert not out.exists()


def test_missing_toml_path_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "does_not_exist.toml"
    out = tmp_path / "out"
    rc, stdout, err = cli(["run", str(path), "--out", str(out)], capsys)
    assert_one_error_line(rc, stdout, err, str(path), "not found")
    assert not out.exists()
    with pytest.raises(ScenarioError):
        load_scenario(path)


# --------------------------------------------------------------------- 5. slungload shaper
def test_shaper_zvd_json(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, err = cli(["shaper", "zvd", "--cable-length", "1", "--json"], capsys)
    assert rc == 0, err
    data = json.loads(out)
    assert set(data) == {"times", "amplitudes"}
    # Paper eq. 39: impulses at 0, 1.0032, 2.0064 s (half and whole period of sqrt(g / 1 m)).
    np.testing.assert_allclose(data["times"], [0.0, 1.0032, 2.0064], atol=1e-3)
    np.testing.assert_allclose(data["times"], zvd_times(1.0), atol=1e-9)
    np.testing.assert_allclose(data["amplitudes"], [0.25, 0.5, 0.25], atol=1e-12)


@pytest.mark.parametrize(("argv", "needle"), [
    (["shaper", "zvd", "--frequency", "-1"], "--frequency = -1.0: must be > 0 (rad/s)"),
    (["shaper", "zvd", "--frequency", "3", "--damping", "1.5"], "--damping = 1.5"),
    (["shaper", "zvd", "--cable-length", "0"], "--cable-length = 0.0: must be > 0 (m)"),
    (["shaper", "foo", "--cable-length", "1"], "foo"),
], ids=["negative_frequency", "damping_1.5", "zero_cable", "unknown_kind"])
def test_shaper_bad_input_exit_2(argv: list[str], needle: str,
                                 capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, err = cli(argv, capsys)
    assert_one_error_line(rc, out, err, needle)
    assert out == ""


# --------------------------------------------------------------------- 6. shaped square
def test_run_square_with_zvd(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "square_zvd"
    rc, _, err = cli(["run", "square", "--shaper", "zvd", "--duration", "30", "--out",
                      str(out)], capsys)
    assert rc == 0, err
    assert sl.Params.sadr2014().cable_length == pytest.approx(1.0)
    times = zvd_times(1.0)
    metrics = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
    sh = metrics["shaper"]
    assert sh["kind"] == "zvd"
    np.testing.assert_allclose(sh["times"], times, atol=1e-9)
    np.testing.assert_allclose(sh["amplitudes"], [0.25, 0.5, 0.25], atol=1e-12)
    assert sh["frequency"] == pytest.approx(math.sqrt(G / 1.0))

    header, data = read_csv(out / "trajectory.csv")
    assert data.shape[0] == int(30 * SAMPLE_RATE) + 1
    col = {name: data[:, i] for i, name in enumerate(header)}
    ref = np.column_stack([col["x_ref"], col["y_ref"], col["z_ref"]])
    np.testing.assert_allclose(ref[-1], [0.0, 0.0, 3.0], atol=1e-8)
    # Shaping convolves the reference with the impulses: r_s(t) = sum A_i r(t - t_i).
    square = load_scenario("square").trajectory
    t = col["t"][::25]
    expected = sum(a * square.evaluate(t - ti).pos
                   for a, ti in zip([0.25, 0.5, 0.25], times, strict=True))
    np.testing.assert_allclose(ref[::25], expected, atol=1e-7)
    # The shaped reference comes to rest one shaper length after the square's 24 s.
    assert metrics["rest_time_s"] == pytest.approx(24.0 + times[-1], abs=1e-9)


# --------------------------------------------------------------------- 7. --help
@pytest.mark.parametrize("argv", [["--help"], ["run", "--help"], ["shaper", "--help"],
                                  ["verify", "--help"], ["reproduce", "--help"]],
                         ids=["main", "run", "shaper", "verify", "reproduce"])
def test_help_exits_0(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 0
    out = capsys.readouterr().out
    prog = "slungload" if argv[0] == "--help" else f"slungload {argv[0]}"
    assert out.startswith(f"usage: {prog}")
    if argv[0] == "--help":
        for cmd in ("run", "shaper", "verify", "reproduce"):
            assert cmd in out


# --------------------------------------------------------------------- 8. run ending on event
EVENT_TOML = """\
[scenario]
name = "paper_pid_linear"
duration = 2.0

[initial]
position = [0.0, 0.0, 2.0]  # m, 1.7 m from the path's start

[trajectory]
kind = "linear"
duration = 2.0

[controller]
kind = "pid"
gains = "paper"  # Table 1's PID gains go slack at 0.73 s on this path (docs/paper.md)

[cable]
model = "taut"  # the paper's cable: a slack one ends the run
"""

INITIAL_LIMIT_TOML = EVENT_TOML.replace("[initial]\n", "[initial]\nalpha = 1.54  # rad, 88 deg\n")


def test_event_run_scenario(tmp_path: Path) -> None:
    path = tmp_path / "paper_pid_linear.toml"
    path.write_text(EVENT_TOML, encoding="utf-8")
    res = run_scenario(path)
    assert not res.completed
    assert res.event is not None
    assert res.event.name == "slack_cable"
    assert 0.5 < res.event.time < 1.0
    m = res.metrics()
    assert m["completed"] is False
    assert m["event"]["name"] == "slack_cable"


def test_initial_cable_angle_past_the_limit_is_an_input_error(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "steep.toml"
    path.write_text(INITIAL_LIMIT_TOML, encoding="utf-8")
    out = tmp_path / "out"
    rc, stdout, err = cli(["run", str(path), "--out", str(out)], capsys)
    assert_one_error_line(rc, stdout, err, "[initial] alpha = 1.54",
                          "must be in (-1.483529864, 1.483529864) (rad)")
    assert not out.exists()
    alpha = 2.0  # the case: the load above the quadrotor
    path.write_text(INITIAL_LIMIT_TOML.replace("1.54", str(alpha)), encoding="utf-8")
    with pytest.raises(ScenarioError,
                       match=r"\[initial\] alpha = 2.0: must be in \(-1.483529864, "):
        run_scenario(path)


def test_event_run_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "paper_pid_linear.toml"
    path.write_text(EVENT_TOML, encoding="utf-8")
    out = tmp_path / "out"
    rc, _, err = cli(["run", str(path), "--out", str(out)], capsys)
    assert rc == 1
    assert "Traceback" not in err
    metrics = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
    assert metrics["completed"] is False
    assert metrics["event"]["name"] == "slack_cable"
    events = [ln for ln in err.splitlines() if ln.startswith("slungload: event:")]
    assert len(events) == 1
    assert "slack" in events[0]
