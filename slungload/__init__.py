"""slungload: a quadrotor carrying a cable-suspended load (Sadr, Moosavian, Zarafshan 2014).

The public names::

    import slungload as sl
    p = sl.Params.sadr2014()
    ne, lag = sl.NewtonEulerModel(p), sl.LagrangeModel(p)
    res = sl.simulate(ne, sl.ModelBasedController(p), sl.trajectories.Circle(), 40.0)
"""

__version__ = "0.1.0"

from slungload._compile_cache import configure as _configure_cache  # noqa: E402
from slungload._vector_width import configure as _configure_width  # noqa: E402

_configure_cache()  # before any compiled function is defined
_configure_width()  # (idem: numba reads its target's features once)

from slungload import environment, shaping, sweep, trajectories  # noqa: E402
from slungload.control.base import Controller, ReferenceSample  # noqa: E402
from slungload.control.model_based import MBAGains, ModelBasedController  # noqa: E402
from slungload.control.open_loop import ConstantCommand, OpenLoopSchedule  # noqa: E402
from slungload.control.pid import PIDController, PIDGains  # noqa: E402
from slungload.events import Event  # noqa: E402
from slungload.models import LagrangeModel, Model, NewtonEulerModel  # noqa: E402
from slungload.models.winch import LagrangeWinchModel, NewtonEulerWinchModel  # noqa: E402
from slungload.models.winch_servo import Winch  # noqa: E402
from slungload.params import ParamError, Params  # noqa: E402
from slungload.results import SimResult  # noqa: E402
from slungload.scenario import load_scenario, run_scenario  # noqa: E402
from slungload.sim import initial_state, simulate  # noqa: E402
from slungload.trajectories.base import Reference, Trajectory  # noqa: E402


def __getattr__(name: str) -> object:
    """``sl.plots`` (:mod:`slungload.report.plots`) and ``sl.report_page``
    (:func:`slungload.report.interactive.report_page`), imported on first use: matplotlib
    is not loaded by ``import slungload``."""
    if name == "plots":
        from slungload.report import plots

        return plots
    if name == "report_page":
        from slungload.report.interactive import report_page

        return report_page
    raise AttributeError(f"module 'slungload' has no attribute {name!r}")


def __dir__() -> list[str]:
    """The module's names, with those loaded on first use (tab completion shows them)."""
    return sorted({*globals(), "plots", "report_page"})


__all__ = [
    "ConstantCommand",
    "Controller",
    "Event",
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
    "initial_state",
    "load_scenario",
    "run_scenario",
    "environment",
    "shaping",
    "simulate",
    "sweep",
    "trajectories",
]
