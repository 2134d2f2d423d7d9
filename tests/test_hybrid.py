"""The hybrid taut/slack cable and the chart-free taut cable, checked against physics.

Closed forms: a slack load flies a parabola; the total momentum changes only by the
external impulse, jerks or not; a perfectly inelastic jerk takes mu v_r^2 / 2 of kinetic
energy, a jerk of restitution e takes (1 - e^2) of that; bounces in a uniformly
accelerating frame last e times as long each time; a load whirling about a falling
quadrotor moves in a circle at constant speed and conserves energy through the
horizontal cable, where the (alpha, beta) chart is singular.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from conftest import assert_one_error_line, cli

import slungload as sl
from slungload.environment import Impulse
from slungload.models.slack import LOAD_V, LOAD_X, N_FREE, chart, jerk
from slungload.models.state import ALPHA, ALPHA_DOT, BETA, VX, VZ, X, Z

DT = 1e-3


def _params(**kw):
    return sl.Params.sadr2014(k_l=0.0, k_r=0.0, **kw)


def _momentum(p, res):
    return p.m * res.state[:, VX:VZ + 1] + p.m_load * res.load_velocity


def _energy(p, res):
    v, vL = res.state[:, VX:VZ + 1], res.load_velocity
    return (0.5 * p.m * np.sum(v * v, axis=1) + 0.5 * p.m_load * np.sum(vL * vL, axis=1)
            + p.g * (p.m * res.state[:, Z] + p.m_load * res.load_position[:, 2]))


def _toss(p, impulse, thrust, duration=1.5, **kw):
    """Open loop, level, a vertical impulse on the hanging load in the period [0.5, 0.501)."""
    return sl.simulate(p, [thrust, 0.0, 0.0, 0.0], None, duration, dt=DT,
                       disturbances=[Impulse([0.0, 0.0, impulse], at=0.5005)], **kw)


def test_a_flight_that_never_goes_slack_is_the_taut_model_bit_for_bit():
    for model in ("newton_euler", "lagrange"):
        hybrid = sl.run_scenario("circle", model=model)
        taut = sl.run_scenario("circle", model=model, cable="taut")
        assert hybrid.slack_phases == 0 and hybrid.switches == 0
        np.testing.assert_array_equal(hybrid.state, taut.state)
        np.testing.assert_array_equal(hybrid.tension, taut.tension)
        assert hybrid.taut.all()


def test_a_tossed_load_flies_the_parabola():
    """An upward impulse I on the hanging load, delivered as I / dt over one control
    period: the tension would go negative, so the cable goes slack at the period's start
    and the load flies free, under the push and then gravity alone (1e-9 m)."""
    p = _params()
    I = 0.5  # N s
    res = _toss(p, I, p.hover_thrust)
    assert res.completed
    assert res.switch_t[0] == pytest.approx(0.5, abs=1e-12)
    assert not res.switch_taut[0]
    t_end = res.switch_t[1]  # the jerk
    t1 = 0.501
    a_push = I / (p.m_load * DT) - p.g
    z1 = 1.0 + 0.5 * a_push * DT**2  # the load hangs 1 m below the quadrotor at z = 2 m
    v1 = a_push * DT
    free = (res.t >= t1 - 1e-12) & (res.t < t_end)
    assert free.sum() > 100 and not res.taut[free].any()
    tau = res.t[free] - t1
    z = z1 + v1 * tau - 0.5 * p.g * tau**2
    np.testing.assert_allclose(res.load_position[free, 2], z, rtol=0, atol=1e-9)
    np.testing.assert_allclose(res.load_position[free, :2], 0.0, atol=1e-12)
    assert np.all(res.tension[free] == 0.0)


def test_momentum_changes_by_the_external_impulse_across_each_jerk():
    """Thrust 10 % above the weight, level: between two control instants the total
    momentum changes by (U1 - (m + m_L) g) dt along z, whether the cable jerks taut in
    between or not (the jerk is internal)."""
    p = _params()
    U1 = 1.1 * p.hover_thrust
    res = _toss(p, 0.5, U1, duration=2.0, restitution=0.3)
    assert res.completed and res.slack_phases >= 2
    P = _momentum(p, res)
    step = (U1 - p.total_mass * p.g) * DT
    for ts in res.switch_t[res.switch_taut]:
        k = np.searchsorted(res.t, ts) - 1  # t_k <= ts < t_k+1
        dP = P[k + 1] - P[k]
        scale = np.linalg.norm(P[k])
        assert abs(dP[2] - step) <= 1e-10 * scale, (ts, dP, step)
        np.testing.assert_allclose(dP[:2], 0.0, atol=1e-10 * scale)


@pytest.mark.parametrize("e", [0.0, 0.5, 1.0])
def test_a_jerk_takes_the_closed_form_energy_and_keeps_the_momentum(rng, e):
    """Impulse J = (1 + e) mu v_r along the cable: kinetic energy lost
    (1 - e^2) mu v_r^2 / 2, momentum unchanged (random states at the cable's length)."""
    p = _params()
    arr = p.to_array()
    mu = p.m * p.m_load / p.total_mass
    for _ in range(200):
        c = np.zeros(N_FREE)
        c[X:X + 3] = rng.normal(size=3)
        u = rng.normal(size=3)
        u /= np.linalg.norm(u)
        c[LOAD_X:LOAD_X + 3] = c[X:X + 3] + p.cable_length * u
        c[VX:VX + 3] = rng.normal(size=3)
        c[LOAD_V:LOAD_V + 3] = rng.normal(size=3)
        v_r = np.dot(c[LOAD_V:LOAD_V + 3] - c[VX:VX + 3], u)
        if v_r <= 0.1:
            continue
        before = c.copy()
        ke = lambda s: 0.5 * p.m * s[VX:VX + 3] @ s[VX:VX + 3] + 0.5 * p.m_load * (  # noqa: E731
            s[LOAD_V:LOAD_V + 3] @ s[LOAD_V:LOAD_V + 3])
        taut = jerk(c, arr, e, 1e-9)
        assert taut == (e == 0.0)
        lost = ke(before) - ke(c)
        assert lost == pytest.approx((1 - e**2) * 0.5 * mu * v_r**2, rel=1e-9, abs=1e-13)
        P0 = p.m * before[VX:VX + 3] + p.m_load * before[LOAD_V:LOAD_V + 3]
        P1 = p.m * c[VX:VX + 3] + p.m_load * c[LOAD_V:LOAD_V + 3]
        np.testing.assert_allclose(P1, P0, rtol=0, atol=1e-13 * (1 + np.abs(P0).max()))
        v_r_after = np.dot(c[LOAD_V:LOAD_V + 3] - c[VX:VX + 3], u)
        assert v_r_after == pytest.approx(-e * v_r, abs=1e-12)


def test_a_cable_never_pushes(rng):
    """At the length but coming together, a jerk does nothing: the cable stays slack."""
    p = _params()
    c = np.zeros(N_FREE)
    c[LOAD_X + 2] = -p.cable_length
    c[LOAD_V + 2] = 0.5  # the load rising towards the quadrotor
    before = c.copy()
    assert not jerk(c, p.to_array(), 0.0, 1e-9)
    np.testing.assert_array_equal(c, before)


def test_bounces_shrink_by_the_restitution():
    """Level thrust and a ballistic load: their relative acceleration is constant, so a
    rebound at e v_r lasts e times as long as the flight before it."""
    p = _params()
    e = 0.5
    res = _toss(p, 0.5, p.hover_thrust, duration=2.0, restitution=e)
    t = res.switch_t
    slack_starts = t[~res.switch_taut]
    jerks = t[res.switch_taut]
    n = min(slack_starts.size, jerks.size)
    assert n >= 4
    durations = jerks[:n] - slack_starts[:n]
    np.testing.assert_allclose(durations[2:n] / durations[1:n - 1], e, rtol=1e-6)
    assert res.slack_phases == slack_starts.size
    assert res.taut[-1]  # the bounces end (below g h the cable stays taut)
    assert res.slack_time == pytest.approx(durations.sum(), rel=1e-9)


def test_a_horizontal_cable_is_flown_through_and_energy_is_kept():
    """No thrust, no drag: both bodies fall together and the load whirls about the
    quadrotor in the y-z plane at the rate it started with, through alpha = 90 deg
    (where the chart is singular) again and again; its relative position stays
    r (0, sin w t, -cos w t) and the energy is conserved (1e-9 relative)."""
    p = _params()
    w = 3.0  # rad/s
    x0 = sl.initial_state(p, [0.0, 0.0, 50.0])
    x0[ALPHA_DOT] = w
    res = sl.simulate(p, [0.0, 0.0, 0.0, 0.0], None, 5.0, x0=x0, dt=DT)
    assert res.completed
    assert res.slack_phases == 0
    assert np.abs(res.state[:, ALPHA]).max() > math.radians(89.0)
    rel = res.load_position - res.position
    wt = w * res.t
    expected = p.cable_length * np.column_stack([0 * wt, np.sin(wt), -np.cos(wt)])
    np.testing.assert_allclose(rel, expected, rtol=0, atol=1e-9)
    E = _energy(p, res)
    np.testing.assert_allclose(E, E[0], rtol=1e-9)
    mu = p.m * p.m_load / p.total_mass
    np.testing.assert_allclose(res.tension, mu * p.cable_length * w**2, rtol=1e-9)


def test_the_chart_free_flight_agrees_with_the_chart_where_both_hold():
    """Off the chart and back: a whirl of 40 deg amplitude never leaves the chart; one
    of 89 deg does, and its samples below 70 deg agree with the same motion flown with
    the chart margin at 1 deg (chart almost throughout) to 1e-9."""
    p = _params()
    x0 = sl.initial_state(p, [0.0, 0.0, 50.0])
    x0[ALPHA_DOT] = 2.0
    a = sl.simulate(p, [0.0] * 4, None, 1.0, x0=x0, dt=DT)
    b = sl.simulate(p, [0.0] * 4, None, 1.0, x0=x0, dt=DT, singularity_margin_deg=1.0)
    low = np.abs(a.state[:, ALPHA]) < math.radians(70.0)
    np.testing.assert_allclose(a.load_position[low], b.load_position[low], atol=1e-9)


def test_the_taut_cable_model_stops_where_the_hybrid_flies_on():
    """Table 1's gains: the PID on the linear path and the MBA on the circle lose the
    load's tension; the taut model stops there, the hybrid one flies to the end."""
    for kw in ({"scenario": "linear", "controller": "pid"}, {"scenario": "circle"}):
        taut = sl.run_scenario(**kw, gains="paper", cable="taut")
        assert taut.event is not None and taut.event.name == "slack_cable"
        hybrid = sl.run_scenario(**kw, gains="paper")
        assert hybrid.completed, hybrid.event
        assert hybrid.slack_phases >= 1 and hybrid.slack_time > 0.0
        m = hybrid.metrics()
        assert m["slack_phases"] == hybrid.slack_phases
        assert m["slack_time_s"] == hybrid.slack_time
        # the first slack instant is where the taut model stopped
        assert hybrid.switch_t[0] == pytest.approx(taut.event.time, abs=1e-12)


def test_the_csv_has_the_load_and_the_mode(tmp_path):
    p = _params()
    res = _toss(p, 0.5, p.hover_thrust, duration=1.0)
    path = tmp_path / "t.csv"
    res.to_csv(path, every=1)
    header = path.read_text(encoding="utf-8").splitlines()[0].split(",")
    i = header.index("xL")  # the original columns end there; later ones are appended
    assert header[i:i + 4] == ["xL", "yL", "zL", "taut"] and i + 4 == 31
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_allclose(data[:, i + 2], res.load_position[:, 2], rtol=1e-9)
    np.testing.assert_array_equal(data[:, i + 3], res.taut.astype(float))
    assert 0 < (data[:, i + 3] == 0).sum() < data.shape[0]
    vz = data[:, header.index("vzL")]  # the load's velocity, taut or slack
    np.testing.assert_allclose(vz, res.load_velocity[:, 2], rtol=1e-9, atol=1e-12)


BASE = """\
[scenario]
duration = 0.5
[trajectory]
kind = "hover"
position = [0.0, 0.0, 2.0]
[controller]
kind = "mba"
"""


@pytest.mark.parametrize(("extra", "needle"), [
    ("[cable]\nrestitution = -0.1\n", "[cable] restitution = -0.1: must be in [0, 1]"),
    ("[cable]\nrestitution = 1.5\n", "[cable] restitution = 1.5: must be in [0, 1]"),
    ('[cable]\nmodel = "elastic"\n', "[cable] model = 'elastic': allowed are taut, hybrid"),
    ("[cable]\nlength = 2.0\n", "[cable] unknown key 'length'; allowed are model, restitution"),
])
def test_bad_cable_tables_are_refused(tmp_path, capsys, extra, needle):
    path = tmp_path / "c.toml"
    path.write_text(BASE + extra, encoding="utf-8")
    out = tmp_path / "out"
    rc, stdout, err = cli(["run", str(path), "--out", str(out)], capsys)
    assert_one_error_line(rc, stdout, err, needle)
    assert not out.exists()


def test_simulate_refuses_a_bad_cable():
    p = _params()
    with pytest.raises(ValueError, match=r"^restitution = 2: must be in \[0, 1\]"):
        sl.simulate(p, [p.hover_thrust, 0, 0, 0], None, 0.1, restitution=2)
    with pytest.raises(ValueError, match=r"^cable = 'rope': allowed are taut, hybrid"):
        sl.simulate(p, [p.hover_thrust, 0, 0, 0], None, 0.1, cable="rope")


def test_the_cable_model_from_a_file_and_the_command_line(tmp_path, capsys):
    path = tmp_path / "c.toml"
    path.write_text(BASE + '[cable]\nmodel = "Taut"\nrestitution = 0.25\n', encoding="utf-8")
    sc = sl.load_scenario(path)
    assert (sc.cable, sc.restitution) == ("taut", 0.25)
    out = tmp_path / "o"
    rc, stdout, _ = cli(["run", "linear", "--controller", "pid", "--gains", "paper",
                         "--duration", "3", "--out", str(out)], capsys)
    assert rc == 0 and "cable slack" in stdout
    rc, _, err = cli(["run", "linear", "--controller", "pid", "--gains", "paper",
                      "--duration", "3", "--cable", "taut", "--out", str(tmp_path / "o2")],
                     capsys)
    assert rc == 1 and "slack" in err


def test_restitution_from_the_command_line(tmp_path, capsys):
    out = tmp_path / "o"
    rc, stdout, err = cli(["run", "hover", "--restitution", "1.5", "--out", str(out)], capsys)
    assert_one_error_line(rc, stdout, err, "--restitution = 1.5: must be in [0, 1]")
    assert not out.exists()
    phases = {}
    for e in ("0", "0.5"):
        rc, _, _ = cli(["run", "linear", "--controller", "pid", "--gains", "paper",
                        "--duration", "3", "--restitution", e, "--out", str(out / e)], capsys)
        assert rc == 0
        phases[e] = json.loads((out / e / "metrics.json").read_text())["slack_phases"]
    assert phases["0.5"] > phases["0"] >= 1  # each rebound starts a slack phase


@pytest.mark.parametrize("prev", [3.0, 3.0 + 2 * math.pi, -3.3, 0.2])
def test_the_chart_of_a_free_state_keeps_beta_on_its_turn(prev):
    """The chart written from the bodies' positions (slack, or off the chart) takes beta
    within pi of its previous value: the same direction, no 2 pi jump in the record."""
    c = np.zeros(N_FREE)
    beta = math.pi + 0.05  # the load just past the top in the x-z plane
    c[LOAD_X:LOAD_X + 3] = -np.array([math.sin(beta), 0.0, math.cos(beta)])
    c[BETA] = prev
    chart(c)
    assert abs(c[BETA] - prev) <= math.pi
    assert (math.sin(c[BETA]), math.cos(c[BETA])) == pytest.approx(
        (math.sin(beta), math.cos(beta)), abs=1e-14)  # 2 pi turns added: rounding
    assert c[ALPHA] == pytest.approx(0.0, abs=1e-15)
