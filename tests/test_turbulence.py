"""Dryden turbulence: its spectra and variances against the MIL-F-8785C closed forms,
its low-altitude intensities, its seeds, and its place in scenario files.

The expected spectra are the standard's one-sided PSDs, written here from the standard
(not imported from the generator); Welch's estimate of a long seeded record must match
them within 10 % in every band, and the variances within 5 %.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import assert_one_error_line, cli
from scipy.signal import welch

import slungload as sl
from slungload.environment import Dryden, make_disturbance
from slungload.environment.base import D_WIND

SIGMA = np.array([1.0, 0.8, 0.5])    # m/s
LENGTH = np.array([20.0, 10.0, 5.0])  # m
SPEED = 10.0                         # m/s


def _mil_psd(omega, sigma, length, speed, longitudinal):
    """MIL-F-8785C 3.7.2.2, one-sided over omega (rad/s)."""
    x = length * omega / speed
    if longitudinal:
        return sigma**2 * 2 * length / (np.pi * speed) / (1 + x**2)
    return sigma**2 * length / (np.pi * speed) * (1 + 3 * x**2) / (1 + x**2)**2


@pytest.fixture(scope="module")
def record():
    """20 000 s of turbulence at 100 Hz (correlation times 0.5 to 2 s)."""
    fs = 100.0
    t = np.arange(2_000_000) / fs
    return fs, Dryden(sigma=SIGMA, scale_length=LENGTH, airspeed=SPEED, seed=3).components(t)


def test_the_variances_are_the_given_intensities(record):
    _, uvw = record
    np.testing.assert_allclose(uvw.var(axis=0), SIGMA**2, rtol=0.05)
    assert np.all(np.abs(uvw.mean(axis=0)) < 0.05 * SIGMA)


def test_the_spectra_are_the_dryden_forms_within_10_percent(record):
    """Welch's PSD (per Hz) against 2 pi Phi(2 pi f), averaged over log-spaced bands from
    0.05 Hz to 10 Hz (a tenth of the sampling rate, where aliasing is negligible)."""
    fs, uvw = record
    edges = np.geomspace(0.05, 10.0, 9)
    for i in range(3):
        f, S = welch(uvw[:, i], fs=fs, nperseg=8192)
        model = 2 * np.pi * _mil_psd(2 * np.pi * f, SIGMA[i], LENGTH[i], SPEED, i == 0)
        for lo, hi in zip(edges[:-1], edges[1:], strict=True):
            band = (f >= lo) & (f < hi)
            ratio = S[band].mean() / model[band].mean()
            assert ratio == pytest.approx(1.0, abs=0.10), (i, lo, hi, ratio)


def test_the_discretisation_is_exact_on_a_coarse_grid():
    """The increments are the filter's own (Van Loan), so even a grid of 0.2 s (coarser
    than the shortest correlation time) gives the variance and the one-step
    autocorrelation of the continuous process: exp(-dt V / L) for u."""
    dt = 0.2
    t = np.arange(400_000) * dt
    uvw = Dryden(sigma=SIGMA, scale_length=LENGTH, airspeed=SPEED, seed=5).components(t)
    np.testing.assert_allclose(uvw.var(axis=0), SIGMA**2, rtol=0.05)
    u = uvw[:, 0]
    rho = np.mean(u[1:] * u[:-1]) / np.mean(u * u)
    assert rho == pytest.approx(np.exp(-dt * SPEED / LENGTH[0]), abs=0.01)


def test_the_low_altitude_model_becomes_isotropic_at_1000_ft():
    """MIL-F-8785C's low-altitude lengths and intensities join the isotropic
    medium-altitude model at 1000 ft: L_u = L_v = L_w = 1000 ft, sigma_u = sigma_w."""
    d = Dryden("moderate", altitude=304.8)
    np.testing.assert_allclose(d.scale_length, 304.8, rtol=1e-12)
    np.testing.assert_allclose(d.sigma, d.sigma[2], rtol=1e-12)
    assert d.sigma[2] == pytest.approx(0.1 * 30 * 1852 / 3600, rel=1e-12)  # 0.1 W20
    assert d.airspeed == pytest.approx(30 * 1852 / 3600, rel=1e-12)


def test_the_heading_turns_the_components():
    """u along the heading: at 90 deg it blows along y, and the variances follow."""
    t = np.arange(200_000) * 0.05
    rows = Dryden(sigma=[1.0, 0.0, 0.0], scale_length=LENGTH, airspeed=SPEED,
                  heading_deg=90.0).sample(t)
    wind = rows[:, D_WIND:D_WIND + 3]
    assert np.abs(wind[:, 0]).max() < 1e-12
    assert np.all(wind[:, 2] == 0.0)
    assert wind[:, 1].var() == pytest.approx(1.0, rel=0.05)


def test_one_seed_gives_one_flight_bit_for_bit():
    a = sl.run_scenario("turbulence", duration=3.0)
    b = sl.run_scenario("turbulence", duration=3.0)
    np.testing.assert_array_equal(a.state, b.state)
    other = sl.run_scenario("turbulence", duration=3.0, disturbances=[
        sl.environment.ConstantWind([7.7, 0, 0]), Dryden("light", seed=1)])
    assert np.abs(other.state - a.state).max() > 1e-3


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"intensity": "gale"}, r"^intensity = 'gale': allowed are light, moderate, severe"),
    ({"altitude": 500.0}, r"^altitude = 500.0: must be in \[3.048, 304.8\] \(m\)"),
    ({"sigma": [1, 1, 1]}, r"^sigma and scale_length: give both"),
    ({"sigma": [1, 1, 1], "scale_length": [1, 1, 1]}, r"^airspeed: required with sigma"),
    ({"sigma": [1, -1, 1], "scale_length": [1, 1, 1], "airspeed": 3.0},
     r"^sigma = \[1, -1, 1\]: must be >= 0"),
    ({"seed": -1}, r"^seed = -1: must be"),
])
def test_bad_turbulence_is_refused_in_one_line(kwargs, match):
    with pytest.raises(ValueError, match=match):
        make_disturbance("dryden", **kwargs)


def test_a_bad_intensity_in_a_file_is_refused(tmp_path, capsys):
    path = tmp_path / "t.toml"
    path.write_text('[scenario]\nduration = 0.5\n[trajectory]\nkind = "hover"\n'
                    'position = [0.0, 0.0, 2.0]\n[controller]\nkind = "mba"\n[environment]\n'
                    'wind = { kind = "dryden", intensity = "extreme" }\n', encoding="utf-8")
    out = tmp_path / "out"
    rc, stdout, err = cli(["run", str(path), "--out", str(out)], capsys)
    assert_one_error_line(rc, stdout, err, "[environment] wind: intensity = 'extreme'",
                          "light, moderate, severe")
    assert not out.exists()


def test_sampled_filter_is_kept_read_only() -> None:
    """A turbulence met before reuses its sampled filter (no scipy call, no BLAS threads
    woken), and nobody can change the kept matrices."""
    from slungload.environment.turbulence import _sampled_filter

    first = _sampled_filter(1.5, 200.0, 8.0, False, 1e-3)
    again = _sampled_filter(1.5, 200.0, 8.0, False, 1e-3)
    assert all(a is b for a, b in zip(first, again, strict=True))
    for m in first:
        with pytest.raises(ValueError):
            m.flat[0] = 0.0
