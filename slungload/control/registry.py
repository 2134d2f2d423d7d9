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
from typing import Any

from slungload.control.base import CompiledKind, CompiledLoopController, Controller
from slungload.control.gains import GainError, Gains
from slungload.control.model_based import ModelBasedController
from slungload.control.open_loop import OpenLoopSchedule
from slungload.control.pid import PIDController
from slungload.params import Params

__all__ = ["CONTROLLERS", "COMPILED", "controller_class", "make_controller", "make_gains",
           "compiled_code"]

#: Controllers by name, in the order the command line lists them.
CONTROLLERS: dict[str, type[CompiledLoopController]] = {
    "mba": ModelBasedController,
    "pid": PIDController,
}

#: Every compiled kind, in code order (code = position).
COMPILED: tuple[type[CompiledKind], ...] = (
    OpenLoopSchedule,
    *(c for c in CONTROLLERS.values() if issubclass(c, CompiledKind)),
)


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
    if not isinstance(name, str) or name not in CONTROLLERS:
        raise ValueError(f"controller = {name!r}: allowed are " + ", ".join(CONTROLLERS))
    return CONTROLLERS[name]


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
    cls = controller_class(name).gains_class
    if isinstance(gains, str):
        return cls.preset(gains)
    if isinstance(gains, Gains):
        if not isinstance(gains, cls):
            raise GainError(f"{type(gains).__name__} given for controller {name!r}")
        return gains
    if not isinstance(gains, dict):
        raise GainError(f"gains = {gains!r}: expected a preset name, a table of gains or "
                        f"{cls.__name__}")
    allowed = [f.name for f in dataclasses.fields(cls)]
    for key in gains:
        if key not in allowed:
            raise GainError(f"unknown gain {key!r} for {name}; allowed are "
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


def compiled_code(cls: type) -> int | None:
    """A compiled kind's integer code in the dispatch, or None if it has none.

    Parameters
    ----------
    cls : type
        A :class:`~slungload.control.base.CompiledKind` subclass.

    Returns
    -------
    int or None
        The position in :data:`COMPILED` of the class or of its nearest registered base
        with the same compiled update (a
        :class:`~slungload.control.open_loop.ConstantCommand` is an open-loop schedule);
        None if there is none: the simulator then calls the controller from Python.
    """
    for base in cls.__mro__:
        if base in COMPILED and base.step is cls.step:
            return COMPILED.index(base)
    return None
