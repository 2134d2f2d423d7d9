"""The sampled closed loop linearized about hover: its modes and the swing mode.

The simulator's closed loop is a map over one control period dt. With the augmented state
``x = [y, c]`` (the 16 plant states ``[q, q_dot]`` and the controller's memory c), one
period is

1. the controller computes the command from ``(t, y_k, reference, gains, c_k)`` and updates
   its memory to ``c_{k+1}``,
2. the rotor limits apply to the command,
3. the plant integrates one period with the command held (RK4, zero-order hold):
   ``y_{k+1}``.

:func:`closed_loop_step` is that map, compiled, built from the same pieces the simulator
uses (:func:`slungload.sim.kernels.hold`, :func:`slungload.sim.kernels.saturate_into`,
the controllers' compiled updates through the dispatch).
:func:`slungload.analysis.modes.closed_loop_modes` differentiates it at a hover (central
finite differences), which gives the Jacobian ``Phi`` of the sampled closed loop, its eigenvalues
``z_i`` and their continuous-time equivalents ``s_i = log(z_i) / dt``. The swing of the load
appears as the oscillatory mode dominated by the cable angles, one per vertical plane:
alpha swings the load in the y-z plane, beta in the x-z plane.

Controller memory in x
----------------------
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

The modes of that map are in :mod:`slungload.analysis.modes`.
"""

from __future__ import annotations

import copy
import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from slungload import validation as check
from slungload._jit import njit
from slungload.control import registry as controllers
from slungload.control.base import Controller, ReferenceSample
from slungload.control.gains import Gains
from slungload.environment.base import ZERO_ROW
from slungload.models import registry as models
from slungload.models.state import N_STATE, TAUT_CABLE
from slungload.params import Params, require_params
from slungload.sim._dispatch import controller_update
from slungload.sim.dispatch import require_current
from slungload.sim.kernels import hold, saturate_into, work_arrays
from slungload.validation import as_vector

__all__ = ["STATE_NAMES", "closed_loop_step", "hover_map", "HoverMap", "central_jacobian"]

#: Names of the 16 plant states ``[q, q_dot]``.
STATE_NAMES = TAUT_CABLE.names


@njit(cache=True, error_model="numpy")
def closed_loop_step(model: int, x: np.ndarray, t: float, ref: np.ndarray, kind: int,
                     gains: np.ndarray, cstate0: np.ndarray, c_index: np.ndarray,
                     pm: np.ndarray, p: np.ndarray, dt: float, nsub: int,
                     x_next: np.ndarray) -> None:
    """One control period of the closed loop (compiled): ``x_next = F(x)``.

    Parameters
    ----------
    model : int
        The model's code in the dispatch (:mod:`slungload.models.registry`).
    x : ndarray, shape (16 + nc,)
        Augmented state: ``[q, q_dot]`` (SI, rad) then the nc controller states that are
        part of the linearization, in the order of ``c_index``.
    t : float
        Time (s) of the control instant.
    ref : ndarray, shape (12,)
        Packed reference sample (:class:`slungload.trajectories.base.Reference`).
    kind : int
        The controller's code in the dispatch (:mod:`slungload.control.registry`).
    gains : ndarray
        The controller's gain array.
    cstate0 : ndarray
        The full controller state with the entries not in x (e.g. the MBA's "primed"
        flag) at their fixed values.
    c_index : ndarray of int64, shape (nc,)
        Which entries of the controller state x carries.
    pm : ndarray
        The controller's model parameters.
    p : ndarray
        The plant's parameter array.
    dt : float
        Control period (s).
    nsub : int
        RK4 steps per period.
    x_next : ndarray, shape (16 + nc,)
        Output: the augmented state one period later.
    """
    y = x[:N_STATE].copy()
    c = cstate0.copy()
    nc = c_index.shape[0]
    for i in range(nc):
        c[c_index[i]] = x[N_STATE + i]
    Uc = np.empty(4)
    controller_update(kind, t, y, ref, gains, c, pm, dt, Uc)
    Ua = np.empty(4)
    saturate_into(Uc, p, Ua)
    hold(model, t, y, Ua, ZERO_ROW, p, dt / nsub, nsub, work_arrays(y.shape[0]), False)
    for i in range(N_STATE):
        x_next[i] = y[i]
    for i in range(nc):
        x_next[N_STATE + i] = c[c_index[i]]


@functools.cache
def _step_for(model: int, kind: int) -> Callable:
    """:func:`closed_loop_step` compiled for one model and one controller, their codes
    constants: the linearisation compiles only their kernels (cached, per pair)."""

    @njit(cache=True, error_model="numpy")
    def step(x: np.ndarray, ref: np.ndarray, gains: np.ndarray, cstate0: np.ndarray,
             c_index: np.ndarray, pm: np.ndarray, p: np.ndarray, dt: float, nsub: int,
             x_next: np.ndarray) -> None:
        closed_loop_step(model, x, 0.0, ref, kind, gains, cstate0, c_index, pm, p, dt, nsub,
                         x_next)

    return step


@functools.cache
def _hold_for(model: int) -> Callable:
    """:func:`slungload.sim.kernels.hold` compiled for one model, its code a constant."""

    @njit(cache=True, error_model="numpy")
    def held(t: float, y: np.ndarray, Ua: np.ndarray, d: tuple, p: np.ndarray, h: float,
             nsub: int, work: tuple, check: bool) -> None:
        hold(model, t, y, Ua, d, p, h, nsub, work, check)

    return held


@dataclass
class HoverMap:
    """The closed-loop map at a hover, callable as ``F(x) -> x_next`` (Python-level).

    Parameters
    ----------
    fn : callable
        ``fn(x) -> x_next`` over one control period.
    x0 : ndarray, shape (16 + nc,)
        The hover (augmented state: ``[q, q_dot]`` in SI and rad, then the nc controller
        memory entries).
    names : tuple of str
        Names of the augmented state's entries.
    controller : Controller
        The controller in the loop.
    """

    fn: Callable[[np.ndarray], np.ndarray]
    x0: np.ndarray
    names: tuple[str, ...]
    controller: Controller

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """The augmented state one period after x.

        Parameters
        ----------
        x : ndarray, shape (16 + nc,)
            Augmented state, laid out as ``x0`` (SI, rad).

        Returns
        -------
        ndarray, shape (16 + nc,)
            ``fn(x)``: the augmented state one control period later.
        """
        return self.fn(x)


def _make_controller(params: Params, controller: str | Controller | object,
                     gains: str | Gains) -> Controller:
    if isinstance(controller, str):  # the registry says what is allowed
        return controllers.make_controller(controller.strip().lower(), params, gains)
    return controllers.as_controller(controller)


def hover_map(params: Params, controller: str | Controller | object,
              gains: str | Gains, position: Sequence[float], dt: float,
              model: str, substeps: int) -> HoverMap:
    """Build the one-period map of the closed loop at a hover and its equilibrium.

    Parameters
    ----------
    params : Params
        The plant (and the controller's model of it, for a named controller).
    controller : str or Controller
        A registered controller by name, or any controller.
    gains : str or Gains
        Gains of a named controller.
    position : array_like, shape (3,)
        Hover position (m); yaw 0.
    dt : float
        Control period (s).
    model : str
        A registered plant model.
    substeps : int
        RK4 steps per control period.

    Returns
    -------
    HoverMap
        The map, its fixed point and the state names.
    """
    require_current()
    require_params(params)
    mcode = models.model_code(models.model_class(model))
    dt = check.positive("dt", dt, "s")
    nsub = check.integer("substeps", substeps, 1)
    pos = as_vector("position", position, 3)
    p = params.to_array()
    ref = np.zeros(12)
    ref[0:3] = pos  # hover: at rest at pos, yaw 0
    ctrl = _make_controller(params, controller, gains)
    ctrl.set_control_period(dt)
    ctrl.reset()
    form = controllers.compiled_form(ctrl)
    y0 = np.zeros(N_STATE)
    y0[0:3] = pos

    if form is not None:
        kind, comp = form
        c0, c_index, c_names = type(ctrl).memory(comp.gains)
        gains_a = np.ascontiguousarray(comp.gains, dtype=float)
        pm = np.ascontiguousarray(comp.model_params, dtype=float)

        step = _step_for(mcode, kind)

        def fn(x: np.ndarray) -> np.ndarray:
            out = np.empty(x.shape[0])
            step(np.ascontiguousarray(x, dtype=float), ref, gains_a, c0, c_index, pm, p, dt,
                 nsub, out)
            return out

        x0 = np.concatenate([y0, np.zeros(c_index.shape[0])])
        return HoverMap(fn, x0, STATE_NAMES + c_names, ctrl)

    # A Python controller: call it from Python on a fresh copy each time (memoryless).
    base = ctrl
    work = work_arrays(N_STATE)
    hold_for = _hold_for(mcode)

    def fn_py(x: np.ndarray) -> np.ndarray:
        c = copy.deepcopy(base)
        y = np.array(x[:N_STATE], dtype=float)
        Uc = np.asarray(c.update(0.0, y.copy(), ReferenceSample(0.0, ref.copy())),
                        dtype=float)
        if Uc.shape != (4,):
            raise ValueError(f"controller {base.name!r}: update() must return 4 numbers "
                             f"[U1..U4], got shape {Uc.shape}")
        Ua = np.empty(4)
        saturate_into(np.ascontiguousarray(Uc), p, Ua)
        hold_for(0.0, y, Ua, ZERO_ROW, p, dt / nsub, nsub, work, False)
        return y

    return HoverMap(fn_py, y0, STATE_NAMES, ctrl)


def central_jacobian(f: Callable[[np.ndarray], np.ndarray], x0: np.ndarray,
                     eps: float) -> np.ndarray:
    """The Jacobian of f at x0 by central differences.

    Parameters
    ----------
    f : callable
        ``f(x) -> ndarray`` of the same length as x.
    x0 : ndarray, shape (n,)
        Where to differentiate.
    eps : float
        Step, in the units of each entry of x.

    Returns
    -------
    ndarray, shape (n, n)
        ``J[:, j] = (f(x0 + eps e_j) - f(x0 - eps e_j)) / (2 eps)``.
    """
    n = x0.shape[0]
    J = np.empty((n, n))
    for j in range(n):
        xp = x0.copy()
        xm = x0.copy()
        xp[j] += eps
        xm[j] -= eps
        J[:, j] = (f(xp) - f(xm)) / (2.0 * eps)
    return J
