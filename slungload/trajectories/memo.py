"""A trajectory that remembers its last samples, for runs that share one.

The runs of a study fly the same scenario's trajectory again and again on the same grid
of control instants, and computing the samples (39,001 for the square) is a large share
of a run's time beside its compiled flight. :class:`Remembered` wraps a trajectory,
samples it as the wrapped one does and keeps its last samplings, keyed by their exact
times, so that a run on a grid already sampled takes the samples as they are. A shaped
reference samples its base at one shifted grid per impulse, each remembered too.

What it keeps is bounded twice: at most :data:`KEEP` samplings, and at most
:data:`KEEP_BYTES` of them (the oldest go first); a sampling of fewer than
:data:`MIN_SAMPLES` instants (a start, a single time) or of more than ``KEEP_BYTES`` is
computed and not kept. A copy or a pickle of it keeps nothing. It is safe to share
between threads.

The samples it gives back are the wrapped trajectory's own, float for float, made
read-only: they are shared by every run that asks for the same times, so nobody may
change them (a caller that wants to needs a copy, as :meth:`Reference.packed` makes one).
The wrapped trajectory must not change after it is wrapped: what is remembered would
no longer be what it gives (:mod:`slungload.sweep` wraps the scenarios it reads once per
process and never changes).
"""

from __future__ import annotations

import copy
import threading
from collections import OrderedDict
from typing import Any

import numpy as np

from slungload.trajectories.base import Reference, Trajectory

__all__ = ["Remembered", "KEEP", "KEEP_BYTES", "MIN_SAMPLES"]

#: Samplings kept at most: a shaped reference with five impulses samples its base at five
#: grids.
KEEP = 8
#: Bytes of samples kept at most (each instant takes 13 floats and its key 1).
KEEP_BYTES = 64 * 2**20
#: Samplings of fewer instants are computed afresh (they cost less than they would take).
MIN_SAMPLES = 64
_FIELDS = ("t", "pos", "vel", "acc", "yaw", "yaw_rate", "yaw_acc")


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
        self._start_keeping()

    def _start_keeping(self) -> None:
        self._kept: OrderedDict[bytes, Reference] = OrderedDict()
        self._bytes = 0
        self._lock = threading.Lock()

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__") or name in ("inner", "_kept", "_bytes", "_lock"):
            raise AttributeError(name)
        return getattr(self.inner, name)

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        for name in ("_kept", "_bytes", "_lock"):
            state.pop(name, None)
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._start_keeping()

    def __copy__(self) -> Remembered:
        return Remembered(self.inner)

    def __deepcopy__(self, memo: dict) -> Remembered:
        return Remembered(copy.deepcopy(self.inner, memo))

    def _evaluate(self, t: np.ndarray) -> Reference:
        size = t.size * 8 * (len(_FIELDS) + 7)  # t, 3 x 3 columns, 3 yaws and the key
        if t.size < MIN_SAMPLES or size > KEEP_BYTES:
            return self.inner.evaluate(t)
        key = t.tobytes()
        with self._lock:
            ref = self._kept.get(key)
            if ref is not None:
                self._kept.move_to_end(key)
                return ref
        got = self.inner.evaluate(t)
        fields = {name: np.array(getattr(got, name), dtype=float) for name in _FIELDS}
        for a in fields.values():
            a.setflags(write=False)
        ref = Reference(**fields)
        with self._lock:
            if key not in self._kept:
                self._kept[key] = ref
                self._bytes += size
            while len(self._kept) > KEEP or self._bytes > KEEP_BYTES:
                old, _ = self._kept.popitem(last=False)
                self._bytes -= len(old) * (len(_FIELDS) + 7)
        return ref

    def __repr__(self) -> str:
        return repr(self.inner)
