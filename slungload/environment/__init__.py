"""What pushes on the vehicle and the load from outside (the contract:
:mod:`slungload.environment.base`): wind (:mod:`~slungload.environment.wind`), turbulence
(:mod:`~slungload.environment.turbulence`), impacts
(:mod:`~slungload.environment.impacts`), the registry and the template. ``simulate`` takes
them as ``disturbances``; a calm run's external-input row is zero.
"""

from slungload.environment.base import N_D, Disturbance, row_at, zero_rows
from slungload.environment.impacts import ForcePulse, Impulse
from slungload.environment.registry import DISTURBANCES, make_disturbance
from slungload.environment.turbulence import Dryden
from slungload.environment.wind import ConstantWind, Gust

__all__ = ["DISTURBANCES", "Disturbance", "N_D", "row_at", "zero_rows", "make_disturbance",
           "ConstantWind", "Gust", "Dryden", "Impulse", "ForcePulse"]
