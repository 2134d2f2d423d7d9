"""Tests of the Lagrange model (slungload.models.lagrange and its generated code).

Expected values come from the physics (closed forms worked out by hand from
T = 1/2 m |p_dot|^2 + 1/2 m_L |p_L_dot|^2 + 1/2 omega^T J omega, p_L = p - r n), from
conservation laws, or from a fresh symbolic derivation, never from printed output.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
import sympy as sp

from slungload.frames import (
    body_rate_matrix,
    cable_direction,
    cable_direction_dot,
    cable_jacobian,
    rotation,
)
from slungload.models import _lagrange_generated as gen
from slungload.models import lagrange_derivation
from slungload.models.lagrange import (
    LagrangeModel,
    lagrange_accelerations,
    lagrange_derivative,
)
from slungload.params import Params
from slungload.validation import as_vector

P0 = Params.sadr2014()


def random_params(rng: np.random.Generator) -> Params:
    """A valid parameter set with every entry of p different from the paper's."""
    jx, jy = rng.uniform(5e-3, 1e-2, 2)
    jz = rng.uniform(0.6, 0.95) * (jx + jy)        # a physical (triangle-inequality) body
    return Params.sadr2014(
        m=rng.uniform(0.4, 1.0),
        m_load=rng.uniform(0.1, 0.6),
        cable_length=rng.uniform(0.3, 2.0),
        inertia=(jx, jy, jz),
        g=rng.uniform(9.7, 9.9),
        k_l=rng.uniform(0.0, 0.3),
        k_r=rng.uniform(0.0, 0.05),
    )


def random_state(rng: np.random.Generator, angle: float = 1.2,
                 rate: float = 2.0) -> tuple[np.ndarray, np.ndarray]:
    """q with |theta|, |alpha| <= angle (< 90 deg), qd with rates up to ``rate``."""
    q = np.concatenate([rng.uniform(-3.0, 3.0, 3), rng.uniform(-angle, angle, 5)])
    q[5] = rng.uniform(-np.pi, np.pi)
    qd = rng.uniform(-rate, rate, 8)
    return q, qd


def energy_by_hand(q: np.ndarray, qd: np.ndarray, P: Params) -> tuple[float, float]:
    """T and V straight from the definitions, with the frames module (not the derivation)."""
    r = P.cable_length
    p_d = qd[:3]
    pL_d = p_d - r * cable_direction_dot(q[6], q[7], qd[6], qd[7])
    omega = body_rate_matrix(q[3], q[4]) @ qd[3:6]
    J = np.diag(P.inertia)
    T = 0.5 * P.m * p_d @ p_d + 0.5 * P.m_load * pL_d @ pL_d + 0.5 * omega @ J @ omega
    zL = q[2] - r * cable_direction(q[6], q[7])[2]
    V = P.m * P.g * q[2] + P.m_load * P.g * zL
    return T, V


def mass_matrix_by_hand(q: np.ndarray, P: Params) -> np.ndarray:
    """M from T: (m + m_L) I3, -m_L r Jn coupling, m_L r^2 Jn^T Jn, W^T J W."""
    r, mL = P.cable_length, P.m_load
    Jn = cable_jacobian(q[6], q[7])
    W = body_rate_matrix(q[3], q[4])
    M = np.zeros((8, 8))
    M[:3, :3] = (P.m + mL) * np.eye(3)
    M[:3, 6:] = -mL * r * Jn
    M[6:, :3] = M[:3, 6:].T
    M[6:, 6:] = mL * r**2 * Jn.T @ Jn
    M[3:6, 3:6] = W.T @ np.diag(P.inertia) @ W
    return M


def rk4(f, y: np.ndarray, dt: float, n: int) -> np.ndarray:
    """Fixed-step classical Runge-Kutta; returns every state, shape (n + 1, len(y))."""
    out = np.empty((n + 1, y.size))
    out[0] = y
    for k in range(n):
        k1 = f(y)
        k2 = f(y + 0.5 * dt * k1)
        k3 = f(y + 0.5 * dt * k2)
        k4 = f(y + dt * k3)
        y = y + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        out[k + 1] = y
    return out


# ------------------------------------------------------------------ generated code is current
@pytest.fixture(scope="module")
def derivation():
    return lagrange_derivation.derive()


def test_generated_file_matches_fresh_derivation(derivation):
    d = derivation
    par = [d.params[k] for k in ("m", "m_load", "r", "Jx", "Jy", "Jz", "g", "k_l", "k_r")]
    args = [*d.q, *d.qd, *par]
    f = {name: sp.lambdify(args, expr, modules="numpy")
         for name, expr in (("M", d.M), ("V", d.V), ("G", d.G), ("B", d.B), ("D", d.D),
                            ("T", d.T), ("Vpot", d.Vpot))}
    rng = np.random.default_rng(20140101)
    for _ in range(20):
        P = random_params(rng)
        p = P.to_array()
        q, qd = random_state(rng)
        vals = [*q, *qd, P.m, P.m_load, P.cable_length, *P.inertia, P.g, P.k_l, P.k_r]
        pairs = [
            (gen.mass_matrix(q, p), f["M"](*vals)),
            (gen.velocity_terms(q, qd, p), f["V"](*vals)),
            (gen.gravity_terms(q, p), f["G"](*vals)),
            (gen.input_matrix(q, p), f["B"](*vals)),
            (gen.friction_terms(q, qd, p), f["D"](*vals)),
            (gen.kinetic_energy(q, qd, p), f["T"](*vals)),
            (gen.potential_energy(q, p), f["Vpot"](*vals)),
        ]
        for got, ref in pairs:
            ref = np.asarray(ref, dtype=float).reshape(np.shape(got))
            scale = np.max(np.abs(ref))
            np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-14 * scale)


def test_command_line_regenerates(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        lagrange_derivation.main(["--help"])
    assert exc.value.code == 0
    assert "--out" in capsys.readouterr().out
    out = tmp_path / "gen.py"
    assert lagrange_derivation.main(["--out", str(out)]) == 0
    text = out.read_text()
    shipped = lagrange_derivation.DEFAULT_OUT.read_text()
    assert "DO NOT EDIT" in text and lagrange_derivation.COMMAND in text
    compile(text, str(out), "exec")
    version = re.search(r"\(SymPy ([^)]+)\)", shipped).group(1)
    if version == sp.__version__:  # same SymPy: the regenerated text is identical
        assert text == shipped
        assert lagrange_derivation.main(["--check"]) == 0


# ------------------------------------------------------------------ structure and closed forms
def test_mass_matrix_symmetric_positive_definite():
    rng = np.random.default_rng(1)
    for _ in range(50):
        P = random_params(rng)
        q, _ = random_state(rng)
        M = gen.mass_matrix(q, P.to_array())
        np.testing.assert_array_equal(M, M.T)
        assert np.linalg.eigvalsh(M).min() > 0.0
        np.linalg.cholesky(M)


def test_mass_matrix_at_rest_hanging():
    P = P0
    m, mL, r = P.m, P.m_load, P.cable_length
    Jx, Jy, Jz = P.inertia
    M = LagrangeModel(P).mass_matrix(np.zeros(8))
    # p_L_dot = [xd - r betad, yd + r alphad, zd] at q = 0.
    expected = np.zeros((8, 8))
    expected[:3, :3] = (m + mL) * np.eye(3)
    expected[3:6, 3:6] = np.diag([Jx, Jy, Jz])
    expected[6, 6] = expected[7, 7] = mL * r**2
    expected[1, 6] = expected[6, 1] = mL * r       # y with alpha
    expected[0, 7] = expected[7, 0] = -mL * r      # x with beta
    np.testing.assert_allclose(M, expected, rtol=1e-15, atol=0.0)


def test_mass_matrix_closed_form_everywhere():
    rng = np.random.default_rng(2)
    for _ in range(20):
        P = random_params(rng)
        q, _ = random_state(rng)
        M = gen.mass_matrix(q, P.to_array())
        np.testing.assert_allclose(M, mass_matrix_by_hand(q, P), rtol=1e-13, atol=1e-15)
        # M[7, 7] = m_L r^2 cos^2(alpha); no coupling of attitude with x, y, z or the cable.
        assert M[7, 7] == pytest.approx(P.m_load * P.cable_length**2 * np.cos(q[6]) ** 2,
                                        rel=1e-13)
        assert not M[3:6, [0, 1, 2, 6, 7]].any()


def test_gravity_terms():
    P = P0
    model = LagrangeModel(P)
    np.testing.assert_allclose(model.gravity_terms(np.zeros(8)),
                               [0, 0, P.total_mass * P.g, 0, 0, 0, 0, 0], rtol=1e-15, atol=0)
    rng = np.random.default_rng(3)
    for _ in range(10):
        q, _ = random_state(rng)
        a, b = q[6], q[7]
        mgr = P.m_load * P.g * P.cable_length
        expected = [0, 0, P.total_mass * P.g, 0, 0, 0,
                    mgr * np.sin(a) * np.cos(b), mgr * np.cos(a) * np.sin(b)]
        np.testing.assert_allclose(model.gravity_terms(q), expected, rtol=1e-14, atol=1e-15)


def test_input_and_friction_by_virtual_work():
    rng = np.random.default_rng(4)
    for _ in range(10):
        P = random_params(rng)
        model = LagrangeModel(P)
        q, qd = random_state(rng)
        R = rotation(q[3], q[4], q[5])
        W = body_rate_matrix(q[3], q[4])
        B = np.zeros((8, 4))
        B[:3, 0] = R[:, 2]
        B[3:6, 1:] = W.T
        np.testing.assert_allclose(model.input_matrix(q), B, rtol=1e-14, atol=1e-15)
        D = np.zeros(8)
        D[:3] = -P.k_l * qd[:3]
        D[3:6] = W.T @ (-P.k_r * W @ qd[3:6])
        np.testing.assert_allclose(model.friction_terms(q, qd), D, rtol=1e-12, atol=1e-15)
        U = rng.uniform(-1, 1, 4)
        np.testing.assert_allclose(model.generalized_force(q, qd, U), B @ U + D,
                                   rtol=1e-12, atol=1e-14)


def test_velocity_terms_from_kinetic_energy():
    """V = (dM/dt) qd - dT/dq, with both derivatives by central differences."""
    rng = np.random.default_rng(5)
    h = 1e-6
    for _ in range(10):
        P = random_params(rng)
        p = P.to_array()
        q, qd = random_state(rng)
        Mdot = (gen.mass_matrix(q + h * qd, p) - gen.mass_matrix(q - h * qd, p)) / (2 * h)
        dTdq = np.empty(8)
        for i in range(8):
            e = np.zeros(8)
            e[i] = h
            dTdq[i] = (energy_by_hand(q + e, qd, P)[0] - energy_by_hand(q - e, qd, P)[0]) / (2 * h)
        expected = Mdot @ qd - dTdq
        V = LagrangeModel(P).velocity_terms(q, qd)
        np.testing.assert_allclose(V, expected, rtol=0, atol=1e-7 * np.abs(expected).max())


def test_energy_matches_definition():
    rng = np.random.default_rng(6)
    for _ in range(10):
        P = random_params(rng)
        q, qd = random_state(rng)
        T, V = LagrangeModel(P).energy(q, qd)
        T_ref, V_ref = energy_by_hand(q, qd, P)
        assert T == pytest.approx(T_ref, rel=1e-13)
        assert V == pytest.approx(V_ref, rel=1e-13, abs=1e-13)
        assert T == pytest.approx(0.5 * qd @ gen.mass_matrix(q, P.to_array()) @ qd, rel=1e-13)


# ------------------------------------------------------------------ dynamics
def test_hover_is_an_equilibrium():
    model = LagrangeModel(P0)
    q = np.array([0, 0, 2.0, 0, 0, 0, 0, 0])
    qdd = model.accelerations(q, np.zeros(8), [P0.total_mass * P0.g, 0, 0, 0])
    np.testing.assert_allclose(qdd, 0.0, rtol=0, atol=1e-12)
    assert model.cable_tension(q, np.zeros(8), [P0.hover_thrust, 0, 0, 0]) == pytest.approx(
        P0.m_load * P0.g, rel=1e-14)


def test_energy_conserved_without_inputs_and_friction():
    P = Params.sadr2014(k_l=0.0, k_r=0.0)
    p = P.to_array()
    rng = np.random.default_rng(7)
    q0 = np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-0.3, 0.3, 5)])
    # Small roll and pitch rates keep the torque-free tumbling away from theta = 90 deg;
    # the cable turns mainly about y (beta) so that alpha stays small too.
    qd0 = np.concatenate([rng.uniform(-1, 1, 3), rng.uniform(-0.05, 0.05, 2),
                          rng.uniform(-1, 1, 1), rng.uniform(-0.1, 0.1, 1),
                          rng.uniform(1.0, 1.5, 1)])
    U = np.zeros(4)

    def f(y):
        return np.concatenate([y[8:], lagrange_accelerations(y[:8], y[8:], U, p)])

    traj = rk4(f, np.concatenate([q0, qd0]), 1e-3, 10_000)
    assert np.abs(traj[:, 4]).max() < 1.2 and np.abs(traj[:, 6]).max() < 1.2  # regular chart
    model = LagrangeModel(P)
    E = np.array([sum(model.energy(y[:8], y[8:])) for y in traj])
    T0 = model.energy(q0, qd0)[0]
    # Relative to the initial kinetic energy (the total depends on the potential's zero).
    assert np.abs(E - E[0]).max() <= 1e-9 * T0
    # The swing really moved: the cable turned by several radians in free fall.
    assert np.ptp(traj[:, 7]) > 3.0


def test_power_balance():
    """dE/dt = qd . (B U + D), with dE/dt by a central difference of the hand-written E."""
    rng = np.random.default_rng(8)
    h = 1e-5
    for _ in range(10):
        P = random_params(rng).replace(k_l=0.2, k_r=0.03)
        model = LagrangeModel(P)
        q, qd = random_state(rng)
        U = np.array([rng.uniform(0, 20), *rng.uniform(-0.5, 0.5, 3)])
        qdd = model.accelerations(q, qd, U)
        Ep = sum(energy_by_hand(q + h * qd, qd + h * qdd, P))
        Em = sum(energy_by_hand(q - h * qd, qd - h * qdd, P))
        dEdt = (Ep - Em) / (2 * h)
        power = qd @ model.generalized_force(q, qd, U)
        scale = np.abs(qd * model.generalized_force(q, qd, U)).sum()
        assert dEdt == pytest.approx(power, abs=1e-7 * scale)


def test_load_force_is_along_the_cable():
    """m_L (p_L_dd + g e3) = T n: only the cable (tension T) and gravity act on the load."""
    rng = np.random.default_rng(9)
    h = 1e-6
    for _ in range(10):
        P = random_params(rng)
        model = LagrangeModel(P)
        q, qd = random_state(rng)
        U = np.array([rng.uniform(0, 20), *rng.uniform(-0.5, 0.5, 3)])
        qdd = model.accelerations(q, qd, U)
        r = P.cable_length
        Jn = cable_jacobian(q[6], q[7])
        Jn_dot = (cable_jacobian(q[6] + h * qd[6], q[7] + h * qd[7])
                  - cable_jacobian(q[6] - h * qd[6], q[7] - h * qd[7])) / (2 * h)
        pL_dd = qdd[:3] - r * (Jn @ qdd[6:] + Jn_dot @ qd[6:])
        force = P.m_load * (pL_dd + np.array([0, 0, P.g]))
        T = model.cable_tension(q, qd, U)
        n = cable_direction(q[6], q[7])
        np.testing.assert_allclose(force, T * n, rtol=0, atol=1e-7 * (1 + abs(T)))


def test_derivative_for_simulator():
    rng = np.random.default_rng(10)
    q, qd = random_state(rng)
    U = np.array([9.0, 0.1, -0.2, 0.05])
    dy = np.empty(16)
    T = lagrange_derivative(0.0, np.concatenate([q, qd]), tuple(U), (0.0,) * 9, P0.to_array(),
                            dy)
    model = LagrangeModel(P0)
    np.testing.assert_array_equal(dy[:8], qd)
    np.testing.assert_allclose(dy[8:], model.accelerations(q, qd, U), rtol=1e-15)
    assert T == pytest.approx(model.cable_tension(q, qd, U), rel=1e-15)


def test_inverse_dynamics_round_trip():
    rng = np.random.default_rng(11)
    for _ in range(20):
        P = random_params(rng)
        model = LagrangeModel(P)
        q, qd = random_state(rng)
        U = np.array([rng.uniform(0, 20), *rng.uniform(-0.5, 0.5, 3)])
        qdd = model.accelerations(q, qd, U)
        U_back, residual = model.inverse_dynamics(q, qd, qdd)
        np.testing.assert_allclose(U_back, U, rtol=1e-9, atol=1e-10)
        assert residual < 1e-9


def test_inverse_dynamics_infeasible_motion():
    """Pure x acceleration of 1 m/s^2, level and at rest, no swing: impossible.

    rhs = M qdd + G = [m + m_L, 0, (m + m_L) g, 0, 0, 0, 0, -m_L r]; at level attitude the
    inputs reach only the z, phi, theta, psi rows, so the best U is [(m + m_L) g, 0, 0, 0]
    and the residual is sqrt((m + m_L)^2 + (m_L r)^2).
    """
    P = P0
    model = LagrangeModel(P)
    q = np.array([0, 0, 2.0, 0, 0, 0, 0, 0])
    qdd = np.zeros(8)
    qdd[0] = 1.0
    U, residual = model.inverse_dynamics(q, np.zeros(8), qdd)
    np.testing.assert_allclose(U, [P.total_mass * P.g, 0, 0, 0], rtol=1e-14, atol=1e-14)
    expected = np.hypot(P.total_mass, P.m_load * P.cable_length)
    assert residual == pytest.approx(expected, rel=1e-13)
    assert residual > 0.5


# ------------------------------------------------------------------ input validation
def test_lists_are_accepted():
    model = LagrangeModel(P0)
    a = model.accelerations([0, 0, 2, 0, 0, 0, 0, 0], [0] * 8, (P0.hover_thrust, 0, 0, 0))
    assert a.shape == (8,)
    assert model.mass_matrix([0] * 8).shape == (8, 8)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda m: m.accelerations(np.zeros(7), np.zeros(8), np.zeros(4)),
         r"^q: expected shape \(8,\), got \(7,\)$"),
        (lambda m: m.accelerations(np.zeros(8), np.zeros((8, 1)), np.zeros(4)),
         r"^qd: expected shape \(8,\), got \(8, 1\)$"),
        (lambda m: m.accelerations(np.zeros(8), np.zeros(8), [1.0, 2.0, 3.0]),
         r"^U: expected shape \(4,\), got \(3,\)$"),
        (lambda m: m.accelerations(np.zeros(8), [0, 0, 0, np.nan, 0, 0, 0, 0], np.zeros(4)),
         r"^qd: contains NaN or inf at index 3"),
        (lambda m: m.inverse_dynamics(np.zeros(8), np.zeros(8), [0] * 7 + [np.inf]),
         r"^qdd: contains NaN or inf at index 7"),
        (lambda m: m.energy("abcdefgh", np.zeros(8)), r"^q: expected real numbers"),
        (lambda m: m.mass_matrix(3.0), r"^q: expected shape \(8,\), got \(\)$"),
        (lambda m: m.friction_terms(np.zeros(8), [[0] * 8]), r"^qd: expected shape"),
        (lambda m: m.generalized_force(np.zeros(8), np.zeros(8), np.zeros(5)), r"^U: "),
        (lambda m: m.cable_tension(np.zeros(8), np.zeros(8), [1j, 0, 0, 0]), r"^U: "),
        (lambda m: m.velocity_terms([0, [1, 2]], np.zeros(8)), r"^q: "),
        (lambda m: m.gravity_terms(None), r"^q: "),
        (lambda m: m.input_matrix(np.zeros(9)), r"^q: expected shape \(8,\), got \(9,\)$"),
    ],
)
def test_bad_input_raises_value_error(call, match):
    with pytest.raises(ValueError, match=match) as exc:
        call(LagrangeModel(P0))
    assert "\n" not in str(exc.value)


def test_as_vector():
    v = as_vector("w", [1, 2, 3.5], 3)
    assert v.dtype == np.float64 and v.flags.c_contiguous
    np.testing.assert_array_equal(v, [1.0, 2.0, 3.5])
    for bad in ([1, 2, True], [1, "2", 3], np.array([True, False, True])):  # not numbers
        with pytest.raises(ValueError, match=r"^w: expected"):
            as_vector("w", bad, 3)
    strided = np.arange(6.0)[::2]
    assert as_vector("w", strided, 3).flags.c_contiguous
    with pytest.raises(ValueError, match=r"^w: contains NaN or inf at index 1"):
        as_vector("w", [0.0, -np.inf, 0.0], 3)


def test_model_rejects_non_params():
    with pytest.raises(ValueError, match="params"):
        LagrangeModel({"m": 1.0})
