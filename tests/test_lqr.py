"""The LQR about hover (slungload.control.lqr).

Physics checks: the hover linearisation against its closed forms, the Riccati gain
against the cost it promises (a Lyapunov equation of the closed loop), the sampled closed
loop's modes, a load released at 20 deg calmed within three pendulum periods, the same
at any yaw (a turn about the vertical changes nothing), and the circle flown with a load
20 % lighter than the controller believes.
"""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

import slungload as sl
from slungload.analysis import closed_loop_modes
from slungload.control.gains import GainError
from slungload.control.lqr import (
    N_AUG,
    LQRController,
    LQRGains,
    hover_linearisation,
    lqr_gain,
)
from slungload.control.registry import CONTROLLERS
from slungload.models.state import (
    ALPHA,
    ALPHA_DOT,
    BETA,
    BETA_DOT,
    PHI_DOT,
    PSI_DOT,
    THETA,
    THETA_DOT,
    VX,
    VZ,
)
from slungload.trajectories import Hover

P = sl.Params.sadr2014()
PERIOD = 2 * math.pi * math.sqrt(P.cable_length / P.g)  # 2.006 s


def test_the_hover_linearisation_is_the_closed_form() -> None:
    A, B = hover_linearisation(P)
    m, mL, r, g = P.m, P.m_load, P.cable_length, P.g
    # a tilt pitches the whole thrust (m + m_L) g onto the quadrotor alone; the hanging
    # load pulls back by m_L g beta; the cable swings at sqrt(g (m + m_L) / (m r))
    assert A[VX, THETA] == pytest.approx(g * (m + mL) / m, rel=1e-8)
    assert A[VX, BETA] == pytest.approx(-g * mL / m, rel=1e-8)
    assert A[BETA_DOT, BETA] == pytest.approx(-g * (m + mL) / (m * r), rel=1e-8)
    assert A[ALPHA_DOT, ALPHA] == pytest.approx(-g * (m + mL) / (m * r), rel=1e-8)
    assert B[VZ, 0] == pytest.approx(1.0 / (m + mL), rel=1e-8)
    for i, J in zip((PHI_DOT, THETA_DOT, PSI_DOT), P.inertia, strict=True):
        assert B[i, 1 + (i - PHI_DOT)] == pytest.approx(1.0 / J, rel=1e-8)
    assert not np.any(np.abs(A[:8, 8:] - np.eye(8)) > 1e-12)  # q_dot is the rate of q


def test_the_gain_delivers_the_cost_it_promises() -> None:
    gains = LQRGains()
    K = lqr_gain(P, gains)
    assert K.shape == (4, N_AUG) and not K.flags.writeable
    A, B = hover_linearisation(P)
    Aa = np.zeros((N_AUG, N_AUG))
    Aa[:16, :16] = A
    Aa[16:, :3] = np.eye(3)
    Ba = np.vstack([B, np.zeros((3, 4))])
    Q, R = np.diag(gains.state_weights()), np.diag(gains.input_weights())
    Acl = Aa - Ba @ K
    assert np.all(np.linalg.eigvals(Acl).real < 0.0)
    # the cost of the closed loop from x0 is x0' X x0, X from the Lyapunov equation;
    # for the optimal gain X is the Riccati solution, and any other gain costs more
    X = scipy.linalg.solve_continuous_lyapunov(Acl.T, -(Q + K.T @ R @ K))
    P_are = scipy.linalg.solve_continuous_are(Aa, Ba, Q, R)
    assert np.allclose(X, P_are, rtol=1e-6, atol=1e-9 * np.abs(P_are).max())
    x0 = np.zeros(N_AUG)
    x0[BETA] = math.radians(10.0)
    for scale in (0.9, 1.1):
        K2 = K * scale
        X2 = scipy.linalg.solve_continuous_lyapunov((Aa - Ba @ K2).T,
                                                    -(Q + K2.T @ R @ K2))
        assert x0 @ X2 @ x0 > x0 @ X @ x0


def test_registered_stable_and_the_swing_is_damped() -> None:
    assert CONTROLLERS["lqr"] is LQRController
    cm = closed_loop_modes(P, "lqr")
    assert cm.is_asymptotically_stable and cm.max_real_s < 0.0
    assert "int_x" in cm.state_names  # the integrals are part of the loop
    swings = cm.swing_modes()
    assert set(swings) == {"x-z", "y-z"}
    assert all(m.damping >= 0.3 for m in swings.values())
    # every oscillatory mode the cable takes part in is damped, not only the swing
    cable = cm.share([ALPHA, BETA, ALPHA_DOT, BETA_DOT])
    assert all(cm.mode(k).damping >= 0.3 for k in range(len(cm.s))
               if cm.z[k].imag > 0 and cable[k] > 0.01)


def _released(controller: str, yaw: float = 0.0) -> sl.SimResult:
    """Hover, the load released 20 deg out in the heading frame's y-z plane."""
    a = math.radians(20.0)
    n = (0.0, -math.sin(a), math.cos(a))  # the cable (load to quadrotor), heading frame
    nx = math.cos(yaw) * n[0] - math.sin(yaw) * n[1]  # turned to the world frame
    ny = math.sin(yaw) * n[0] + math.cos(yaw) * n[1]
    sc = sl.load_scenario("hover")
    sc = dataclasses.replace(sc, trajectory=Hover((0.0, 0.0, 2.0), yaw=yaw),
                             initial={**sc.initial, "alpha": -math.asin(ny),
                                      "beta": math.atan2(nx, n[2]), "yaw": yaw})
    return sl.run_scenario(sc, controller=controller, duration=8.0)


def test_a_load_released_at_20_deg_is_calmed_within_three_periods_at_any_yaw() -> None:
    res = _released("lqr")
    late = res.t >= 3 * PERIOD
    assert res.completed and res.swing_deg[late].max() < 2.0
    # turned 60 deg about the vertical, the same flight: the gain is turned with the yaw
    turned = _released("lqr", yaw=math.radians(60.0))
    assert turned.completed
    assert np.allclose(turned.swing_deg, res.swing_deg, rtol=0.0, atol=1e-6)
    assert np.allclose(np.linalg.norm(turned.position_error, axis=1),
                       np.linalg.norm(res.position_error, axis=1), atol=1e-8)


def test_the_circle_with_a_load_lighter_than_believed() -> None:
    light = P.replace(m_load=0.8 * P.m_load)
    lqr = sl.run_scenario("circle", controller="lqr", params=light, controller_params=P)
    pid = sl.run_scenario("circle", controller="pid", params=light, controller_params=P)
    mba = sl.run_scenario("circle", controller="mba", params=light, controller_params=P)
    assert lqr.completed and lqr.rms_error_over(20.0) < 1e-3  # the integrals trim it
    ml, mp = lqr.metrics(), pid.metrics()
    assert ml["max_swing_deg"] <= mp["max_swing_deg"]
    assert ml["rms_position_error_m"] <= mp["rms_position_error_m"]
    # the paper's MBA, trusting its model, flies above by g dm / ((m + m_L) Kp)
    offset = P.g * (0.2 * P.m_load) / ((P.m + P.m_load) * 4.0)
    assert np.mean(mba.position_error[mba.t > 20.0, 2]) == pytest.approx(offset, rel=0.02)


def test_without_the_integral_the_memory_leaves_the_loop() -> None:
    g = LQRGains(integral=False)
    K = lqr_gain(P, g)
    assert np.all(K[:, 16:] == 0.0)
    cm = closed_loop_modes(P, "lqr", gains=g)
    assert "int_x" not in cm.state_names and cm.is_asymptotically_stable


def test_bad_weights_are_one_line(tmp_path: Path) -> None:
    with pytest.raises(GainError, match="swing_scale_deg"):
        LQRGains(swing_scale_deg=0.0)
    with pytest.raises(GainError, match=r"torque_scale\[1\]"):
        LQRGains(torque_scale=(0.05, -1.0, 0.05))
    text = sl.scenario.scenario_text("hover").replace('kind = "mba"', 'kind = "lqr"') + "\n"
    good = tmp_path / "good.toml"
    good.write_text(text.replace('gains = "tuned"', "gains = { swing_scale_deg = 3.0 }"),
                    encoding="utf-8")
    res = sl.run_scenario(str(good), duration=0.5)
    assert res.controller == "lqr" and res.info["gains"]["swing_scale_deg"] == 3.0
    for bad, needle in [("gains = { thrust_scale = -1.0 }", "thrust_scale = -1.0"),
                        ("gains = { position_scale = nan }", "position_scale"),
                        ('gains = "paper"', "paper"),
                        ("gains = { integral = 1 }", "integral"),
                        ("gains = { rate_scale_deg = 0.0 }", "rate_scale_deg")]:
        path = tmp_path / "bad.toml"
        path.write_text(text.replace('gains = "tuned"', bad), encoding="utf-8")
        out = subprocess.run([sys.executable, "-m", "slungload", "run", str(path), "--out",
                              str(tmp_path / "o")], capture_output=True, text=True,
                             timeout=300)
        assert out.returncode == 2 and needle in out.stderr, out.stderr
        assert len(out.stderr.strip().splitlines()) == 1
        assert not (tmp_path / "o").exists()


def test_a_steady_push_is_trimmed_while_the_yaw_turns() -> None:
    # a constant 0.5 N on the load along x, the reference's yaw turning three times in
    # 60 s: the integrals, kept in the world frame, trim the push; without them the
    # hover sits off by about the push over the position gain
    from slungload.environment.template import ConstantLoadForce
    from slungload.trajectories import Waypoints

    pts = np.tile([0.0, 0.0, 2.0], (4, 1))
    path = Waypoints(pts, [0.0, 20.0, 40.0, 60.0], yaw=[0.0, 2 * math.pi, 4 * math.pi,
                                                         6 * math.pi], hold=5.0)
    push = ConstantLoadForce([0.5, 0.0, 0.0], start=0.0, length=100.0)

    def late_error(gains: LQRGains) -> float:
        res = sl.simulate(P, LQRController(P, gains), path, duration=65.0,
                          disturbances=push)
        k = (res.t > 25.0) & (res.t < 55.0)
        return float(np.sqrt(np.mean(np.sum(res.position_error[k, :2] ** 2, axis=1))))

    trimmed, untrimmed = late_error(LQRGains()), late_error(LQRGains(integral=False))
    assert trimmed < 0.01 < 0.3 < untrimmed
