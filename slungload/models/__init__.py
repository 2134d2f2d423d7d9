"""Plant models of the quadrotor with a swing load (the contract: :mod:`slungload.models.base`).

- :class:`NewtonEulerModel`: Newton's and Euler's laws by hand, in vector form.
- :class:`LagrangeModel`: derived from the Lagrangian with SymPy, generated numba code.

The two are independent and checked against each other (``slungload verify`` and the tests).
"""

from slungload.models.base import Model
from slungload.models.lagrange import LagrangeModel
from slungload.models.newton_euler import NewtonEulerModel
from slungload.models.registry import MODELS, model_class, model_code
from slungload.models.state import TAUT_CABLE, StateLayout

__all__ = ["MODELS", "LagrangeModel", "Model", "NewtonEulerModel", "StateLayout", "TAUT_CABLE",
           "model_class", "model_code"]
