"""The swing-damping MBA (slungload.control.swing_damping).

Physics checks: the linearised closed loop's modes (every one decaying, the swing damped
to at least 0.3 where the paper's MBA leaves it undamped), a load released at 20 deg
swinging below 2 deg within three pendulum periods, and, with its swing gains at zero,
the paper's MBA float for float (the two share one code path).
"""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import slungload as sl
from slungload.analysis import closed_loop_modes
from slungload.control.registry import CONTROLLERS
from slungload.control.swing_damping import (
    SwingDampingController,
    SwingDampingGains,
    swing_gains,
)

P = sl.Params.sadr2014()
PERIOD = 2 * math.pi * math.sqrt(P.cable_length / P.g)  # 2.006 s


def test_registered_and_the_gains_place_the_swing_pair() -> None:
    assert CONTROLLERS["swing_damping"] is SwingDampingController
    c, k = swing_gains()
    assert tuple(SwingDampingGains().to_array(P)[17:19]) == (c, k)
    # the eigenvalues of the linear model x'' = a, d'' = -w^2 d - a,
    # a = -Kp x - Kd x' + c d' + k d (state x, x', d, d'), not the polynomial
    w2, kp, kd = P.g / P.cable_length, 4.0, 4.0
    A = np.array([[0, 1, 0, 0], [-kp, -kd, k, c], [0, 0, 0, 1], [kp, kd, -w2 - k, -c]])
    roots = np.linalg.eigvals(A)
    swing = roots[np.argmin(np.abs(np.abs(roots) - math.sqrt(w2)))]
    assert abs(swing) == pytest.approx(math.sqrt(w2), rel=1e-9)
    assert -swing.real / abs(swing) == pytest.approx(0.5, rel=1e-9)
    assert np.all(roots.real < 0)
    with pytest.raises(ValueError, match="would not be damped"):
        swing_gains(kd=0.5, zeta=0.9)


def test_the_gains_are_placed_for_the_controllers_own_cable() -> None:
    short = P.replace(cable_length=0.5)
    c, k = swing_gains(short)
    assert tuple(SwingDampingGains().to_array(short)[17:19]) == (c, k) != swing_gains(P)
    cm = closed_loop_modes(short, "swing_damping")
    swing = cm.swing_modes()["x-z"]
    assert swing.frequency == pytest.approx(math.sqrt(short.g / 0.5), rel=0.02)
    assert swing.damping == pytest.approx(0.5, abs=0.05)
    given = SwingDampingGains(swing_rate_gain=1.0, swing_angle_gain=2.0)
    assert tuple(given.to_array(short)[17:19]) == (1.0, 2.0)


def test_every_mode_decays_and_the_swing_is_damped() -> None:
    cm = closed_loop_modes(P, "swing_damping")
    assert cm.is_asymptotically_stable and cm.max_real_s < 0.0
    swings = cm.swing_modes()
    assert set(swings) == {"x-z", "y-z"}
    for m in swings.values():  # the placed pair, on the full sampled loop
        assert m.frequency == pytest.approx(math.sqrt(P.g / P.cable_length), rel=0.02)
        assert m.damping == pytest.approx(0.5, abs=0.05) and m.damping >= 0.3
    # the paper's MBA: the same frequency region, no damping at all
    mba = closed_loop_modes(P, "mba").swing_modes()
    assert all(abs(m.damping) < 1e-3 for m in mba.values())


def _released(controller: str, swing_deg: float = 20.0) -> sl.SimResult:
    sc = sl.load_scenario("hover")
    sc = dataclasses.replace(sc, initial={**sc.initial, "alpha": math.radians(swing_deg)})
    return sl.run_scenario(sc, controller=controller, duration=8.0)


def test_a_load_released_at_20_deg_is_calmed_within_three_periods() -> None:
    assert 3 * PERIOD == pytest.approx(6.02, abs=0.01)
    damped = _released("swing_damping")
    late = damped.t >= 6.0
    assert damped.completed and damped.swing_deg[late].max() < 2.0
    mba = _released("mba")
    # undamped in the linearisation; at 20 deg it keeps over 90 % of its swing (18.95 deg)
    assert mba.swing_deg[late].max() > 18.0


def test_with_zero_swing_gains_it_is_the_mba_float_for_float() -> None:
    g = SwingDampingGains(swing_rate_gain=0.0, swing_angle_gain=0.0, ki_z=0.0)
    here = sl.run_scenario("line_curve_line", controller=SwingDampingController(P, g))
    mba = sl.run_scenario("line_curve_line", controller="mba")
    assert np.array_equal(here.state, mba.state) and np.array_equal(here.U, mba.U)


def test_the_circle_is_tracked_as_closely_as_the_readme_says() -> None:
    res = sl.run_scenario("circle", controller="swing_damping")
    mba = sl.run_scenario("circle", controller="mba")
    assert res.completed and res.rms_error_over(20.0) < 0.002
    assert res.rms_error_over(20.0) < mba.rms_error_over(20.0) + 1e-3


def test_the_height_integral_trims_a_load_lighter_than_believed() -> None:
    light = P.replace(m_load=0.8 * P.m_load)
    # trusting its model, the MBA's vertical loop settles above by g dm / ((m + m_L) Kp)
    offset = P.g * (0.2 * P.m_load) / ((P.m + P.m_load) * 4.0)  # 0.155 m
    off = sl.run_scenario("hover", controller=SwingDampingController(
        P, SwingDampingGains(ki_z=0.0)), params=light, duration=20.0)
    assert off.position_error[-1, 2] == pytest.approx(offset, rel=1e-3)
    on = sl.run_scenario("hover", controller="swing_damping", params=light,
                         controller_params=P, duration=20.0)
    assert abs(on.position_error[-1, 2]) < 1e-3
    cm = closed_loop_modes(P, "swing_damping")
    assert "int_z" in cm.state_names and cm.is_asymptotically_stable
    # on the circle: below the tuned PID's largest swing, on the reference once settled
    circ = sl.run_scenario("circle", controller="swing_damping", params=light,
                           controller_params=P)
    pid = sl.run_scenario("circle", controller="pid", params=light, controller_params=P)
    assert circ.metrics()["max_swing_deg"] < pid.metrics()["max_swing_deg"]
    assert circ.rms_error_over(20.0) < 0.002 < pid.rms_error_over(20.0)


def test_gains_from_toml_and_bad_gains_are_one_line(tmp_path: Path) -> None:
    text = sl.scenario.scenario_text("hover").replace(
        'kind = "mba"', 'kind = "swing_damping"') + "\n"
    assert 'kind = "swing_damping"' in text
    good = tmp_path / "good.toml"
    good.write_text(text.replace('gains = "tuned"', 'gains = { swing_rate_gain = 1.5 }'),
                    encoding="utf-8")
    res = sl.run_scenario(str(good), duration=0.5)
    assert res.info["gains"]["swing_rate_gain"] == 1.5 and res.controller == "swing_damping"
    for bad, needle in [("gains = { swing_rate_gain = -1.0 }", "swing_rate_gain = -1.0"),
                        ('gains = "paper"', "paper"),
                        ("gains = { swing_rate_gain = nan }", "swing_rate_gain"),
                        ("gains = { swing_damping_ratio = 1.5 }", "swing_damping_ratio"),
                        ("gains = { swing_damping_ratio = 0.95, kd_pos = 0.5 }",
                         "cannot be placed")]:
        path = tmp_path / "bad.toml"
        path.write_text(text.replace('gains = "tuned"', bad), encoding="utf-8")
        out = subprocess.run([sys.executable, "-m", "slungload", "run", str(path), "--out",
                              str(tmp_path / "o")], capture_output=True, text=True,
                             timeout=300)
        assert out.returncode == 2 and needle in out.stderr, out.stderr
        assert len(out.stderr.strip().splitlines()) == 1
        assert not (tmp_path / "o").exists()
