"""A trajectory that remembers its last samples, for runs that share one.

The runs of a study fly the same scenario's trajectory again and again on the same grid
of control instants: the square's 39,001 samples cost more to compute (about 7 ms) than a
quarter of its flight. :class:`Remembered` wraps a trajectory, samples it as the wrapped
one does and keeps the last :data:`KEEP` samplings, keyed by their exact times, so that a
run on a grid already sampled takes the samples as they are. A shaped reference samples
its base at a few shifted grids, each remembered too.

The samples it gives back are the wrapped trajectory's own, float for float, made
read-only: they are shared by every run that asks for the same times, so nobody may
change them (a caller that wants to needs a copy, as :meth:`Reference.packed` makes one).
The wrapped trajectory must not change after it is wrapped: what is remembered would
no longer be what it gives (:func:`slungload.sweep` wraps the scenarios it reads once
per process and never changes).
"""

from __future__ import annotations

from collections import OrderedDict
from typing import Any

import numpy as np

from slungload.trajectories.base import Reference, Trajectory

__all__ = ["Remembered", "KEEP"]

#: Samplings remembered (the last ones used): a shaped reference with four impulses
#: samples its base at four grids.
KEEP = 8


class Remembered(Trajectory):
    """A trajectory that samples as ``inner`` does and remembers its last samplings.

    Parameters
    ----------
    inner : Trajectory
        The trajectory wrapped; it must not change afterwards.

    Attributes
    ----------
    inner : Trajectory
        The trajectory wrapped. Its other attributes (``rest_time``, ``duration``, a
        path's ``speed``...) are read through the wrapper.
    """

    def __init__(self, inner: Trajectory) -> None:
        if not isinstance(inner, Trajectory):
            raise TypeError(f"inner: expected a Trajectory, got {type(inner).__name__}")
        self.inner = inner
        self.rest_time = inner.rest_time
        self.duration = inner.duration
        self._kept: OrderedDict[bytes, Reference] = OrderedDict()

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__") or name in ("inner", "_kept"):
            raise AttributeError(name)
        return getattr(self.inner, name)

    def _evaluate(self, t: np.ndarray) -> Reference:
        key = t.tobytes()
        ref = self._kept.get(key)
        if ref is None:
            ref = self.inner.evaluate(t)
            fields = {name: np.array(getattr(ref, name), dtype=float)
                      for name in ("t", "pos", "vel", "acc", "yaw", "yaw_rate", "yaw_acc")}
            for a in fields.values():
                a.setflags(write=False)
            ref = Reference(**fields)
            self._kept[key] = ref
            if len(self._kept) > KEEP:
                self._kept.popitem(last=False)
        else:
            self._kept.move_to_end(key)
        return ref

    def __repr__(self) -> str:
        return repr(self.inner)
