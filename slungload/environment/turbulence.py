"""Dryden turbulence: the MIL-F-8785C spectra, low-altitude intensities, seeded and exact.

The turbulence is a random wind ``(u, v, w)`` with the Dryden spectra (MIL-F-8785C,
section 3.7.2; MIL-HDBK-1797 gives the same spectra written with half the lateral and
vertical scale lengths). As one-sided power spectral densities over the angular frequency
``omega`` (rad/s), ``integral_0^inf Phi(omega) d omega = sigma**2``::

    Phi_u(omega) = sigma_u**2 * 2 L_u / (pi V) / (1 + (L_u omega / V)**2)
    Phi_v(omega) = sigma_v**2 * L_v / (pi V) * (1 + 3 (L_v omega / V)**2)
                   / (1 + (L_v omega / V)**2)**2

and ``Phi_w`` as ``Phi_v`` with ``sigma_w, L_w``. ``V`` (m/s) is the speed at which the
frozen turbulence is carried past the vehicle (Taylor's hypothesis): for a hovering or
slow vehicle, the mean wind's speed. ``u`` lies along the mean wind's horizontal heading,
``v`` across it (horizontal), ``w`` along the world z axis. The field is uniform in space
(:mod:`slungload.environment.wind` says why that is enough here).

The intensities and scale lengths come from the low-altitude model (MIL-F-8785C 3.7.2.3,
altitude ``h`` in feet, 10 ft <= h <= 1000 ft)::

    L_w = h,        L_u = L_v = h / (0.177 + 0.000823 h)**1.2        (ft)
    sigma_w = 0.1 W20,   sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)**0.4

with the wind speed at 20 ft ``W20`` = 15, 30 and 45 knots for light, moderate and severe
turbulence; or they are given directly (``sigma``, ``scale_length``).

Generation: each component is the output of its shaping filter (first order for u,
second order for v and w) driven by white noise, discretised *exactly* on the control
grid: the filter's state advances by its transition matrix and a Gaussian increment whose
covariance is the integral of the noise over one period (Van Loan's method), and it starts
from the filter's stationary distribution. The samples therefore have the continuous
process's variance and autocovariance at the control instants exactly, from the first
instant, at any control rate; the recursion runs compiled. One ``seed`` gives one
realisation, bit for bit: each component draws from its own generator, spawned from the
seed (``numpy.random.SeedSequence(seed).spawn(3)``), so that a long run can be sampled
window after window (:class:`DrydenStream`) and get the same realisation as when it is
sampled whole.

A flight calls no BLAS: OpenBLAS starts its threads for a call and leaves them spinning
for a while after it, on another core, where they take the time of the other processes of
a pool. So each component's sampled filter is kept for the next turbulence with the same
parameters (:func:`_sampled_filter`), the increments are summed in the compiled recursion
and the heading is turned column by column, not by numpy's matrix product, which would
call BLAS.
"""

from __future__ import annotations

import functools
import warnings

import numpy as np
from scipy.linalg import expm, solve_continuous_lyapunov

from slungload import validation as check
from slungload._jit import njit
from slungload.environment.base import D_WIND, N_D, Disturbance, control_period

__all__ = ["Dryden", "DrydenStream", "INTENSITIES", "low_altitude", "dryden_psd"]

KNOT = 1852.0 / 3600.0  # m/s
FOOT = 0.3048  # m
#: The wind speed at 20 ft, W20 (m/s), of each named intensity (MIL-F-8785C 3.7.2.3).
INTENSITIES = {"light": 15.0 * KNOT, "moderate": 30.0 * KNOT, "severe": 45.0 * KNOT}
#: The altitudes (m) the low-altitude model holds for: 10 ft to 1000 ft.
ALTITUDE_RANGE = (10.0 * FOOT, 1000.0 * FOOT)


def low_altitude(intensity: str, altitude: float) -> tuple[np.ndarray, np.ndarray]:
    """Intensities and scale lengths of the low-altitude Dryden model.

    Parameters
    ----------
    intensity : {"light", "moderate", "severe"}
        The turbulence's severity (W20 = 15, 30, 45 knots).
    altitude : float
        Height above ground (m), 3.048 to 304.8 (10 ft to 1000 ft).

    Returns
    -------
    sigma : ndarray, shape (3,)
        ``(sigma_u, sigma_v, sigma_w)`` (m/s).
    scale_length : ndarray, shape (3,)
        ``(L_u, L_v, L_w)`` (m).
    """
    w20 = INTENSITIES[check.lookup("intensity", intensity, INTENSITIES)]
    h = check.in_range("altitude", altitude, *ALTITUDE_RANGE, "m") / FOOT
    factor = 0.177 + 0.000823 * h
    sigma_w = 0.1 * w20
    sigma_uv = sigma_w / factor**0.4
    l_uv = h / factor**1.2 * FOOT
    return np.array([sigma_uv, sigma_uv, sigma_w]), np.array([l_uv, l_uv, h * FOOT])


def dryden_psd(omega: np.ndarray, sigma: float, scale_length: float, airspeed: float,
               longitudinal: bool) -> np.ndarray:
    """The Dryden one-sided power spectral density of one component.

    Parameters
    ----------
    omega : ndarray
        Angular frequency (rad/s), >= 0.
    sigma : float
        The component's standard deviation (m/s).
    scale_length : float
        Its scale length (m).
    airspeed : float
        The speed carrying the turbulence past the vehicle (m/s).
    longitudinal : bool
        True for u (first-order form), False for v and w.

    Returns
    -------
    ndarray
        ``Phi(omega)`` ((m/s)**2 per rad/s), whose integral over ``[0, inf)`` is
        ``sigma**2``.
    """
    x = scale_length * np.asarray(omega, dtype=float) / airspeed
    if longitudinal:
        return sigma**2 * 2.0 * scale_length / (np.pi * airspeed) / (1.0 + x**2)
    return sigma**2 * scale_length / (np.pi * airspeed) * (1.0 + 3.0 * x**2) / (1.0 + x**2)**2


def _filter(sigma: float, scale_length: float, airspeed: float,
            longitudinal: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The shaping filter ``x' = A x + B eta``, ``y = C x`` of one component.

    ``eta`` is white noise of intensity pi, so that ``|C (sI - A)^-1 B|**2`` is
    :func:`dryden_psd` and the output's variance is ``sigma**2``.
    """
    tau = scale_length / airspeed
    if longitudinal:  # sigma sqrt(2 L / (pi V)) / (1 + tau s)
        gain = sigma * np.sqrt(2.0 * tau / np.pi)
        return np.array([[-1.0 / tau]]), np.array([1.0]), np.array([gain / tau])
    # sigma sqrt(L / (pi V)) (1 + sqrt(3) tau s) / (1 + tau s)**2, controllable form
    gain = sigma * np.sqrt(tau / np.pi)
    a = np.array([[0.0, 1.0], [-1.0 / tau**2, -2.0 / tau]])
    return a, np.array([0.0, 1.0]), np.array([gain / tau**2, gain * np.sqrt(3.0) / tau])


def _discrete(a: np.ndarray, b: np.ndarray,
              dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Transition matrix, increment factor and stationary factor of the sampled filter.

    Van Loan: ``expm([[-A, Q], [0, A^T]] dt)`` holds ``Phi = e^{A dt}`` and the increment
    covariance ``Qd = integral_0^dt e^{A s} Q e^{A^T s} ds``, with ``Q = pi B B^T``.
    """
    n = a.shape[0]
    q = np.pi * np.outer(b, b)
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n] = -a
    m[:n, n:] = q
    m[n:, n:] = a.T
    e = expm(m * dt)
    phi = e[n:, n:].T
    qd = phi @ e[:n, n:]
    p = solve_continuous_lyapunov(a, -q)
    return phi, _sqrt(qd), _sqrt(p)


@functools.lru_cache(maxsize=256)
def _sampled_filter(sigma: float, scale_length: float, airspeed: float, longitudinal: bool,
                    dt: float) -> tuple[np.ndarray, ...]:
    """One component's filter sampled every dt: Phi, the increment and stationary factors,
    and C; read-only, and kept for the next turbulence with the same parameters.

    A run does not call scipy's linear algebra for a turbulence it has met before: beside
    its own cost, each call wakes OpenBLAS's threads, which then spin on another core for
    a while and slow the other processes of a pool (``docs/performance.md``).
    """
    a, b, c = _filter(sigma, scale_length, airspeed, longitudinal)
    out = (*_discrete(a, b, dt), c)
    for m in out:
        m.setflags(write=False)
    return out


def _sqrt(cov: np.ndarray) -> np.ndarray:
    """A factor ``S`` with ``S S^T = cov`` for a symmetric positive semidefinite ``cov``."""
    vals, vecs = np.linalg.eigh(0.5 * (cov + cov.T))
    return vecs * np.sqrt(np.clip(vals, 0.0, None))


@njit(cache=True, error_model="numpy")
def _start(s0: np.ndarray, z0: np.ndarray) -> np.ndarray:
    """The first state ``x_0 = S0 z0``: ``z0`` standard normal draws, ``S0`` factoring the
    stationary covariance (in compiled loops: no BLAS call)."""
    n = z0.shape[0]
    x = np.empty(n)
    for i in range(n):
        s = 0.0
        for j in range(n):
            s += s0[i, j] * z0[j]
        x[i] = s
    return x


@njit(cache=True, error_model="numpy")
def _advance(phi: np.ndarray, sq: np.ndarray, x: np.ndarray, z: np.ndarray, c: np.ndarray,
             y: np.ndarray) -> None:
    """Outputs ``y_k = C x_k`` of ``x_{k+1} = Phi x_k + S z_k``, the state advanced in place.

    ``y[0]`` is the output of the state ``x`` given; each row of ``z`` (standard normal
    draws, ``S`` factoring the per-period covariance) then advances it one period, so
    ``z`` has ``y.size - 1`` rows and ``x`` ends at the last output's state.
    """
    n = x.shape[0]
    xn = np.empty(n)
    for k in range(y.shape[0]):
        s = 0.0
        for i in range(n):
            s += c[i] * x[i]
        y[k] = s
        if k + 1 < y.shape[0]:
            for i in range(n):
                s = 0.0
                for j in range(n):
                    s += sq[i, j] * z[k, j]
                for j in range(n):
                    s += phi[i, j] * x[j]
                xn[i] = s
            x[:] = xn


class DrydenStream:
    """One realisation of a :class:`Dryden` turbulence, sampled window after window.

    Each component draws from its own generator (``SeedSequence(seed).spawn(3)``), so a
    component's draws do not depend on how many instants the others took, and the
    realisation does not depend on the windows: called on consecutive windows of the
    control grid, it gives the rows that one call on the whole grid gives, bit for bit.

    Parameters
    ----------
    turbulence : Dryden
        What is sampled.
    dt : float
        The control period (s), > 0.
    """

    def __init__(self, turbulence: Dryden, dt: float) -> None:
        self.turbulence = turbulence
        self.dt = dt
        self._rngs = [np.random.default_rng(s)
                      for s in np.random.SeedSequence(turbulence.seed).spawn(3)]
        self._states: list[np.ndarray | None] = [None, None, None]
        self._last: int | None = None  # the last instant given

    def components(self, t: np.ndarray) -> np.ndarray:
        """``(u, v, w)`` at the instants of the next window, in the turbulence's own axes.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Control instants ``k dt`` (s), evenly spaced, increasing. The first call
            starts the realisation at ``t[0]`` (from the filters' stationary
            distribution); each later call must begin at the instant after the last one
            given, or at that instant itself (it is given again, the same).

        Returns
        -------
        ndarray, shape (N, 3)
            ``u`` along the heading, ``v`` across it, ``w`` up (m/s).

        Raises
        ------
        ValueError
            If the window does not follow on from the last one.
        """
        t = np.asarray(t, dtype=float)
        tb = self.turbulence
        k0 = int(round(t[0] / self.dt))
        if self._last is not None and k0 not in (self._last, self._last + 1):
            raise ValueError(f"Dryden turbulence: a window starting at t = {t[0]:g} s does "
                             "not follow on from the last one, which ended at t = "
                             f"{self._last * self.dt:g} s")
        out = np.zeros((t.size, 3))
        for i in range(3):
            if tb.sigma[i] == 0.0:
                continue
            phi, inc_factor, stationary, c = _sampled_filter(
                float(tb.sigma[i]), float(tb.scale_length[i]), tb.airspeed, i == 0, self.dt)
            rng, x = self._rngs[i], self._states[i]
            lead = 0  # outputs computed before the window's first: one, from the last state
            if x is None:  # the first instant: the stationary distribution
                x = self._states[i] = _start(stationary, rng.standard_normal(phi.shape[0]))
            elif k0 == self._last + 1:
                lead = 1
            y = np.empty(t.size + lead)
            _advance(phi, inc_factor, x, rng.standard_normal((y.size - 1, phi.shape[0])), c, y)
            out[:, i] = y[lead:]
        self._last = k0 + t.size - 1
        return out

    def __call__(self, t: np.ndarray) -> np.ndarray:
        """The turbulent wind at the next window's instants, world frame.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Control instants (s), as for :meth:`components`.

        Returns
        -------
        ndarray, shape (N, N_D)
            The air velocity (m/s) in the wind columns, zeros elsewhere.
        """
        uvw = self.components(t)
        h = np.radians(self.turbulence.heading_deg)
        axes = np.array([[np.cos(h), np.sin(h), 0.0], [-np.sin(h), np.cos(h), 0.0],
                         [0.0, 0.0, 1.0]])
        rows = np.zeros((uvw.shape[0], N_D))
        for j in range(3):  # world axis j (column by column: see the module)
            rows[:, D_WIND + j] = (uvw[:, 0] * axes[0, j] + uvw[:, 1] * axes[1, j]
                                   + uvw[:, 2] * axes[2, j])
        return rows


class Dryden(Disturbance):
    """Dryden turbulence, uniform in space, on the control grid (see the module).

    Parameters
    ----------
    intensity : {"light", "moderate", "severe"}, optional
        Named severity of the low-altitude model (default ``"light"``); ignored when
        ``sigma`` and ``scale_length`` are given.
    altitude : float, optional
        Height above ground for the low-altitude model (m, 3.048 to 304.8; default 10).
    sigma : array_like, shape (3,), optional
        ``(sigma_u, sigma_v, sigma_w)`` (m/s, >= 0), given instead of a named intensity
        (with ``scale_length`` and ``airspeed``).
    scale_length : array_like, shape (3,), optional
        ``(L_u, L_v, L_w)`` (m, > 0).
    airspeed : float, optional
        The speed carrying the turbulence past the vehicle (m/s, > 0). Default for a
        named intensity: its W20 (7.7, 15.4, 23.2 m/s); required with ``sigma``.
    heading_deg : float, optional
        Direction of ``u`` in the horizontal plane, from x towards y (deg; default 0).
    seed : int, optional
        Seed of the generator (>= 0; default 0): one seed, one realisation.
    heading : float, optional
        Deprecated name of ``heading_deg`` (deg, as before), kept working with a
        ``DeprecationWarning``: an angle's name ends in ``_deg`` when it is in degrees.
    """

    name = "dryden"

    def __init__(self, intensity: str = "light", altitude: float = 10.0,
                 sigma: object = None, scale_length: object = None,
                 airspeed: float | None = None, heading_deg: float | None = None,
                 seed: int = 0, *, heading: float | None = None) -> None:
        if (sigma is None) != (scale_length is None):
            raise ValueError("sigma and scale_length: give both (m/s, m) or neither "
                             "(then intensity and altitude set them)")
        if sigma is None:
            self.intensity = check.lookup("intensity", intensity, INTENSITIES)
            self.sigma, self.scale_length = low_altitude(self.intensity, altitude)
            default_speed: float | None = INTENSITIES[self.intensity]
        else:
            self.intensity = None
            self.sigma = check.as_vector("sigma", sigma, 3)
            self.scale_length = check.as_vector("scale_length", scale_length, 3)
            if np.any(self.sigma < 0.0):
                raise ValueError(f"sigma = {check.show(sigma)}: must be >= 0 (m/s)")
            if np.any(self.scale_length <= 0.0):
                raise ValueError(f"scale_length = {check.show(scale_length)}: must be > 0 (m)")
            default_speed = None
        if airspeed is None and default_speed is None:
            raise ValueError("airspeed: required with sigma (m/s, > 0: the speed carrying "
                             "the turbulence past the vehicle)")
        self.airspeed = check.positive("airspeed", default_speed if airspeed is None
                                       else airspeed, "m/s")
        if heading is not None:
            if heading_deg is not None:
                raise ValueError("heading, heading_deg: give heading_deg only (deg; heading "
                                 "is its deprecated name)")
            warnings.warn("Dryden: heading is deprecated; give heading_deg (deg, the same "
                          "value): an angle's name ends in _deg when it is in degrees",
                          DeprecationWarning, stacklevel=2)
            heading_deg = check.real("heading", heading, "deg")
        self.heading_deg = check.real("heading_deg", 0.0 if heading_deg is None
                                      else heading_deg, "deg")
        self.seed = check.integer("seed", seed, 0)

    @property
    def heading(self) -> float:
        """The heading (deg): :attr:`heading_deg`, under its deprecated name."""
        return self.heading_deg

    @property
    def blows(self) -> bool:
        """Whether any of the three intensities is above zero."""
        return bool(np.any(self.sigma > 0.0))

    def components(self, t: np.ndarray) -> np.ndarray:
        """The turbulence ``(u, v, w)`` at the control instants, in its own axes.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Control instants (s), evenly spaced (at least two); the realisation starts
            at ``t[0]``.

        Returns
        -------
        ndarray, shape (N, 3)
            ``u`` along the heading, ``v`` across it, ``w`` up (m/s).
        """
        t = np.asarray(t, dtype=float)
        return DrydenStream(self, control_period(t, "Dryden turbulence")).components(t)

    def sample(self, t: np.ndarray) -> np.ndarray:
        """The turbulent wind at every control instant, world frame.

        Parameters
        ----------
        t : ndarray, shape (N,)
            Control instants (s), evenly spaced (at least two); the realisation starts
            at ``t[0]``.

        Returns
        -------
        ndarray, shape (N, N_D)
            The air velocity (m/s) in the wind columns, zeros elsewhere.
        """
        t = np.asarray(t, dtype=float)
        return DrydenStream(self, control_period(t, "Dryden turbulence"))(t)

    def stream(self, dt: float) -> DrydenStream:
        """The realisation, sampled window after window (:class:`DrydenStream`).

        Parameters
        ----------
        dt : float
            The control period (s).

        Returns
        -------
        DrydenStream
            Called on consecutive windows of the control grid, it gives what
            :meth:`sample` gives on the whole grid.
        """
        return DrydenStream(self, dt)
