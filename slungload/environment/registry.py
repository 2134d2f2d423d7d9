"""The registered disturbances (wind, gusts, turbulence, impacts): name -> class.

Adding one is one line here (copy :mod:`slungload.environment.template` to write it).
None is registered yet: every run is calm.
"""

from __future__ import annotations

from slungload.environment.base import Disturbance

__all__ = ["DISTURBANCES"]

#: Disturbances by the name a scenario file gives.
DISTURBANCES: dict[str, type[Disturbance]] = {}
