"""The trajectories scenario files can name, and the factory that builds one by name.

To register a new trajectory, import its class here and add one line to
:data:`TRAJECTORIES` (see :mod:`slungload.trajectories.base` for the contract it must
meet).
"""

from __future__ import annotations

import inspect
from typing import Any

from slungload import validation as check
from slungload.trajectories.base import Trajectory, TrajectoryError
from slungload.trajectories.paths import LineCurveLine, Square
from slungload.trajectories.simple import Circle, Hover, Linear, TakeOff
from slungload.trajectories.waypoints import MinimumSnap, Waypoints

__all__ = ["TRAJECTORIES", "make_trajectory"]

#: Trajectory classes by the name scenario files use.
TRAJECTORIES: dict[str, type[Trajectory]] = {
    "hover": Hover,
    "takeoff": TakeOff,
    "linear": Linear,
    "circle": Circle,
    "line_curve_line": LineCurveLine,
    "square": Square,
    "waypoints": Waypoints,
    "minimum_snap": MinimumSnap,
}


def make_trajectory(kind: str, **kwargs: Any) -> Trajectory:
    """Build a trajectory by name.

    Parameters
    ----------
    kind : str
        A key of :data:`TRAJECTORIES` (compared by :func:`slungload.validation.name_key`:
        case, spaces and hyphens do not matter).
    **kwargs
        Constructor arguments of that class (SI units, see each class).

    Returns
    -------
    Trajectory
        The constructed trajectory.

    Raises
    ------
    ValueError
        (:class:`TrajectoryError`) for an unknown kind, an unknown or missing keyword, or
        an argument out of range; the one-line message names it.
    """
    known = ", ".join(TRAJECTORIES)
    if not isinstance(kind, str):
        raise TrajectoryError(
            f"kind = {check.show(kind)}: must be a trajectory name, one of {known}"
        )
    key = check.name_key(kind)
    if key not in TRAJECTORIES:
        raise TrajectoryError(f"kind = {check.show(kind)}: unknown trajectory; known are {known}")
    cls = TRAJECTORIES[key]
    sig = inspect.signature(cls)
    allowed = list(sig.parameters)
    for name in kwargs:
        if name not in sig.parameters:
            raise TrajectoryError(
                f"{key}: unknown keyword {check.show(name)}; allowed are {', '.join(allowed)}"
            )
    try:
        sig.bind(**kwargs)
    except TypeError as exc:
        raise TrajectoryError(f"{key}: {exc}; allowed keywords are {', '.join(allowed)}") \
            from None
    return cls(**kwargs)
