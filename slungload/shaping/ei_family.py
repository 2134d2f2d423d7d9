"""Extra-insensitive shapers: EI, 2-hump EI and 3-hump EI (Singhose).

They accept a residual vibration ``v_tol`` (option, default 0.05, unitless fraction) at the
design frequency (EI, 3-hump EI) or at humps beside it (2-hump EI), in exchange for a much
wider band of low vibration:

``ei``
    3 impulses at 0, ``T_d / 2``, ``T_d``; ``V = v_tol`` with ``dV/domega = 0`` at the design
    frequency and an exact zero on each side.
``ei2``
    4 impulses at multiples of ``T_d / 2``; ``V = 0`` at the design frequency, two humps
    ``V = v_tol`` beside it and an exact zero outside each.
``ei3``
    5 impulses at multiples of ``T_d / 2``; a hump at the design frequency, two zeros on each
    side with a hump between them.

Undamped, they have closed forms. With damping no closed form exists: the defining
conditions are solved with :func:`scipy.optimize.root`, following the damping from 0 in
steps of 0.01 from the closed form, and the result is checked (converged to 1e-11,
amplitudes positive, times increasing, zeros and humps in the undamped order,
``V <= v_tol`` between the outer zeros). The damping a design accepts falls with ``v_tol``
(:data:`EI_KIND`'s :meth:`~slungload.shaping.base.ShaperKind.damping_limit`).

The design functions follow the contract of :mod:`slungload.shaping.base`: design natural
frequency 1 rad/s, so times are in units of ``1 / omega_n`` (s rad/s); amplitudes unitless,
positive, summing to 1.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from slungload.shaping.base import OptionSpec, ShaperError, ShaperKind, _vibration_normalised

__all__ = ["ei", "ei2", "ei3", "EI_KIND", "EI2_KIND", "EI3_KIND", "V_TOL_MIN_DAMPED"]


# --------------------------------------------------------------------------------------------
# Undamped closed forms (normalised: design natural frequency 1 rad/s)
# --------------------------------------------------------------------------------------------


def _ei_undamped(v: float) -> tuple[np.ndarray, np.ndarray]:
    a = np.array([(1 + v) / 4, (1 - v) / 2, (1 + v) / 4])
    return np.array([0.0, 0.5, 1.0]) * 2 * math.pi, a


def _ei2_undamped(v: float) -> tuple[np.ndarray, np.ndarray]:
    x = (v * v * (math.sqrt(1 - v * v) + 1)) ** (1.0 / 3.0)
    a1 = (3 * x * x + 2 * x + 3 * v * v) / (16 * x)
    a2 = 0.5 - a1
    return np.array([0.0, 0.5, 1.0, 1.5]) * 2 * math.pi, np.array([a1, a2, a2, a1])


def _ei3_undamped(v: float) -> tuple[np.ndarray, np.ndarray]:
    a1 = (1 + 3 * v + 2 * math.sqrt(2 * v * (v + 1))) / 16
    a2 = (1 - v) / 4
    a3 = 1 - 2 * (a1 + a2)
    return np.array([0.0, 0.5, 1.0, 1.5, 2.0]) * 2 * math.pi, np.array([a1, a2, a3, a2, a1])


# --------------------------------------------------------------------------------------------
# Damped designs: the defining equations, solved by continuation
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _EIStructure:
    """Shape of an EI-family sensitivity curve: what happens at the design frequency and how
    many exact zeros and humps (local maxima equal to v_tol) lie around it."""

    undamped: Callable[[float], tuple[np.ndarray, np.ndarray]]
    design_is_hump: bool  # True: V = v_tol with dV/dw = 0 at design; False: V = 0 there
    n_zeros: int
    n_humps: int
    pattern: str  # order of zeros (z), humps (h) and the design frequency (d) along omega


_EI_STRUCTURES = {
    "ei": _EIStructure(_ei_undamped, True, 2, 0, "zdz"),
    "ei2": _EIStructure(_ei2_undamped, False, 2, 2, "zhdhz"),
    "ei3": _EIStructure(_ei3_undamped, True, 4, 2, "zhzdzhz"),
}

#: Damping step of the numerical continuation from the undamped closed form.
_EI_STEP = 0.01


def _z_and_dz(amps: np.ndarray, times: np.ndarray, w: float, zeta: float
              ) -> tuple[complex, complex]:
    lam = complex(zeta, math.sqrt(1.0 - zeta * zeta))
    tau = times - times[-1]
    with np.errstate(all="ignore"):  # iterates may wander; non-finite values are handled
        e = amps * np.exp(w * lam * tau)
        return complex(e.sum()), complex((e * lam * tau).sum())


def _ei_equations(x: np.ndarray, n: int, st: _EIStructure, v: float, zeta: float
                  ) -> np.ndarray:
    """Defining equations of an EI-family shaper (normalised, design frequency 1 rad/s).

    Unknowns ``x = [A_1..A_n, t_2..t_n, zero frequencies, hump frequencies]``; equations:
    ``sum A = 1``; at the design frequency ``V = v_tol`` and ``dV/dw = 0`` (a hump), or
    ``C = S = 0`` (a zero); ``C = S = 0`` at each zero frequency; ``V = v_tol`` and
    ``dV/dw = 0`` at each hump frequency. As many equations as unknowns.
    """
    amps = x[:n]
    times = np.concatenate([[0.0], x[n:2 * n - 1]])
    extra = x[2 * n - 1:]
    zeros, humps = extra[:st.n_zeros], extra[st.n_zeros:]
    out = [amps.sum() - 1.0]

    def hump(w: float) -> list[float]:
        z, dz = _z_and_dz(amps, times, w, zeta)
        return [(z * z.conjugate()).real - v * v, (z.conjugate() * dz).real]

    def zero(w: float) -> list[float]:
        z, _ = _z_and_dz(amps, times, w, zeta)
        return [z.real, z.imag]

    out += hump(1.0) if st.design_is_hump else zero(1.0)
    for w in zeros:
        out += zero(w)
    for w in humps:
        out += hump(w)
    res = np.asarray(out, dtype=float)
    return np.where(np.isfinite(res), res, 1e6)


def _undamped_extrema(times: np.ndarray, amps: np.ndarray, st: _EIStructure
                      ) -> tuple[np.ndarray, np.ndarray]:
    """Zero and hump frequencies (rad/s, design 1) of an undamped EI-family shaper."""
    r = np.linspace(0.02, 1.98, 19601)
    v = _vibration_normalised(amps, times, r, 0.0)
    inner = np.arange(1, r.size - 1)
    minima = inner[(v[inner] <= v[inner - 1]) & (v[inner] < v[inner + 1])]
    maxima = inner[(v[inner] >= v[inner - 1]) & (v[inner] > v[inner + 1])]
    away = lambda idx: idx[np.abs(r[idx] - 1.0) > 1e-3]  # noqa: E731
    zeros = r[away(minima)]
    humps = r[away(maxima)]
    # keep the ones nearest the design frequency (the shaper's band), symmetric about it
    zeros = np.sort(zeros[np.argsort(np.abs(zeros - 1.0))[:st.n_zeros]])
    humps = np.sort(humps[np.argsort(np.abs(humps - 1.0))[:st.n_humps]])
    if zeros.size != st.n_zeros or humps.size != st.n_humps:  # pragma: no cover - closed forms
        raise ShaperError("v_tol: the undamped EI shaper has an unexpected sensitivity curve")
    return zeros, humps


def _split(x: np.ndarray, n: int, st: _EIStructure
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Unknowns -> (amplitudes, times with t_1 = 0, zero frequencies, hump frequencies)."""
    extra = x[2 * n - 1:]
    return (x[:n], np.concatenate([[0.0], x[n:2 * n - 1]]), extra[:st.n_zeros],
            extra[st.n_zeros:])


def _ei_problem(x: np.ndarray, n: int, st: _EIStructure, v: float, zeta: float) -> str | None:
    """What is wrong with a candidate EI-family solution, or None if it is sound."""
    amps, times, zeros, humps = _split(x, n, st)
    if not np.all(np.isfinite(x)) or np.max(np.abs(_ei_equations(x, n, st, v, zeta))) > 1e-11:
        return "did not converge"
    if np.any(amps <= 0.0):
        return "gave a non-positive amplitude"
    if np.any(np.diff(times) <= 1e-6 * times[-1]):
        return "gave impulse times out of order"
    marks = np.concatenate([zeros, humps, [1.0]])
    labels = np.array(["z"] * zeros.size + ["h"] * humps.size + ["d"])
    if np.any(marks <= 0.0) or "".join(labels[np.argsort(marks)]) != st.pattern:
        return "lost the shape of its sensitivity curve"
    band = np.linspace(zeros[0], zeros[-1], 4001)
    vmax = float(np.max(_vibration_normalised(amps, times, band, zeta)))
    if vmax > v * (1.0 + 1e-6):
        return f"exceeds v_tol inside its band (V max {vmax:.4g})"
    return None


def _ei_step(x: np.ndarray, n: int, st: _EIStructure, v: float, zeta: float
             ) -> np.ndarray | None:
    from scipy.optimize import root  # here, not at import: scipy.optimize is slow to import

    sol = root(_ei_equations, x, args=(n, st, v, zeta), method="hybr",
               options={"xtol": 1e-14, "maxfev": 200 * x.size})
    return sol.x if _ei_problem(sol.x, n, st, v, zeta) is None else None


@lru_cache(maxsize=256)
def _ei_damped(kind: str, v: float, zeta: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Numerical EI-family shaper (normalised to 1 rad/s), by continuation in damping.

    Starts from the undamped closed form (its zeros and humps located on a grid, then
    polished) and follows the solution to ``zeta`` in steps of at most 0.01, halving a step
    that fails (down to 1e-4). Raises ShaperError if the branch cannot be followed or the
    final solution fails the checks of :func:`_ei_problem`.
    """
    st = _EI_STRUCTURES[kind]
    times0, amps0 = st.undamped(v)
    n = times0.size
    x = np.concatenate([amps0, times0[1:], *_undamped_extrema(times0, amps0, st)])
    x_new = _ei_step(x, n, st, v, 0.0)
    problem = None
    if x_new is None:  # pragma: no cover - the closed forms satisfy the equations
        problem = "did not converge"
    else:
        x, z, step = x_new, 0.0, _EI_STEP
        while z < zeta:
            z_next = min(z + step, zeta)
            x_new = _ei_step(x, n, st, v, z_next)
            if x_new is None:
                step /= 2.0
                if step < 1e-4:
                    problem = _ei_problem(x, n, st, v, zeta) or "did not converge"
                    break
                continue
            x, z, step = x_new, z_next, min(2.0 * step, _EI_STEP)
    if problem is not None:
        raise ShaperError(
            f"damping = {zeta!r}: the numerical {kind} design (v_tol = {v!r}) {problem}; "
            f"use a smaller damping or another shaper"
        )
    amps, times, _, _ = _split(x, n, st)
    return tuple(times.tolist()), tuple((amps / amps.sum()).tolist())


# --------------------------------------------------------------------------------------------
# The design functions
# --------------------------------------------------------------------------------------------


def _make(kind: str, zeta: float, v_tol: float) -> tuple[np.ndarray, np.ndarray]:
    if zeta == 0.0:
        return _EI_STRUCTURES[kind].undamped(v_tol)
    times, amps = _ei_damped(kind, float(v_tol), float(zeta))
    return np.array(times), np.array(amps)


def ei(zeta: float, v_tol: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
    """Extra-insensitive shaper: 3 impulses, ``V = v_tol`` at the design frequency.

    Parameters
    ----------
    zeta : float
        Design damping ratio (unitless), in [0, ``EI_KIND.damping_limit({"v_tol": v_tol})``).
    v_tol : float, optional
        Tolerated residual vibration (unitless fraction), in (0, 0.25]; at least
        :data:`V_TOL_MIN_DAMPED` when ``zeta > 0``. Default 0.05.

    Returns
    -------
    times : ndarray, shape (3,)
        Impulse times in units of ``1 / omega_n`` (s rad/s), for omega_n = 1 rad/s.
    amplitudes : ndarray, shape (3,)
        Impulse amplitudes (unitless), positive, summing to 1.

    Raises
    ------
    ShaperError
        If the damped numerical design fails its checks.
    """
    return _make("ei", zeta, v_tol)


def ei2(zeta: float, v_tol: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
    """2-hump extra-insensitive shaper: 4 impulses, humps ``V = v_tol`` beside the design.

    Parameters
    ----------
    zeta : float
        Design damping ratio (unitless), in [0, ``EI2_KIND.damping_limit({"v_tol": v_tol})``).
    v_tol : float, optional
        Tolerated residual vibration (unitless fraction), in (0, 0.25]; at least
        :data:`V_TOL_MIN_DAMPED` when ``zeta > 0``. Default 0.05.

    Returns
    -------
    times : ndarray, shape (4,)
        Impulse times in units of ``1 / omega_n`` (s rad/s), for omega_n = 1 rad/s.
    amplitudes : ndarray, shape (4,)
        Impulse amplitudes (unitless), positive, summing to 1.

    Raises
    ------
    ShaperError
        If the damped numerical design fails its checks.
    """
    return _make("ei2", zeta, v_tol)


def ei3(zeta: float, v_tol: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
    """3-hump extra-insensitive shaper: 5 impulses, a hump ``V = v_tol`` at the design.

    Parameters
    ----------
    zeta : float
        Design damping ratio (unitless), in [0, ``EI3_KIND.damping_limit({"v_tol": v_tol})``).
    v_tol : float, optional
        Tolerated residual vibration (unitless fraction), in (0, 0.25]; at least
        :data:`V_TOL_MIN_DAMPED` when ``zeta > 0``. Default 0.05.

    Returns
    -------
    times : ndarray, shape (5,)
        Impulse times in units of ``1 / omega_n`` (s rad/s), for omega_n = 1 rad/s.
    amplitudes : ndarray, shape (5,)
        Impulse amplitudes (unitless), positive, summing to 1.

    Raises
    ------
    ShaperError
        If the damped numerical design fails its checks.
    """
    return _make("ei3", zeta, v_tol)


# --------------------------------------------------------------------------------------------
# Options and damping limits
# --------------------------------------------------------------------------------------------

_V_TOL = OptionSpec(0.05, 0.0, 0.25, low_open=True,
                    description="tolerated residual vibration (fraction)")

#: Lowest v_tol the numerical (damped) EI designs accept: below it their zeros merge and the
#: equations become singular (v_tol -> 0 turns EI into ZVD).
V_TOL_MIN_DAMPED = 0.005

#: Damping limits of the numerical EI family: ``(v_tol_k, zeta_k)`` means designs with
#: ``v_tol_{k-1} < v_tol <= v_tol_k`` are accepted for ``damping < zeta_k``. Found by sweeping
#: damping in steps of 0.01 for each v_tol_k until the continuation failed (the branch ends
#: where the upper zero of V runs off to infinite frequency, or at a fold), then taking
#: 0.02 less; the limits decrease with v_tol. tests/test_shapers.py re-checks them at
#: v_tol values between the grid points.
_EI_DAMPING_LIMITS: dict[str, tuple[tuple[float, float], ...]] = {
    "ei": ((0.01, 0.78), (0.02, 0.76), (0.03, 0.72), (0.05, 0.67), (0.075, 0.62),
           (0.1, 0.57), (0.15, 0.50), (0.2, 0.44), (0.25, 0.25)),
    "ei2": ((0.005, 0.64), (0.01, 0.59), (0.02, 0.53), (0.03, 0.48), (0.05, 0.43),
            (0.075, 0.37), (0.1, 0.33), (0.15, 0.22), (0.2, 0.18), (0.25, 0.15)),
    "ei3": ((0.005, 0.49), (0.01, 0.44), (0.02, 0.38), (0.03, 0.35), (0.05, 0.30),
            (0.075, 0.21), (0.1, 0.18), (0.15, 0.13), (0.2, 0.11), (0.25, 0.09)),
}
#: Overall cap on the design damping of the numerical EI family.
_EI_ZETA_CAP = 0.6


def _ei_limit(kind: str) -> Callable[[Mapping[str, float]], float]:
    table = _EI_DAMPING_LIMITS[kind]

    def limit(options: Mapping[str, float]) -> float:
        v = options["v_tol"]
        for v_k, zeta_k in table:
            if v <= v_k:
                return zeta_k
        return 0.0  # pragma: no cover - v_tol is range-checked first

    return limit


def _ei_kind(name: str, make: Callable[..., tuple[np.ndarray, np.ndarray]], description: str,
             aliases: tuple[str, ...] = ()) -> ShaperKind:
    return ShaperKind(name, make, _EI_ZETA_CAP, {"v_tol": _V_TOL}, aliases, description,
                      _ei_limit(name))


EI_KIND = _ei_kind("ei", ei, "extra-insensitive, 3 impulses")
EI2_KIND = _ei_kind("ei2", ei2, "2-hump extra-insensitive, 4 impulses",
                    ("2hump_ei", "2-hump-ei", "2hump-ei", "ei_2hump", "2-hump_ei"))
EI3_KIND = _ei_kind("ei3", ei3, "3-hump extra-insensitive, 5 impulses",
                    ("3hump_ei", "3-hump-ei", "3hump-ei", "ei_3hump", "3-hump_ei"))
