"""Modes of the sampled closed loop linearised at a hover, and the load's swing mode.

:func:`closed_loop_modes` differentiates the one-period map of
:mod:`slungload.analysis.closed_loop` at a hover (central finite differences), which gives
the Jacobian ``Phi`` of the sampled closed loop, its eigenvalues ``z_i`` and their
continuous-time equivalents ``s_i = log(z_i) / dt``. The swing of the load appears as the
oscillatory mode dominated by the cable angles, one per vertical plane: alpha swings the
load in the y-z plane, beta in the x-z plane.

Controller memory in x (each controller's ``memory``)
----------------------------------------------------
- MBA: the previous roll and pitch set-points, from which it differences the set-point
  rates (feed-forward). At hover the set-points are 0, so the memory's fixed point is 0;
  the "primed" flag is held set (steady operation, not the first step). With the
  feed-forward off (``setpoint_rate_limit = 0``, the paper's preset) the memory does not
  affect the command and is left out of x.
- PID: the six integrators, fixed point 0 at hover (zero error and no force to trim).
  An integrator whose gain is 0 does not affect the command and is left out of x.
- A Python controller (no compiled form) is called through its ``update``; its internal
  state cannot be perturbed, so every evaluation starts from a copy of it as reset:
  it is linearized as if memoryless.

The command line ``slungload modes`` prints
:func:`slungload.analysis.modes_report.report`.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from slungload import validation as check
from slungload.analysis.closed_loop import central_jacobian, hover_map
from slungload.control.base import Controller
from slungload.control.gains import Gains
from slungload.models.state import ALPHA, ALPHA_DOT, BETA, BETA_DOT
from slungload.params import Params

__all__ = ["ClosedLoopModes", "Mode", "SwingMode", "PLANES", "closed_loop_modes",
           "swing_mode"]

_I_ALPHA = (ALPHA, ALPHA_DOT)  # the swing in the y-z plane
_I_BETA = (BETA, BETA_DOT)  # the swing in the x-z plane
#: The two swing planes, keyed as :meth:`ClosedLoopModes.swing_modes` returns them.
PLANES = {"x-z": ("beta", _I_BETA), "y-z": ("alpha", _I_ALPHA)}

_FIXED_POINT_TOL = 1e-9  # largest |x_{k+1} - x_k| accepted at the equilibrium
#: Least share of a swing mode's squared eigenvector on the cable angles and rates.
SWING_SHARE = 0.2
#: The least share accepted when no mode of a plane reaches :data:`SWING_SHARE`.
SWING_SHARE_MIN = 0.05
_MARGINAL_TOL = 1e-9  # | |z| - 1 | below this: marginal (round-off of the Jacobian)
_DEGENERATE_TOL = 1e-6  # |z_i - z_j| below this: one repeated eigenvalue


@dataclass(frozen=True)
class Mode:
    """One mode of the sampled closed loop.

    Parameters
    ----------
    index : int
        Column of the mode in :attr:`ClosedLoopModes.eigenvectors`.
    z : complex
        Eigenvalue of the one-period map (unitless).
    s : complex
        Continuous equivalent ``log(z) / dt`` (1/s); ``-inf`` for z = 0.
    frequency : float
        Natural frequency ``w_n = |s|`` (rad/s).
    damping : float
        Damping ratio ``zeta = -Re(s) / |s|`` (unitless; negative: growing).
    dominant : tuple of (str, float)
        The states with the largest participation (normalised |eigenvector| components,
        unitless, the squares of all summing to 1), largest first.
    """

    index: int
    z: complex
    s: complex
    frequency: float
    damping: float
    dominant: tuple[tuple[str, float], ...]

    @property
    def magnitude(self) -> float:
        """|z| (unitless): below 1 decays, above 1 grows per control period."""
        return abs(self.z)

    def as_dict(self) -> dict:
        """JSON-friendly dict (non-finite numbers as None).

        Returns
        -------
        dict
            ``s_real``, ``s_imag`` (1/s), ``z_abs`` (unitless), ``frequency`` (rad/s),
            ``damping`` (unitless) and ``dominant`` (a list of ``[state name, share]``).
        """
        return {
            "s_real": _finite(self.s.real), "s_imag": _finite(self.s.imag),
            "z_abs": abs(self.z), "frequency": _finite(self.frequency),
            "damping": _finite(self.damping),
            "dominant": [[n, v] for n, v in self.dominant],
        }


@dataclass(frozen=True)
class SwingMode(Mode):
    """The swing of the load in one vertical plane.

    Parameters
    ----------
    index, z, s, frequency, damping, dominant
        As for :class:`Mode`: column, eigenvalue (unitless), ``log(z) / dt`` (1/s),
        natural frequency (rad/s), damping ratio (unitless) and dominant states.
    plane : str
        ``"x-z"`` (cable angle beta) or ``"y-z"`` (alpha).
    angle : str
        ``"beta"`` or ``"alpha"``.
    cable_share : float
        Fraction (unitless, 0 to 1) of the mode's squared eigenvector on that plane's cable
        angle and its rate.
    vector : ndarray of complex, shape (n,)
        Its unit eigenvector (for a repeated eigenvalue, the combination confined to the
        plane, which may differ from the column ``index`` of the eigenvector matrix).
    """

    plane: str = ""
    angle: str = ""
    cable_share: float = 0.0
    vector: np.ndarray | None = field(default=None, compare=False, repr=False)

    def as_dict(self) -> dict:
        """JSON-friendly dict: :meth:`Mode.as_dict` plus the plane.

        Returns
        -------
        dict
            The keys of :meth:`Mode.as_dict`, then ``plane``, ``angle`` and
            ``cable_share`` (unitless).
        """
        d = super().as_dict()
        d.update(plane=self.plane, angle=self.angle, cable_share=self.cable_share)
        return d


def _finite(v: float) -> float | None:
    return float(v) if math.isfinite(v) else None


def _mode_numbers(s: complex) -> tuple[float, float]:
    w = abs(s)
    if not math.isfinite(w):
        return math.inf, 1.0
    if w == 0.0:
        return 0.0, 0.0
    return w, -s.real / w


@dataclass(frozen=True)
class ClosedLoopModes:
    """Modes of the sampled closed loop linearized at a hover.

    Parameters
    ----------
    z : ndarray of complex, shape (n,)
        Eigenvalues of the one-period Jacobian (unitless), least stable first.
    s : ndarray of complex, shape (n,)
        Continuous equivalents ``log(z) / dt`` (1/s).
    eigenvectors : ndarray of complex, shape (n, n)
        Unit-norm right eigenvectors, column k for mode k.
    participation : ndarray, shape (n, n)
        ``|eigenvectors|``: row i state, column k mode (unitless, squares sum to 1).
    jacobian : ndarray, shape (n, n)
        The Jacobian ``Phi`` of the one-period map.
    state_names : tuple of str
        Names of the n states of x: the 16 plant states, then the controller's memory.
    equilibrium : ndarray, shape (n,)
        The hover the loop is linearized at (SI, rad).
    dt : float
        Control period (s).
    controller, gains : str
        What was linearized (names, for reports).
    params : Params
        The plant.
    tol : float
        ``| |z| - 1 |`` up to which a mode counts as marginal (round-off of the
        finite-difference Jacobian).
    """

    z: np.ndarray
    s: np.ndarray
    eigenvectors: np.ndarray
    participation: np.ndarray
    jacobian: np.ndarray
    state_names: tuple[str, ...]
    equilibrium: np.ndarray
    dt: float
    controller: str
    gains: str
    params: Params
    tol: float = _MARGINAL_TOL

    # ------------------------------------------------------------- stability
    @property
    def eigenvalues(self) -> np.ndarray:
        """The eigenvalues z of the one-period map (same as :attr:`z`)."""
        return self.z

    @property
    def is_stable(self) -> bool:
        """No mode grows: every ``|z| <= 1 + tol`` (marginal modes allowed)."""
        return bool(np.all(np.abs(self.z) <= 1.0 + self.tol))

    @property
    def is_asymptotically_stable(self) -> bool:
        """Every mode decays: every ``|z| < 1 - tol``."""
        return bool(np.all(np.abs(self.z) < 1.0 - self.tol))

    @property
    def max_real_s(self) -> float:
        """Largest real part of s (1/s): the slowest decay, or the fastest growth."""
        return float(np.max(self.s.real))

    def mode(self, k: int) -> Mode:
        """Mode k (column k of :attr:`eigenvectors`).

        Parameters
        ----------
        k : int
            Index of the mode, 0 for the least stable.

        Returns
        -------
        Mode
            Its eigenvalue, frequency (rad/s), damping ratio and its three states of
            largest participation.
        """
        w, zeta = _mode_numbers(complex(self.s[k]))
        col = self.participation[:, k]
        order = np.argsort(-col)[:3]
        dom = tuple((self.state_names[i], float(col[i])) for i in order)
        return Mode(int(k), complex(self.z[k]), complex(self.s[k]), w, zeta, dom)

    def modes(self) -> list[Mode]:
        """All modes, least stable first (complex pairs listed once each, both signs).

        Returns
        -------
        list of Mode
            ``[mode(0), ..., mode(n - 1)]``.
        """
        return [self.mode(k) for k in range(self.z.shape[0])]

    def unstable_modes(self) -> list[Mode]:
        """Modes with ``|z| > 1 + tol`` (growing).

        Returns
        -------
        list of Mode
            The growing modes, least stable first; empty if there are none.
        """
        return [self.mode(k) for k in np.flatnonzero(np.abs(self.z) > 1.0 + self.tol)]

    def marginal_modes(self) -> list[Mode]:
        """Modes with ``| |z| - 1 | <= tol``: neither decaying nor growing within round-off.

        Returns
        -------
        list of Mode
            The marginal modes, least stable first; empty if there are none.
        """
        return [self.mode(k) for k in np.flatnonzero(np.abs(np.abs(self.z) - 1.0) <= self.tol)]

    def share(self, states: Sequence[str | int]) -> np.ndarray:
        """Fraction of each mode's squared eigenvector on the given states, shape (n,).

        Parameters
        ----------
        states : sequence of str or int
            States by name (of :attr:`state_names`) or by index.

        Returns
        -------
        ndarray, shape (n,)
            For each mode, the sum of its squared participation over ``states``
            (unitless, 0 to 1).
        """
        idx = [self.state_names.index(s) if isinstance(s, str) else int(s) for s in states]
        return np.sum(self.participation[idx, :] ** 2, axis=0)

    def dominant_modes(self, states: Sequence[str | int], count: int = 2) -> list[Mode]:
        """The ``count`` modes with the largest share on ``states``, largest first.

        A conjugate pair counts as two modes.

        Parameters
        ----------
        states : sequence of str or int
            States by name or index, as for :meth:`share`.
        count : int
            How many modes to return.

        Returns
        -------
        list of Mode
            At most ``count`` modes, by decreasing :meth:`share` on ``states``.
        """
        order = np.argsort(-self.share(states), kind="stable")[:count]
        return [self.mode(int(k)) for k in order]

    # ------------------------------------------------------------- the swing
    def swing_modes(self) -> dict[str, SwingMode]:
        """The load's swing in each vertical plane.

        The swing in a plane is the oscillatory mode (Im z > 0: one of its conjugate pair)
        with the largest share of its squared eigenvector on that plane's cable angle and
        rate (alpha for the y-z plane, beta for the x-z plane), provided the cable angles
        of both planes hold a fifth of it at least (:data:`SWING_SHARE`; a controller that
        damps the swing moves the quadrotor with the load, and the quadrotor's velocity
        and attitude then hold much of the mode). A controller that keeps the load under
        the quadrotor (the LQR) may leave no mode with that much on the cable: the
        swing is then the oscillatory mode with the most on the plane's cable, if the
        cable angles hold at least a twentieth of it (:data:`SWING_SHARE_MIN`). At hover
        the two planes are
        symmetric, so the two swings share one repeated eigenvalue;
        :func:`closed_loop_modes` has already chosen its eigenvectors one per plane.

        Returns
        -------
        dict
            ``{"x-z": SwingMode, "y-z": SwingMode}``, a plane missing if no oscillatory
            cable mode was found for it.
        """
        V = self.eigenvectors
        cable = self.share(list(_I_ALPHA) + list(_I_BETA))
        osc = [k for k in range(V.shape[1])
               if self.z[k].imag > 0.0 and np.isfinite(self.s[k])]
        out: dict[str, SwingMode] = {}
        for plane, (angle, idx) in PLANES.items():
            other = _I_ALPHA if plane == "x-z" else _I_BETA
            sh = self.share(list(idx))
            so = self.share(list(other))
            best = [k for k in osc if cable[k] > SWING_SHARE and sh[k] > so[k]]
            if not best:
                best = [k for k in osc if cable[k] > SWING_SHARE_MIN and sh[k] > so[k]]
            if not best:
                continue
            k = max(best, key=lambda j: sh[j])
            m = self.mode(k)
            out[plane] = SwingMode(m.index, m.z, m.s, m.frequency, m.damping, m.dominant,
                                   plane=plane, angle=angle, cable_share=float(sh[k]),
                                   vector=V[:, k].copy())
        return out

    def as_dict(self) -> dict:
        """JSON-friendly summary: stability, the swing modes and every mode.

        Returns
        -------
        dict
            ``controller``, ``gains``, ``dt`` (s), ``states``, ``stable``,
            ``asymptotically_stable``, ``max_real_s`` (1/s), ``pendulum_frequency`` and
            ``free_swing_frequency`` (rad/s), ``swing`` (plane to :meth:`SwingMode.as_dict`),
            and ``unstable``, ``marginal`` and ``modes`` (lists of :meth:`Mode.as_dict`).
        """
        sw = self.swing_modes()
        return {
            "controller": self.controller,
            "gains": self.gains,
            "dt": self.dt,
            "states": list(self.state_names),
            "stable": self.is_stable,
            "asymptotically_stable": self.is_asymptotically_stable,
            "max_real_s": _finite(self.max_real_s),
            "pendulum_frequency": self.params.pendulum_frequency,
            "free_swing_frequency": self.params.free_swing_frequency,
            "swing": {k: v.as_dict() for k, v in sw.items()},
            "unstable": [m.as_dict() for m in self.unstable_modes()],
            "marginal": [m.as_dict() for m in self.marginal_modes()],
            "modes": [m.as_dict() for m in self.modes()],
        }


#: Groups of states of the decoupled motions at hover (yaw 0), used to separate the
#: eigenvectors of a repeated eigenvalue (the x-z and y-z planes are symmetric; the vertical
#: and yaw loops may have equal gains).
_GROUPS = (
    ("x", "theta", "beta", "x_dot", "theta_dot", "beta_dot", "int_x", "int_theta",
     "theta_d_prev"),
    ("y", "phi", "alpha", "y_dot", "phi_dot", "alpha_dot", "int_y", "int_phi",
     "phi_d_prev"),
    ("z", "z_dot", "int_z"),
    ("psi", "psi_dot", "int_psi"),
)


def _split(V2: np.ndarray, P: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Within span(V2), the unit vectors of largest and smallest share on ``diag(P)``.

    Maximises ``c^H A c / c^H B c`` with ``A = V2^H diag(P) V2``, ``B = V2^H V2``; returns
    both vectors and the spread of the two shares.
    """
    A = V2.conj().T @ (P[:, None] * V2)
    B = V2.conj().T @ V2
    Li = np.linalg.inv(np.linalg.cholesky(B))
    C = Li @ A @ Li.conj().T
    lam, W = np.linalg.eigh(0.5 * (C + C.conj().T))
    cs = Li.conj().T @ W
    va = V2 @ cs[:, -1]
    vb = V2 @ cs[:, 0]
    return va / np.linalg.norm(va), vb / np.linalg.norm(vb), float(lam[-1] - lam[0])


def _separate_repeated(J: np.ndarray, z: np.ndarray, V: np.ndarray,
                       names: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Re-choose the eigenvectors of each repeated pair of eigenvalues, one per motion.

    Any combination of the two eigenvectors of a repeated eigenvalue is an eigenvector,
    and LAPACK returns an arbitrary one, typically mixing the x-z and y-z planes. For
    each pair (``|z_i - z_j| < 1e-6``) the combinations of largest and smallest share on
    one group of :data:`_GROUPS` (the group that separates them best) replace them; their
    eigenvalues become the Rayleigh quotients.
    """
    z = z.copy()
    V = V.copy()
    projectors = []
    for group in _GROUPS:
        P = np.array([1.0 if n in group else 0.0 for n in names])
        if P.any():
            projectors.append(P)
    n = z.shape[0]
    used: set[int] = set()
    for i in range(n):
        if i in used:
            continue
        close = [j for j in range(n) if j != i and abs(z[j] - z[i]) < _DEGENERATE_TOL]
        if len(close) != 1 or close[0] in used:
            continue  # simple, or a larger cluster (left as it is)
        j = close[0]
        V2 = V[:, [i, j]]
        best = max((_split(V2, P) for P in projectors), key=lambda r: r[2])
        if best[2] > 0.5:
            real_pair = z[i].imag == 0.0 and z[j].imag == 0.0
            for k, v in ((i, best[0]), (j, best[1])):
                if real_pair:  # a real eigenspace: keep the vectors and eigenvalues real
                    v = v * np.exp(-1j * np.angle(v[np.argmax(np.abs(v))]))
                    v = v.real / np.linalg.norm(v.real) + 0j
                V[:, k] = v
                zk = complex(np.vdot(v, J @ v) / np.vdot(v, v))
                z[k] = complex(zk.real, 0.0) if real_pair else zk
        used.update((i, j))
    return z, V


# ------------------------------------------------------------------------------ analysis
def _label(obj: object, default: str) -> str:
    if isinstance(obj, str):
        return obj
    return default


def closed_loop_modes(
    params: Params,
    controller: str | Controller | object = "mba",
    gains: str | Gains = "tuned",
    position: Sequence[float] = (0.0, 0.0, 3.0),
    dt: float = 1e-3,
    model: str = "newton_euler",
    eps: float = 1e-6,
    *,
    substeps: int = 1,
) -> ClosedLoopModes:
    """Linearize the sampled closed loop at a hover and find its modes.

    Parameters
    ----------
    params : Params
        The plant (and, for ``"mba"``/``"pid"``, the controller's model of it).
    controller : str or Controller
        A registered controller by name (``"mba"``, ``"pid"``, see
        :data:`slungload.control.registry.CONTROLLERS`), or any controller (then ``gains``
        is ignored). One
        with no compiled form is called through ``update`` and linearized as memoryless.
    gains : str or Gains
        Gains of a named controller: a preset ``"tuned"`` or ``"paper"``, or the object.
    position : array_like, shape (3,)
        Hover position (m); yaw 0.
    dt : float
        Control period (s).
    model : {"newton_euler", "lagrange"}
        The plant model.
    eps : float
        Finite-difference step (in the units of each state: m, rad, m/s, rad/s).
    substeps : int
        RK4 steps per control period.

    Returns
    -------
    ClosedLoopModes

    Raises
    ------
    ValueError
        If the hover is not a fixed point of the closed-loop map (the controller does not
        hold it), or for bad arguments.
    """
    eps = check.positive("eps", eps)
    hm = hover_map(params, controller, gains, position, dt, model, substeps)
    x0 = hm.x0
    x1 = hm(x0)
    step = np.abs(x1 - x0)
    if not np.all(np.isfinite(x1)) or float(np.max(step)) > _FIXED_POINT_TOL:
        i = int(np.nanargmax(np.where(np.isfinite(step), step, np.inf)))
        raise ValueError(
            f"the hover at {list(map(float, x0[:3]))} m is not a fixed point of the closed "
            f"loop of controller {hm.controller.name!r}: |x_(k+1) - x_k| = {step[i]:.3g} in "
            f"{hm.names[i]!r} over one period (tolerance {_FIXED_POINT_TOL:g}); the "
            "controller does not hold this hover (e.g. a thrust other than (m + m_L) g)"
        )
    J = central_jacobian(hm, x0, eps)
    z, V = np.linalg.eig(J)
    z, V = _separate_repeated(J, z.astype(complex), V.astype(complex), hm.names)
    with np.errstate(divide="ignore"):
        s = np.log(z) / float(dt)
    order = np.lexsort((-s.imag, -s.real))
    z, s, V = z[order], s[order], V[:, order]
    V = V / np.linalg.norm(V, axis=0)
    cname = (controller.strip().lower() if isinstance(controller, str)
             else hm.controller.name)
    gname = _label(gains, "custom") if isinstance(controller, str) else "-"
    return ClosedLoopModes(
        z=z, s=s, eigenvectors=V, participation=np.abs(V), jacobian=J,
        state_names=hm.names, equilibrium=x0, dt=float(dt), controller=cname, gains=gname,
        params=params,
    )


def swing_mode(
    params: Params,
    controller: str | Controller | object = "mba",
    gains: str | Gains = "tuned",
    **kwargs: object,
) -> tuple[float, float]:
    """The closed-loop swing mode in the x-z plane: natural frequency and damping ratio.

    Parameters
    ----------
    params, controller, gains
        As for :func:`closed_loop_modes`.
    **kwargs
        Passed on to :func:`closed_loop_modes` (position, dt, model, eps, substeps).

    Returns
    -------
    tuple (float, float)
        ``w_n = |s|`` (rad/s) and ``zeta = -Re(s) / |s|`` (unitless).

    Raises
    ------
    ValueError
        If no oscillatory mode dominated by the cable angle beta exists (e.g. the
        controller makes the swing an aperiodic mode).

    Warns
    -----
    RuntimeWarning
        If the y-z plane's swing (alpha) differs from the x-z plane's: at hover they
        should agree for a controller that treats x and y alike.
    """
    cm = closed_loop_modes(params, controller, gains, **kwargs)  # type: ignore[arg-type]
    sw = cm.swing_modes()
    if "x-z" not in sw:
        raise ValueError(f"controller {cm.controller!r}: no oscillatory mode dominated by the "
                         "cable angle beta (x-z plane) found")
    xz = sw["x-z"]
    yz = sw.get("y-z")
    if yz is not None and (abs(yz.frequency - xz.frequency) > 1e-6 * xz.frequency
                           or abs(yz.damping - xz.damping) > 1e-6):
        warnings.warn(
            f"the swing planes disagree: x-z w_n = {xz.frequency:.6g} rad/s, "
            f"zeta = {xz.damping:.4g}; y-z w_n = {yz.frequency:.6g} rad/s, "
            f"zeta = {yz.damping:.4g}", RuntimeWarning, stacklevel=2)
    return xz.frequency, xz.damping
