"""The load-tracking and swing-recovery metrics: ``rms_load_position_error_m`` and
``swing_settle_time_s`` (slungload.results), and when a disturbance ends.

Expected values: the hover offset of a controller with a wrong load model (the closed form
of tests/test_plant_and_belief.py), and the crossing time of an exponentially decaying
swing, ln(A / 1 deg) / lambda.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import slungload as sl
from slungload.models.state import ALPHA
from slungload.results import SETTLED_SWING_DEG, SimResult

G = 9.80665
P = sl.Params.sadr2014()


def test_the_load_hangs_below_the_reference_and_follows_the_hover_offset() -> None:
    exact = sl.run_scenario("hover", duration=5.0).metrics()
    assert exact["rms_load_position_error_m"] < 1e-9  # it hangs one cable length below
    light = P.replace(m_load=0.24)
    res = sl.run_scenario("hover", params=light, duration=30.0)
    kp = res.info["gains"]["kp_pos"][2]
    offset = G * (P.m_load - light.m_load) / (kp * (P.m + P.m_load))
    below = res.ref_pos[-1] - [0.0, 0.0, P.cable_length]
    assert np.linalg.norm(res.load_position[-1] - below) == pytest.approx(offset, rel=1e-6)
    assert 0.0 < res.metrics()["rms_load_position_error_m"] <= offset * (1 + 1e-9)


def _decaying(amplitude_deg: float, rate: float, rest: float, until: float,
              end: float = 10.0) -> SimResult:
    t = np.arange(0.0, end + 1e-9, 1e-3)
    state = np.zeros((t.size, 16))
    state[:, 2] = 2.0
    state[:, ALPHA] = math.radians(amplitude_deg) * np.exp(-rate * t)
    ref = np.zeros((t.size, 12))
    ref[:, 2] = 2.0
    return SimResult(t=t, state=state, U_cmd=np.zeros((t.size, 4)), U=np.zeros((t.size, 4)),
                     tension=np.full(t.size, 3.0), reference=ref, params=P, model="m",
                     controller="c", dt=1e-3, rest_time=rest, disturbed_until=until)


def test_settle_time_of_an_exponentially_decaying_swing() -> None:
    cross = math.log(20.0 / SETTLED_SWING_DEG) / 1.5  # 1.997 s
    for rest, until in ((0.0, 0.0), (0.5, 1.2), (1.2, 0.5)):
        got = _decaying(20.0, 1.5, rest, until).metrics()["swing_settle_time_s"]
        start = max(rest, until)
        assert cross - start <= got <= cross - start + 1e-3 + 1e-12
    assert _decaying(20.0, 1.5, 3.0, 0.0).metrics()["swing_settle_time_s"] == 0.0
    assert _decaying(20.0, 0.1, 0.0, 0.0).metrics()["swing_settle_time_s"] is None
    assert _decaying(20.0, 1.5, math.inf, 0.0).metrics()["swing_settle_time_s"] is None
    assert _decaying(20.0, 1.5, 0.0, 12.0).metrics()["swing_settle_time_s"] is None
    # calm for less than a pendulum period before the end: not known to have settled
    assert _decaying(20.0, 1.5, 0.0, 0.0, end=cross + 1.0).metrics()[
        "swing_settle_time_s"] is None


def test_an_undamped_swing_passing_zero_at_the_end_has_not_settled() -> None:
    """|alpha| = A |cos(w t)| is below 1 deg near every zero: ending there is no settling."""
    res = _decaying(10.0, 0.0, 0.0, 0.0, end=10.0)
    w = math.sqrt(P.g / P.cable_length)
    end = (2 * 9 + 1) * math.pi / (2 * w)  # a zero of the cosine, 9.53 s
    t = np.arange(0.0, end + 1e-12, 1e-3)
    state = res.state[:t.size].copy()
    state[:, ALPHA] = math.radians(10.0) * np.cos(w * t)
    res = SimResult(t=t, state=state, U_cmd=res.U_cmd[:t.size], U=res.U[:t.size],
                    tension=res.tension[:t.size], reference=res.reference[:t.size], params=P,
                    model="m", controller="c", dt=1e-3, rest_time=0.0)
    assert res.swing_deg[-1] < SETTLED_SWING_DEG  # it does end below 1 deg
    assert res.metrics()["swing_settle_time_s"] is None


def test_when_disturbances_end() -> None:
    env = sl.environment
    assert sl.run_scenario("kick", duration=2.0).disturbed_until == 1.0
    gust = sl.load_scenario("gust").environment_spec["environment"]["wind"]
    assert sl.run_scenario("gust", duration=1.0).disturbed_until == gust["start"] + gust["length"]
    assert env.ForcePulse([1.0, 0, 0], at=2.0, duration=0.5).transient_until == 2.5
    assert env.ConstantWind([3.0, 0, 0]).transient_until == 0.0
    assert env.Dryden("light", altitude=10.0).transient_until == 0.0  # stationary
    assert sl.run_scenario("hover", duration=1.0).disturbed_until == 0.0


def test_the_swing_damping_mba_settles_after_a_kick_and_the_mba_does_not() -> None:
    damped = sl.run_scenario("kick", controller="swing_damping").metrics()
    mba = sl.run_scenario("kick", controller="mba").metrics()
    assert damped["swing_settle_time_s"] is not None and damped["swing_settle_time_s"] < 3.0
    assert mba["swing_settle_time_s"] is None  # undamped: still above 1 deg at 15 s


def test_the_control_effort_is_the_rms_departure_from_hover() -> None:
    res = _decaying(5.0, 1.0, 0.0, 0.0)
    t = res.t
    res.U[:, 0] = P.hover_thrust + 0.3 * np.sin(2 * math.pi * t)  # ten whole periods
    res.U[:, 1], res.U[:, 2] = 0.03, 0.04  # |tau| = 0.05 N m
    m = res.metrics()
    n = t.size  # the sine's RMS over whole periods is A / sqrt(2); the end sample adds 0
    assert m["rms_thrust_change_N"] == pytest.approx(0.3 / math.sqrt(2) * math.sqrt(
        (n - 1) / n), rel=1e-9)
    assert m["rms_torque_Nm"] == pytest.approx(0.05, rel=1e-12)
    # flown open loop at a constant command, the rotors deliver it as given
    flown = sl.simulate(P, [P.hover_thrust + 0.2, 0.0, 0.0, 0.0], duration=1.0)
    assert flown.metrics()["rms_thrust_change_N"] == pytest.approx(0.2, rel=1e-9)
    assert flown.metrics()["rms_torque_Nm"] == pytest.approx(0.0, abs=1e-12)


def test_the_sums_are_compensated_exact_to_a_rounding_over_a_million_samples() -> None:
    """A constant error of 0.1 m over 10^6 samples: the sum of squares is the exact one to
    a rounding (a plain running sum drifts by about 1e-11 relative here), so the RMS
    is 0.1 to an ulp; the same for the torque's sum."""
    from slungload.metrics import S_ERR, S_TORQUE, add_samples, new_sums

    n = 1_000_000
    state = np.zeros((n, 16))
    state[:, 0] = 0.1  # x: 0.1 m from the reference at the origin
    ref, U = np.zeros((n, 12)), np.zeros((n, 4))
    U[:, 1] = 0.1
    m = new_sums(0.05, math.inf, 5.0, 0.0, 1.0, 0.0)
    add_samples(m, np.arange(n) * 1e-3, state, ref, 0, U, np.ones(n), np.zeros((n, 3)))
    exact = math.fsum([0.1 * 0.1] * n)
    naive = 0.0
    for _ in range(n):
        naive += 0.1 * 0.1
    assert abs(naive - exact) > 1e-12 * exact  # the case needs the compensation
    for at in (S_ERR, S_TORQUE):
        assert abs((m[at] + m[at + 1]) - exact) <= 4.5e-16 * exact
        assert math.sqrt((m[at] + m[at + 1]) / n) == pytest.approx(0.1, rel=2.3e-16)


def test_the_extremes_keep_a_nan_as_numpy_does() -> None:
    from slungload.metrics import S_MAX_ERR, S_MIN_TENSION, add_samples, new_sums

    state, ref, U = np.zeros((3, 16)), np.zeros((3, 12)), np.zeros((3, 4))
    state[:, 0] = [1.0, math.nan, 2.0]
    m = new_sums(0.05, math.inf, 5.0, 0.0, 1.0, 0.0)
    add_samples(m, np.arange(3.0), state, ref, 0, U, np.array([3.0, math.nan, 1.0]),
                np.zeros((3, 3)))
    assert math.isnan(m[S_MAX_ERR]) and math.isnan(m[S_MIN_TENSION])
    assert np.isnan(np.maximum(1.0, np.array([math.nan, 2.0]).max()))  # numpy's own rule


def test_a_sample_not_taken_changes_nothing_and_a_strided_accumulator_is_a_flat_one() -> None:
    """The lanes keep each run's accumulator as rows of their buffer and take a sample
    only where one waits (a select, not a branch): samples given with take=False must
    leave it as it was, and one read at a stride must hold what add_sample gathers."""
    from numba import njit

    from slungload.metrics import (
        N_SUMS,
        S_ERR,
        S_MIN_TENSION,
        S_REACH,
        S_SEEN_SETTLED,
        accumulate,
        add_sample,
        new_sums,
    )
    from slungload.trig import sincos

    @njit(cache=True, error_model="numpy")
    def strided(m, lanes, lane, take, t, y, ref, U, T, load):
        for j in range(t.size):
            accumulate(m, lane, lanes, take[j], t[j], (y[j, 0], y[j, 1], y[j, 2]),
                       (ref[j, 0], ref[j, 1], ref[j, 2]),
                       (sincos(y[j, 6])[1], sincos(y[j, 7])[1], sincos(y[j, 3])[1],
                        sincos(y[j, 4])[1]), (load[j, 0], load[j, 1], load[j, 2]),
                       (U[j, 0], U[j, 1], U[j, 2], U[j, 3]), T[j])

    @njit(cache=True, error_model="numpy")
    def flat(m, take, t, y, ref, U, T, load):
        for j in range(t.size):
            if take[j]:
                add_sample(m, t[j], y[j], ref[j], 0, U[j], 0, T[j], load[j, 0], load[j, 1],
                           load[j, 2])

    rng = np.random.default_rng(4)
    n, lanes, lane = 4000, 5, 3
    t = np.arange(n) * 0.01  # 40 s: the rest and calm windows (from 20 s) are crossed
    y = rng.normal(0.0, 0.05, (n, 16))
    y[:, 6] = 0.03 * np.sin(0.7 * t)  # a swing that passes the settled threshold
    ref, U = rng.normal(0.0, 0.05, (n, 12)), rng.normal(0.0, 1.0, (n, 4))
    T, load = rng.uniform(-1.0, 5.0, n), rng.normal(0.0, 1.0, (n, 3))
    T[100] = math.nan  # a NaN kept once seen
    take = rng.random(n) < 0.6
    take[100] = True
    m0 = new_sums(0.05, 20.0, 5.0, 0.0, 1.0, 4.0)
    want = m0.copy()
    flat(want, take, t, y, ref, U, T, load)
    rows = np.full(N_SUMS * lanes, -7.0)  # the other lanes' entries: never touched
    rows[lane::lanes] = m0
    strided(rows, lanes, lane, take, t, y, ref, U, T, load)
    np.testing.assert_array_equal(rows[lane::lanes], want)
    others = np.delete(rows.reshape(N_SUMS, lanes), lane, axis=1)
    assert (others == -7.0).all()
    assert want[S_ERR] != m0[S_ERR] and math.isnan(want[S_MIN_TENSION])  # (they were)
    assert want[S_REACH + 2] > 0.0 and want[S_SEEN_SETTLED] == 1.0
    none = rows.copy()
    strided(none, lanes, lane, np.zeros(n, dtype=np.bool_), t, y, ref, U, T, load)
    np.testing.assert_array_equal(none, rows)
