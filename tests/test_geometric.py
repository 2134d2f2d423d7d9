"""The geometric load-position controller (slungload.control.geometric).

Physics checks: the hover is its equilibrium (thrust (m + m_L) g, no torque), the sampled
closed loop decays in every mode, a load released at 20 deg is calmed within three
pendulum periods, the load follows the circle to well under a centimetre, and a load
lighter than the controller believes is trimmed by the integral.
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
from slungload.control.geometric import GeometricController, GeometricGains, geometric_update
from slungload.control.registry import CONTROLLERS

P = sl.Params.sadr2014()
PERIOD = 2 * math.pi * math.sqrt(P.cable_length / P.g)


def _load_error(res: sl.SimResult, since: float) -> float:
    """RMS distance (m) of the load from the point one cable length below the reference."""
    k = res.t >= since
    below = res.ref_pos[k] - [0.0, 0.0, P.cable_length]
    return float(np.sqrt(np.mean(np.sum((res.load_position[k] - below) ** 2, axis=1))))


def test_the_hover_is_its_equilibrium() -> None:
    assert CONTROLLERS["geometric"] is GeometricController
    gains = GeometricGains().to_array(P)
    c0, _, _ = GeometricController.memory(gains)
    y = np.zeros(16)
    y[2] = 2.0
    ref = np.zeros(12)
    ref[2] = 2.0
    U = np.empty(4)
    cstate = c0.copy()
    geometric_update(0.0, y, ref, gains, cstate, P.to_array(), 1e-3, U)
    assert U[0] == pytest.approx(P.hover_thrust, rel=1e-12)
    assert np.all(np.abs(U[1:]) < 1e-12)
    assert np.array_equal(cstate, c0)  # the memory's fixed point


def test_every_mode_of_the_sampled_loop_decays() -> None:
    cm = closed_loop_modes(P, "geometric")
    assert cm.is_asymptotically_stable and cm.max_real_s < 0.0
    assert "qc_x_prev" in cm.state_names and "int_load_z" in cm.state_names
    osc = [cm.mode(k).damping for k in range(len(cm.s)) if cm.z[k].imag > 0]
    assert min(osc) > 0.3


def test_a_load_released_at_20_deg_is_calmed_within_three_periods() -> None:
    sc = sl.load_scenario("hover")
    sc = dataclasses.replace(sc, initial={**sc.initial, "alpha": math.radians(20.0)})
    res = sl.run_scenario(sc, controller="geometric", duration=8.0)
    assert res.completed and res.swing_deg[res.t >= 3 * PERIOD].max() < 2.0


def test_the_load_follows_the_circle() -> None:
    res = sl.run_scenario("circle", controller="geometric")
    assert res.completed and _load_error(res, 20.0) < 0.01  # the issue: below 1 cm
    # the MBA, which tracks the quadrotor, leaves the load trailing its swing
    mba = sl.run_scenario("circle", controller="mba")
    assert _load_error(res, 20.0) < _load_error(mba, 20.0)


def test_a_load_lighter_than_believed_is_trimmed() -> None:
    light = P.replace(m_load=0.24)
    hover = sl.run_scenario("hover", controller="geometric", params=light,
                            controller_params=P, duration=30.0)
    assert hover.completed and _load_error(hover, 25.0) < 1e-3
    # without the integral the load sits off by the thrust error over M kp: the model
    # believes the cable pulls m_L g more than it does
    off = sl.run_scenario("hover", controller=GeometricController(
        P, GeometricGains(ki_pos=0.0)), params=light, duration=30.0)
    dz = off.load_position[-1, 2] - (off.ref_pos[-1, 2] - P.cable_length)
    assert dz == pytest.approx(P.g * 0.06 / ((P.m + P.m_load) * 4.0), rel=0.02)
    circ = sl.run_scenario("circle", controller="geometric", params=light,
                           controller_params=P)
    pid = sl.run_scenario("circle", controller="pid", params=light, controller_params=P)
    mc, mp = circ.metrics(), pid.metrics()
    assert mc["max_swing_deg"] <= mp["max_swing_deg"]
    assert mc["rms_load_position_error_m"] <= mp["rms_load_position_error_m"]


def test_a_reference_far_away_asks_no_more_than_the_bound() -> None:
    # the quadrotor starts 6 m from its hover point: the load's error fed to the law is
    # bounded at 2 m, so the swing stays moderate and the cable taut
    sc = sl.load_scenario("hover")
    sc = dataclasses.replace(sc, initial={**sc.initial, "position": [6.0, 0.0, 2.0]})
    res = sl.run_scenario(sc, controller="geometric", duration=15.0)
    unbounded = sl.run_scenario(sc, controller=GeometricController(
        P, GeometricGains(position_error_limit=100.0)), duration=15.0)
    assert res.completed and res.metrics()["slack_time_s"] == 0.0
    assert res.swing_deg.max() < 45.0 < unbounded.swing_deg.max()
    assert _load_error(res, 12.0) < 0.01


def test_bad_gains_are_one_line(tmp_path: Path) -> None:
    text = sl.scenario.scenario_text("hover").replace(
        'kind = "mba"', 'kind = "geometric"') + "\n"
    for bad, needle in [("gains = { kp_cable = -1.0 }", "kp_cable = -1.0"),
                        ("gains = { ki_pos = nan }", "ki_pos"),
                        ('gains = "paper"', "paper"),
                        ("gains = { kd_cable = [1, 2] }", "kd_cable"),
                        ("gains = { position_error_limit = 0.0 }", "position_error_limit")]:
        path = tmp_path / "bad.toml"
        path.write_text(text.replace('gains = "tuned"', bad), encoding="utf-8")
        out = subprocess.run([sys.executable, "-m", "slungload", "run", str(path), "--out",
                              str(tmp_path / "o")], capture_output=True, text=True,
                             timeout=300)
        assert out.returncode == 2 and needle in out.stderr, out.stderr
        assert len(out.stderr.strip().splitlines()) == 1
        assert not (tmp_path / "o").exists()
