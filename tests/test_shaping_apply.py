"""Tests of slungload.shaping.apply: shaping a reference (paper eqs. 40 to 42)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from slungload.shaping import ShapedTrajectory, Shaper, design, shape
from slungload.trajectories import Reference, Trajectory

G = 9.80665


class Hold(Trajectory):
    """A point held at rest."""

    def __init__(self, point, yaw=0.0):
        self.point = np.asarray(point, dtype=float)
        self.yaw0 = float(yaw)
        self.rest_time = 0.0
        self.duration = 5.0

    def _evaluate(self, t):
        n = t.size
        z3 = np.zeros((n, 3))
        return Reference(t=t, pos=np.tile(self.point, (n, 1)), vel=z3, acc=z3.copy(),
                         yaw=np.full(n, self.yaw0), yaw_rate=np.zeros(n), yaw_acc=np.zeros(n))


class MinJerk(Trajectory):
    """Quintic (minimum-jerk) move from p0 to p1 and yaw0 to yaw1 over [0, T]; held outside."""

    def __init__(self, p0, p1, T, yaw0=0.0, yaw1=0.0):
        self.p0, self.p1 = np.asarray(p0, float), np.asarray(p1, float)
        self.yaw0, self.yaw1 = yaw0, yaw1
        self.T = T
        self.rest_time = T
        self.duration = T + 3.0

    def _evaluate(self, t):
        s = np.clip(t / self.T, 0.0, 1.0)
        inside = (t > 0) & (t < self.T)
        h = 10 * s**3 - 15 * s**4 + 6 * s**5
        dh = np.where(inside, (30 * s**2 - 60 * s**3 + 30 * s**4) / self.T, 0.0)
        ddh = np.where(inside, (60 * s - 180 * s**2 + 120 * s**3) / self.T**2, 0.0)
        d = self.p1 - self.p0
        dy = self.yaw1 - self.yaw0
        return Reference(t=t, pos=self.p0 + np.outer(h, d), vel=np.outer(dh, d),
                         acc=np.outer(ddh, d), yaw=self.yaw0 + h * dy, yaw_rate=dh * dy,
                         yaw_acc=ddh * dy)


class Step(Trajectory):
    """A unit step in x at t = 0 (derivatives are impulses; reported as 0)."""

    rest_time = 0.0
    duration = 10.0

    def _evaluate(self, t):
        n = t.size
        pos = np.zeros((n, 3))
        pos[:, 0] = (t >= 0).astype(float)
        z3 = np.zeros((n, 3))
        return Reference(t=t, pos=pos, vel=z3, acc=z3.copy(), yaw=np.zeros(n),
                         yaw_rate=np.zeros(n), yaw_acc=np.zeros(n))


@pytest.fixture
def move():
    return MinJerk([0.0, 0.0, 1.0], [2.0, -1.0, 3.0], T=1.5, yaw0=0.2, yaw1=1.4)


def test_shape_none_is_identity(move):
    assert shape(move, None) is move
    sh = design("zvd", cable_length=1.0)
    shaped = shape(move, sh)
    assert isinstance(shaped, ShapedTrajectory) and isinstance(shaped, Trajectory)
    assert shaped.base is move and shaped.shaper is sh


def test_rest_time_and_duration(move):
    sh = design("zvd", cable_length=1.0)
    shaped = shape(move, sh)
    assert shaped.rest_time == pytest.approx(move.rest_time + sh.duration)
    assert shaped.duration == pytest.approx(move.duration + sh.duration)


@pytest.mark.parametrize("kind", ["zv", "zvd", "ei3"])
def test_constant_reference_unchanged(kind):
    base = Hold([1.0, -2.0, 3.0], yaw=0.7)
    shaped = shape(base, design(kind, frequency=2.0))
    t = np.linspace(-1.0, 10.0, 301)
    a, b = base.evaluate(t).packed(), shaped.evaluate(t).packed()
    np.testing.assert_allclose(b, a, rtol=0, atol=1e-14)


@pytest.mark.parametrize("kind", ["zv", "mzv", "zvd", "ei", "ei2"])
def test_shaped_reference_ends_where_unshaped_ends(move, kind):
    sh = design(kind, cable_length=0.8, damping=0.05)
    shaped = shape(move, sh)
    t = shaped.rest_time + np.array([0.0, 0.5, 3.0])
    ref = shaped.evaluate(t)
    end = move.evaluate(move.rest_time)
    np.testing.assert_allclose(ref.pos, np.tile(end.pos, (3, 1)), atol=1e-12)
    np.testing.assert_allclose(ref.yaw, end.yaw[0], atol=1e-12)
    np.testing.assert_allclose(ref.vel, 0.0, atol=1e-12)
    np.testing.assert_allclose(ref.acc, 0.0, atol=1e-12)
    np.testing.assert_allclose(ref.yaw_rate, 0.0, atol=1e-12)
    # and it starts where the unshaped one starts
    np.testing.assert_allclose(shaped.evaluate(0.0).pos, move.evaluate(0.0).pos, atol=1e-12)


def test_z_unshaped_and_xy_yaw_convolved(move):
    """Eq. 42: x, y, yaw (and their derivatives) are sum A_i X(t - t_i); z is X(t)."""
    sh = design("zvd", cable_length=1.0)
    shaped = shape(move, sh)
    t = np.linspace(-0.5, 5.0, 223)
    got = shaped.evaluate(t)
    now = move.evaluate(t)
    np.testing.assert_array_equal(got.pos[:, 2], now.pos[:, 2])
    np.testing.assert_array_equal(got.vel[:, 2], now.vel[:, 2])
    np.testing.assert_array_equal(got.acc[:, 2], now.acc[:, 2])
    want = sum(a * move.evaluate(t - ti).packed() for ti, a in zip(sh.times, sh.amplitudes,
                                                                   strict=True))
    cols = [0, 1, 3, 4, 6, 7, 9, 10, 11]  # x, y, vx, vy, ax, ay, yaw, yaw rate, yaw acc
    np.testing.assert_allclose(got.packed()[:, cols], want[:, cols], atol=1e-14)


def test_shaped_derivatives_consistent(move):
    shaped = shape(move, design("ei", cable_length=1.0))
    t = np.linspace(0.05, 4.0, 400)
    h = 1e-5
    p_plus, p_minus = shaped.evaluate(t + h), shaped.evaluate(t - h)
    ref = shaped.evaluate(t)
    np.testing.assert_allclose(ref.vel, (p_plus.pos - p_minus.pos) / (2 * h), atol=1e-6)
    np.testing.assert_allclose(ref.acc, (p_plus.vel - p_minus.vel) / (2 * h), atol=1e-5)
    np.testing.assert_allclose(ref.yaw_rate, (p_plus.yaw - p_minus.yaw) / (2 * h), atol=1e-6)


def step_response_residual(shaper: Shaper | None, w: float) -> float:
    """Drive x'' = w^2 (u - x) with the (shaped) unit step u and return the amplitude of the
    oscillation of x about 1 after the reference has come to rest. Integrated piecewise between
    the steps of the staircase, where u is constant (sampled from the trajectory)."""
    ref = shape(Step(), shaper)
    edges = list(shaper.times) if shaper is not None else [0.0]
    edges.append(edges[-1] + 1.0)
    y = np.zeros(2)
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        u = float(ref.evaluate(0.5 * (a + b)).pos[0, 0])
        sol = solve_ivp(lambda _t, s, u=u: [s[1], w * w * (u - s[0])], (a, b), y,
                        rtol=1e-12, atol=1e-14, method="DOP853")
        y = sol.y[:, -1]
    u_end = float(ref.evaluate(edges[-1]).pos[0, 0])
    assert u_end == pytest.approx(1.0, abs=1e-14)
    return math.hypot(y[0] - 1.0, y[1] / w)


def test_zv_shaped_step_leaves_no_residual_oscillation():
    w = math.sqrt(G / 1.0)
    assert step_response_residual(None, w) == pytest.approx(1.0, rel=1e-9)  # unshaped: 1
    assert step_response_residual(design("zv", frequency=w), w) < 1e-9
    assert step_response_residual(design("zvd", frequency=w), w) < 1e-9
    # mistuned by 10 %: ZV leaves V = |cos(pi 1.1 / 2)|, ZVD its square
    w_true = 1.1 * w
    v_zv = step_response_residual(design("zv", frequency=w), w_true)
    v_zvd = step_response_residual(design("zvd", frequency=w), w_true)
    assert v_zv == pytest.approx(abs(math.cos(math.pi * 1.1 / 2)), rel=1e-7)
    assert v_zvd == pytest.approx(math.cos(math.pi * 1.1 / 2) ** 2, rel=1e-7)


def test_shaped_move_leaves_pendulum_at_rest():
    """Linearised load swing under a moving suspension point: r theta'' + g theta = -a_x(t).
    A ZV-, MZV- or ZVD-shaped minimum-jerk move leaves no swing after it comes to rest."""
    r = 1.0
    w = math.sqrt(G / r)
    base = MinJerk([0.0, 0.0, 1.0], [2.0, 0.0, 1.0], T=1.0)

    def residual_swing(traj):
        def f(t, s):
            a = traj.evaluate(t).acc[0, 0]
            return [s[1], -w * w * s[0] - a / r]

        sol = solve_ivp(f, (0.0, traj.rest_time), [0.0, 0.0], rtol=1e-11, atol=1e-13,
                        method="DOP853", max_step=0.01)
        th, thd = sol.y[:, -1]
        return math.hypot(th, thd / w)

    unshaped = residual_swing(base)
    assert unshaped > 0.1  # a fast move swings the load (linear model: scale is arbitrary)
    for kind in ("zv", "mzv", "zvd"):
        assert residual_swing(shape(base, design(kind, cable_length=r))) < 1e-8 * unshaped
    # undamped, shaping scales the residual swing of any move by V: EI leaves exactly v_tol
    ei = residual_swing(shape(base, design("ei", cable_length=r, v_tol=0.05)))
    assert ei / unshaped == pytest.approx(0.05, rel=1e-6)


def test_scalar_time_and_type_errors(move):
    shaped = shape(move, design("zv", frequency=3.0))
    ref = shaped.evaluate(1.0)
    assert ref.pos.shape == (1, 3) and ref.yaw.shape == (1,)
    with pytest.raises(TypeError):
        ShapedTrajectory(move, "zvd")
    with pytest.raises(TypeError):
        ShapedTrajectory("move", design("zv", frequency=3.0))
