"""Input shaping: impulse-train shapers (ZV, ZVD, ..., EI family) and shaped references.

>>> from slungload import shaping
>>> sh = shaping.design("zvd", cable_length=1.0)      # paper eqs. 37 to 39
>>> ref = shaping.shape(trajectory, sh)                # paper eqs. 40 to 42  # doctest: +SKIP

Modules: :mod:`~slungload.shaping.base` (the :class:`Shaper` value, residual vibration and
the contract of a shaper kind), :mod:`~slungload.shaping.zv_family` (ZV, ZVD, ZVDD, ZVDDD,
MZV), :mod:`~slungload.shaping.ei_family` (EI, 2-hump and 3-hump EI),
:mod:`~slungload.shaping.registry` (the kinds, :func:`design`, specs such as
``"ei(v_tol=0.02)"``), :mod:`~slungload.shaping.template` (start here to add a kind) and
:mod:`~slungload.shaping.apply` for shaping a :class:`~slungload.trajectories.Trajectory`.
:mod:`~slungload.shaping.shapers` re-exports the first four for compatibility.
"""

from slungload.shaping.apply import ShapedTrajectory, shape
from slungload.shaping.base import (
    Shaper,
    ShaperError,
    ShaperKind,
    insensitivity,
    residual_vibration,
    sensitivity_curve,
)
from slungload.shaping.registry import (
    KINDS,
    REGISTRY,
    canonical_kind,
    design,
    design_from_spec,
    parse_spec,
)

__all__ = [
    "KINDS",
    "REGISTRY",
    "ShapedTrajectory",
    "Shaper",
    "ShaperError",
    "ShaperKind",
    "canonical_kind",
    "design",
    "design_from_spec",
    "insensitivity",
    "parse_spec",
    "residual_vibration",
    "sensitivity_curve",
    "shape",
]
