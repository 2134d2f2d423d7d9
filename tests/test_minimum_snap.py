"""Minimum-snap paths (slungload.trajectories.MinimumSnap).

The checks are the variational ones: the path interpolates, starts and ends at rest with
zero jerk, is C6 at the waypoints, and the integral of its snap squared is stationary and
least against every admissible change (one that keeps the waypoints and the end
conditions). Then the geometric load controller, which wants smooth references, flown
along one.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.polynomial import Polynomial

import slungload as sl
from slungload.trajectories import MinimumSnap, TrajectoryError, Waypoints, make_trajectory

PTS = np.array([[0.0, 0.0, 2.0], [1.0, 0.5, 2.5], [2.0, -0.5, 2.0], [3.0, 0.0, 3.0]])
TIMES = np.array([0.0, 2.0, 3.5, 6.0])


def _change() -> Polynomial:
    """An admissible change of the path: zero at every waypoint, and zero with its first
    three derivatives at both ends (so the ends stay at rest with zero jerk); its
    derivatives at the interior waypoints are free."""
    t0, t1 = TIMES[0], TIMES[-1]
    p = Polynomial([-t0, 1.0]) ** 4 * Polynomial([-t1, 1.0]) ** 4
    for tk in TIMES[1:-1]:
        p = p * Polynomial([-tk, 1.0])
    return p / np.abs(p(np.linspace(t0, t1, 1001))).max()


def _integral(f) -> float:  # noqa: ANN001
    """The integral of f over the path's time, segment by segment, by Gauss-Legendre
    quadrature (exact for the polynomials here: the pieces are polynomials)."""
    x, w = np.polynomial.legendre.leggauss(12)
    total = 0.0
    for a, b in zip(TIMES[:-1], TIMES[1:], strict=True):
        t = 0.5 * (b - a) * x + 0.5 * (a + b)
        total += 0.5 * (b - a) * float(np.sum(w * f(t)))
    return total


def test_it_interpolates_and_rests_at_both_ends() -> None:
    path = MinimumSnap(PTS, TIMES, hold=1.0)
    assert np.allclose(path.derivative(TIMES, 0), PTS, atol=1e-12)
    for order in (1, 2, 3):
        assert np.allclose(path.derivative(TIMES[[0, -1]], order), 0.0, atol=1e-9)
    ref = path.evaluate(np.array([-1.0, 6.5]))  # held outside the motion
    assert np.allclose(ref.pos, PTS[[0, -1]]) and np.allclose(ref.vel, 0.0)
    assert np.allclose(path.derivative(np.array([7.0]), 4), 0.0)
    assert path.rest_time == 6.0 and path.duration == 7.0


def test_it_is_c6_at_the_waypoints() -> None:
    path = MinimumSnap(PTS, TIMES)
    eps = 1e-7
    for tk in TIMES[1:-1]:
        for order in range(7):
            left = path.derivative(np.array([tk - eps]), order)
            right = path.derivative(np.array([tk + eps]), order)
            scale = np.abs(path.derivative(np.array([tk]), order)).max() + 1.0
            assert np.abs(left - right).max() < 1e-4 * scale, order
    # the quintic (minimum jerk) path's snap does jump there
    q = Waypoints(PTS, TIMES)
    tk = TIMES[1]
    jump = np.abs(q.derivative(np.array([tk - eps]), 5) - q.derivative(np.array([tk + eps]), 5))
    assert jump.max() > 1e-3


def test_its_snap_integral_is_the_least() -> None:
    path = MinimumSnap(PTS, TIMES)
    phi4 = _change().deriv(4)
    J0 = _integral(lambda t: np.sum(path.derivative(t, 4) ** 2, axis=1))
    scale = np.sqrt(J0 * _integral(lambda t: phi4(t) ** 2))
    for axis in range(3):
        # the first variation, 2 int(snap phi^(4)), vanishes at the optimum ...
        first = _integral(lambda t, a=axis: path.derivative(t, 4)[:, a] * phi4(t))
        assert abs(first) < 1e-9 * scale
        # ... and any change costs snap
        for eps in (-0.05, 0.05):
            changed = _integral(lambda t, a=axis, e=eps: np.sum(
                (path.derivative(t, 4) + e * phi4(t)[:, None] * np.eye(3)[a]) ** 2, axis=1))
            assert changed > J0
    # the check can fail: the minimum-jerk path through the same points (whose snap
    # jumps at the waypoints) is not stationary for the snap (it has less snap in all,
    # but it does not start with zero jerk: it is not one of the paths compared)
    q = Waypoints(PTS, TIMES)
    assert abs(_integral(lambda t: q.derivative(t, 4)[:, 0] * phi4(t))) > 1e-3 * scale


def test_by_name_and_bad_input() -> None:
    path = make_trajectory("minimum_snap", points=PTS.tolist(), times=TIMES.tolist())
    assert isinstance(path, MinimumSnap)
    with pytest.raises(TrajectoryError, match="order"):
        path.derivative([1.0], 8)
    with pytest.raises(TrajectoryError, match="increasing"):
        MinimumSnap(PTS, [0.0, 2.0, 2.0, 3.0])


def test_the_geometric_controller_carries_the_load_along_it() -> None:
    # the square's corners as waypoints, 6 s a side: the load (one cable length below the
    # reference) follows within millimetres (1.4 mm RMS); the paper's square, with its
    # acceleration steps, leaves it 80 times further off
    corners = [[0, 0, 2], [3, 0, 2], [3, 3, 2], [0, 3, 2], [0, 0, 2]]
    path = MinimumSnap(corners, [0.0, 6.0, 12.0, 18.0, 24.0], hold=15.0)
    res = sl.simulate(sl.Params.sadr2014(), "geometric", path, duration=path.duration)
    square = sl.run_scenario("square", controller="geometric")
    m, ms = res.metrics(), square.metrics()
    assert res.completed and m["rms_load_position_error_m"] < 0.005
    assert m["rms_load_position_error_m"] < ms["rms_load_position_error_m"] / 20
