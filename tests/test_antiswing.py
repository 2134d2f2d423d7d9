"""The anti-swing case studies: what input shaping does to the closed loop's swing."""

import numpy as np
import pytest

import slungload as sl
from slungload.scenario import run_scenario


@pytest.fixture(scope="module")
def lcl():
    return {k: run_scenario("line_curve_line", shaper=k) for k in ("none", "zv", "zvd", "ei")}


def test_shaping_cancels_the_settled_swing_on_line_curve_line(lcl):
    base = lcl["none"].metrics()["residual_swing_settled_deg"]
    assert base > 5.0  # the MBA leaves the unshaped swing undamped
    for kind in ("zv", "zvd"):
        assert lcl[kind].metrics()["residual_swing_settled_deg"] < 0.01 * base
    # EI leaves by design its tolerance (5 %) at the exact frequency: ZVD beats it there
    ei = lcl["ei"].metrics()["residual_swing_settled_deg"] / base
    assert ei == pytest.approx(0.05, abs=0.01)
    # shaping lengthens the manoeuvre by the shaper's duration
    assert lcl["zvd"].rest_time - lcl["none"].rest_time == pytest.approx(2 * np.pi / np.sqrt(
        9.80665))


def test_the_closed_loop_obeys_superposition(params):
    """Shaping theory's premise: the shaped run's swing is the impulse-weighted sum of the
    unshaped run's swing delayed by the impulse times."""
    tr = sl.trajectories.Square(speed=0.5, hold=10.0)
    sh = sl.shaping.design("zvd", cable_length=params.cable_length)
    x0 = sl.initial_state(params, [0, 0, 3])
    mba = sl.ModelBasedController(params)
    a = sl.simulate(params, mba, tr, tr.duration, x0=x0)
    b = sl.simulate(params, mba, sl.shaping.shape(tr, sh), tr.duration, x0=x0)
    pred = np.zeros((a.t.size, 2))
    for ti, Ai in zip(sh.times, sh.amplitudes, strict=True):
        k = int(round(ti / a.dt))
        pred[k:] += Ai * a.state[: a.t.size - k, 6:8]
    scale = np.abs(a.state[:, 6:8]).max()
    assert np.abs(b.state[:, 6:8] - pred).max() < 0.02 * scale


def test_residual_swing_at_rest_still_holds_the_last_deceleration(lcl):
    """Why ZVD leaves ~10 % at the moment the reference stops but < 1 % a few seconds on."""
    m = lcl["zvd"]
    t_rest = m.rest_time
    at_rest = m.swing_deg[(m.t >= t_rest) & (m.t < t_rest + 1)].max()
    later = m.swing_deg[m.t >= t_rest + 5].max()
    assert at_rest > 10 * later
    # the vehicle is still moving when the reference has stopped
    speed = np.linalg.norm(m.qd[:, :3], axis=1)
    assert speed[np.searchsorted(m.t, t_rest)] > 0.05


def test_closed_loop_tuned_shaper_beats_the_pendulum_one_for_pid():
    base = run_scenario("line_curve_line", controller="pid", shaper="none")
    pend = run_scenario("line_curve_line", controller="pid", shaper="zvd")
    tuned = run_scenario("line_curve_line", controller="pid", shaper="zvd",
                         shaper_tuning="closed-loop")
    mode = tuned.info["identified_swing_mode"]
    assert 0.05 < mode["damping"] < 0.5
    assert mode["frequency_rad_s"] != pytest.approx(np.sqrt(9.80665), rel=0.01)
    r_base, r_pend, r_tuned = (r.metrics()["residual_swing_settled_deg"]
                               for r in (base, pend, tuned))
    assert r_pend < r_base
    assert r_tuned < 0.5 * r_pend


def test_mistuned_shaper_leaves_more_swing(params):
    """A ZVD designed for 1 m flown with a 1.5 m cable: frequency ratio 0.816, where ZVD's
    V = cos^2(pi r / 2) is about 0.08 -- more than at the design, less than unshaped."""
    p15 = sl.Params.sadr2014(cable_length=1.5)
    sh = sl.shaping.design("zvd", cable_length=1.0)
    base = run_scenario("line_curve_line", params=p15, shaper="none").metrics()
    bad = run_scenario("line_curve_line", params=p15, shaper=sh).metrics()
    good = run_scenario("line_curve_line", params=p15, controller_params=p15,
                        shaper="zvd").metrics()  # designed for the cable it flies
    ratio = bad["residual_swing_settled_deg"] / base["residual_swing_settled_deg"]
    w = np.sqrt(9.80665 / 1.5) / np.sqrt(9.80665 / 1.0)
    assert ratio == pytest.approx(np.cos(np.pi * w / 2) ** 2, abs=0.03)
    assert good["residual_swing_settled_deg"] < bad["residual_swing_settled_deg"]
