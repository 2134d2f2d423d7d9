"""The registered controllers: name -> class. Adding a controller is one line here.

:data:`CONTROLLERS` holds the feedback controllers a user picks by name (TOML
``[controller] kind``, ``--controller``, :func:`slungload.run_scenario`,
``slungload modes``); each is built as ``cls(params, gains, dt)``. :data:`COMPILED` is
every controller kind the compiled loop runs, in the order of their integer codes: the
open-loop schedule first, then the compiled controllers of :data:`CONTROLLERS`. After
adding a line, regenerate the compiled dispatch with ``python -m slungload.sim.dispatch``
(a test fails while it is out of date); append, never reorder.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

from slungload.control.base import (
    CompiledController,
    CompiledKind,
    CompiledLoopController,
    Controller,
    FunctionController,
)
from slungload.control.gains import GainError, Gains
from slungload.control.open_loop import ConstantCommand, OpenLoopSchedule
from slungload.params import Params
from slungload.validation import load_classes, lookup, show

__all__ = ["CONTROLLERS", "COMPILED", "controller_class", "make_controller", "make_gains",
           "compiled_code", "compiled_form", "as_controller"]

#: Controllers by name, in the order the command line lists them: "module:Class".
CONTROLLERS: dict[str, type[CompiledLoopController]] = load_classes({
    "mba": "slungload.control.model_based:ModelBasedController",
    "pid": "slungload.control.pid:PIDController",
    "swing_damping": "slungload.control.swing_damping:SwingDampingController",
    "lqr": "slungload.control.lqr:LQRController",
    "geometric": "slungload.control.geometric:GeometricController",
})

#: Every compiled kind, in code order (code = position).
COMPILED: tuple[type[CompiledKind], ...] = (OpenLoopSchedule, *CONTROLLERS.values())


def controller_class(name: str) -> type[CompiledLoopController]:
    """The controller class registered under ``name``.

    Parameters
    ----------
    name : str
        A key of :data:`CONTROLLERS`.

    Returns
    -------
    type
        The controller class.

    Raises
    ------
    ValueError
        For an unknown name, listing the known ones.
    """
    return CONTROLLERS[lookup("controller", name, CONTROLLERS)]


def make_gains(name: str, gains: str | dict | Gains = "tuned") -> Gains:
    """The gains object for a registered controller.

    Parameters
    ----------
    name : str
        A key of :data:`CONTROLLERS`.
    gains : str, dict or Gains
        A preset name, a table of gain fields (the others keep their defaults), or a
        ready gains object of the controller's class.

    Returns
    -------
    Gains
        Validated gains of the controller's ``gains_class``.

    Raises
    ------
    GainError
        For an unknown preset or field, a value out of range, or gains of another
        controller; the message names it.
    """
    ctrl = controller_class(name)
    cls = ctrl.gains_class
    if isinstance(gains, str):
        return cls.preset(lookup(f"gains preset of {ctrl.name}", gains, cls.PRESETS,
                                 error=GainError))
    if isinstance(gains, Gains):
        if not isinstance(gains, cls):
            raise GainError(f"{type(gains).__name__} given for controller {name!r}")
        return gains
    if not isinstance(gains, dict):
        raise GainError(f"gains = {show(gains)}: expected a preset name, a table of gains or "
                        f"{cls.__name__}")
    allowed = [f.name for f in dataclasses.fields(cls)]
    for key in gains:
        if key not in allowed:
            raise GainError(f"unknown gain {show(key)} for {name}; allowed are "
                            + ", ".join(allowed))
    return cls(**gains)


def make_controller(name: str, params: Params, gains: Any = "tuned",
                    dt: float = 1e-3) -> Controller:
    """Build a registered controller.

    Parameters
    ----------
    name : str
        A key of :data:`CONTROLLERS`.
    params : Params
        The controller's model of the plant.
    gains : str, dict or Gains
        As for :func:`make_gains`.
    dt : float
        Control period (s) it assumes; :func:`slungload.simulate` sets it again.

    Returns
    -------
    Controller
        The controller.
    """
    return controller_class(name)(params, make_gains(name, gains), dt=dt)


def compiled_code(step: Callable) -> int | None:
    """A compiled update's integer code in the dispatch, or None if it is not registered.

    Parameters
    ----------
    step : callable
        A compiled controller update (the ``step`` of a
        :class:`~slungload.control.base.CompiledKind`).

    Returns
    -------
    int or None
        Its position in :data:`COMPILED`; None if no registered kind has it (the
        simulator then calls the controller from Python).
    """
    for code, cls in enumerate(COMPILED):
        if cls.step is step:
            return code
    return None


def compiled_form(ctrl: Controller) -> tuple[int, CompiledController] | None:
    """How the compiled loop runs a controller, if it can.

    Parameters
    ----------
    ctrl : Controller
        Any controller.

    Returns
    -------
    tuple (int, CompiledController) or None
        Its code in the dispatch and its description; None for a controller that runs
        from Python (no compiled form, or an update that is not registered).
    """
    comp = ctrl.compiled()
    if comp is None:
        return None
    code = compiled_code(comp.step)
    return None if code is None else (code, comp)


def as_controller(obj: object) -> Controller:
    """Turn what a user passes as a controller into a :class:`Controller`.

    Parameters
    ----------
    obj : Controller, callable, or array_like of shape (4,)
        A controller, a function ``f(t, state, ref) -> U``, or a constant command.

    Returns
    -------
    Controller
    """
    if isinstance(obj, Controller):
        return obj
    if callable(obj):
        return FunctionController(obj)
    if obj is None:
        raise ValueError("controller: required (a Controller, a function or a constant U)")
    return ConstantCommand(obj)
