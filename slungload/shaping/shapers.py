"""Input shapers: a re-export of the public names of the modules below, for imports that
name ``slungload.shaping.shapers``.

New code should import from :mod:`slungload.shaping` or from:

- :mod:`slungload.shaping.base`: :class:`Shaper`, :class:`ShaperError`, :class:`OptionSpec`,
  :class:`ShaperKind`, :func:`residual_vibration`, :func:`sensitivity_curve`,
  :func:`insensitivity`, and the contract a shaper kind must meet;
- :mod:`slungload.shaping.zv_family`: ZV, ZVD, ZVDD, ZVDDD and MZV (closed forms);
- :mod:`slungload.shaping.ei_family`: EI, 2-hump EI and 3-hump EI;
- :mod:`slungload.shaping.registry`: :data:`REGISTRY`, :data:`KINDS`,
  :func:`canonical_kind`, :func:`design`, :func:`parse_spec`, :func:`design_from_spec`;
- :mod:`slungload.shaping.template`: a template for adding a shaper kind.
"""

from __future__ import annotations

from slungload.shaping.base import (
    G_STANDARD,  # noqa: F401 - importable from here (m/s^2), kept outside __all__
    OptionSpec,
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
    "Shaper",
    "ShaperError",
    "ShaperKind",
    "OptionSpec",
    "REGISTRY",
    "KINDS",
    "canonical_kind",
    "design",
    "design_from_spec",
    "parse_spec",
    "residual_vibration",
    "sensitivity_curve",
    "insensitivity",
]
