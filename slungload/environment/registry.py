"""The registered disturbances (wind, gusts, turbulence, impacts): name -> ``"module:Class"``.

Adding one is one line here (copy :mod:`slungload.environment.template` to write it).
"""

from __future__ import annotations

from slungload.environment.base import Disturbance
from slungload.validation import load_classes

__all__ = ["DISTURBANCES", "make_disturbance"]

#: Disturbances by the name a scenario file gives; the class's ``name`` is its key.
DISTURBANCES: dict[str, type[Disturbance]] = load_classes({
    "constant": "slungload.environment.wind:ConstantWind",
    "gust": "slungload.environment.wind:Gust",
    "dryden": "slungload.environment.turbulence:Dryden",
    "impulse": "slungload.environment.impacts:Impulse",
    "force": "slungload.environment.impacts:ForcePulse",
})


def make_disturbance(kind: str, **kwargs: object) -> Disturbance:
    """A registered disturbance by name.

    Parameters
    ----------
    kind : str
        A key of :data:`DISTURBANCES` (case, spaces and hyphens aside).
    **kwargs
        The class's arguments (SI units, see each class).

    Returns
    -------
    Disturbance
    """
    from slungload import validation as check

    cls = DISTURBANCES[check.lookup("kind", kind, DISTURBANCES)]
    try:
        return cls(**kwargs)
    except TypeError as exc:
        raise ValueError(f"{kind}: {exc}") from None
