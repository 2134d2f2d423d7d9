"""The closed loop linearized at hover: expected values from physics, and the simulator."""

import argparse
import contextlib
import io
import json
import math

import numpy as np
import pytest

import slungload as sl
from slungload import analysis as an
from slungload.cli import modes as modes_cli

HOVER = (0.0, 0.0, 3.0)


@pytest.fixture(scope="module")
def mba_tuned(params):
    return an.closed_loop_modes(params, "mba", "tuned")


@pytest.fixture(scope="module")
def mba_paper(params):
    return an.closed_loop_modes(params, "mba", "paper")


@pytest.fixture(scope="module")
def pid_tuned(params):
    return an.closed_loop_modes(params, "pid", "tuned")


def _extrema(x):
    i = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:])) + 1
    j = np.flatnonzero((x[1:-1] < x[:-2]) & (x[1:-1] <= x[2:])) + 1
    return i, j


def _envelope_fit(t, x, t_from=0.0):
    """Growth rate (1/s) of the half peak-to-peak envelope and the damped frequency (rad/s)."""
    i, j = _extrema(x)
    i, j = i[t[i] >= t_from], j[t[j] >= t_from]
    n = min(i.size, j.size)
    tm = 0.5 * (t[i[:n]] + t[j[:n]])
    amp = 0.5 * (x[i[:n]] - x[j[:n]])
    rate = np.polyfit(tm, np.log(amp), 1)[0]
    w_d = math.pi / np.mean(np.diff(np.sort(np.concatenate([t[i], t[j]]))))
    return rate, w_d


def test_open_loop_swing_is_the_free_vehicle_pendulum(params):
    # Constant hover thrust, no torque: the quadrotor and the load swing about their common
    # centre of mass, which shortens the effective pendulum by m / (m + m_L).
    cmd = sl.ConstantCommand([params.hover_thrust, 0.0, 0.0, 0.0])
    cm = an.closed_loop_modes(params, cmd)
    assert len(cm.state_names) == 16  # no controller memory
    sw = cm.swing_modes()
    w_free = math.sqrt(params.g * (params.m + params.m_load) / (params.m * params.cable_length))
    for plane in ("x-z", "y-z"):
        assert sw[plane].frequency == pytest.approx(w_free, rel=1e-4)
        assert abs(sw[plane].damping) < 1e-6  # the drag factors are 1e-14
    assert sw["x-z"].angle == "beta" and sw["y-z"].angle == "alpha"
    # the free vehicle drifts: rigid-body modes at z = 1, reported as marginal, not hidden
    assert cm.marginal_modes()
    assert not cm.is_asymptotically_stable


def test_a_command_that_does_not_hold_hover_is_refused(params):
    cmd = sl.ConstantCommand([1.1 * params.hover_thrust, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="not a fixed point"):
        an.closed_loop_modes(params, cmd)


def test_mba_holds_the_suspension_point_so_the_load_swings_at_sqrt_g_over_r(params, mba_tuned):
    # With a perfect attitude the MBA's force F = m (a_c + g e3) + T_c n cancels the
    # cable's pull exactly, so the quadrotor's position error obeys
    # e'' + Kd e' + Kp e = 0 whatever the load does: starting at hover, the suspension
    # point stays put and the load is a pendulum on a fixed pivot, w = sqrt(g / r),
    # undamped (paper eq. 33). The attitude loop (30 rad/s) makes the force lag a little:
    # the mode sits 0.1 % below sqrt(g / r) and grows very slowly (zeta = -1.5e-3, a
    # time constant of about 220 s).
    w_p = params.pendulum_frequency
    sw = mba_tuned.swing_modes()
    for plane in ("x-z", "y-z"):
        assert sw[plane].frequency == pytest.approx(w_p, rel=1.5e-3)
        assert abs(sw[plane].damping) < 2e-3
        assert sw[plane].cable_share > 0.8
    assert sw["x-z"].frequency == pytest.approx(sw["y-z"].frequency, rel=1e-9)
    assert an.swing_mode(params, "mba", "tuned") == pytest.approx(
        (sw["x-z"].frequency, sw["x-z"].damping), rel=1e-9)
    # the controller memory (previous set-points for the rate feed-forward) is in x
    assert mba_tuned.state_names[16:] == ("phi_d_prev", "theta_d_prev", "phi_d_rate_prev",
                                         "theta_d_rate_prev")


RATE_FF_ONLY = {"setpoint_accel_limit": 0.0}  # set-point rates fed forward, not accelerations


def test_mba_swing_tends_to_the_fixed_pivot_as_the_attitude_loop_stiffens(params):
    # With the set-point rates fed forward but not their accelerations, the departure from
    # the fixed pivot is the attitude loop's lag, so the shift of the frequency and the
    # damping shrink like 1 / w_att^2.
    out = []
    for w in (30.0, 60.0, 120.0):
        g = sl.MBAGains(kp_att=w * w, kd_att=2.0 * w, **RATE_FF_ONLY)
        f, z = an.swing_mode(params, "mba", g)
        out.append((abs(f / params.pendulum_frequency - 1.0), abs(z)))
    for (d0, z0), (d1, z1) in zip(out[:-1], out[1:], strict=True):
        assert 3.0 < d0 / d1 < 5.0
        assert 3.0 < z0 / z1 < 5.0
    assert out[-1][0] < 1e-4 and out[-1][1] < 2e-4


def test_mba_position_poles_are_the_roots_of_s2_kd_s_kp(params, mba_tuned):
    g = sl.MBAGains.preset("tuned")
    for axis in ("x", "z"):
        kd, kp = g.kd_pos["xyz".index(axis)], g.kp_pos["xyz".index(axis)]
        pair = mba_tuned.dominant_modes([axis, f"{axis}_dot"], 2)
        s = np.array([m.s for m in pair])
        # a double pole at -2 splits under perturbation: compare the pair's sum and product,
        # the coefficients of its characteristic polynomial s^2 + Kd s + Kp
        assert -np.sum(s).real == pytest.approx(kd, rel=0.03)
        assert np.prod(s).real == pytest.approx(kp, rel=0.03)
        assert abs(np.sum(s).imag) < 1e-9
        assert all(abs(m.s + 2.0) < 0.2 for m in pair)


def test_accel_feed_forward_removes_the_lag(params):
    """Feeding the set-point accelerations forward too (the tuned default) leaves the
    swing within 1e-4 of sqrt(g / r) and its damping within 1e-4 of zero."""
    f, z = an.swing_mode(params, "mba", "tuned")
    f_rate, z_rate = an.swing_mode(params, "mba", sl.MBAGains(**RATE_FF_ONLY))
    assert abs(f / params.pendulum_frequency - 1.0) < 1e-4 and abs(z) < 1e-4
    assert abs(z) < 0.1 * abs(z_rate)


def test_mba_swing_grows_in_simulation_at_the_predicted_rate(params):
    # the rate-only feed-forward has a clearly measurable growth: tie it to the simulator
    g = sl.MBAGains(**RATE_FF_ONLY)
    sw = an.closed_loop_modes(params, "mba", g).swing_modes()["x-z"]
    assert sw.s.real > 1e-3
    x0 = sl.initial_state(params, HOVER)
    x0[7] = 0.03  # rad
    res = sl.simulate(params, sl.ModelBasedController(params, g), sl.trajectories.Hover(HOVER),
                      30.0, x0=x0)
    assert res.event is None
    rate, w_d = _envelope_fit(res.t, res.state[:, 7], 1.0)
    assert rate == pytest.approx(sw.s.real, rel=0.05)
    assert w_d == pytest.approx(sw.s.imag, rel=1e-3)


def test_pid_tuned_is_stable_and_damps_the_swing(params, pid_tuned):
    assert pid_tuned.is_stable and pid_tuned.is_asymptotically_stable
    assert not pid_tuned.unstable_modes()
    assert pid_tuned.max_real_s < 0.0
    # the position loop moves the suspension point: the swing is damped and shifted
    f, z = an.swing_mode(params, "pid", "tuned")
    assert 0.0 < z < 1.0
    assert 0.5 * params.pendulum_frequency < f < 2.0 * params.pendulum_frequency
    # integrators with a zero gain (attitude) carry no state
    assert pid_tuned.state_names[16:] == ("int_x", "int_y", "int_z")


def test_pid_swing_decay_in_simulation_matches_the_eigenvalue(params, pid_tuned):
    # Ties the linearization to the simulator: a small initial swing decays at Re(s) and
    # oscillates at Im(s) of the identified mode.
    sw = pid_tuned.swing_modes()["x-z"]
    x0 = sl.initial_state(params, HOVER)
    x0[7] = 0.01  # rad
    res = sl.simulate(params, sl.PIDController(params), sl.trajectories.Hover(HOVER), 12.0,
                      x0=x0)
    rate, w_d = _envelope_fit(res.t, res.state[:, 7])
    assert rate == pytest.approx(sw.s.real, rel=0.01)
    assert w_d == pytest.approx(sw.s.imag, rel=2e-3)


def test_linear_prediction_follows_the_simulator(params, pid_tuned):
    sw = pid_tuned.swing_modes()["x-z"]
    v = sw.vector * np.exp(-1j * np.angle(sw.vector[7]))
    dx = 1e-4 * v.real / abs(v[7])
    dx[16:] = 0.0  # the simulator starts the integrators at 0
    x0 = pid_tuned.equilibrium + dx
    res = sl.simulate(params, sl.PIDController(params), sl.trajectories.Hover(HOVER), 2.0,
                      x0=x0[:16])
    d = dx.copy()
    for _ in range(2000):
        d = pid_tuned.jacobian @ d
    err = np.abs(res.state[-1] - (pid_tuned.equilibrium[:16] + d[:16]))
    assert np.max(err) < 1e-3 * np.max(np.abs(d[:16]))


def test_paper_mba_gains_are_unstable_and_the_simulator_agrees(params, mba_paper):
    # The paper's attitude loop (Kpr = 100, Kdr = 80: poles -1.27 and -78.7 rad/s) is as
    # slow as its position loop; the cascade oscillates at about 10 rad/s and grows.
    assert not mba_paper.is_stable
    worst = max(mba_paper.unstable_modes(), key=lambda m: m.s.real)
    assert worst.s.real > 0.1
    assert worst.dominant[0][0] in ("theta_dot", "phi_dot")  # the attitude rates
    x0 = sl.initial_state(params, HOVER)
    x0[4] = 1e-7  # rad
    res = sl.simulate(params, sl.ModelBasedController(params, "paper"),
                      sl.trajectories.Hover(HOVER), 14.0, x0=x0)
    assert res.event is None
    rate, w_d = _envelope_fit(res.t, res.state[:, 4], 6.0)
    assert rate == pytest.approx(worst.s.real, rel=0.02)
    assert w_d == pytest.approx(abs(worst.s.imag), rel=0.01)


def test_loop_poles_closed_form():
    poles = an.loop_poles(sl.MBAGains.preset("paper"))
    for key in ("position", "attitude"):
        for axis in poles[key]:
            np.testing.assert_allclose(axis, [-40 + math.sqrt(1500), -40 - math.sqrt(1500)])
            np.testing.assert_allclose(axis, [-1.27, -78.73], atol=5e-3)
    tuned = an.loop_poles("tuned", controller="mba")
    np.testing.assert_allclose(tuned["position"][0], [-2.0, -2.0])
    np.testing.assert_allclose(tuned["attitude"][2], [-30.0, -30.0])
    g = sl.PIDGains.preset("tuned")
    pid = an.loop_poles(g)
    for i in range(3):
        r = pid["position"][i]
        assert r.shape == (3,)
        # Vieta for s^3 + Kd s^2 + Kp s + Ki
        assert -np.sum(r).real == pytest.approx(g.kd_pos[i])
        assert -np.prod(r).real == pytest.approx(g.ki_pos[i])
        assert np.all(r.real < 0)
    assert pid["attitude"][0].shape == (2,)  # Ki = 0: a PD loop


def test_python_controller_is_linearized_through_update(params):
    class PythonMBA(sl.ModelBasedController):
        def compiled(self):
            return None

    comp = an.closed_loop_modes(params, sl.ModelBasedController(params, "paper"))
    py = an.closed_loop_modes(params, PythonMBA(params, "paper"))
    np.testing.assert_allclose(py.jacobian, comp.jacobian, rtol=0, atol=1e-8)
    np.testing.assert_allclose(np.sort_complex(py.z), np.sort_complex(comp.z), atol=1e-6)


def test_lagrange_model_gives_the_same_swing(params, mba_tuned):
    f, z = an.swing_mode(params, "mba", "tuned", model="lagrange")
    sw = mba_tuned.swing_modes()["x-z"]
    assert f == pytest.approx(sw.frequency, rel=1e-8)
    assert z == pytest.approx(sw.damping, abs=1e-8)


def test_report_and_cli(params):
    text = an.report(params, controllers=("pid",), gains=("tuned",), list_modes=True)
    assert "| pid | tuned | yes |" in text
    assert "all modes" in text
    parser = argparse.ArgumentParser()
    modes_cli.register(parser.add_subparsers())
    args = parser.parse_args(["modes", "--controller", "pid", "--gains", "tuned", "--json"])
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert args.func(args) == 0
    out = json.loads(buf.getvalue())
    assert out["stable"] is True
    assert 0.0 < out["swing"]["x-z"]["damping"] < 1.0
    assert len(out["loop_poles"]["position"]) == 3


def test_bad_arguments(params):
    with pytest.raises(ValueError, match="controller"):
        an.closed_loop_modes(params, "hal9000")
    with pytest.raises(ValueError, match="model"):
        an.closed_loop_modes(params, "mba", model="euler")
    with pytest.raises(ValueError, match="dt"):
        an.closed_loop_modes(params, "mba", dt=0.0)
