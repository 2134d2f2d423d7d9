"""Tests of slungload.trajectories: values from the definitions (eqs. 18 and 29, geometry)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import slungload.reference
from slungload.trajectories import (
    TRAJECTORIES,
    ArcSegment,
    Circle,
    Hover,
    Linear,
    LineCurveLine,
    LineSegment,
    MinimumSnap,
    PiecewisePath,
    Reference,
    Square,
    TakeOff,
    Trajectory,
    TrajectoryError,
    Waypoints,
    make_trajectory,
)
from slungload.trajectories.template import StraightMove

WP_POINTS = [[0.0, 0.0, 2.0], [1.0, 0.5, 2.5], [2.0, 2.0, 3.0], [0.5, 3.0, 3.0]]
WP_TIMES = [0.0, 3.0, 7.0, 12.0]


def all_defaults() -> list[Trajectory]:
    """One instance of every registered kind (waypoints need their points and times)."""
    return [
        Hover(), TakeOff(), Linear(), Circle(), LineCurveLine(), Square(),
        Waypoints(WP_POINTS, WP_TIMES, yaw=[0.0, 0.3, -0.2, 1.0]),
    ]


def ids(trajs: list[Trajectory]) -> list[str]:
    return [type(t).__name__ for t in trajs]


def fd(f: np.ndarray, h: float) -> np.ndarray:
    """Central difference of samples spaced h apart (drops the two end samples)."""
    return (f[2:] - f[:-2]) / (2.0 * h)


# ---------------------------------------------------------------------------- eq. 18
def test_takeoff_eq18_values() -> None:
    tr = TakeOff()
    ref = tr.evaluate([0.0, 5.0, 10.0])
    np.testing.assert_allclose(ref.pos[:, 2], [2.0, 2.5, 3.0], atol=1e-12)
    np.testing.assert_allclose(ref.pos[:, :2], 0.0)
    # dz/dt = -0.006 t^2 + 0.06 t: 0 at both ends, 0.15 m/s at t = 5 s.
    np.testing.assert_allclose(ref.vel[:, 2], [0.0, 0.15, 0.0], atol=1e-12)
    # d2z/dt2 = -0.012 t + 0.06: 0.06 at t = 0, 0 at t = 5 (velocity maximum).
    np.testing.assert_allclose(ref.acc[:2, 2], [0.06, 0.0], atol=1e-12)
    assert tr.rest_time == 10.0 and tr.duration == 10.0


def test_takeoff_max_climb_rate_at_5s() -> None:
    t = np.linspace(0.0, 10.0, 10001)
    vz = TakeOff().evaluate(t).vel[:, 2]
    assert t[np.argmax(vz)] == pytest.approx(5.0)
    assert vz.max() == pytest.approx(0.15, abs=1e-12)


def test_takeoff_z0_shifts_constant() -> None:
    ref = TakeOff(z0=0.5).evaluate([0.0, 10.0])
    np.testing.assert_allclose(ref.pos[:, 2], [0.5, 1.5], atol=1e-12)


def test_takeoff_short_duration_holds_its_end() -> None:
    tr = TakeOff(duration=4.0)
    ref = tr.evaluate([4.0, 20.0])
    z4 = -0.002 * 64 + 0.03 * 16 + 2.0
    np.testing.assert_allclose(ref.pos[:, 2], [z4, z4], atol=1e-12)
    np.testing.assert_allclose(ref.vel, 0.0)


# ---------------------------------------------------------------------------- eq. 29
def test_linear_eq29_values() -> None:
    t = np.array([0.0, 1.0, 5.0, 12.5, 19.0])
    ref = Linear().evaluate(t)
    expected = np.column_stack([0.2 * t + 1.0, 0.2 * t + 1.0, np.full_like(t, 3.0)])
    np.testing.assert_allclose(ref.pos, expected, atol=1e-12)
    np.testing.assert_allclose(ref.vel, np.tile([0.2, 0.2, 0.0], (5, 1)))
    np.testing.assert_allclose(ref.acc, 0.0)


def test_linear_rest_outside() -> None:
    tr = Linear(duration=20.0)
    ref = tr.evaluate([-3.0, -0.1, 20.0, 25.0])
    np.testing.assert_allclose(ref.pos[:2], [[1, 1, 3], [1, 1, 3]], atol=1e-12)
    np.testing.assert_allclose(ref.pos[2:], [[5, 5, 3], [5, 5, 3]], atol=1e-12)
    np.testing.assert_allclose(ref.vel, 0.0)
    assert tr.rest_time == 20.0


def test_linear_overrides() -> None:
    ref = Linear(duration=4.0, velocity=(0.0, -0.5, 0.25), offset=(2, 2, 2)).evaluate(2.0)
    np.testing.assert_allclose(ref.pos[0], [2.0, 1.0, 2.5])
    np.testing.assert_allclose(ref.vel[0], [0.0, -0.5, 0.25])


# ---------------------------------------------------------------------------- circle
def test_circle_geometry() -> None:
    tr = Circle(radius=2.0, center=(0.5, -1.0, 3.0), omega=0.2, duration=40.0)
    t = np.linspace(0.0, 39.9, 2000)
    ref = tr.evaluate(t)
    rel = ref.pos - tr.center
    np.testing.assert_allclose(np.linalg.norm(rel, axis=1), 2.0, rtol=1e-12)
    np.testing.assert_allclose(ref.pos[:, 2], 3.0)
    np.testing.assert_allclose(np.linalg.norm(ref.vel, axis=1), 2.0 * 0.2, rtol=1e-12)
    # Velocity tangent, acceleration radius omega^2 towards the centre.
    np.testing.assert_allclose(np.einsum("ij,ij->i", rel, ref.vel), 0.0, atol=1e-12)
    np.testing.assert_allclose(ref.acc, -(0.2**2) * rel, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(ref.acc, axis=1), 2.0 * 0.04, rtol=1e-12)


def test_circle_start_and_direction() -> None:
    tr = Circle()
    np.testing.assert_allclose(tr.start, [2.0, 0.0, 3.0], atol=1e-12)
    ref = tr.evaluate(0.0)
    np.testing.assert_allclose(ref.vel[0], [0.0, 0.4, 0.0], atol=1e-12)  # counter-clockwise
    # A quarter turn takes (pi/2) / omega.
    q = Circle().evaluate(math.pi / 2 / 0.2)
    np.testing.assert_allclose(q.pos[0], [0.0, 2.0, 3.0], atol=1e-12)
    ph = Circle(phase=math.pi).start
    np.testing.assert_allclose(ph, [-2.0, 0.0, 3.0], atol=1e-12)


def test_circle_holds_point_at_duration() -> None:
    tr = Circle(duration=10.0)
    assert tr.rest_time == 10.0
    ref = tr.evaluate([10.0, 30.0])
    p10 = [2.0 * math.cos(2.0), 2.0 * math.sin(2.0), 3.0]
    np.testing.assert_allclose(ref.pos, [p10, p10], atol=1e-12)
    np.testing.assert_allclose(ref.vel, 0.0)
    np.testing.assert_allclose(ref.acc, 0.0)


# ---------------------------------------------------------------------------- finite differences
@pytest.mark.parametrize(
    "traj, t0, t1",
    [
        (TakeOff(), 0.01, 9.99),
        (Linear(), 0.01, 19.99),
        (Circle(), 0.01, 39.99),
        (Circle(radius=1.5, omega=-0.7, phase=0.4, duration=20.0), 0.01, 19.99),
        # Waypoints are C2 everywhere, including across both ends.
        (Waypoints(WP_POINTS, WP_TIMES, yaw=[0.0, 0.3, -0.2, 1.0]), -2.0, 15.0),
        (Hover(), -1.0, 5.0),
    ],
    ids=["takeoff", "linear", "circle", "circle_cw", "waypoints", "hover"],
)
def test_smooth_derivatives_match_finite_differences(traj: Trajectory, t0: float,
                                                     t1: float) -> None:
    h = 1e-4
    t = np.arange(t0, t1, h)
    ref = traj.evaluate(t)
    np.testing.assert_allclose(fd(ref.pos, h), ref.vel[1:-1], atol=1e-6)
    # The acceleration is continuous but the jerk may step (at the ends of the take-off
    # and of the waypoint spline): there the central difference errs by |jerk step| h / 4.
    np.testing.assert_allclose(fd(ref.vel, h), ref.acc[1:-1], atol=5e-5)
    np.testing.assert_allclose(fd(ref.yaw, h), ref.yaw_rate[1:-1], atol=1e-6)
    np.testing.assert_allclose(fd(ref.yaw_rate, h), ref.yaw_acc[1:-1], atol=5e-5)


@pytest.mark.parametrize("traj", [LineCurveLine(), Square()], ids=["lcl", "square"])
def test_piecewise_derivatives_away_from_kinks(traj: PiecewisePath) -> None:
    h = 1e-4
    knots = np.concatenate([[0.0], np.cumsum([s.length for s in traj.segments])]) / traj.speed
    for a, b in zip(knots[:-1], knots[1:], strict=True):
        t = np.arange(a + 1e-3, b - 1e-3, h)
        ref = traj.evaluate(t)
        np.testing.assert_allclose(fd(ref.pos, h), ref.vel[1:-1], atol=1e-7)
        np.testing.assert_allclose(fd(ref.vel, h), ref.acc[1:-1], atol=1e-6)


# ---------------------------------------------------------------------------- line-curve-line
def test_line_curve_line_geometry() -> None:
    tr = LineCurveLine()
    length = 6.0 + math.pi / 2.0
    assert tr.length == pytest.approx(length, rel=1e-12)
    assert tr.rest_time == pytest.approx(length / 0.5, rel=1e-12)
    assert tr.duration == pytest.approx(length / 0.5 + 15.0, rel=1e-12)
    np.testing.assert_allclose(tr.start, [0.0, 0.0, 3.0], atol=1e-12)
    end = tr.evaluate(tr.rest_time).pos[0]
    np.testing.assert_allclose(end, [4.0, 4.0, 3.0], atol=1e-12)
    np.testing.assert_allclose(tr.end, [4.0, 4.0, 3.0], atol=1e-12)


def test_line_curve_line_phases() -> None:
    tr = LineCurveLine()
    # First leg: 3 m along +x in 6 s.
    ref = tr.evaluate([2.0, 6.0 - 1e-9])
    np.testing.assert_allclose(ref.pos[0], [1.0, 0.0, 3.0], atol=1e-12)
    np.testing.assert_allclose(ref.pos[1], [3.0, 0.0, 3.0], atol=1e-8)
    np.testing.assert_allclose(ref.acc, 0.0)
    # Arc: centre (3, 1, 3), radius 1, pi/2 m long, pi s at 0.5 m/s.
    t_arc = np.linspace(6.0 + 1e-6, 6.0 + math.pi - 1e-6, 200)
    arc = tr.evaluate(t_arc)
    rel = arc.pos - [3.0, 1.0, 3.0]
    np.testing.assert_allclose(np.linalg.norm(rel, axis=1), 1.0, rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(arc.acc, axis=1), 0.25, rtol=1e-12)
    np.testing.assert_allclose(arc.acc, -0.25 * rel, atol=1e-12)  # towards the centre
    mid = tr.evaluate(6.0 + math.pi / 2.0).pos[0]
    np.testing.assert_allclose(mid, [3.0 + math.sqrt(0.5), 1.0 - math.sqrt(0.5), 3.0],
                               atol=1e-12)
    # Second leg: along +y from (4, 1, 3).
    t2 = 6.0 + math.pi + 2.0
    ref2 = tr.evaluate(t2)
    np.testing.assert_allclose(ref2.pos[0], [4.0, 2.0, 3.0], atol=1e-12)
    np.testing.assert_allclose(ref2.vel[0], [0.0, 0.5, 0.0], atol=1e-12)


def test_line_curve_line_speed_and_tangent_continuity() -> None:
    tr = LineCurveLine()
    t = np.linspace(0.0, tr.rest_time - 1e-9, 5001)
    ref = tr.evaluate(t)
    np.testing.assert_allclose(np.linalg.norm(ref.vel, axis=1), 0.5, rtol=1e-12)
    for tj in (6.0, 6.0 + math.pi):
        eps = 1e-7
        j = tr.evaluate([tj - eps, tj + eps])
        np.testing.assert_allclose(j.vel[0], j.vel[1], atol=1e-6)
        np.testing.assert_allclose(j.pos[0], j.pos[1], atol=1e-6)


def test_line_curve_line_other_start() -> None:
    tr = LineCurveLine(start=(1.0, -2.0, 5.0), first_leg=2.0, radius=0.5, second_leg=1.0,
                       speed=1.0, hold=0.0)
    np.testing.assert_allclose(tr.end, [3.5, -0.5, 5.0], atol=1e-12)
    assert tr.rest_time == pytest.approx(3.0 + 0.25 * math.pi)
    assert tr.duration == tr.rest_time


# ---------------------------------------------------------------------------- square
def test_square_corners_and_timing() -> None:
    tr = Square()
    assert tr.rest_time == pytest.approx(24.0)
    assert tr.duration == pytest.approx(39.0)
    ref = tr.evaluate([0.0, 6.0, 12.0, 18.0, 24.0])
    np.testing.assert_allclose(
        ref.pos, [[0, 0, 3], [3, 0, 3], [3, 3, 3], [0, 3, 3], [0, 0, 3]], atol=1e-12
    )
    mids = tr.evaluate([3.0, 9.0, 15.0, 21.0])
    np.testing.assert_allclose(
        mids.pos, [[1.5, 0, 3], [3, 1.5, 3], [1.5, 3, 3], [0, 1.5, 3]], atol=1e-12
    )
    np.testing.assert_allclose(
        mids.vel, [[0.5, 0, 0], [0, 0.5, 0], [-0.5, 0, 0], [0, -0.5, 0]], atol=1e-12
    )
    t = np.linspace(-5.0, 40.0, 4001)
    np.testing.assert_allclose(tr.evaluate(t).acc, 0.0)


def test_square_general_polygon() -> None:
    tr = Square(corners=[(0, 0), (4, 0), (4, 3)], z=1.0, speed=1.0, hold=2.0)
    assert tr.rest_time == pytest.approx(12.0)  # 4 + 3 + 5 m
    np.testing.assert_allclose(tr.evaluate(7.0).pos[0], [4.0, 3.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(tr.evaluate(9.5).vel[0], [-0.8, -0.6, 0.0], atol=1e-12)


# ---------------------------------------------------------------------------- piecewise engine
def test_piecewise_path_custom_segments() -> None:
    arc = ArcSegment(center=(0, 0, 1), radius=1.0, start_angle=0.0, sweep=-math.pi)
    path = PiecewisePath([arc, LineSegment((-1, 0, 1), (-1, 2, 1))], speed=2.0)
    assert path.length == pytest.approx(math.pi + 2.0)
    ref = path.evaluate(math.pi / 4.0)  # a quarter turn clockwise: at (0, -1, 1)
    np.testing.assert_allclose(ref.pos[0], [0.0, -1.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(ref.vel[0], [-2.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(ref.acc[0], [0.0, 4.0, 0.0], atol=1e-12)


def test_piecewise_rejects_gap() -> None:
    with pytest.raises(ValueError, match="must join"):
        PiecewisePath([LineSegment((0, 0, 0), (1, 0, 0)), LineSegment((1, 1, 0), (2, 1, 0))],
                      speed=1.0)


# ---------------------------------------------------------------------------- rest outside
@pytest.mark.parametrize("traj", all_defaults(), ids=ids(all_defaults()))
def test_at_rest_before_start_and_after_rest_time(traj: Trajectory) -> None:
    start = traj.evaluate(0.0).pos[0]
    before = traj.evaluate(np.array([-100.0, -1.0, -1e-9]))
    np.testing.assert_allclose(before.pos, np.tile(start, (3, 1)), atol=1e-8)
    for arr in (before.vel, before.acc):
        np.testing.assert_array_equal(arr, 0.0)
    np.testing.assert_array_equal(before.yaw_rate, 0.0)
    np.testing.assert_array_equal(before.yaw_acc, 0.0)

    tr = traj.rest_time
    end = traj.evaluate(tr).pos[0]
    after = traj.evaluate(np.array([tr, tr + 1e-6, tr + 1.0, tr + 1000.0]))
    np.testing.assert_allclose(after.pos, np.tile(end, (4, 1)), atol=1e-12)
    np.testing.assert_array_equal(after.vel, 0.0)
    np.testing.assert_array_equal(after.acc, 0.0)
    np.testing.assert_array_equal(after.yaw_rate, 0.0)
    np.testing.assert_array_equal(after.yaw_acc, 0.0)
    assert np.all(after.yaw == after.yaw[0])
    assert traj.duration >= traj.rest_time


def test_end_points() -> None:
    np.testing.assert_allclose(Square().evaluate(1e6).pos[0], [0, 0, 3], atol=1e-12)
    np.testing.assert_allclose(LineCurveLine().evaluate(1e6).pos[0], [4, 4, 3], atol=1e-12)
    np.testing.assert_allclose(TakeOff().evaluate(1e6).pos[0], [0, 0, 3], atol=1e-12)
    np.testing.assert_allclose(Hover((1, 2, 3), yaw=0.5).evaluate(1e6).pos[0], [1, 2, 3])
    assert Hover(yaw=0.5).evaluate(-4.0).yaw[0] == 0.5


# ---------------------------------------------------------------------------- waypoints
def test_waypoints_interpolate_and_rest() -> None:
    tr = Waypoints(WP_POINTS, WP_TIMES, yaw=[0.0, 0.3, -0.2, 1.0], hold=3.0)
    ref = tr.evaluate(WP_TIMES)
    np.testing.assert_allclose(ref.pos, WP_POINTS, atol=1e-12)
    np.testing.assert_allclose(ref.yaw, [0.0, 0.3, -0.2, 1.0], atol=1e-12)
    ends = tr.evaluate([0.0, 12.0 - 1e-12])
    np.testing.assert_allclose(ends.vel, 0.0, atol=1e-9)
    np.testing.assert_allclose(ends.acc, 0.0, atol=1e-9)
    assert tr.rest_time == 12.0 and tr.duration == 15.0


def test_waypoints_two_points_and_constant_yaw() -> None:
    tr = Waypoints([[0, 0, 1], [1, 0, 1]], [1.0, 3.0], yaw=0.7)
    ref = tr.evaluate([0.0, 2.0, 3.0])
    np.testing.assert_allclose(ref.pos[:, 0], [0.0, 0.5, 1.0], atol=1e-12)  # symmetric
    np.testing.assert_allclose(ref.yaw, 0.7)
    # The minimum-jerk peak speed 15/8 * distance / time at the midpoint.
    assert ref.vel[1, 0] == pytest.approx(15.0 / 8.0 * 1.0 / 2.0, rel=1e-9)


# ---------------------------------------------------------------------------- vectorisation
@pytest.mark.parametrize("traj", all_defaults(), ids=ids(all_defaults()))
def test_vectorised_matches_elementwise(traj: Trajectory) -> None:
    t = np.linspace(-5.0, traj.rest_time + 5.0, 100_000)
    ref = traj.evaluate(t)
    assert isinstance(ref, Reference)
    assert ref.pos.shape == ref.vel.shape == ref.acc.shape == (100_000, 3)
    assert ref.yaw.shape == ref.yaw_rate.shape == ref.yaw_acc.shape == (100_000,)
    assert ref.packed().shape == (100_000, 12)
    assert np.all(np.isfinite(ref.packed()))
    for i in (0, 1234, 50_000, 77_777, 99_999):
        one = traj.evaluate(float(t[i]))  # scalar time
        assert one.pos.shape == (1, 3)
        np.testing.assert_allclose(one.packed()[0], ref.packed()[i], atol=1e-12)


def test_shifted_sum_is_a_valid_input_shaping_use() -> None:
    # Input shaping sums A_i traj(t - t_i): negative times must be accepted.
    tr = Square()
    t = np.linspace(0.0, 40.0, 4001)
    shaped = 0.5 * tr.evaluate(t).pos + 0.5 * tr.evaluate(t - 1.0).pos
    np.testing.assert_allclose(shaped[0], [0.0, 0.0, 3.0])
    np.testing.assert_allclose(shaped[-1], [0.0, 0.0, 3.0], atol=1e-12)


# ---------------------------------------------------------------------------- registry
def test_registry_and_factory() -> None:
    assert set(TRAJECTORIES) == {"hover", "takeoff", "linear", "circle", "line_curve_line",
                                 "square", "waypoints", "minimum_snap"}
    c = make_trajectory("circle", radius=1.0, omega=0.5)
    assert isinstance(c, Circle) and c.radius == 1.0
    assert isinstance(make_trajectory("Line-Curve-Line"), LineCurveLine)
    w = make_trajectory("waypoints", points=WP_POINTS, times=WP_TIMES)
    assert isinstance(w, Waypoints)
    assert "Circle(radius=1.0" in repr(c)


def test_factory_errors() -> None:
    with pytest.raises(ValueError, match=r"'spiral'.*known are hover, takeoff"):
        make_trajectory("spiral")
    with pytest.raises(ValueError, match=r"unknown keyword 'radius'.*position"):
        make_trajectory("hover", radius=2.0)
    with pytest.raises(ValueError, match="points"):
        make_trajectory("waypoints", times=[0, 1])
    with pytest.raises(ValueError, match="radius"):
        make_trajectory("circle", radius=-1.0)
    with pytest.raises(ValueError, match="kind"):
        make_trajectory(3)  # type: ignore[arg-type]


# ---------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "build, name",
    [
        (lambda: Hover(position=(0, 0)), "position"),
        (lambda: Hover(position=(0, 0, float("nan"))), "position"),
        (lambda: Hover(yaw=float("inf")), "yaw"),
        (lambda: Hover(duration=0.0), "duration"),
        (lambda: TakeOff(duration=-1.0), "duration"),
        (lambda: TakeOff(duration=12.0), "duration"),
        (lambda: TakeOff(z0=float("nan")), "z0"),
        (lambda: TakeOff(z0="high"), "z0"),
        (lambda: Linear(duration=0.0), "duration"),
        (lambda: Linear(velocity=(1, 2)), "velocity"),
        (lambda: Linear(offset=(1, 2, float("inf"))), "offset"),
        (lambda: Circle(radius=0.0), "radius"),
        (lambda: Circle(radius=-2.0), "radius"),
        (lambda: Circle(omega=0.0), "omega"),
        (lambda: Circle(omega=float("nan")), "omega"),
        (lambda: Circle(duration=-5.0), "duration"),
        (lambda: Circle(center="origin"), "center"),
        (lambda: Circle(phase=None), "phase"),
        (lambda: LineCurveLine(speed=-0.5), "speed"),
        (lambda: LineCurveLine(speed=0.0), "speed"),
        (lambda: LineCurveLine(radius=0.0), "radius"),
        (lambda: LineCurveLine(first_leg=-1.0), "first_leg"),
        (lambda: LineCurveLine(second_leg=float("inf")), "second_leg"),
        (lambda: LineCurveLine(hold=-1.0), "hold"),
        (lambda: LineCurveLine(start=(0, 0, 0, 0)), "start"),
        (lambda: Square(speed=-1.0), "speed"),
        (lambda: Square(corners=[(0, 0, 0), (1, 1, 1)]), "corners"),
        (lambda: Square(corners=[(0, 0)]), "corners"),
        (lambda: Square(corners=[(0, 0), (0, 0), (1, 1)]), "corners"),
        (lambda: Square(z=float("nan")), "z"),
        (lambda: Square(hold=-2.0), "hold"),
        (lambda: Waypoints([[0, 0, 0], [1, 1]], [0, 1]), "points"),
        (lambda: Waypoints([[0, 0, 0]], [0]), "points"),
        (lambda: Waypoints(np.zeros((50, 2)), np.arange(50.0)), "points"),
        (lambda: Circle(radius=np.float64(-1.0)), "radius = -1.0"),
        (lambda: Waypoints([[0, 0, 0], [1, 1, float("nan")]], [0, 1]), "points"),
        (lambda: Waypoints([[0, 0, 0], [1, 1, 1]], [0, 1, 2]), "times"),
        (lambda: Waypoints([[0, 0, 0], [1, 1, 1]], [1, 1]), "times"),
        (lambda: Waypoints([[0, 0, 0], [1, 1, 1]], [2, 1]), "times"),
        (lambda: Waypoints([[0, 0, 0], [1, 1, 1]], [-1, 1]), "times"),
        (lambda: Waypoints([[0, 0, 0], [1, 1, 1]], [0, float("inf")]), "times"),
        (lambda: Waypoints([[0, 0, 0], [1, 1, 1]], [0, 1], yaw=[0, 1, 2]), "yaw"),
        (lambda: Waypoints([[0, 0, 0], [1, 1, 1]], [0, 1], hold=-1), "hold"),
        (lambda: ArcSegment((0, 0, 0), 1.0, 0.0, 0.0), "sweep"),
        (lambda: PiecewisePath([], speed=1.0), "segments"),
    ],
)
def test_bad_input_raises_one_line_value_error(build, name: str) -> None:
    with pytest.raises(ValueError) as info:
        build()
    msg = str(info.value)
    assert name in msg
    assert "\n" not in msg


def test_bad_times_to_evaluate() -> None:
    with pytest.raises(ValueError, match="t:"):
        Circle().evaluate([0.0, float("nan")])


# ---------------------------------------------------------------------------- package layout
def test_old_import_path_and_package_names() -> None:
    # slungload.reference is a compatibility shim: the same classes, not copies.
    assert slungload.reference.Trajectory is Trajectory
    assert slungload.reference.Reference is Reference
    assert slungload.reference.REF_WIDTH == 12
    import slungload.trajectories as pkg

    assert set(pkg.__all__) >= {"TrajectoryError", "Hover", "TakeOff", "Linear", "Circle",
                                "LineSegment", "ArcSegment", "PiecewisePath", "LineCurveLine",
                                "Square", "Waypoints", "TRAJECTORIES", "make_trajectory",
                                "TAKEOFF_A3", "TAKEOFF_A2", "TAKEOFF_CLIMB_TIME"}
    assert all(hasattr(pkg, name) for name in pkg.__all__)
    assert issubclass(TrajectoryError, ValueError)


# ---------------------------------------------------------------------------- the template
def test_template_meets_the_contract() -> None:
    """The template's class keeps the contract of slungload.trajectories.base.

    Expected values from the definition: p = a + (b - a) s(t/T) with
    s(u) = 10 u^3 - 15 u^4 + 6 u^5, so s(1/2) = 1/2, s'(1/2) = 15/8 and s''(1/2) = 0.
    """
    a, b, T = np.array([1.0, -2.0, 3.0]), np.array([4.0, 2.0, 3.0]), 5.0
    tr = StraightMove(start=a, end=b, move_time=T, hold=2.0)
    assert isinstance(tr, Trajectory)
    assert tr.rest_time == T and tr.duration == T + 2.0
    assert StraightMove not in TRAJECTORIES.values()  # a template, not registered
    assert repr(tr).startswith("StraightMove(start=[1.0, -2.0, 3.0]")

    # Arrays in, arrays of the right shapes out; a scalar gives one sample.
    t = np.linspace(-3.0, T + 3.0, 20_001)
    ref = tr.evaluate(t)
    assert isinstance(ref, Reference)
    assert ref.pos.shape == ref.vel.shape == ref.acc.shape == (t.size, 3)
    assert ref.yaw.shape == ref.yaw_rate.shape == ref.yaw_acc.shape == (t.size,)
    np.testing.assert_array_equal(ref.t, t)
    assert np.all(np.isfinite(ref.packed()))
    one = tr.evaluate(1.3)
    assert one.pos.shape == (1, 3)
    np.testing.assert_allclose(one.packed()[0], tr.evaluate([0.0, 1.3]).packed()[1])

    # Values from calculus: midpoint, peak speed along b - a, no acceleration there.
    mid = tr.evaluate(T / 2.0)
    np.testing.assert_allclose(mid.pos[0], (a + b) / 2.0, atol=1e-12)
    np.testing.assert_allclose(mid.vel[0], 15.0 / 8.0 * (b - a) / T, atol=1e-12)
    np.testing.assert_allclose(mid.acc[0], 0.0, atol=1e-12)
    # s''(u) = 60 u (1 - u)(1 - 2u): at u = 1/4 it is 45/8.
    np.testing.assert_allclose(tr.evaluate(T / 4.0).acc[0], 45.0 / 8.0 * (b - a) / T**2,
                               atol=1e-12)

    # At rest outside [0, rest_time): start held before, end held after, exactly.
    before = tr.evaluate([-100.0, -1.0, -1e-9])
    after = tr.evaluate([T, T + 1e-6, T + 1000.0])
    np.testing.assert_allclose(before.pos, np.tile(a, (3, 1)), atol=1e-12)
    np.testing.assert_allclose(after.pos, np.tile(b, (3, 1)), atol=1e-12)
    for r in (before, after):
        for arr in (r.vel, r.acc, r.yaw, r.yaw_rate, r.yaw_acc):
            np.testing.assert_array_equal(arr, 0.0)

    # Velocity and acceleration are the derivatives, across both ends too (C2).
    h = 1e-4
    tt = np.arange(-1.0, T + 1.0, h)
    r = tr.evaluate(tt)
    np.testing.assert_allclose(fd(r.pos, h), r.vel[1:-1], atol=1e-6)
    np.testing.assert_allclose(fd(r.vel, h), r.acc[1:-1], atol=5e-5)

    # Bad arguments raise a one-line TrajectoryError naming them.
    for kwargs, name in [({"move_time": 0.0}, "move_time"), ({"hold": -1.0}, "hold"),
                         ({"start": (0, 0)}, "start"), ({"end": "here"}, "end")]:
        with pytest.raises(TrajectoryError, match=name) as info:
            StraightMove(**kwargs)
        assert "\n" not in str(info.value)


def test_a_remembered_trajectory_gives_the_same_samples_read_only() -> None:
    """Remembered: the wrapped trajectory's samples float for float, kept for the same
    times (the same object back), read-only, the last KEEP samplings only; the wrapped
    one's attributes read through it."""
    from slungload.trajectories import Square
    from slungload.trajectories.memo import KEEP, Remembered

    inner = Square()
    memo = Remembered(inner)
    t = np.arange(0, 39001) * 1e-3
    got, want = memo.evaluate(t), inner.evaluate(t)
    for name in ("t", "pos", "vel", "acc", "yaw", "yaw_rate", "yaw_acc"):
        assert np.array_equal(getattr(got, name), getattr(want, name))
        assert not getattr(got, name).flags.writeable
    assert np.array_equal(got.packed(), want.packed())
    assert memo.evaluate(t.copy()) is got  # the same times, not the same array
    assert memo.evaluate(t + 1e-3) is not got
    for i in range(KEEP):
        memo.evaluate(t - i - 1.0)
    assert memo.evaluate(t) is not got  # pushed out by KEEP later samplings
    assert memo.rest_time == inner.rest_time and memo.speed == inner.speed
    assert repr(memo) == repr(inner)
    with pytest.raises(TypeError, match="inner: expected a Trajectory"):
        Remembered("square")


def test_a_remembered_trajectory_keeps_within_bounds_and_across_threads() -> None:
    """A start (one instant) is not kept, nor a sampling larger than KEEP_BYTES; the
    bytes kept stay under KEEP_BYTES; a copy or a pickle keeps nothing and samples the
    same; threads sharing one get the same samples and no error."""
    import copy
    import pickle
    from concurrent.futures import ThreadPoolExecutor

    from slungload.trajectories import Square
    from slungload.trajectories.memo import KEEP_BYTES, Remembered

    memo = Remembered(Square())
    assert memo.evaluate(0.0) is not memo.evaluate(0.0)
    assert memo.evaluate(0.0).pos.flags.writeable
    big = np.linspace(0.0, 30.0, KEEP_BYTES // (14 * 8) + 1)
    assert memo.evaluate(big) is not memo.evaluate(big)
    rows = KEEP_BYTES // (14 * 8) // 3  # three fit, a fourth pushes the first out
    grids = [np.linspace(0.0, 30.0 + i, rows) for i in range(4)]
    first = memo.evaluate(grids[0])
    for g in grids[1:]:
        memo.evaluate(g)
    assert memo._bytes <= KEEP_BYTES and memo.evaluate(grids[0]) is not first
    t = np.arange(0, 5001) * 1e-3
    kept = memo.evaluate(t)
    for other in (copy.copy(memo), copy.deepcopy(memo), pickle.loads(pickle.dumps(memo))):
        assert not other._kept
        again = other.evaluate(t)
        assert again is not kept and np.array_equal(again.pos, kept.pos)
    shared = Remembered(Square())
    times = [np.arange(0, 2001) * 1e-3 + 0.01 * (i % 12) for i in range(400)]
    want = [Square().evaluate(x).pos for x in times]
    with ThreadPoolExecutor(4) as pool:
        got = list(pool.map(lambda x: shared.evaluate(x).pos, times))
    assert all(np.array_equal(a, b) for a, b in zip(got, want, strict=True))


@pytest.mark.parametrize("make", [
    lambda: Square(corners=[[0, 0], [3, 0], [3, 3], [0, 3]], z=3.0, speed=0.5, hold=15.0),
    lambda: LineCurveLine(),
    lambda: Waypoints([[0, 0, 3], [3, 0, 3], [3, 3, 3.5], [0, 0, 3]], [0, 6, 12, 18]),
    lambda: MinimumSnap([[0, 0, 3], [3, 0, 3], [3, 3, 3.5], [0, 0, 3]], [0, 6, 12, 18],
                        yaw=[0.0, 0.5, 1.0, 1.5]),
])
def test_a_trajectory_filled_chunk_by_chunk_is_the_same_at_every_sample(make):
    """The grid is sampled CHUNK instants at a time: each sample is the one the trajectory
    gives at its time alone, float for float, at the chunks' seams too."""
    from slungload.trajectories.base import CHUNK

    tr = make()
    rng = np.random.default_rng(7)
    t = rng.uniform(-2.0, tr.rest_time + 5.0, 2 * CHUNK + 321)  # any order, both ends
    whole = tr.evaluate(t).packed()
    assert whole.shape == (t.size, 12) and np.all(np.isfinite(whole))
    picks = np.unique(np.concatenate([[0, CHUNK - 1, CHUNK, 2 * CHUNK - 1, 2 * CHUNK,
                                       t.size - 1], rng.integers(0, t.size, 40)]))
    for i in picks:
        assert np.array_equal(tr.evaluate(t[i]).packed()[0], whole[i]), i
