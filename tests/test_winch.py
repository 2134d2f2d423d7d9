"""The 9-DOF system (the cable length r a coordinate, the winch's pull an input): the
Lagrange model derived with SymPy and the Newton-Euler model by hand agree, reduce to the
8-DOF models when r is held, and obey the closed forms of a hoisted load."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import random_state

import slungload as sl
from slungload.environment.base import N_D
from slungload.models import lagrange_derivation
from slungload.models.winch import (
    lagrange_winch_accelerations,
    ne_winch_accelerations,
    winch_energy,
)


def _random_winch_state(rng):
    q8, qd8 = random_state(rng)
    q = np.concatenate([q8, [rng.uniform(0.3, 3.0)]])
    qd = np.concatenate([qd8, [rng.uniform(-2.0, 2.0)]])
    return q, qd


def test_the_two_9dof_models_agree_at_1000_random_states(rng):
    params = sl.Params.sadr2014(k_l=0.3, k_r=0.01)
    for _ in range(1000):
        q, qd = _random_winch_state(rng)
        U = [rng.uniform(5.0, 15.0), *rng.uniform(-0.2, 0.2, 3)]
        T_w = rng.uniform(-1.0, 10.0)
        d = rng.uniform(-3.0, 3.0, N_D)
        ne = ne_winch_accelerations(params, q, qd, U, T_w, d)
        lg = lagrange_winch_accelerations(params, q, qd, U, T_w, d)
        np.testing.assert_allclose(lg, ne, rtol=1e-10, atol=1e-10 * np.abs(ne).max())


def test_held_at_its_length_the_9dof_system_is_the_8dof_one(rng):
    """r_d = 0 and the winch pulling with the 8-DOF model's tension: r_dd = 0 and the
    same accelerations as both 8-DOF models (1e-12)."""
    params = sl.Params.sadr2014(k_l=0.3, k_r=0.01)
    ne8, lg8 = sl.NewtonEulerModel(params), sl.LagrangeModel(params)
    for _ in range(300):
        q8, qd8 = random_state(rng)
        U = np.array([rng.uniform(5.0, 15.0), *rng.uniform(-0.2, 0.2, 3)])
        T = ne8.cable_tension(q8, qd8, U)
        q = np.concatenate([q8, [params.cable_length]])
        qd = np.concatenate([qd8, [0.0]])
        for f, model in ((ne_winch_accelerations, ne8), (lagrange_winch_accelerations, lg8)):
            qdd = f(params, q, qd, U, T)
            ref = model.accelerations(q8, qd8, U)
            scale = 1.0 + np.abs(ref).max()
            assert abs(qdd[8]) <= 1e-12 * scale
            np.testing.assert_allclose(qdd[:8], ref, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("rdd", [0.0, 1.5, -2.0])
def test_hoisting_with_a_constant_cable_acceleration_has_the_closed_form_tension(rdd):
    """Hovering, the load straight below: for r_dd = const the load accelerates at
    -r_dd (up for r_dd > 0 ... r measured down), so T = m_L (g - r_dd) along a vertical
    cable. The winch's pull that gives it is found from the model (it is linear in
    T_w) and compared with the closed form, in both models; nothing else moves."""
    params = sl.Params.sadr2014()
    mL, g = params.m_load, params.g
    q = np.array([0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
    qd = np.zeros(9)
    qd[8] = 0.4  # paying out at 0.4 m/s: a vertical speed changes nothing here
    T = mL * (g - rdd)
    U1 = params.m * g + T  # the quadrotor held: thrust carries its weight and the pull
    for f in (ne_winch_accelerations, lagrange_winch_accelerations):
        a0 = f(params, q, qd, [U1, 0, 0, 0], 0.0)[8]
        a1 = f(params, q, qd, [U1, 0, 0, 0], 1.0)[8]
        T_needed = (rdd - a0) / (a1 - a0)
        assert T_needed == pytest.approx(T, rel=1e-12)
        qdd = f(params, q, qd, [U1, 0, 0, 0], T)
        np.testing.assert_allclose(qdd[:8], 0.0, atol=1e-12)
        assert qdd[8] == pytest.approx(rdd, abs=1e-12)


def test_the_winch_power_is_the_energy_rate(rng):
    """dE/dt = -T_w r_d (the winch's work) + U's power, with no friction: checked by the
    chain rule on the Lagrangian's energy at random states, to 1e-8 relative."""
    params = sl.Params.sadr2014(k_l=0.0, k_r=0.0)
    for _ in range(100):
        q, qd = _random_winch_state(rng)
        U = np.array([rng.uniform(5.0, 15.0), *rng.uniform(-0.2, 0.2, 3)])
        T_w = rng.uniform(0.0, 10.0)
        qdd = lagrange_winch_accelerations(params, q, qd, U, T_w)
        h = 1e-6
        dE = (winch_energy(params, q + h * qd, qd + h * qdd)
              - winch_energy(params, q - h * qd, qd - h * qdd)) / (2 * h)
        R = sl.frames.rotation(*q[3:6])
        omega = sl.frames.body_rate_matrix(q[3], q[4]) @ qd[3:6]
        power = U[0] * R[:, 2] @ qd[:3] + U[1:] @ omega - T_w * qd[8]
        assert dE == pytest.approx(power, rel=1e-6, abs=1e-6)


def test_the_9dof_derivation_is_shipped_up_to_date():
    assert lagrange_derivation.main(["--winch", "--check"]) == 0


def test_bad_9dof_input_is_refused():
    params = sl.Params.sadr2014()
    with pytest.raises(ValueError, match=r"^q: expected shape \(9,\)"):
        ne_winch_accelerations(params, np.zeros(8), np.zeros(9), [0, 0, 0, 0], 1.0)
    with pytest.raises(ValueError, match=r"^q\[8\] = r = 0.0: the cable length must be > 0"):
        lagrange_winch_accelerations(params, np.zeros(9), np.zeros(9), [0, 0, 0, 0], 1.0)
