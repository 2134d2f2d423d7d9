"""slungload: a quadrotor carrying a cable-suspended load (Sadr, Moosavian, Zarafshan 2014).

The public names::

    import slungload as sl
    p = sl.Params.sadr2014()
    ne, lag = sl.NewtonEulerModel(p), sl.LagrangeModel(p)
    res = sl.simulate(ne, sl.ModelBasedController(p), sl.trajectories.Circle(), 40.0)
"""

__version__ = "0.1.0"

# The public names, each imported on first use (PEP 562): ``import slungload`` defines no
# compiled function and so leaves numba's target uninitialised, which lets the command
# line choose numba's vector width before anything compiles (slungload._vector_width),
# and loads neither matplotlib nor the simulator until they are needed.
_NAMES = {
    "Controller": "slungload.control.base",
    "ReferenceSample": "slungload.control.base",
    "MBAGains": "slungload.control.model_based",
    "ModelBasedController": "slungload.control.model_based",
    "ConstantCommand": "slungload.control.open_loop",
    "OpenLoopSchedule": "slungload.control.open_loop",
    "PIDController": "slungload.control.pid",
    "PIDGains": "slungload.control.pid",
    "Event": "slungload.events",
    "LagrangeModel": "slungload.models",
    "Model": "slungload.models",
    "NewtonEulerModel": "slungload.models",
    "LagrangeWinchModel": "slungload.models.winch",
    "NewtonEulerWinchModel": "slungload.models.winch",
    "Winch": "slungload.models.winch_servo",
    "ParamError": "slungload.params",
    "Params": "slungload.params",
    "SimResult": "slungload.results",
    "load_scenario": "slungload.scenario",
    "run_scenario": "slungload.scenario",
    "scenario_spec": "slungload.scenario",
    "FlightSpec": "slungload.sim",
    "flight_spec": "slungload.sim",
    "fly": "slungload.sim",
    "initial_state": "slungload.sim",
    "simulate": "slungload.sim",
    "windows": "slungload.sim",
    "Reference": "slungload.trajectories.base",
    "Trajectory": "slungload.trajectories.base",
    "report_page": "slungload.report.interactive",
}
#: Subpackages and modules reached as attributes (``sl.trajectories.Circle()``).
_MODULES = {"environment": "slungload.environment", "shaping": "slungload.shaping",
            "sweep": "slungload.sweep", "trajectories": "slungload.trajectories",
            "plots": "slungload.report.plots"}


def __getattr__(name: str) -> object:
    """A public name, or a submodule, imported on first use (see ``_NAMES``)."""
    import importlib

    if name in _NAMES:
        value = getattr(importlib.import_module(_NAMES[name]), name)
    elif name in _MODULES:
        value = importlib.import_module(_MODULES[name])
    else:
        try:
            value = importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"{__name__}.{name}":
                raise
            raise AttributeError(f"module 'slungload' has no attribute {name!r}") from None
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """The module's names, with those loaded on first use (tab completion shows them)."""
    return sorted({*globals(), *_NAMES, *_MODULES})


__all__ = [
    "ConstantCommand",
    "Controller",
    "Event",
    "FlightSpec",
    "LagrangeModel",
    "LagrangeWinchModel",
    "MBAGains",
    "Model",
    "ModelBasedController",
    "NewtonEulerModel",
    "NewtonEulerWinchModel",
    "OpenLoopSchedule",
    "PIDController",
    "PIDGains",
    "ParamError",
    "Params",
    "Reference",
    "ReferenceSample",
    "SimResult",
    "Trajectory",
    "Winch",
    "__version__",
    "flight_spec",
    "fly",
    "initial_state",
    "load_scenario",
    "run_scenario",
    "scenario_spec",
    "windows",
    "environment",
    "shaping",
    "simulate",
    "sweep",
    "trajectories",
]
