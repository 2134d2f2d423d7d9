"""Controllers: the model-based one's exactness, limits, PID anti-windup, gains, case studies."""

import math

import numpy as np
import pytest

import slungload as sl
from slungload.control.gains import GainError
from slungload.control.model_based import attitude_setpoint
from slungload.frames import rotation
from slungload.scenario import run_scenario


def _eq24_flight(params, w_att):
    """Start 5 cm above a hover point, the load swinging through the vertical."""
    g = sl.MBAGains(kp_pos=4.0, kd_pos=4.0, kp_att=w_att**2, kd_att=2 * w_att)
    x0 = sl.initial_state(params, [0.0, 0.0, 3.05])
    x0[14:16] = [0.25, -0.3]  # cable-angle rates (rad/s): about 7 deg of swing
    ref = sl.trajectories.Hover(position=(0, 0, 3), duration=5.0)
    res = sl.simulate(params, sl.ModelBasedController(params, g), ref, 5.0, x0=x0)
    assert res.completed
    z_expected = 3.0 + 0.05 * (1 + 2.0 * res.t) * np.exp(-2.0 * res.t)
    return (np.max(np.abs(res.position[:, 2] - z_expected)),
            np.max(np.abs(res.position[:, :2])), res)


def test_mba_error_obeys_eq24_while_the_load_swings(params):
    """e'' + Kd e' + Kp e = 0 (eq. 24); with Kp = Kd^2 / 4 = 4 its closed form is
    (1 + 2 t) e^(-2 t). The cable's pull (vertical and centripetal here) is compensated by
    the model, so the load's swing does not disturb the quadrotor, and the swing goes on
    undamped about the held suspension point."""
    dz, dxy, res = _eq24_flight(params, 30.0)  # the default attitude loop
    assert res.swing_deg.max() > 6.0
    assert dz < 0.05 * 2e-3
    assert dxy < 1e-3
    assert res.swing_deg[res.t > 4].max() > 0.98 * res.swing_deg.max()
    # the horizontal residue comes from the finite attitude loop: it shrinks as the loop
    # gets faster; the vertical one (0.03 % of the offset) is at the sampling's floor
    dz2, dxy2, _ = _eq24_flight(params, 300.0)
    assert dxy2 < 0.1 * dxy
    assert max(dz, dz2) < 0.05 * 1e-3


def test_mba_holds_the_suspension_point_so_the_swing_is_sqrt_g_over_r(params):
    x0 = sl.initial_state(params, [0, 0, 3])
    x0[7] = 0.02
    res = sl.simulate(params, sl.ModelBasedController(params), None, 20.0, x0=x0)
    beta, t = res.state[:, 7], res.t
    s = np.nonzero(np.sign(beta[:-1]) != np.sign(beta[1:]))[0]
    tc = t[s] - beta[s] * (t[s + 1] - t[s]) / (beta[s + 1] - beta[s])
    w = 2 * np.pi / (2 * np.mean(np.diff(tc)))
    assert w == pytest.approx(params.pendulum_frequency, rel=2e-3)


def test_attitude_setpoint_points_the_thrust_along_the_force(rng):
    for _ in range(50):
        F = np.array([*rng.uniform(-3, 3, 2), rng.uniform(5, 15)])
        psi = rng.uniform(-np.pi, np.pi)
        Fx, Fy, Fz, phi, theta = attitude_setpoint(F[0], F[1], F[2], psi, math.radians(80), 0.1)
        b3 = rotation(phi, theta, psi)[:, 2]
        Fl = np.array([Fx, Fy, Fz])
        np.testing.assert_allclose(b3, Fl / np.linalg.norm(Fl), atol=1e-12)


def test_attitude_setpoint_limits_tilt_and_never_gives_nan():
    lim = math.radians(35)
    for F in ([1e6, -1e6, 1.0], [5.0, 0.0, -20.0], [0.0, 0.0, 0.0], [1e-300, 0, 1e-300]):
        Fx, Fy, Fz, phi, theta = attitude_setpoint(*F, 0.3, lim, 0.5)
        assert all(math.isfinite(v) for v in (Fx, Fy, Fz, phi, theta))
        tilt = math.acos(math.cos(phi) * math.cos(theta))
        assert tilt <= lim + 1e-12
        assert Fz >= 0.5


def test_large_initial_error_is_flown_without_nan(params):
    """A 36 m step: while the cable is taut the set-points stay within the tilt limit (35
    deg by default); the violent flight may end on an event (the load swings up and the
    taut cable would go slack), but cleanly, never with NaN. With the hybrid cable it flies
    on, slack, and stays finite."""
    ref = sl.trajectories.Hover(position=(30, -20, 10), duration=10)
    x0 = sl.initial_state(params, [0, 0, 2])
    for ctrl in (sl.ModelBasedController(params), sl.PIDController(params)):
        res = sl.simulate(params, ctrl, ref, 3.0, x0=x0, cable="taut")
        assert res.t.size > 1000
        assert np.all(np.isfinite(res.state)) and np.all(np.isfinite(res.U))
        tilt = np.degrees(np.arccos(np.cos(res.state[:, 3]) * np.cos(res.state[:, 4])))
        assert tilt.max() < 35.0 + 5.0
        hybrid = sl.simulate(params, ctrl, ref, 3.0, x0=x0)
        assert hybrid.t.size > 1000
        assert np.all(np.isfinite(hybrid.state)) and np.all(np.isfinite(hybrid.U))


def test_pid_integrators_do_not_wind_up(params):
    """Hold a point far out of reach of the tilt limit: the integrators stay bounded."""
    gains = sl.PIDGains()
    pid = sl.PIDController(params, gains)
    ref = sl.trajectories.Hover(position=(100, 0, 2), duration=5)
    sl.simulate(params, pid, ref, 5.0, x0=sl.initial_state(params, [0, 0, 2]))
    ki = np.array(gains.ki_pos)
    assert np.all(np.abs(ki * pid._state[:3]) <= gains.i_limit_pos + 1e-12)


def test_table1_presets():
    g = sl.MBAGains.preset("paper")
    assert g.kp_pos == (100.0,) * 3 and g.kd_pos == (80.0,) * 3
    assert g.kp_att == (100.0,) * 3 and g.kd_att == (80.0,) * 3
    p = sl.PIDGains.preset("paper")
    assert p.kp_pos == (50, 50, 40) and p.kd_pos == (8, 8, 14) and p.ki_pos == (8, 8, 20)
    assert p.kp_att == (80,) * 3 and p.ki_att == (10,) * 3 and p.kd_att == (8, 8, 6)
    # the paper's MBA loop s^2 + 80 s + 100 has a slow pole near -1.27 rad/s
    slow = max(np.roots([1, 80, 100]).real)
    assert slow == pytest.approx(-40 + math.sqrt(1500), rel=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [({"kp_pos": -1.0}, "kp_pos"), ({"kd_att": (1, 2)}, "kd_att"),
     ({"kp_att": float("nan")}, "kp_att"), ({"max_tilt_deg": 95.0}, "max_tilt_deg")],
)
def test_bad_gains(kwargs, field):
    with pytest.raises(GainError, match=f"^{field}"):
        sl.MBAGains(**kwargs)


def test_unknown_preset():
    with pytest.raises(GainError, match="tuned"):
        sl.PIDGains.preset("fast")


# ------------------------------------------------------------------ the paper's flights
def test_circle_mba_converges_below_a_centimetre_and_beats_pid():
    mba = run_scenario("circle", controller="mba")
    pid_paper = run_scenario("circle", controller="pid", gains="paper")
    pid = run_scenario("circle", controller="pid")
    assert mba.completed and pid.completed
    e_mba = mba.rms_error_over(20.0)
    assert e_mba < 0.01
    assert pid_paper.rms_error_over(20.0) > 3 * e_mba
    assert pid.rms_error_over(20.0) > 3 * e_mba
    # PID's x error oscillates about zero (a lag rotating with the reference) and does not
    # converge: it keeps changing sign with an amplitude well above the MBA's error
    ex = pid.position_error[pid.t >= 20.0, 0]
    assert ex.min() < -5 * e_mba and ex.max() > 5 * e_mba


def test_linear_mba_reaches_the_path_sooner_than_pid():
    mba = run_scenario("linear", controller="mba").metrics()
    pid = run_scenario("linear", controller="pid").metrics()
    assert mba["reach_time_s"] is not None and pid["reach_time_s"] is not None
    assert mba["reach_time_s"] < pid["reach_time_s"]


@pytest.mark.parametrize("scenario", ["hover", "takeoff"])
@pytest.mark.parametrize("controller", ["mba", "pid"])
def test_hover_and_takeoff_closed_loop(scenario, controller):
    res = run_scenario(scenario, controller=controller)
    m = res.metrics()
    assert res.completed
    assert m["max_swing_deg"] < 1.0
    assert m["max_position_error_m"] < 0.01


def test_paper_mba_gains_fly_badly():
    """Evidence for docs/paper.md: Table 1's MBA gains lose the load on the circle."""
    res = run_scenario("circle", controller="mba", gains="paper")
    tuned = run_scenario("circle", controller="mba")
    assert (not res.completed) or res.metrics()["max_swing_deg"] > 5 * tuned.metrics()[
        "max_swing_deg"]


def test_the_mba_of_a_run_alone_and_of_the_lanes_give_the_same_floats(rng):
    # mba_update (the loop of one run) takes mba_core's steps with its last one called;
    # the lanes inline mba_core's lane form (tuples, no wrapping, sincos_medium). All
    # three must agree bit for bit wherever the lane form says its shortcuts held, and
    # it must say so exactly where they could not (an angle difference beyond pi, an
    # angle beyond trig.MEDIUM)
    from slungload.control.model_based import G_MAX_TILT, MBAGains, mba_core, mba_update
    p = sl.Params.sadr2014()
    pm = p.to_array()
    gains = MBAGains().to_array(p)
    n_ok = n_out = 0
    for j in range(400):
        y = rng.normal(0.0, 0.3, 16)
        y[2] += 2.0
        ref = rng.normal(0.0, 0.5, 12)
        mem = np.array([rng.normal(0.0, 0.2), rng.normal(0.0, 0.2), float(j % 3 != 0),
                        rng.normal(0.0, 1.0), rng.normal(0.0, 1.0), float(j % 5 != 0)])
        if j % 4 == 1:  # yawed far from the reference: the lane form cannot wrap it
            y[5] = rng.choice([-1.0, 1.0]) * rng.uniform(3.2, 9.0)
        if j % 8 == 3:  # a memory of set-points more than pi away (rates differenced)
            mem[0] = rng.choice([-1.0, 1.0]) * 4.0
        if j % 16 == 7:  # a yaw beyond the lanes' sine range
            ref[9] = 1e7
        U, c = np.empty(4), mem.copy()
        mba_update(0.0, y, ref, gains, c, pm, 0.001, U)
        tan_tilt = math.tan(gains[G_MAX_TILT])
        u0, m0, ok0 = mba_core(y, ref, gains, mem.copy(), pm, 0.001, tan_tilt, False)
        u1, m1, ok1 = mba_core(tuple(y), tuple(ref), tuple(gains), tuple(mem), tuple(pm),
                               0.001, tan_tilt, True)
        assert ok0
        np.testing.assert_array_equal(np.array(u0), U)
        np.testing.assert_array_equal(np.array(m0), c)
        far = (abs(y[5] - ref[9]) > math.pi
               or (mem[2] > 0.5 and abs(m0[0] - mem[0]) >= math.pi) or abs(ref[9]) > 1e6)
        assert ok1 == (not far), j
        if ok1:
            np.testing.assert_array_equal(np.array(u1), U)
            np.testing.assert_array_equal(np.array(m1), c)
            n_ok += 1
        else:
            n_out += 1
    assert n_ok > 200 and n_out > 50
