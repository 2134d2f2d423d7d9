"""The environment: the external-input row read by both models, wind, gusts and impacts.

Expected values come from physics: the two independent models agree on the row's effect;
a calm row changes nothing, bit for bit; an impulse changes the system's momentum by the
impulse; the 1-cosine gust has its closed form; a steady wind carries a drifting vehicle
along at the wind's speed.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import assert_one_error_line, cli, random_state

import slungload as sl
from slungload.environment import ConstantWind, ForcePulse, Gust, Impulse, make_disturbance
from slungload.environment.base import N_D
from slungload.frames import cable_direction_dot
from slungload.models.lagrange import lagrange_derivative
from slungload.models.newton_euler import ne_derivative
from slungload.models.state import ALPHA, ALPHA_DOT, BETA, BETA_DOT, N_STATE


def _derivative(kernel, p, y, U, d):
    dy = np.empty(N_STATE)
    T = kernel(0.0, y, tuple(float(u) for u in U), tuple(float(x) for x in d), p, dy)
    return dy, T


def test_both_models_read_the_external_row_alike(rng):
    """Newton-Euler by hand and Lagrange from SymPy: the same accelerations and tension
    under random wind and forces, at random states (1e-10 relative)."""
    # drags that the wind acts through, on the quadrotor and on the load
    params = sl.Params.sadr2014(k_l=0.3, k_l2=0.05, k_r=0.01, load_drag_coefficient=0.47,
                                load_diameter=0.3)
    p = params.to_array()
    for _ in range(200):
        q, qd = random_state(rng)
        y = np.concatenate([q, qd])
        U = [rng.uniform(5.0, 15.0), *rng.uniform(-0.2, 0.2, 3)]
        d = rng.uniform(-3.0, 3.0, N_D)
        dy_ne, T_ne = _derivative(ne_derivative, p, y, U, d)
        dy_lg, T_lg = _derivative(lagrange_derivative, p, y, U, d)
        np.testing.assert_allclose(dy_lg, dy_ne, rtol=1e-10, atol=1e-10 * np.abs(dy_ne).max())
        assert T_lg == pytest.approx(T_ne, rel=1e-10, abs=1e-12)


def test_a_force_on_the_load_along_the_cable_changes_the_tension_only(params):
    """Hanging at rest, a force F straight down on the load: the tension is m_L g + F and
    nothing accelerates with the quadrotor held by its thrust (m + m_L) g + F."""
    p = params.to_array()
    y = np.zeros(N_STATE)
    y[2] = 2.0
    F = 0.7
    d = np.zeros(N_D)
    d[8] = -F
    for kernel in (ne_derivative, lagrange_derivative):
        dy, T = _derivative(kernel, p, y, [params.hover_thrust + F, 0, 0, 0], d)
        assert T == pytest.approx(params.m_load * params.g + F, rel=1e-12)
        np.testing.assert_allclose(dy[8:], 0.0, atol=1e-12)


@pytest.mark.parametrize("model", ["newton_euler", "lagrange"])
def test_a_calm_row_changes_nothing_bit_for_bit(params, model):
    mdl = sl.models.registry.model_class(model)(params)
    traj = sl.trajectories.Circle()
    runs = [sl.simulate(mdl, sl.ModelBasedController(params), traj, 2.0, disturbances=d)
            for d in (None, [], [ConstantWind([0.0, 0.0, 0.0])], Gust([0.0, 0.0, 0.0]))]
    for r in runs[1:]:
        assert np.array_equal(r.state, runs[0].state)
        assert np.array_equal(r.tension, runs[0].tension)


def _momentum(params, state):
    """m v + m_L v_L (kg m/s), v_L = v - r n_dot."""
    v = state[:, 8:11]
    nd = np.array([cable_direction_dot(s[ALPHA], s[BETA], s[ALPHA_DOT], s[BETA_DOT])
                   for s in state])
    return params.m * v + params.m_load * (v - params.cable_length * nd)


# the vertical part pulls the cable taut: a load kicked up, or a quadrotor kicked down,
# would slacken it (the taut model ends such a run with the slack_cable event)
@pytest.mark.parametrize(("target", "I"), [("load", [0.2, -0.1, -0.05]),
                                           ("quadrotor", [0.2, -0.1, 0.05])])
def test_an_impulse_changes_the_momentum_by_the_impulse(target, I):
    """No drag, level, the weight's thrust: only the impulse changes the total momentum."""
    params = sl.Params.sadr2014(k_l=0.0, k_r=0.0)
    I = np.array(I)
    for substeps, rtol in ((1, 1e-7), (8, 1e-11)):
        res = sl.simulate(params, [params.hover_thrust, 0, 0, 0], None, 3.0,
                          substeps=substeps, disturbances=[Impulse(I, at=1.0, target=target)])
        assert res.completed
        P = _momentum(params, res.state)
        k = np.searchsorted(res.t, 1.0)
        np.testing.assert_allclose(P[:k], 0.0, atol=1e-12)  # the weight's thrust, rounded
        # after the kick the momentum stays what it became ...
        np.testing.assert_allclose(P[k + 1:], np.broadcast_to(P[k + 1], P[k + 1:].shape),
                                   rtol=0, atol=1e-12)
        # ... the impulse, up to RK4's truncation error over the kick's period (a force
        # of I / dt), which falls as the fourth power of the step
        np.testing.assert_allclose(P[k + 1], I, rtol=0, atol=rtol * np.linalg.norm(I))


def test_the_gust_has_its_closed_form():
    A = np.array([4.0, -1.0, 0.5])
    g = Gust(A, start=5.0, length=2.0)
    t = np.array([0.0, 4.999, 5.0, 5.5, 6.0, 6.5, 7.0, 7.001, 20.0])
    w = g.sample(t)[:, :3]
    shape = np.array([0, 0, 0, 0.5, 1.0, 0.5, 0, 0, 0])
    np.testing.assert_allclose(w, shape[:, None] * A, atol=1e-15)
    assert not g.sample(t)[:, 3:].any()


def test_impacts_deliver_their_impulse_whatever_the_rate():
    for dt in (1e-3, 2e-3, 1e-2):
        t = np.arange(0.0, 2.0 + dt / 2, dt)
        rows = Impulse([0.2, 0, 0], at=0.5).sample(t)
        assert rows[:-1, 6].sum() * dt == pytest.approx(0.2, rel=1e-12)
        pulse = ForcePulse([0, 1.5, 0], at=0.5, duration=0.2, target="quadrotor").sample(t)
        assert pulse[:, 4].sum() * dt == pytest.approx(1.5 * 0.2, rel=1e-9)


def test_a_steady_wind_carries_a_drifting_vehicle_along():
    """With drag on its airspeed and the weight's thrust, the system drifts until it
    moves with the air: the centre of mass's velocity tends to the wind's."""
    params = sl.Params.sadr2014(k_l=0.5, k_r=0.0)
    w = np.array([2.0, -1.0, 0.0])
    res = sl.simulate(params, [params.hover_thrust, 0, 0, 0], None, 60.0,
                      disturbances=ConstantWind(w))
    assert res.completed
    v_cm = _momentum(params, res.state[-1:])[0] / params.total_mass
    np.testing.assert_allclose(v_cm, w, atol=1e-3)


@pytest.mark.parametrize(("kind", "kwargs", "match"), [
    ("gust", {"amplitude": [1, 0, 0], "length": -1.0}, r"^length = -1.0: must be > 0"),
    ("gust", {"amplitude": [1, 0]}, r"^amplitude = \[1, 0\]: must be three numbers"),
    ("impulse", {"impulse": [1, 0, 0], "target": "wing"}, r"^target = 'wing': allowed"),
    ("whirlwind", {}, r"^kind = 'whirlwind': allowed are constant, gust, dryden, impulse, force"),
    ("constant", {"speed": 3.0}, r"^constant: .*speed"),
])
def test_bad_disturbances_are_refused_in_one_line(kind, kwargs, match):
    with pytest.raises(ValueError, match=match):
        make_disturbance(kind, **kwargs)


def test_simulate_refuses_what_is_not_a_disturbance(params):
    with pytest.raises(ValueError, match=r"^disturbances = 'gust': expected a Disturbance"):
        sl.simulate(params, [params.hover_thrust, 0, 0, 0], None, 0.1, disturbances="gust")


# ------------------------------------------------------------------ scenarios
def test_the_kick_scenario_swings_the_load_as_a_struck_pendulum():
    """A sideways impulse I on the hanging load gives it v0 = I / m_L (the cable, vertical,
    transmits nothing sideways during the blow); the MBA holds the quadrotor nearly still,
    so the load swings as a pendulum struck at rest: amplitude 2 asin(v0 / (2 sqrt(g r)))."""
    res = sl.run_scenario("kick")
    p = res.params
    v0 = 0.2 / p.m_load
    amplitude = np.degrees(2.0 * np.arcsin(v0 / (2.0 * np.sqrt(p.g * p.cable_length))))
    before = res.t < 1.0
    assert res.swing_deg[before].max() == 0.0
    assert res.swing_deg.max() == pytest.approx(amplitude, rel=0.01)
    calm = sl.run_scenario("kick", disturbances=[])
    assert calm.swing_deg.max() == 0.0


BASE_TOML = """\
[scenario]
duration = 0.5
[trajectory]
kind = "hover"
position = [0.0, 0.0, 2.0]
[controller]
kind = "mba"
"""


@pytest.mark.parametrize(("extra", "needle"), [
    ('[environment]\nwind = { kind = "tornado" }\n',
     "[environment] wind kind = 'tornado': allowed are constant, gust"),
    ('[environment]\nwind = { kind = "gust", amplitude = [1.0, 0.0, 0.0], length = -2.0 }\n',
     "[environment.wind] length = -2.0: must be > 0 (s)"),  # the schema's, as an editor's
    ('[[environment.wind]]\nkind = "constant"\nvelocity = [1.0, 0.0]\n',
     "[environment.wind][0].velocity = [1.0, 0.0]: must be three numbers (m/s)"),
    ("[[disturbance]]\nat = 1.0\nforce = [1.0, 0.0, 0.0]\n",
     "[[disturbance]] number 1: a force needs a duration (s)"),
    ("[[disturbance]]\nat = 1.0\nimpulse = [1.0, 0.0, 0.0]\nduration = 0.1\n",
     "an impulse has none"),
    ("[[disturbance]]\nat = -1.0\nimpulse = [1.0, 0.0, 0.0]\n",
     "[disturbance][0].at = -1.0: must be >= 0 (s)"),
    ('[[disturbance]]\nimpulse = [1.0, 0.0, 0.0]\ntarget = "wing"\n',
     "target = 'wing': allowed are load, quadrotor"),
])
def test_bad_environments_in_a_file_are_refused(tmp_path, capsys, extra, needle):
    path = tmp_path / "env.toml"
    path.write_text(BASE_TOML + extra, encoding="utf-8")
    out = tmp_path / "out"
    rc, stdout, err = cli(["run", str(path), "--out", str(out)], capsys)
    assert_one_error_line(rc, stdout, err, needle)
    assert not out.exists()


def test_winds_in_a_file_add(tmp_path):
    path = tmp_path / "w.toml"
    path.write_text(BASE_TOML + '[[environment.wind]]\nkind = "constant"\n'
                    "velocity = [1.0, 0.0, 0.0]\n[[environment.wind]]\nkind = \"Gust\"\n"
                    "amplitude = [0.0, 2.0, 0.0]\nstart = 0.0\nlength = 1.0\n",
                    encoding="utf-8")
    sc = sl.load_scenario(path)
    assert [type(d).__name__ for d in sc.disturbances] == ["ConstantWind", "Gust"]


@pytest.mark.parametrize("model", ["newton_euler", "lagrange"])
def test_a_steady_wind_holds_the_load_at_the_drag_angle(model):
    """Hovering in a steady wind V, the load at rest feels the drag D = 1/2 rho C_d A V^2
    downwind: the cable settles at atan(D / (m_L g)) from the vertical, the load downwind
    (beta < 0 for a wind along +x). The drag also damps the swing, so it gets there."""
    params = sl.Params.sadr2014(load_drag_coefficient=0.47, load_diameter=0.3)
    V = 4.0
    mdl = sl.models.registry.model_class(model)(params)
    res = sl.simulate(mdl, sl.ModelBasedController(params), sl.trajectories.Hover((0, 0, 2)),
                      80.0, disturbances=ConstantWind([V, 0.0, 0.0]))
    assert res.completed
    D = params.load_drag * V**2
    angle = np.arctan(D / (params.m_load * params.g))
    assert res.state[-1, BETA] == pytest.approx(-angle, abs=1e-6)
    assert res.state[-1, ALPHA] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("model", ["newton_euler", "lagrange"])
def test_the_quadratic_drag_tilts_the_hover_by_its_force(model):
    """Hovering in a steady wind W with the quadrotor's quadratic drag (no linear
    friction) and the load's drag D_L (which also damps the swing, so the system comes to
    rest): at rest the thrust's horizontal part carries both drags, so it leans into the
    wind by atan((k_l2 W^2 + D_L) / ((m + m_L) g)), while the cable hangs at the load's own
    drag angle atan(D_L / (m_L g))."""
    params = sl.Params.sadr2014(k_l=0.0, k_l2=0.02, load_drag_coefficient=0.47,
                                load_diameter=0.3)
    W = 4.0
    mdl = sl.models.registry.model_class(model)(params)
    res = sl.simulate(mdl, sl.ModelBasedController(params), sl.trajectories.Hover((0, 0, 2)),
                      80.0, disturbances=ConstantWind([0.0, W, 0.0]))
    assert res.completed
    D_L = params.load_drag * W**2
    lean = np.arctan((params.k_l2 * W**2 + D_L) / (params.total_mass * params.g))
    thrust_axis = sl.frames.rotation(*res.state[-1, 3:6])[:, 2]
    assert np.arctan2(-thrust_axis[1], thrust_axis[2]) == pytest.approx(lean, abs=1e-6)
    assert thrust_axis[0] == pytest.approx(0.0, abs=1e-9)
    n = sl.frames.cable_direction(*res.state[-1, [ALPHA, BETA]])  # from the load up
    assert np.arctan2(-n[1], n[2]) == pytest.approx(np.arctan(D_L / (params.m_load
                                                                    * params.g)), abs=1e-6)


def test_load_drag_from_a_file(tmp_path):
    path = tmp_path / "d.toml"
    path.write_text(BASE_TOML + "[load]\ndrag_coefficient = 0.47\ndiameter = 0.3\n",
                    encoding="utf-8")
    p = sl.load_scenario(path).params
    assert p.load_drag == pytest.approx(0.5 * 1.225 * 0.47 * np.pi * 0.15**2, rel=1e-15)
    path.write_text(BASE_TOML + "[load]\ndrag_coefficient = -1.0\n", encoding="utf-8")
    with pytest.raises(ValueError, match=r"\[load\] drag_coefficient = -1.0: must be in "
                                         r"\[0, 10\]"):
        sl.load_scenario(path)


def test_the_gust_scenario_swings_within_the_pulse_bounds():
    """An undamped oscillator under a smooth pulse load swings at most twice, and (for a
    pulse longer than half its period) at least once, the static response to the peak
    load (the shock spectrum's bounds). Here the peak load is the drag of the 4 m/s gust
    on the load at rest, D = 1/2 rho C_d A V^2, whose static cable angle is atan(D / (m_L g))."""
    res = sl.run_scenario("gust")
    p = res.params
    static = np.degrees(np.arctan(p.load_drag * 4.0**2 / (p.m_load * p.g)))
    assert res.swing_deg[res.t < 2.0].max() == 0.0
    assert static < res.swing_deg.max() < 2.0 * static


def test_the_gust_response_figure_draws_swing_error_and_wind(tmp_path):
    from slungload.report import figures as plots

    sc = sl.load_scenario("gust")
    runs = {c.upper(): sl.run_scenario(sc, controller=c, duration=6.0) for c in ("mba", "pid")}
    t = runs["MBA"].t
    wind = sum(d.sample(t) for d in sc.disturbances)[:, 0]
    assert wind.max() == pytest.approx(4.0, rel=1e-6)  # the gust's peak (m/s)
    path = plots.plot_gust_response(runs, t, wind, tmp_path / "s5.png", number="S5",
                                    text="gust")
    assert path.stat().st_size > 20_000
