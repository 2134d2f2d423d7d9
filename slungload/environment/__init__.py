"""What pushes on the vehicle and the load from outside (the contract:
:mod:`slungload.environment.base`). Empty today but for the contract, the template and the
registry: every run is calm, the external-input row is zero.
"""

from slungload.environment.base import N_D, Disturbance, row_at, zero_rows
from slungload.environment.registry import DISTURBANCES

__all__ = ["DISTURBANCES", "Disturbance", "N_D", "row_at", "zero_rows"]
