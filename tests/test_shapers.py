"""Tests of the shapers (slungload.shaping: base, zv_family, ei_family, registry, template,
the shapers shim) and the ``slungload shaper`` command.

Expected values come from theory: the paper's eqs. 37 to 39, closed forms of the residual
vibration, the literature's insensitivity table (shared/REFERENCES.md) and independent
simulations of a damped oscillator.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from slungload.cli import main
from slungload.shaping import (
    KINDS,
    REGISTRY,
    Shaper,
    ShaperError,
    canonical_kind,
    design,
    design_from_spec,
    ei_family,
    insensitivity,
    parse_spec,
    registry,
    residual_vibration,
    sensitivity_curve,
    template,
)
from slungload.shaping import shapers as shapers_module

G = 9.80665
REPO = Path(__file__).resolve().parents[1]
CLOSED_FORMS = ("zv", "mzv", "zvd", "zvdd", "zvddd")
EI_KINDS = ("ei", "ei2", "ei3")


def eq30(shaper: Shaper, w: float, zeta: float) -> float:
    """Paper eqs. 30 and 31 written literally (C and S sums), normalised by sum A."""
    wd = w * math.sqrt(1 - zeta**2)
    c = sum(a * math.exp(zeta * w * t) * math.cos(wd * t)
            for t, a in zip(shaper.times, shaper.amplitudes, strict=True))
    s = sum(a * math.exp(zeta * w * t) * math.sin(wd * t)
            for t, a in zip(shaper.times, shaper.amplitudes, strict=True))
    return math.exp(-zeta * w * shaper.times[-1]) * math.hypot(c, s) / shaper.amplitudes.sum()


# --------------------------------------------------------------------------------------------
# The paper's ZVD shaper and the closed forms
# --------------------------------------------------------------------------------------------


def test_zvd_cable_length_1_matches_eq_39():
    sh = design("zvd", cable_length=1.0)
    # eq. 39: t2 = 1.00322, t3 = 2.00644 s (the paper rounds); exact: Td/2 = pi sqrt(r / g)
    np.testing.assert_allclose(sh.times, [0.0, 1.00322, 2.00644], atol=1e-3)
    np.testing.assert_allclose(sh.times, [0.0, math.pi / math.sqrt(G), 2 * math.pi / math.sqrt(G)],
                               rtol=1e-14)
    np.testing.assert_allclose(sh.amplitudes, [0.25, 0.5, 0.25], rtol=1e-14)
    assert sh.frequency == pytest.approx(math.sqrt(G))  # eq. 33
    assert sh.kind == "zvd" and sh.damping == 0.0 and sh.n_impulses == 3


@pytest.mark.parametrize("zeta", [0.0, 0.3, 0.7])
def test_zvd_eq_37_38(zeta):
    w = 2.5
    sh = design("zvd", frequency=w, damping=zeta)
    k = math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
    td = 2 * math.pi / (w * math.sqrt(1 - zeta**2))
    np.testing.assert_allclose(sh.times, [0, td / 2, td], rtol=1e-14)
    np.testing.assert_allclose(sh.amplitudes, np.array([1, 2 * k, k * k]) / (1 + 2 * k + k * k),
                               rtol=1e-14)


@pytest.mark.parametrize("kind", CLOSED_FORMS)
@pytest.mark.parametrize("zeta", [0.0, 0.02, 0.1, 0.3, 0.6, 0.9])
def test_closed_forms_zero_vibration_at_design(kind, zeta):
    w = 3.7
    sh = design(kind, frequency=w, damping=zeta)
    assert residual_vibration(sh, w, zeta) < 1e-12
    assert eq30(sh, w, zeta) < 1e-12


@pytest.mark.parametrize(("kind", "order"), [("zv", 1), ("zvd", 2), ("zvdd", 3), ("zvddd", 4)])
@pytest.mark.parametrize("zeta", [0.0, 0.1])
def test_zv_family_vanishing_derivatives(kind, order, zeta):
    """ZV^n has an n-fold zero at the design frequency: V(1 + h) ~ h^n (eqs. 34, 35)."""
    sh = design(kind, frequency=1.0, damping=zeta)
    h = 1e-3
    ratio = residual_vibration(sh, 1 + 2 * h, zeta) / residual_vibration(sh, 1 + h, zeta)
    assert ratio == pytest.approx(2.0**order, rel=0.02)


def test_mzv_undamped_times_and_amplitudes():
    sh = design("mzv", frequency=2 * math.pi)  # period 1 s
    np.testing.assert_allclose(sh.times, [0, 0.375, 0.75], rtol=1e-14)
    a1 = 1 / (2 + math.sqrt(2))
    np.testing.assert_allclose(sh.amplitudes, [a1, math.sqrt(2) * a1, a1], rtol=1e-14)


# --------------------------------------------------------------------------------------------
# Independent check of eq. 30 for the damped closed forms: simulate the oscillator
# --------------------------------------------------------------------------------------------


def impulse_train_response(sh: Shaper, w: float, zeta: float, t: np.ndarray) -> np.ndarray:
    """Convolution of the impulse train with x'' + 2 zeta w x' + w^2 x = delta(t)."""
    wd = w * math.sqrt(1 - zeta**2)
    y = np.zeros_like(t)
    for ti, ai in zip(sh.times, sh.amplitudes, strict=True):
        s = t - ti
        y += np.where(s >= 0, ai * np.exp(-zeta * w * s) * np.sin(wd * s) / wd, 0.0)
    return y


def ode_residual_amplitude(sh: Shaper, w: float, zeta: float) -> tuple[float, float]:
    """Integrate the oscillator between impulses (each a velocity kick of A_i) with solve_ivp.

    Returns the amplitude of the free oscillation left after the last impulse, and that of
    the oscillation a single unit impulse starts (for scale). Eq. 30 measures the first
    against the second: the residual vibration relative to an unshaped impulse given at t_N.
    """

    def f(_t, y):
        return [y[1], -2 * zeta * w * y[1] - w * w * y[0]]

    y = np.zeros(2)
    t_prev = 0.0
    for ti, ai in zip(sh.times, sh.amplitudes, strict=True):
        if ti > t_prev:
            sol = solve_ivp(f, (t_prev, ti), y, rtol=1e-12, atol=1e-14, method="DOP853")
            y = sol.y[:, -1]
        y = y + [0.0, ai]
        t_prev = ti
    wd = w * math.sqrt(1 - zeta**2)

    def amp(v):  # envelope of the free damped oscillation through state v
        return math.hypot(v[0], (v[1] + zeta * w * v[0]) / wd)

    return amp(y), amp([0.0, 1.0])


@pytest.mark.parametrize("kind", ["zv", "zvd"])
@pytest.mark.parametrize("zeta", [0.05, 0.2, 0.5])
def test_damped_zv_zvd_leave_no_vibration_in_simulation(kind, zeta):
    w = 2.0
    sh = design(kind, frequency=w, damping=zeta)
    t = sh.duration + np.linspace(0.0, 4 * sh.period, 2001)
    y = impulse_train_response(sh, w, zeta, t)
    single = impulse_train_response(Shaper([0.0], [1.0]), w, zeta, t)
    assert np.max(np.abs(y)) < 1e-12 * np.max(np.abs(single)) + 1e-15
    shaped, unshaped = ode_residual_amplitude(sh, w, zeta)
    assert shaped < 1e-8 * unshaped
    # and eq. 30 agrees with the simulation for a mistuned mode
    w2 = 1.2 * w
    shaped2, unshaped2 = ode_residual_amplitude(sh, w2, zeta)
    assert shaped2 / unshaped2 == pytest.approx(residual_vibration(sh, w2, zeta), rel=1e-6)


# --------------------------------------------------------------------------------------------
# EI family
# --------------------------------------------------------------------------------------------


def _undamped_ei_zeros(kind: str, sh: Shaper) -> list[float]:
    """Frequency ratios of the exact zeros of undamped EI-family shapers (closed forms)."""
    a = sh.amplitudes
    if kind == "ei":  # V(r) = |A2 + 2 A1 cos(pi r)|
        r = math.acos(-a[1] / (2 * a[0])) / math.pi
        return [r, 2 - r]
    if kind == "ei2":  # V = |2u (4 A1 u^2 - 3 A1 + A2)|, u = cos(pi r / 2)
        u = math.sqrt((3 * a[0] - a[1]) / (4 * a[0]))
        r = 2 * math.acos(u) / math.pi
        return [r, 1.0, 2 - r]
    # ei3: V = |4 A1 c^2 + 2 A2 c + A3 - 2 A1|, c = cos(pi r)
    cs = np.roots([4 * a[0], 2 * a[1], a[2] - 2 * a[0]])
    rs = sorted(math.acos(c) / math.pi for c in cs.real)
    return sorted(rs + [2 - r for r in rs])


@pytest.mark.parametrize("kind", EI_KINDS)
@pytest.mark.parametrize("v_tol", [0.01, 0.05, 0.1, 0.2])
def test_undamped_ei_family_closed_forms(kind, v_tol):
    sh = design(kind, frequency=1.0, v_tol=v_tol)
    for r in _undamped_ei_zeros(kind, sh):
        assert residual_vibration(sh, r) < 1e-12
    r, v = sensitivity_curve(sh, np.linspace(0.3, 1.7, 140001))
    inside = (r > _undamped_ei_zeros(kind, sh)[0]) & (r < _undamped_ei_zeros(kind, sh)[-1])
    assert np.max(v[inside]) == pytest.approx(v_tol, rel=1e-6)  # humps reach v_tol
    if kind in ("ei", "ei3"):
        assert residual_vibration(sh, 1.0) == pytest.approx(v_tol, rel=1e-12)
    else:
        assert residual_vibration(sh, 1.0) < 1e-12


def _local_extrema(sh: Shaper, zeta: float, lo: float, hi: float):
    r = np.linspace(lo, hi, 20001)
    v = residual_vibration(sh, r * sh.frequency, zeta)
    i = np.arange(1, r.size - 1)
    minima = i[(v[i] < v[i - 1]) & (v[i] <= v[i + 1])]
    maxima = i[(v[i] > v[i - 1]) & (v[i] >= v[i + 1])]

    def refine(k, sign):
        res = minimize_scalar(lambda x: sign * residual_vibration(sh, x * sh.frequency, zeta),
                              bounds=(r[k - 1], r[k + 1]), method="bounded",
                              options={"xatol": 1e-12})
        return res.x, sign * res.fun

    return [refine(k, 1) for k in minima], [refine(k, -1) for k in maxima]


@pytest.mark.parametrize("kind", EI_KINDS)
@pytest.mark.parametrize("zeta", [0.0, 0.03, 0.1, 0.2])
@pytest.mark.parametrize("v_tol", [0.02, 0.05])
def test_ei_family_defining_properties(kind, zeta, v_tol):
    w = 3.0
    sh = design(kind, frequency=w, damping=zeta, v_tol=v_tol)
    n_zeros = {"ei": 2, "ei2": 3, "ei3": 4}[kind]
    n_humps = {"ei": 1, "ei2": 2, "ei3": 3}[kind]
    v1 = residual_vibration(sh, w, zeta)
    if kind == "ei2":
        assert v1 < 1e-10  # 2-hump EI: zero vibration at the design frequency
    else:
        assert v1 == pytest.approx(v_tol, rel=1e-9)  # EI, 3-hump EI: exactly v_tol there
    minima, maxima = _local_extrema(sh, zeta, 0.3, 2.0)
    # nearest the design frequency: the shaper's zeros (V = 0) and humps (V = v_tol)
    minima = sorted(minima, key=lambda m: abs(m[0] - 1))[:n_zeros]
    maxima = sorted(maxima, key=lambda m: abs(m[0] - 1))[:n_humps]
    for _, v in minima:
        assert v < 1e-7
    for _, v in maxima:
        assert v == pytest.approx(v_tol, rel=1e-6)
    zs = sorted(m[0] for m in minima)
    hs = sorted(m[0] for m in maxima)
    assert zs[0] < hs[0] and hs[-1] < zs[-1]  # humps lie between the outer zeros


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.15, 0.25])
def test_amplitudes_positive_and_times_increasing(kind, zeta):
    sh = design(kind, frequency=1.3, damping=zeta)
    assert sh.amplitudes.sum() == pytest.approx(1.0, abs=1e-12)
    assert np.all(sh.amplitudes > 0)
    assert sh.times[0] == 0.0
    assert np.all(np.diff(sh.times) > 0)


@pytest.mark.parametrize("kind", EI_KINDS)
def test_ei_damping_limits_hold_between_table_points(kind):
    """Designs succeed just below the v_tol-dependent damping limit, also for v_tol values
    between the points where the limit was measured, and are refused at the limit."""
    spec = REGISTRY[kind]
    for v_tol in (0.007, 0.015, 0.04, 0.06, 0.09, 0.12, 0.18, 0.22, 0.25):
        limit = spec.damping_limit({"v_tol": v_tol})
        sh = design(kind, frequency=1.0, damping=limit - 0.002, v_tol=v_tol)
        assert np.all(sh.amplitudes > 0) and np.all(np.diff(sh.times) > 0)
        with pytest.raises(ShaperError, match="damping"):
            design(kind, frequency=1.0, damping=limit, v_tol=v_tol)


def test_damping_limits_decrease_with_v_tol():
    for kind in EI_KINDS:
        limits = [REGISTRY[kind].damping_limit({"v_tol": v}) for v in np.linspace(0.005, 0.25, 50)]
        assert all(b <= a for a, b in zip(limits, limits[1:], strict=False))
    assert REGISTRY["zvd"].damping_limit() == 1.0


# --------------------------------------------------------------------------------------------
# Insensitivity and durations (shared/REFERENCES.md)
# --------------------------------------------------------------------------------------------

TABLE = {  # kind: (insensitivity at 5 %, duration in periods)
    "zv": (0.064, 0.5), "mzv": (0.104, 0.75), "zvd": (0.287, 1.0), "zvdd": (0.480, 1.5),
    "ei": (0.400, 1.0), "ei2": (0.725, 1.5), "ei3": (0.964, 2.0),
}


@pytest.mark.parametrize("kind", sorted(TABLE))
def test_insensitivity_and_duration_match_references(kind):
    sh = design(kind, frequency=2 * math.pi)
    width, periods = TABLE[kind]
    assert insensitivity(sh, 0.05) == pytest.approx(width, abs=0.003)
    assert sh.duration_periods == pytest.approx(periods, abs=1e-12)
    assert sh.duration == pytest.approx(periods, abs=1e-12)  # period 1 s


@pytest.mark.parametrize("tol", [0.01, 0.05, 0.2])
def test_insensitivity_edges_exact(tol):
    # undamped ZV: V = |cos(pi r / 2)|; ZVD: V = cos^2(pi r / 2). Root finding, not the
    # 0.001 grid, sets the edges (they sit at tol (1 + 1e-9), hence 1e-8).
    zv = design("zv", frequency=5.0)
    zvd = design("zvd", frequency=5.0)
    assert insensitivity(zv, tol) == pytest.approx(4 * math.asin(tol) / math.pi, abs=1e-8)
    assert insensitivity(zvd, tol) == pytest.approx(4 * math.asin(math.sqrt(tol)) / math.pi,
                                                    abs=1e-8)


def test_insensitivity_special_cases():
    ei = design("ei", frequency=1.0, v_tol=0.1)
    assert insensitivity(ei, 0.05) == 0.0  # V(1) = 0.1 > 0.05: no band
    heavy = design("zvd", frequency=1.0, damping=0.6)  # last impulse alone is < 5 %
    assert math.isinf(insensitivity(heavy, 0.05))
    with pytest.raises(ShaperError, match="tol"):
        insensitivity(ei, 0.0)


def test_residual_vibration_vectorised_and_eq30():
    sh = design("ei2", frequency=2.0, damping=0.1)
    w = np.linspace(0.0, 5.0, 51).reshape(3, 17)
    v = residual_vibration(sh, w, 0.1)
    assert v.shape == (3, 17)
    for wi, vi in zip(w.ravel(), v.ravel(), strict=True):
        assert vi == pytest.approx(eq30(sh, wi, 0.1), abs=1e-13)
    assert isinstance(residual_vibration(sh, 2.0, 0.1), float)
    assert residual_vibration(sh, 0.0) == pytest.approx(1.0)  # no frequency: no reduction
    r, vv = sensitivity_curve(sh)
    assert r[0] == 0.0 and r[-1] == 2.0 and vv.shape == r.shape
    np.testing.assert_allclose(vv, residual_vibration(sh, r * 2.0, 0.1))


# --------------------------------------------------------------------------------------------
# The value type, names and specs
# --------------------------------------------------------------------------------------------


def test_shaper_value_semantics():
    sh = design("ei", frequency=2.0, v_tol=0.04)
    assert sh == design("EI", frequency=2.0, v_tol=0.04)
    assert hash(sh) == hash(design("ei", frequency=2.0, v_tol=0.04))
    assert sh != design("ei", frequency=2.0)
    with pytest.raises(AttributeError):
        sh.kind = "zv"  # frozen
    with pytest.raises(ValueError):
        sh.times[0] = 1.0  # read-only
    d = sh.to_dict()
    assert set(d) == {"kind", "frequency", "damping", "options", "times", "amplitudes"}
    assert d["kind"] == "ei" and d["options"] == {"v_tol": 0.04}
    assert isinstance(d["times"], list) and json.dumps(d)
    assert sh.duration == pytest.approx(math.pi) and sh.n_impulses == 3


@pytest.mark.parametrize(("times", "amps", "field"), [
    ([0.1, 1.0], [0.5, 0.5], "times"),
    ([0.0, 0.0], [0.5, 0.5], "times"),
    ([0.0, 1.0], [0.5, 0.6], "amplitudes"),
    ([0.0, 1.0], [1.0], "times/amplitudes"),
])
def test_shaper_validation(times, amps, field):
    with pytest.raises(ShaperError, match=field):
        Shaper(times, amps)


def test_aliases_and_case():
    assert canonical_kind("ZVD") == "zvd"
    for alias in ("ei2", "2hump_ei", "2-hump-ei", "2HUMP_EI"):
        assert canonical_kind(alias) == "ei2"
    for alias in ("ei3", "3hump_ei", "3-hump-ei"):
        assert canonical_kind(alias) == "ei3"
    assert design("3hump_ei", frequency=1.0).kind == "ei3"


@pytest.mark.parametrize(("text", "kind", "options"), [
    ("zvd", "zvd", {}),
    ("ZVD", "zvd", {}),
    ("ei(v_tol=0.02)", "ei", {"v_tol": 0.02}),
    (" ei3 ( v_tol = 0.05 ) ", "ei3", {"v_tol": 0.05}),
    ("2-hump-ei(v_tol=1e-2)", "ei2", {"v_tol": 0.01}),
    ("mzv()", "mzv", {}),
])
def test_parse_spec(text, kind, options):
    assert parse_spec(text) == (kind, options)


@pytest.mark.parametrize("text", ["ei(", "ei(v_tol)", "ei(v_tol=)", "ei(v_tol=abc)",
                                  "ei(v_tol=0.1,v_tol=0.2)", "ei v_tol=0.1", "", "zvd)",
                                  "ei(v_tol=0.1))", "ei(=0.1)"])
def test_parse_spec_malformed(text):
    with pytest.raises(ShaperError) as err:
        parse_spec(text)
    assert "\n" not in str(err.value)


def test_design_from_spec():
    sh = design_from_spec("ei(v_tol=0.02)", cable_length=1.0, damping=0.05)
    assert sh == design("ei", cable_length=1.0, damping=0.05, v_tol=0.02)
    with pytest.raises(ShaperError, match="unknown"):
        design_from_spec("zvd(v_tol=0.02)", frequency=1.0)


# --------------------------------------------------------------------------------------------
# Bad input
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("kwargs", "words"), [
    ({"kind": "foo", "frequency": 1.0}, ["foo", "zv", "zvd", "ei3"]),  # lists known kinds
    ({"kind": "zvd", "frequency": -1.0}, ["frequency", "-1.0", "> 0"]),
    ({"kind": "zvd", "frequency": 0.0}, ["frequency", "> 0"]),
    ({"kind": "zvd", "frequency": math.inf}, ["frequency", "finite"]),
    ({"kind": "zvd", "frequency": 1.0, "damping": -0.1}, ["damping", "-0.1", "[0, 1)"]),
    ({"kind": "zvd", "frequency": 1.0, "damping": 1.0}, ["damping", "[0, 1)"]),
    ({"kind": "ei3", "frequency": 1.0, "damping": 0.5}, ["damping", "0.5", "ei3", "v_tol"]),
    ({"kind": "zvd", "cable_length": 0.0}, ["cable_length", "> 0"]),
    ({"kind": "zvd", "cable_length": -2.0}, ["cable_length", "-2.0"]),
    ({"kind": "zvd", "frequency": 1.0, "v_tol": 0.1}, ["v_tol", "zvd", "no options"]),
    ({"kind": "ei", "frequency": 1.0, "vtol": 0.1}, ["vtol", "v_tol"]),
    ({"kind": "ei", "frequency": 1.0, "v_tol": 0.0}, ["v_tol", "(0, 0.25]"]),
    ({"kind": "ei", "frequency": 1.0, "v_tol": 0.3}, ["v_tol", "(0, 0.25]"]),
    ({"kind": "ei", "frequency": 1.0, "v_tol": 0.001, "damping": 0.1}, ["v_tol", "0.005"]),
    ({"kind": "zvd", "frequency": 1.0, "cable_length": 1.0}, ["cable_length", "frequency",
                                                               "both"]),
    ({"kind": "zvd"}, ["cable_length", "frequency", "neither"]),
])
def test_design_errors(kwargs, words):
    with pytest.raises(ShaperError) as err:
        design(**kwargs)
    msg = str(err.value)
    assert "\n" not in msg
    for w in words:
        assert w in msg
    assert isinstance(err.value, ValueError)


# --------------------------------------------------------------------------------------------
# Command line
# --------------------------------------------------------------------------------------------


def test_cli_required_check_subprocess():
    env = dict(os.environ, PYTHONPATH=str(REPO))
    out = subprocess.run(
        [sys.executable, "-m", "slungload.cli", "shaper", "zvd", "--cable-length", "1", "--json"],
        capture_output=True, text=True, env=env, cwd=REPO, check=True,
    )
    data = json.loads(out.stdout)
    assert set(data) == {"times", "amplitudes"}
    np.testing.assert_allclose(data["times"], [0.0, 1.0032, 2.0064], atol=1e-3)
    np.testing.assert_allclose(data["amplitudes"], [0.25, 0.5, 0.25], rtol=1e-12)


def test_cli_json_several(capsys):
    assert main(["shaper", "zv", "ei(v_tol=0.02)", "--frequency", "2", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert [d["kind"] for d in data] == ["zv", "ei"]
    assert data[1]["options"] == {"v_tol": 0.02}
    np.testing.assert_allclose(data[0]["times"], [0.0, math.pi / 2])


def test_cli_table(capsys):
    assert main(["shaper", "zvd", "mzv", "--cable-length", "1", "--damping", "0.05"]) == 0
    out = capsys.readouterr().out
    assert "zvd" in out and "mzv" in out and "insensitivity" in out and "time (s)" in out
    sh = design("zvd", cable_length=1.0, damping=0.05)
    assert f"{sh.times[1]:.6f}" in out and f"{sh.amplitudes[2]:.6f}" in out


@pytest.mark.parametrize(("argv", "words"), [
    (["shaper", "foo", "--frequency", "1"], ["foo", "known kinds"]),
    (["shaper", "zvd", "--frequency", "-1"], ["frequency", "-1"]),
    (["shaper", "zvd", "--frequency", "1", "--damping", "1.5"], ["damping", "1.5"]),
    (["shaper", "ei3", "--frequency", "1", "--damping", "0.5"], ["damping", "0.5"]),
    (["shaper", "zvd", "--cable-length", "0"], ["--cable-length = 0.0"]),
    (["shaper", "ei(v_tol=", "--frequency", "1"], ["malformed"]),
    (["shaper", "zvd"], ["--frequency", "--cable-length"]),
    (["shaper", "zvd", "--frequency", "1", "--cable-length", "1"], ["not allowed"]),
])
def test_cli_bad_input_exit_2_one_line(argv, words, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse errors
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    for w in words:
        assert w in err


def test_cli_plot(tmp_path, capsys):
    target = tmp_path / "sens.png"
    assert main(["shaper", "zv", "zvd", "ei", "--frequency", "3", "--plot", str(target)]) == 0
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir()] == ["sens.png"]  # no temp file left


def test_cli_plot_failure_leaves_nothing(tmp_path, monkeypatch, capsys):
    from matplotlib.figure import Figure

    def broken(self, *args, **kwargs):
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(Figure, "savefig", broken)
    target = tmp_path / "sens.png"
    with pytest.raises(RuntimeError):
        main(["shaper", "zvd", "--frequency", "3", "--plot", str(target)])
    assert list(tmp_path.iterdir()) == []
    # an existing file is left as it was
    target.write_bytes(b"old")
    with pytest.raises(RuntimeError):
        main(["shaper", "zvd", "--frequency", "3", "--plot", str(target), "--force"])

    assert target.read_bytes() == b"old" and len(list(tmp_path.iterdir())) == 1


def test_cli_plot_bad_path(tmp_path, capsys):
    assert main(["shaper", "zvd", "--frequency", "3", "--plot",
                 str(tmp_path / "nope" / "x.png")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_cli_help_mentions_units(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["shaper", "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    for unit in ("rad/s", "(m", "m/s^2"):
        assert unit in out


def test_shaper_table_tool():
    out = subprocess.run([sys.executable, str(REPO / "tools" / "shaper_table.py")],
                         capture_output=True, text=True, check=True).stdout
    lines = out.strip().splitlines()
    assert lines[0].startswith("| shaper") and len(lines) == 2 + len(KINDS)
    assert "| ZVD | 0.2500 @ 0 T, 0.5000 @ 0.5 T, 0.2500 @ 1 T | 3 | 1 T | 0.287 |" in out


def test_ei_cache_is_not_shared_state():
    """Designs are pure: the same call gives equal values, and mutating one cannot leak."""
    a = design("ei3", frequency=1.0, damping=0.12)
    b = design("ei3", frequency=1.0, damping=0.12)
    assert a == b and a.times is not b.times
    assert ei_family._ei_damped.cache_info().hits >= 1


# --------------------------------------------------------------------------------------------
# The module layout: the compatibility shim and the template of a new kind
# --------------------------------------------------------------------------------------------


def test_shapers_shim_reexports_the_public_names():
    from slungload.shaping import base

    homes = {name: getattr(module, name) for module in (base, registry)
             for name in module.__all__}
    for name in shapers_module.__all__:
        assert getattr(shapers_module, name) is homes[name]
    assert shapers_module.G_STANDARD == G


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.3, 0.7])
def test_template_design_meets_the_contract(zeta):
    """The template's design function: first impulse at 0, increasing times, positive
    amplitudes summing to 1, and no residual vibration at the design frequency (eq. 30)."""
    assert template.TEMPLATE_KIND.name not in REGISTRY  # a template, not a registered kind
    times, amps = template.TEMPLATE_KIND.make(zeta)
    assert times[0] == 0.0 and np.all(np.diff(times) > 0.0)
    assert np.all(amps > 0.0) and amps.sum() == pytest.approx(1.0, abs=1e-15)
    w = 3.13  # rad/s; the design function works at 1 rad/s, times in units of 1 / omega_n
    sh = Shaper(times / w, amps, kind="template_zv", frequency=w, damping=zeta)
    assert residual_vibration(sh, w, zeta) < 1e-12
    assert residual_vibration(sh, w, zeta) == pytest.approx(eq30(sh, w, zeta), abs=1e-13)
    # half a damped period long; undamped, V(r omega) = |cos(pi r / 2)| (two equal impulses)
    assert sh.duration == pytest.approx(math.pi / (w * math.sqrt(1 - zeta**2)), rel=1e-14)
    if zeta == 0.0:
        r = np.linspace(0.0, 3.0, 31)
        np.testing.assert_allclose(residual_vibration(sh, r * w), np.abs(np.cos(np.pi * r / 2)),
                                   atol=1e-14)


def test_template_registers_with_one_line(monkeypatch):
    """Registering the template kind (one REGISTRY entry) makes design() produce it."""
    kind = template.TEMPLATE_KIND
    monkeypatch.setitem(registry.REGISTRY, kind.name, kind)
    monkeypatch.setitem(registry._ALIASES, kind.name, kind.name)
    sh = design("Template_ZV", frequency=2.0, damping=0.1)
    assert sh.kind == "template_zv" and sh.options == {}
    assert sh.times[0] == 0.0 and sh.amplitudes.sum() == pytest.approx(1.0, abs=1e-15)
    assert residual_vibration(sh, 2.0, 0.1) < 1e-12
    zv = design("zv", frequency=2.0, damping=0.1)
    np.testing.assert_allclose(sh.times, zv.times, rtol=1e-14)
    np.testing.assert_allclose(sh.amplitudes, zv.amplitudes, rtol=1e-14)
    with pytest.raises(ShaperError, match="damping"):
        design("template_zv", frequency=2.0, damping=1.0)
