"""A re-export, for imports that name this module: :class:`Reference` and
:class:`Trajectory` live in :mod:`slungload.trajectories.base`.

``from slungload.reference import Reference, Trajectory, REF_WIDTH`` keeps working; new
code imports them from :mod:`slungload.trajectories`.
"""

from __future__ import annotations

from slungload.trajectories.base import REF_WIDTH, Reference, Trajectory

__all__ = ["Reference", "Trajectory", "REF_WIDTH"]
