"""The controller contract: what the simulator calls at the control rate.

A controller maps ``(t, state, reference sample)`` to the command ``U = [U1, U2, U3, U4]``
(thrust in N along body z, body torques in N m). The simulator holds each command for one
control period (zero-order hold) and applies the rotor limits to it. Three ways in:

- **A function** ``f(t, state, ref) -> U``, or a :class:`Controller` subclass with
  :meth:`Controller.update` (and :meth:`Controller.reset` if it keeps state). The simulator
  calls it from Python once per control period; the plant is still integrated by
  compiled code.
- **A compiled controller** runs inside the compiled loop, with no Python per step. To
  add one (copy :mod:`slungload.control.template`):

  1. Write its gains as a dataclass deriving from :class:`~slungload.control.gains.Gains`
     (fields, per-axis ``TRIPLES``, ``PRESETS`` with at least ``"tuned"``, and
     ``to_array(params)`` laid out by module-level ``G_*`` indices).
  2. Write its update as a numba function
     (``@njit(cache=True, error_model="numpy", inline="always")``, inlined into the loop)
     ``update(t, y, ref, gains, cstate, pm, dt, U) -> None``: ``t`` time (s); ``y`` the
     measured state (read it by the named indices of :mod:`slungload.models.state`,
     never by numbers); ``ref`` the packed reference row (indices ``R_*`` of
     :mod:`slungload.trajectories.base`); ``gains`` the array of step 1; ``cstate`` its
     memory (integrators, previous set-points), updated in place; ``pm`` the parameter
     array of the controller's *own* model of the plant (``Params.to_array()``, which a
     robustness study may make differ from the plant's); ``dt`` the control period (s);
     ``U`` the output command (N, N m), written in place.
  3. Subclass :class:`CompiledLoopController` with ``name``, ``gains_class``,
     ``state_size`` (length of ``cstate``) and ``step = staticmethod(update)``; if its
     memory affects the command, override :meth:`CompiledKind.memory` so that the
     linearisation (:mod:`slungload.analysis`) carries it in the state.
  4. Add one line to :mod:`slungload.control.registry` and regenerate the compiled
     dispatch with ``python -m slungload.sim.dispatch`` (a test fails while it is out of
     date). It is then reachable by name from TOML (``[controller] kind``), the command
     line (``--controller``), :func:`slungload.run_scenario` and ``slungload modes``.

What the simulator guarantees: :meth:`Controller.set_control_period` then
:meth:`Controller.reset` before a run; then one call per control instant ``t_k = k dt``,
in order, with the state measured exactly (no noise, no delay) and already checked to be
finite and away from the coordinates' singularities.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from slungload.models.state import N_STATE
from slungload.params import require_params
from slungload.trajectories.base import R_ACC, R_POS, R_VEL, R_YAW, R_YAW_ACC, R_YAW_RATE
from slungload.validation import as_vector

__all__ = [
    "Controller",
    "FunctionController",
    "ReferenceSample",
    "CompiledController",
    "CompiledKind",
    "CompiledLoopController",
]


@dataclass(frozen=True)
class CompiledController:
    """How a built-in controller runs inside the compiled loop.

    Parameters
    ----------
    step : callable
        The compiled update; its position in :data:`slungload.control.registry.COMPILED`
        is its code in the compiled dispatch.
    gains : ndarray
        Gains and settings, layout owned by the controller's module.
    state : ndarray
        Internal state (integrators, previous errors), mutated by the loop.
    model_params : ndarray
        The parameter array of the controller's own model of the plant.
    """

    step: Callable
    gains: np.ndarray
    state: np.ndarray
    model_params: np.ndarray


class ReferenceSample:
    """The reference at one instant, as the controller sees it.

    Parameters
    ----------
    t : float
        Time (s).
    row : ndarray, shape (12,)
        The packed form (see :class:`slungload.trajectories.base.Reference`), kept as
        given (not copied).

    Attributes
    ----------
    pos, vel, acc : ndarray, shape (3,)
        Desired position (m), velocity (m/s), acceleration (m/s^2): views of ``row``.
    yaw, yaw_rate, yaw_acc : float
        Desired yaw (rad) and its rates (rad/s, rad/s^2).
    """

    __slots__ = ("t", "row")

    def __init__(self, t: float, row: np.ndarray) -> None:
        self.t = t
        self.row = row

    @property
    def pos(self) -> np.ndarray:
        return self.row[R_POS:R_POS + 3]

    @property
    def vel(self) -> np.ndarray:
        return self.row[R_VEL:R_VEL + 3]

    @property
    def acc(self) -> np.ndarray:
        return self.row[R_ACC:R_ACC + 3]

    @property
    def yaw(self) -> float:
        return float(self.row[R_YAW])

    @property
    def yaw_rate(self) -> float:
        return float(self.row[R_YAW_RATE])

    @property
    def yaw_acc(self) -> float:
        return float(self.row[R_YAW_ACC])


class Controller:
    """Base class of controllers.

    Subclasses implement :meth:`update`; those with internal state also :meth:`reset`.
    """

    #: Short name used in results and file names.
    name: str = "custom"

    def reset(self) -> None:
        """Clear internal state (integrators); the simulator calls it before each run."""

    def set_control_period(self, dt: float) -> None:
        """Told by the simulator, before :meth:`reset`, the control period dt (s).

        Does nothing here; a controller whose update depends on the period overrides it.

        Parameters
        ----------
        dt : float
            Control period (s).
        """

    def update(self, t: float, state: np.ndarray, ref: ReferenceSample) -> np.ndarray:
        """The command for the next control period.

        Parameters
        ----------
        t : float
            Time (s).
        state : ndarray, shape (16,)
            ``[q, q_dot]`` measured (SI, rad).
        ref : ReferenceSample
            The reference at t.

        Returns
        -------
        array_like, shape (4,)
            ``[U1 (N), U2, U3, U4 (N m)]``.
        """
        raise NotImplementedError

    def compiled(self) -> CompiledController | None:
        """A description for the compiled loop, or None to be called from Python.

        Returns
        -------
        CompiledController or None
            None here: a plain controller runs from Python.
        """
        return None


class FunctionController(Controller):
    """Wrap a plain function ``f(t, state, ref) -> U`` as a controller.

    Parameters
    ----------
    fn : callable
        ``fn(t (s), state (16,), ref (ReferenceSample)) -> U (4,)``.
    name : str
        Name for results.
    """

    def __init__(self, fn: Callable, name: str = "function") -> None:
        if not callable(fn):
            raise ValueError(f"controller: expected a callable, got {type(fn).__name__}")
        self.fn = fn
        self.name = name

    def update(self, t: float, state: np.ndarray, ref: ReferenceSample) -> np.ndarray:
        """The command for the next control period: ``fn(t, state, ref)``.

        Parameters
        ----------
        t : float
            Time (s).
        state : ndarray, shape (16,)
            ``[q, q_dot]`` measured (SI, rad).
        ref : ReferenceSample
            The reference at t.

        Returns
        -------
        array_like, shape (4,)
            What ``fn`` returns, ``[U1 (N), U2, U3, U4 (N m)]``.
        """
        return self.fn(t, state, ref)


class CompiledKind(Controller):
    """A controller whose update is compiled, so that it runs inside the compiled loop.

    Subclasses set ``step`` (the compiled update, see the module contract) and
    ``state_size``, and fill ``_gains``, ``_state`` and ``_pm`` in their constructor.
    """

    #: The compiled update ``step(t, y, ref, gains, cstate, pm, dt, U)``.
    step: Callable
    #: Length of the controller's memory ``cstate``.
    state_size: int = 1
    dt: float = 1e-3
    _gains: np.ndarray
    _state: np.ndarray
    _pm: np.ndarray

    def reset(self) -> None:
        """Clear the memory (integrators, previous set-points)."""
        self._state[:] = 0.0

    def set_control_period(self, dt: float) -> None:
        """Set the control period.

        Parameters
        ----------
        dt : float
            Control period (s).
        """
        self.dt = float(dt)

    def update(self, t: float, state: np.ndarray, ref: ReferenceSample) -> np.ndarray:
        """The command for the next control period, from Python (same code as compiled).

        Parameters
        ----------
        t : float
            Time (s).
        state : ndarray, shape (16,)
            ``[q, q_dot]`` measured (SI, rad).
        ref : ReferenceSample
            The reference at t.

        Returns
        -------
        ndarray, shape (4,)
            ``[U1 (N), U2, U3, U4 (N m)]``.
        """
        U = np.empty(4)
        type(self).step(float(t), as_vector("state", state, N_STATE),
                        np.asarray(ref.row, dtype=float), self._gains, self._state, self._pm,
                        self.dt, U)
        return U

    def compiled(self) -> CompiledController:
        """The controller's description for the compiled loop.

        Returns
        -------
        CompiledController
            Its compiled update, gains, memory (shared, mutated by the loop) and model. An
            update that is not registered runs from Python, through :meth:`update`.
        """
        return CompiledController(type(self).step, self._gains, self._state, self._pm)

    @classmethod
    def memory(cls, gains: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
        """The memory at steady operation and the entries a linearisation must carry.

        Parameters
        ----------
        gains : ndarray
            The gains array (``to_array``), which may switch parts of the memory off.

        Returns
        -------
        c0 : ndarray, shape (state_size,)
            The memory's fixed value at a hover (flags set as in steady operation).
        index : ndarray of int64
            The entries of the memory that affect the command (carried in the state of the
            linearised closed loop).
        names : tuple of str
            Their names.
        """
        return np.zeros(max(cls.state_size, 1)), np.zeros(0, dtype=np.int64), ()


class CompiledLoopController(CompiledKind):
    """Shared body of the compiled feedback controllers (see the module contract).

    Subclasses set the class attributes ``name``, ``gains_class`` (a
    :class:`~slungload.control.gains.Gains` dataclass), ``state_size`` and ``step``.

    Parameters
    ----------
    params : Params
        The controller's model of the plant (it may differ from the plant's, for
        robustness studies).
    gains : gains object or str, optional
        Gains, or a preset name: ``"tuned"`` (default) or ``"paper"`` (Table 1).
    dt : float
        Control period (s) the controller assumes; :func:`slungload.simulate` sets it.
    """

    gains_class: type

    def __init__(self, params: object, gains: object = "tuned", dt: float = 1e-3) -> None:
        require_params(params)
        if isinstance(gains, str):
            gains = self.gains_class.preset(gains)
        if not isinstance(gains, self.gains_class):
            raise ValueError(f"gains: expected {self.gains_class.__name__} or a preset name, "
                             f"got {gains!r}")
        self.params = params
        self.gains = gains
        self.dt = float(dt)
        self._gains = gains.to_array(params)
        self._pm = params.to_array()
        self._state = np.zeros(self.state_size)

    def __repr__(self) -> str:
        return f"{type(self).__name__}(gains={self.gains!r}, dt={self.dt!r})"
