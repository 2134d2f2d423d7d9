"""The simulator: integration accuracy, the two controller paths, events, input checks."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import slungload as sl
from slungload.models.newton_euler import ne_accelerations


def test_rk4_matches_a_tight_reference_solution(params):
    U = np.array([params.hover_thrust * 1.1, 1e-3, -2e-3, 5e-4])
    x0 = sl.initial_state(params, [0, 0, 2])
    x0[6:8] = [0.2, -0.3]
    x0[14:16] = [0.5, 0.2]
    res = sl.simulate(params, U, None, 5.0, x0=x0)
    p = params.to_array()

    def f(_t, y):
        qdd, _T = ne_accelerations(y[:8], y[8:], U, p)
        return np.concatenate([y[8:], qdd])

    ref = solve_ivp(f, (0, 5.0), x0, method="DOP853", rtol=1e-12, atol=1e-12,
                    t_eval=res.t[::500])
    assert np.max(np.abs(ref.y.T - res.state[::500])) < 1e-8


def test_constant_command_is_held_and_limited(params):
    huge = [1e4, 0.0, 0.0, 0.0]  # far above what the rotors can give
    res = sl.simulate(params, huge, None, 0.1)
    np.testing.assert_allclose(res.U_cmd[0], huge)
    assert res.U[0, 0] == pytest.approx(4 * params.k_T * params.rotor_speed_max**2)
    assert np.all(res.U[:, 0] == res.U[0, 0])


def test_python_and_compiled_paths_agree(params):
    traj = sl.trajectories.Circle()
    compiled = sl.simulate(params, sl.ModelBasedController(params), traj, 3.0)

    mba = sl.ModelBasedController(params)

    class Wrapped(sl.Controller):
        name = "wrapped"

        def update(self, t, state, ref):
            return mba.update(t, state, ref)

    python = sl.simulate(params, Wrapped(), traj, 3.0)
    assert python.controller == "wrapped"
    np.testing.assert_allclose(python.state, compiled.state, rtol=0, atol=1e-12)
    np.testing.assert_allclose(python.U, compiled.U, rtol=0, atol=1e-12)

    pid_c = sl.simulate(params, sl.PIDController(params), traj, 3.0)
    pid = sl.PIDController(params)
    pid_p = sl.simulate(params, lambda t, y, r: pid.update(t, y, r), traj, 3.0)
    np.testing.assert_allclose(pid_p.state, pid_c.state, rtol=0, atol=1e-12)


def test_a_function_controller_gets_time_state_and_reference(params):
    seen = []

    def ctrl(t, state, ref):
        seen.append((t, state.shape, ref.pos.copy(), ref.yaw))
        return [params.hover_thrust, 0, 0, 0]

    res = sl.simulate(params, ctrl, sl.trajectories.Hover(position=(1, 2, 3)), 0.01)
    assert len(seen) == len(res.t) == 11
    assert seen[3][0] == pytest.approx(0.003)
    assert seen[0][1] == (16,)
    np.testing.assert_allclose(seen[0][2], [1, 2, 3])


def test_slack_cable_stops_the_run_with_the_taut_cable(params):
    x0 = sl.initial_state(params, [0, 0, 5])
    x0[3] = math.pi  # upside down: the thrust pushes the quadrotor towards the load
    res = sl.simulate(params, [5.0, 0, 0, 0], None, 1.0, x0=x0, cable="taut")
    assert res.event is not None and res.event.name == "slack_cable"
    assert res.t.size == 0 or np.all(np.isfinite(res.state))
    # the hybrid cable goes slack at once; the thrust alone (gravity moves both alike)
    # carries the quadrotor 2 r down past the load, where the cable jerks taut again:
    # 2 r = U1 t^2 / (2 m)
    hybrid = sl.simulate(params, [5.0, 0, 0, 0], None, 1.0, x0=x0)
    assert hybrid.completed and hybrid.slack_phases == 1
    assert hybrid.switch_t[0] == 0.0 and not hybrid.switch_taut[0]
    assert hybrid.switch_t[1] == pytest.approx(
        math.sqrt(4.0 * params.cable_length * params.m / 5.0), rel=1e-9)


def test_an_event_midway_keeps_what_was_computed(params):
    def ctrl(t, state, ref):
        # hover, then a strong pitch torque turns the vehicle towards the Euler angles'
        # singularity (a horizontal cable no longer stops a run)
        return [params.hover_thrust, 0, 0.05 if t > 0.5 else 0.0, 0]

    res = sl.simulate(params, ctrl, None, 5.0, cable="taut")
    assert res.event is not None
    assert res.event.name in ("slack_cable", "pitch_singularity", "cable_angle_singularity")
    assert res.t[-1] > 0.5
    assert np.all(np.isfinite(res.state))
    assert res.metrics()["completed"] is False
    assert res.metrics()["event"]["name"] == res.event.name


def test_pitch_singularity_is_an_event(params):
    x0 = sl.initial_state(params, [0, 0, 5])
    x0[12] = 5.0  # pitch rate, no torque: theta reaches 85 deg after ~0.3 s
    res = sl.simulate(params, [params.hover_thrust, 0, 0, 0], None, 2.0, x0=x0)
    assert res.event is not None and res.event.name == "pitch_singularity"
    assert np.degrees(np.abs(res.state[:, 4])).max() < 85.0
    assert res.event.time == pytest.approx(math.radians(85.0) / 5.0, abs=2e-3)


def test_non_finite_command_is_an_event(params):
    def ctrl(t, state, ref):
        return [float("nan") if t >= 0.2 else params.hover_thrust, 0, 0, 0]

    res = sl.simulate(params, ctrl, None, 1.0)
    assert res.event is not None and res.event.name == "non_finite_state"
    assert res.event.time == pytest.approx(0.2)
    assert np.all(np.isfinite(res.state))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"duration": -1.0}, "duration"), ({"dt": 0.0}, "dt"), ({"substeps": 0}, "substeps"),
     ({"x0": np.full(16, np.nan)}, "x0"), ({"x0": np.zeros(15)}, "x0"),
     ({"controller": None}, "controller"), ({"model": "ne"}, "model")],
)
def test_bad_simulate_arguments(params, kwargs, match):
    args = {"model": params, "controller": [params.hover_thrust, 0, 0, 0], "duration": 1.0}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        sl.simulate(**args)


def test_bad_controller_output_is_reported(params):
    for bad in ([1.0, 2.0], ["a", "b", "c", "d"], [9.3 + 1j, 0, 0, 0], "9.3"):
        with pytest.raises(ValueError, match=r"update\(\) at t = 0 s returned .*; it must "
                                             r"return 4 real numbers"):
            sl.simulate(params, lambda t, y, r, bad=bad: bad, None, 0.1)


def test_lagrange_model_simulates_the_same_flight(params):
    traj = sl.trajectories.Circle()
    a = sl.simulate(sl.NewtonEulerModel(params), sl.ModelBasedController(params), traj, 2.0)
    b = sl.simulate(sl.LagrangeModel(params), sl.ModelBasedController(params), traj, 2.0)
    assert b.model == "lagrange" and a.model == "newton_euler"
    np.testing.assert_allclose(a.state, b.state, atol=1e-9)


def test_result_files(params, tmp_path):
    res = sl.simulate(params, sl.ModelBasedController(params), sl.trajectories.Circle(), 1.0)
    res.save(tmp_path / "out")
    text = (tmp_path / "out" / "trajectory.csv").read_text().splitlines()
    header = text[0].split(",")
    assert header[:9] == ["t", "x", "y", "z", "phi", "theta", "psi", "alpha", "beta"]
    for col in ("x_ref", "y_ref", "z_ref", "swing_deg"):
        assert col in header
    assert len(text) == 1 + 101  # 100 Hz, as `slungload run`, and the last sample
    import json

    m = json.loads((tmp_path / "out" / "metrics.json").read_text())
    for key in ("rms_position_error_m", "max_position_error_m", "final_position_error_m",
                "max_swing_deg", "residual_swing_deg", "rms_swing_deg"):
        assert key in m
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [
        "columns.json", "metrics.json", "trajectory.csv"]  # no temporary files left


def test_record_every_keeps_the_same_flight(params):
    traj = sl.trajectories.Circle()
    full = sl.simulate(params, sl.ModelBasedController(params), traj, 3.0)
    thin = sl.simulate(params, sl.ModelBasedController(params), traj, 3.0, record_every=7)
    np.testing.assert_array_equal(thin.t, full.t[::7].tolist() + [full.t[-1]])
    np.testing.assert_array_equal(thin.state[:-1], full.state[::7])
    np.testing.assert_array_equal(thin.state[-1], full.state[-1])
    np.testing.assert_array_equal(thin.ref_pos[:-1], full.ref_pos[::7])
    # the Python path decimates the same way
    mba = sl.ModelBasedController(params)
    py = sl.simulate(params, lambda t, y, r: mba.update(t, y, r), traj, 3.0, record_every=7)
    np.testing.assert_allclose(py.state, thin.state, atol=1e-12)
    with pytest.raises(ValueError, match="record_every"):
        sl.simulate(params, sl.ModelBasedController(params), traj, 1.0, record_every=0)


def test_event_time_with_record_every(params):
    x0 = sl.initial_state(params, [0, 0, 5])
    x0[12] = 5.0
    res = sl.simulate(params, [params.hover_thrust, 0, 0, 0], None, 2.0, x0=x0,
                      record_every=50)
    assert res.event is not None and res.event.name == "pitch_singularity"
    assert res.event.time == pytest.approx(math.radians(85.0) / 5.0, abs=2e-3)
