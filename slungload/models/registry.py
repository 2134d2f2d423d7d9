"""The registered plant models: name -> class. Adding a model is one line here.

After adding a line, regenerate the simulator's compiled dispatch with
``python -m slungload.sim.dispatch`` (a test fails while it is out of date). The order
fixes each model's integer code in the compiled loop; append, never reorder.
"""

from __future__ import annotations

from slungload.models.base import Model
from slungload.validation import load_classes, lookup

__all__ = ["MODELS", "model_class", "model_code"]

#: Registered models, in code order: "module:Class".
MODELS: dict[str, type[Model]] = load_classes({
    "newton_euler": "slungload.models.newton_euler:NewtonEulerModel",
    "lagrange": "slungload.models.lagrange:LagrangeModel",
    "newton_euler_winch": "slungload.models.winch:NewtonEulerWinchModel",
    "lagrange_winch": "slungload.models.winch:LagrangeWinchModel",
})


def model_class(name: str) -> type[Model]:
    """The model class registered under ``name``.

    Parameters
    ----------
    name : str
        A key of :data:`MODELS`.

    Returns
    -------
    type
        The :class:`~slungload.models.base.Model` subclass.

    Raises
    ------
    ValueError
        For an unknown name, listing the known ones.
    """
    return MODELS[lookup("model", name, MODELS)]


def model_code(model: Model | type[Model]) -> int:
    """The integer code of a model in the compiled dispatch (its registry position).

    Parameters
    ----------
    model : Model or Model subclass
        A registered model or its class.

    Returns
    -------
    int
        Its position in :data:`MODELS`.

    Raises
    ------
    ValueError
        If the model's class is not registered.
    """
    cls = model if isinstance(model, type) else type(model)
    for code, registered in enumerate(MODELS.values()):
        if registered is cls:
            return code
    raise ValueError(f"model {cls.__name__}: not registered in slungload.models.registry; "
                     "add it there and run python -m slungload.sim.dispatch")
