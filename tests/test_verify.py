"""Tests of slungload.paper.verification (paper section 2.2.4) and the figures it draws."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

import slungload as sl
from slungload.cli import main
from slungload.paper.verification import (
    CASES,
    FIG3_NAME,
    FIG4_NAME,
    JSON_NAME,
    RESIDUAL_TOLERANCE,
    VerifyResult,
    inverse_dynamics_schedule,
    run_verification,
    verify_case,
)
from slungload.trajectories import TAKEOFF_A2, TAKEOFF_A3, Hover, TakeOff

DT = 1e-3


@pytest.fixture(scope="module")
def results(params: sl.Params) -> dict[str, VerifyResult]:
    """Every case over the paper's 10 s, computed once."""
    return {r.name: r for r in run_verification(CASES, params, duration=10.0)}


# ---------------------------------------------------------------------------- the paper's cases
@pytest.mark.parametrize("case", ["hover", "takeoff"])
def test_paper_cases_agree_below_a_micrometre(results, case):
    r = results[case]
    assert r.passed, r.summary_line()
    assert r.max_position_discrepancy_m < 1e-6
    assert r.max_angle_discrepancy_rad < 1e-6
    assert r.max_inverse_residual is not None and r.max_inverse_residual < 1e-12
    assert r.t.shape == (10001,) and r.ne.shape == (10001, 8) and not r.events
    assert r.t[-1] == pytest.approx(10.0)


def test_takeoff_follows_eq18(results):
    r = results["takeoff"]
    t = r.t
    z = TAKEOFF_A3 * t**3 + TAKEOFF_A2 * t**2 + 2.0
    np.testing.assert_allclose(r.desired[:, 2], z, atol=1e-12)
    assert r.ne[-1, 2] == pytest.approx(3.0, abs=1e-6)  # climbed 1 m
    # What is left of the zero-order hold with the midpoint command: j dt^2 t / 12.
    jerk = 6.0 * TAKEOFF_A3
    assert r.position_discrepancy[-1, 2] == pytest.approx(jerk * DT**2 * 10.0 / 12.0,
                                                          rel=1e-3)


def test_replay_case_passes_and_exercises_swing_and_attitude(results):
    r = results["replay"]
    assert r.passed, r.summary_line()
    assert r.max_inverse_residual is None
    assert r.max_position_discrepancy_m < 1e-6 and r.max_angle_discrepancy_rad < 1e-6
    # The flight is not trivial: the attitude and the cable really move.
    assert np.abs(r.desired[:, 3:5]).max() > 0.05
    assert np.abs(r.desired[:, 6:8]).max() > 0.05


def test_winch_case_replays_the_9dof_flight_and_the_cable_moves(results):
    r = results["winch"]
    assert r.passed, r.summary_line()
    assert r.desired.shape[1] == 9 and r.max_position_discrepancy_m < 1e-9
    assert np.ptp(r.desired[:, 8]) > 0.45  # the winch paid out and hauled in half a metre
    assert np.abs(r.desired[:, 6:8]).max() > 0.01


def test_hybrid_case_replays_a_flight_through_slack_phases(results, params):
    r = results["hybrid"]
    assert r.passed, r.summary_line()
    assert r.max_position_discrepancy_m < 1e-9
    # the flight it replays does go slack: the paper's PID gains on the linear path
    x0 = np.zeros(16)
    x0[2] = 2.0
    flown = sl.simulate(sl.LagrangeModel(params), sl.PIDController(params, "paper"),
                        sl.trajectories.Linear(), 10.0, x0=x0)
    assert flown.slack_phases >= 1 and flown.slack_time > 0.1


# ---------------------------------------------------------------------------- the commands
def test_hover_command_is_the_weight(params):
    U, res = inverse_dynamics_schedule(sl.LagrangeModel(params), Hover(), 5, DT)
    weight = (params.m + params.m_load) * params.g
    np.testing.assert_allclose(U[:, 0], weight, rtol=1e-15, atol=0.0)
    np.testing.assert_array_equal(U[:, 1:], 0.0)
    assert np.all(res < 1e-12)


def test_takeoff_thrust_in_closed_form_at_the_midpoints(params):
    n = 10001
    U, res = inverse_dynamics_schedule(sl.LagrangeModel(params), TakeOff(), n, DT)
    t = (np.arange(n) + 0.5) * DT
    moving = t < 10.0
    zdd = np.where(moving, 6.0 * TAKEOFF_A3 * t + 2.0 * TAKEOFF_A2, 0.0)
    zd = np.where(moving, 3.0 * TAKEOFF_A3 * t**2 + 2.0 * TAKEOFF_A2 * t, 0.0)
    # Attitude and swing stay zero, so only the vertical Newton equation of both bodies is
    # left (plus the paper's negligible friction k_l = 1e-14 N s/m).
    expected = (params.m + params.m_load) * (params.g + zdd) + params.k_l * zd
    np.testing.assert_allclose(U[:, 0], expected, rtol=1e-14, atol=0.0)
    np.testing.assert_allclose(U[:, 1:], 0.0, atol=1e-15)
    assert res.max() < RESIDUAL_TOLERANCE


def test_a_wrong_model_fails_clearly(params):
    heavier = sl.Params.sadr2014(m_load=params.m_load * 1.1)
    for case in CASES:
        r = verify_case(case, params, duration=2.0, inverse_params=heavier)
        assert not r.passed
        # 10% of the load's weight unbalanced: 0.03 g / 0.95 m/s^2, about 6 cm in 2 s.
        assert r.max_position_discrepancy_m > 1e-2, r.summary_line()
        assert "FAIL" in r.summary_line()


def test_an_infeasible_path_shows_in_the_residual(params):
    # A horizontal acceleration with level attitude cannot be produced by thrust along
    # body z: the residual says so, and the case fails on it.
    U, res = inverse_dynamics_schedule(sl.LagrangeModel(params),
                                       sl.trajectories.Linear(duration=1.0), 3, DT)
    assert np.all(res < 1e-12)  # a constant velocity is feasible
    circle = sl.trajectories.Circle()
    U, res = inverse_dynamics_schedule(sl.LagrangeModel(params), circle, 3, DT)
    # Centripetal acceleration r omega^2 with zero tilt: infeasible, by about its force.
    needed = (params.m + params.m_load) * circle.radius * circle.omega**2
    assert res.min() > 0.5 * needed


def test_to_dict_is_json_ready(results):
    d = results["takeoff"].to_dict()
    text = json.dumps(d, allow_nan=False)
    assert json.loads(text)["max_position_discrepancy_m"] == d["max_position_discrepancy_m"]
    assert d["passed"] is True and d["tolerance_m"] == 1e-6
    assert results["replay"].to_dict()["max_inverse_residual"] is None


@pytest.mark.parametrize(
    "kwargs, word",
    [
        (dict(name="sideways"), "case"),
        (dict(name="hover", duration=-1.0), "duration"),
        (dict(name="hover", duration=float("nan")), "duration"),
        (dict(name="hover", tolerance=-1e-6), "tolerance"),
        (dict(name="hover", dt=0.0), "dt"),
        (dict(name="hover", params="paper"), "params"),
    ],
)
def test_bad_arguments_name_the_option(kwargs, word):
    with pytest.raises(ValueError, match=word):
        verify_case(**kwargs)


# ---------------------------------------------------------------------------- command line
def test_cli_writes_figures_and_json(tmp_path, capsys):
    out = tmp_path / "new" / "dir"
    assert main(["verify", "--out", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    for case in CASES:
        assert any(line.startswith(case) and line.endswith("PASS") for line in lines)
    for name in (FIG3_NAME, FIG4_NAME):
        data = (out / name).read_bytes()
        assert data.startswith(b"\x89PNG") and len(data) > 1000
    doc = json.loads((out / JSON_NAME).read_text())
    assert doc["passed"] is True
    by_name = {c["name"]: c for c in doc["cases"]}
    assert set(by_name) == set(CASES)
    assert by_name["takeoff"]["max_position_discrepancy_m"] < 1e-6
    assert by_name["hover"]["max_inverse_residual"] < 1e-12
    assert not [f for f in os.listdir(out) if f.endswith(".tmp")]  # no leftovers


def test_cli_exit_1_when_a_tolerance_is_exceeded(capsys):
    # The take-off's 1e-8 m hold term exceeds a zero tolerance.
    assert main(["verify", "--case", "takeoff", "--duration", "1", "--tolerance", "0"]) == 1
    out = capsys.readouterr().out.strip().splitlines()
    assert len(out) == 1 and out[0].startswith("takeoff") and out[0].endswith("FAIL")


@pytest.mark.parametrize(
    "argv, word",
    [
        (["--duration", "-1"], "--duration"),
        (["--tolerance=-1e-6"], "--tolerance"),
        (["--tolerance", "-0.5"], "--tolerance"),
        (["--duration", "nan"], "--duration"),
        (["--duration", "1e9"], "--duration"),
    ],
)
def test_cli_bad_input_exits_2_and_writes_nothing(tmp_path, capsys, argv, word):
    out = tmp_path / "out"
    assert main(["verify", *argv, "--out", str(out)]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and word in err[0] and "Traceback" not in captured.err
    assert captured.out == ""
    assert not out.exists()


def test_cli_unknown_case_exits_2(tmp_path, capsys):
    out = tmp_path / "out"
    with pytest.raises(SystemExit) as exc:
        main(["verify", "--case", "sideways", "--out", str(out)])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--case" in err[0] and "hover" in err[0]
    assert not out.exists()


def test_cli_out_must_be_a_directory(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["verify", "--case", "hover", "--duration", "0.1", "--out", str(f)]) == 2
    assert "not a folder" in capsys.readouterr().err
    assert f.read_text() == "x"


# ---------------------------------------------------------------------------- plots
def test_save_figure_is_atomic_and_closes(tmp_path):
    import matplotlib.pyplot as plt

    from slungload.report import figures as plots

    open_before = plt.get_fignums()
    fig, (ax,) = plots.new_figure(title=plots.paper_title(0, "test"))
    ax.plot([0.0, 1.0], [0.0, 1.0], label="line")
    plots.style_axes(ax, "t (s)", "z (m)")
    with pytest.raises(ValueError):  # matplotlib knows no such format
        plots.save_figure(fig, tmp_path / "figure.nosuchformat")
    assert os.listdir(tmp_path) == []  # neither the file nor a temporary one
    assert plt.get_fignums() == open_before  # pyplot holds no figure of ours
    fig, _ = plots.new_figure()
    path = plots.save_figure(fig, tmp_path / "ok.png")
    assert path.read_bytes().startswith(b"\x89PNG") and os.listdir(tmp_path) == ["ok.png"]
