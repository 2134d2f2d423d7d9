"""The winch in the simulator: the 9-DOF models flown with the winch's servo, checked
against the energy balance with the winch's work, the adiabatic invariant of a pendulum
whose cable shortens slowly, closed forms of a hoisted load, and the servo's limits."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import assert_one_error_line, cli

import slungload as sl
from slungload.models.state import N_STATE_WINCH, R_DOT, R
from slungload.models.winch import winch_energy
from slungload.models.winch_servo import smoothstep_profile
from slungload.paper.beyond import HOIST, adiabatic_invariant, hoisting_pendulum
from slungload.report import figures as plots

CALM = dict(k_l=0.0, k_r=0.0)


def _start(p, r0, alpha=0.0, beta=0.0, z=5.0):
    y = np.zeros(N_STATE_WINCH)
    y[2], y[6], y[7], y[R] = z, alpha, beta, r0
    return y


def test_energy_balance_with_the_winchs_work():
    """No drag, constant vertical thrust: over each control period the thrust does
    U1 (z1 - z0) and the cable's pull -T_w (r1 - r0) (both held), so the energy of the
    9-DOF system changes by their sum; to 1e-8 of the winch's work, both models."""
    p = sl.Params.sadr2014(**CALM)
    U1 = (p.m + p.m_load) * p.g
    winch = sl.Winch(reference=[[0.0, 1.0], [1.5, 1.8], [3.5, 0.6]], max_rate=2.0)
    for model in (sl.NewtonEulerWinchModel(p), sl.LagrangeWinchModel(p)):
        res = sl.simulate(model, [U1, 0, 0, 0], duration=4.0, dt=1e-3, winch=winch,
                          x0=_start(p, 1.0, alpha=0.3, beta=-0.2))
        assert res.completed and res.model == model.name
        q, qd = res.state[:, :9], res.state[:, 9:]
        E = np.array([winch_energy(p, a, b) for a, b in zip(q, qd, strict=True)])
        work = np.concatenate([[0.0], np.cumsum(U1 * np.diff(q[:, 2])
                                                 - res.tension[:-1] * np.diff(q[:, R]))])
        winch_work = np.cumsum(res.tension[:-1] * np.diff(q[:, R]))
        assert np.abs(winch_work).max() > 1.0  # the winch does work (J)
        err = np.abs(E - E[0] - work).max()
        assert err <= 1e-8 * np.abs(winch_work).max(), (model.name, err)


def test_a_slowly_shortening_pendulum_keeps_its_adiabatic_invariant(tmp_path):
    """The quadrotor held (a 10 t body at its hover thrust), the cable hauled in from 2 m to
    1 m over 60 s: the swing's energy over its frequency, E / sqrt(g / r), stays the same
    to 1 % and the amplitude grows as r^(-3/4) (figure S6 of ``reproduce``)."""
    res = hoisting_pendulum()
    assert res.completed and res.model == "newton_euler_winch"
    h = HOIST
    J, before, after = adiabatic_invariant(res)
    assert abs(res.state[-1, R] - h["r1"]) < 1e-3
    assert np.abs(res.position - res.position[0]).max() < 1e-4  # the quadrotor is held
    assert after == pytest.approx(before, rel=0.01)
    a = res.state[:, 6]
    amp0 = np.abs(a[res.t < h["start"]]).max()
    amp1 = np.abs(a[res.t > h["end"] + 2.0]).max()
    assert amp0 == pytest.approx(h["alpha0"], rel=1e-3)
    assert amp1 / amp0 == pytest.approx((h["r0"] / h["r1"]) ** 0.75, rel=0.01)
    path = plots.plot_hoisting_pendulum(res, h["alpha0"], h["r0"], tmp_path / "s6.png",
                                        number="S6", text="hoisting")
    assert path.stat().st_size > 20_000


def test_a_constant_pull_hoists_with_the_closed_form_acceleration():
    """A direct force input T on a hanging load under the hover thrust: the cable's
    acceleration is constant, r_dd = g (1 + m_L / m) - T (1 / m + 1 / m_L), and RK4
    flies the parabola to rounding (both models); the load's acceleration then gives the
    tension m_L (g + z_L_dd) = T."""
    p = sl.Params.sadr2014(**CALM)
    U1 = (p.m + p.m_load) * p.g
    for T in (2.0, 4.5):
        winch = sl.Winch(force=[[0.0, T]], initial_length=1.5)
        rdd = p.g * (1.0 + p.m_load / p.m) - T * (1.0 / p.m + 1.0 / p.m_load)
        for model in (sl.NewtonEulerWinchModel(p), sl.LagrangeWinchModel(p)):
            res = sl.simulate(model, [U1, 0, 0, 0], duration=0.5, dt=1e-3, winch=winch)
            assert res.completed
            np.testing.assert_allclose(res.state[:, R], 1.5 + 0.5 * rdd * res.t ** 2,
                                       rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(res.tension, T, rtol=0, atol=0)
            zL = res.load_position[:, 2]
            zL_dd = np.diff(zL, 2) / 1e-6
            np.testing.assert_allclose(p.m_load * (p.g + zL_dd), T, rtol=1e-5)


def test_the_servo_tracks_its_reference_within_its_limits():
    """A move slower than the drum's limit is followed to a few mm and ends on the
    reference; a faster one is flown at the rate limit (to 1 %), with the pull
    within its limit; a hover controller holds the quadrotor meanwhile."""
    p = sl.Params.sadr2014()
    slow = sl.Winch(reference=[[1.0, 1.0], [6.0, 2.0]])
    res = sl.simulate(p, "mba", duration=9.0, dt=1e-3, winch=slow)
    assert res.completed and res.model == "newton_euler_winch"
    ref = smoothstep_profile(slow.points, res.t)
    assert np.abs(res.state[:, R] - ref[:, 0]).max() < 5e-3
    assert abs(res.state[-1, R] - 2.0) < 1e-4
    fast = sl.Winch(reference=[[1.0, 1.0], [2.0, 2.0]], max_rate=0.25, max_force=8.0)
    res = sl.simulate(p, "mba", duration=8.0, dt=1e-3, winch=fast)
    rd = res.state[:, R_DOT]  # the commanded rate is clipped; the rate follows it in 50 ms
    assert 0.24 < rd.max() <= 0.25 * 1.01
    assert res.tension.max() <= 8.0 and res.tension.min() >= 0.0
    assert abs(res.state[-1, R] - 2.0) < 1e-3
    # at the rate limit the metre takes 1 / 0.25 = 4 s
    t_half = res.t[np.argmax(res.state[:, R] >= 1.5)]
    assert 1.0 + 2.0 < t_half < 1.0 + 2.0 + 0.6


def test_held_at_its_length_the_winch_flies_as_the_fixed_cable():
    """A 9-DOF model whose winch holds the length flies the circle as the 8-DOF model does,
    to the servo's small stretch (its pull is held over each period); the two 9-DOF
    models fly the same flight."""
    sc = sl.load_scenario("circle")
    res8 = sl.run_scenario(sc, duration=10.0)
    res9 = sl.run_scenario(sc, duration=10.0, winch=sl.Winch(reference=[[0.0, 1.0]]))
    res9l = sl.run_scenario(sc, duration=10.0, model="lagrange",
                            winch=sl.Winch(reference=[[0.0, 1.0]]))
    assert res9.model == "newton_euler_winch" and res9l.model == "lagrange_winch"
    assert np.abs(res9.state[:, R] - 1.0).max() < 1e-4
    np.testing.assert_allclose(res9.position, res8.position, rtol=0, atol=1e-4)
    np.testing.assert_allclose(res9.load_position, res8.load_position, rtol=0, atol=2e-4)
    np.testing.assert_allclose(res9l.state, res9.state, rtol=0, atol=1e-8)


def test_the_simulator_refuses_what_the_winch_cannot_fly():
    p = sl.Params.sadr2014()
    with pytest.raises(ValueError, match=r"rate_gain = 3000 /s: with the control period dt "
                                         r"= 0.001 s it must be below 1 / dt = 1000 /s"):
        sl.simulate(p, "mba", duration=0.1, winch=sl.Winch(reference=[[0, 1]],
                                                           rate_gain=3000.0))
    with pytest.raises(ValueError, match=r"initial cable length r = 0.02 m .*>= 0.05 m"):
        sl.simulate(sl.Params.sadr2014(cable_length=0.02), "mba", duration=0.1,
                    winch=sl.Winch(force=[[0.0, 3.0]]))
    with pytest.raises(ValueError, match=r"^winch: expected a Winch"):
        sl.simulate(p, "mba", duration=0.1, winch=[[0.0, 1.0]])


def test_a_python_controller_flies_a_winch_as_the_compiled_one_does():
    """A Python controller reads the 8-DOF state (16 values) and flies the flight the
    compiled open loop flies, float for float; a 16-entry start works with no reference."""
    p = sl.Params.sadr2014()
    U = [p.hover_thrust, 0.0, 0.0, 0.0]
    seen = []

    def f(t, state, ref):
        seen.append(state.shape)
        return U

    winch = sl.Winch(reference=[[0.2, 1.0], [1.0, 1.3]])
    x0 = sl.initial_state(p, [0.0, 0.0, 3.0])
    x0[6] = 0.1
    a = sl.simulate(p, f, duration=1.5, x0=x0, winch=winch)
    b = sl.simulate(p, U, duration=1.5, x0=x0, winch=winch)
    assert set(seen) == {(16,)} and a.state.shape[1] == 18
    np.testing.assert_array_equal(a.state, b.state)
    np.testing.assert_array_equal(a.tension, b.tension)
    assert a.state[0, R] == 1.0 and abs(a.state[-1, R] - 1.3) < 1e-2


def test_a_winch_reaching_the_quadrotor_stops_with_a_named_event():
    p = sl.Params.sadr2014(**CALM)
    res = sl.simulate(p, [(p.m + p.m_load) * p.g, 0, 0, 0], duration=2.0, dt=1e-3,
                      winch=sl.Winch(force=[[0.0, 20.0]], max_force=20.0))
    assert not res.completed and res.event.name == "cable_length_limit"
    assert res.state[-1, R] > 0.05 and len(res.t) > 10  # what it computed is kept


@pytest.mark.parametrize("kwargs, words", [
    (dict(reference=[[0.0, 1.0], [2.0, 1.5], [1.0, 2.0]]), "strictly increasing"),
    (dict(reference=[[0.0, 0.01]]), r"in \[0.05, 10000\] m"),
    (dict(reference=[[0.0, 1.0]], max_rate=-1.0), "max_rate"),
    (dict(reference=[[0.0, 1.0]], max_force=0.0), "max_force"),
    (dict(force=[[0.0, -1.0]]), "cannot push"),
    (dict(), "one of the two"),
    (dict(reference=[[0.0, 1.0, 2.0]]), "pairs of numbers"),
    (dict(reference=[]), "pairs of numbers"),
    (dict(reference=[[0.0, float("nan")]]), "finite"),
    (dict(reference=[[0.0, True]]), "pairs of numbers"),
    (dict(reference="1.0"), "pairs of numbers"),
    (dict(reference=[[0.0, 1.0]], max_rate="1"), "max_rate = '1': must be a real number"),
    (dict(reference=[[0.0, 1.0], [1e-300, 2.0]]), "at least 1e-06 s apart"),
    (dict(reference=[[0.0, 1e9]]), r"in \[0.05, 10000\] m"),
    (dict(force=[[0.0, 1.0], [0.0, 2.0]]), "strictly increasing"),
    (dict(reference=[[0.0, 1.0]], initial_length=1.0), "only with a force input"),
])
def test_bad_winch_input_is_refused_by_name(kwargs, words):
    with pytest.raises(ValueError, match=words):
        sl.Winch(**kwargs)


def test_a_scenario_winch_runs_and_bad_tables_exit_2(tmp_path, capsys):
    good = tmp_path / "hoist.toml"
    good.write_text(
        '[scenario]\nname = "hoist"\nduration = 4.0\ncontrol_rate = 500\n'
        '[trajectory]\nkind = "hover"\nposition = [0.0, 0.0, 3.0]\n'
        '[controller]\nkind = "mba"\n'
        '[winch]\nreference = [[0.5, 1.0], [3.0, 1.6]]\nmax_rate = 0.8\n')
    sc = sl.load_scenario(good)
    assert sc.winch is not None and sc.winch.max_rate == 0.8
    out = tmp_path / "out"
    rc, _, _ = cli(["run", str(good), "--out", str(out)], capsys)
    assert rc == 0
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert "r" in header and "r_dot" in header
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["model"] == "newton_euler_winch" and metrics["completed"]
    bad = tmp_path / "bad.toml"
    for old, new, needle in [
            ("[[0.5, 1.0], [3.0, 1.6]]", "[[3.0, 1.0], [0.5, 1.6]]",
             "[winch] reference: times [3.0, 0.5] must be >= 0 and strictly increasing"),
            ("max_rate = 0.8", "max_rate = -0.8", "[winch] max_rate = -0.8: must be > 0"),
            ("max_rate = 0.8", "speed = 0.8", "[winch] unknown key 'speed'")]:
        bad.write_text(good.read_text().replace(old, new))
        rc, stdout, err = cli(["run", str(bad), "--out", str(tmp_path / "o2")], capsys)
        assert_one_error_line(rc, stdout, err, needle)
        assert not (tmp_path / "o2").exists()


def test_paying_out_lowers_the_load_by_the_length_paid_out():
    """The sign conventions: r measured from the quadrotor down, so paying out 0.8 m
    lowers the load 0.8 m below the quadrotor (held by its controller)."""
    p = sl.Params.sadr2014()
    res = sl.simulate(p, "mba", duration=6.0, dt=1e-3,
                      winch=sl.Winch(reference=[[0.5, 1.0], [3.5, 1.8]]))
    dz_load = res.load_position[-1, 2] - res.load_position[0, 2]
    dz_quad = res.position[-1, 2] - res.position[0, 2]
    assert dz_load - dz_quad == pytest.approx(-0.8, abs=2e-3)
    assert math.isfinite(res.metrics()["max_swing_deg"])
