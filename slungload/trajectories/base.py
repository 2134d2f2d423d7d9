"""The trajectory role: what a desired path is, and what a new one must implement.

A trajectory is the reference a controller follows: the desired quadrotor position,
velocity and acceleration, and the desired yaw with its first two derivatives, as
functions of time. Every trajectory, shaped or not, is a :class:`Trajectory`, sampled by
:meth:`Trajectory.evaluate` on a whole array of times at once (vectorised). This lets the
simulator sample the reference on its whole control grid before the compiled loop
starts, with no Python work per step.

What a new trajectory must implement
------------------------------------
A new trajectory is a subclass of :class:`Trajectory` (usually of :class:`_Described`,
which adds a ``repr`` built from the constructor arguments). The module
:mod:`slungload.trajectories.template` is a small working one to copy. It must:

1. Implement ``_evaluate(self, t: np.ndarray) -> Reference``. ``t`` is a 1-D float64
   array of N >= 1 finite times (s), in any order, possibly negative and possibly past
   :attr:`Trajectory.rest_time`. Return a :class:`Reference` of N samples: ``t`` itself,
   ``pos``, ``vel`` and ``acc`` of shape (N, 3) and ``yaw``, ``yaw_rate`` and
   ``yaw_acc`` of shape (N,), finite float arrays, newly allocated (not views of the
   trajectory's own attributes). :func:`_reference` fills absent yaw columns with
   zeros. Work on the whole array with numpy; no Python loop over the samples. A
   trajectory may instead fill :func:`_blank` in place (``ref.pos[:, 0] = ...``): its
   arrays are the columns of one packed array, from reused memory
   (:mod:`slungload.buffers`), which the simulator then flies without copying
   (:class:`~slungload.trajectories.simple.Circle` does). One whose temporaries are many
   fills it :data:`CHUNK` instants at a time with :func:`_chunked` (the piecewise paths and
   the waypoint splines do); its samples must then be sample by sample, so that the
   chunks give the whole.
2. Keep the columns consistent: ``vel`` is the time derivative of ``pos`` and ``acc`` that
   of ``vel``, ``yaw_rate`` that of ``yaw`` and ``yaw_acc`` that of ``yaw_rate``, wherever
   they are differentiable. Where the velocity steps (at a corner, or at a start from rest
   at full speed) there is no finite acceleration: report 0. Keep the yaw continuous
   (unwrapped): input shaping averages yaw samples, which fails across a +-pi wrap.
3. Be at rest outside the active interval: before it starts (t < 0, or its first time) it
   holds its initial point, and from :attr:`Trajectory.rest_time` on it holds its final
   point, with ``vel``, ``acc``, ``yaw_rate`` and ``yaw_acc`` exactly 0 and ``yaw``
   constant. Input shaping evaluates a trajectory at negative and shifted times, so this is
   required. :func:`_moving` gives the mask of the half-open active interval.
4. Set :attr:`Trajectory.rest_time` (s), the time from which the reference no longer moves
   (``inf``, the default, if it never stops), and :attr:`Trajectory.duration` (s), the
   suggested length of a flight along it (``inf`` by default), ``>= rest_time`` when
   ``rest_time`` is finite.
5. Use SI units and radians: positions in m, velocities in m/s, accelerations in m/s^2,
   times in s, angles in rad, rates in rad/s and rad/s^2; vectors in the world frame,
   z up (gravity along -z).
6. Check its constructor arguments with :mod:`slungload.validation`, passing
   ``error=TrajectoryError``, so that a bad argument raises a one-line
   :class:`TrajectoryError` (a ``ValueError``) naming the argument, the value received and
   what is allowed. Give keyword arguments defaults where there is a sensible one:
   scenario files build trajectories by name from keyword arguments.

What :meth:`Trajectory.evaluate` does around it: it turns a scalar or 1-D array_like of
times into a 1-D float64 array (a scalar gives N = 1) and raises ``ValueError`` (message
starting ``t:``) for any other shape or a non-finite time; then it returns what
``_evaluate`` returns, unchecked. The contract above is the subclass's to keep; the test of
the template in ``tests/test_trajectories.py`` shows how to check it.

How to register one
-------------------
1. Put the class in one module of :mod:`slungload.trajectories` named for what it holds
   (copy :mod:`slungload.trajectories.template`), or in an existing module if it belongs
   there.
2. In :mod:`slungload.trajectories.registry`, import it and add one line
   ``"name": Class`` to :data:`~slungload.trajectories.registry.TRAJECTORIES`. Scenario
   files then use ``kind = "name"`` with the constructor's keywords, which
   :func:`~slungload.trajectories.registry.make_trajectory` checks against its signature.
3. To make it public as ``slungload.trajectories.Class``, import it in
   ``slungload/trajectories/__init__.py`` and add it to ``__all__``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from slungload import buffers
from slungload import validation as check
from slungload.params import ParamError

__all__ = ["Reference", "Trajectory", "TrajectoryError", "REF_WIDTH", "R_POS", "R_VEL", "R_ACC",
           "R_YAW", "R_YAW_RATE", "R_YAW_ACC", "CHUNK"]

#: Columns of the packed reference array: pos(3), vel(3), acc(3), yaw, yaw_rate, yaw_acc.
REF_WIDTH = 12
#: First column of each block of the packed reference row (compile-time constants for
#: compiled controllers): position, velocity, acceleration (3 each), yaw and its rates.
R_POS, R_VEL, R_ACC, R_YAW, R_YAW_RATE, R_YAW_ACC = 0, 3, 6, 9, 10, 11
#: The sampled arrays of a :class:`Reference`, in the packed order.
_COLUMNS = ("pos", "vel", "acc", "yaw", "yaw_rate", "yaw_acc")


class TrajectoryError(ParamError):
    """A trajectory argument is out of its allowed range; the message names it."""


@dataclass(frozen=True)
class Reference:
    """A reference sampled at N times.

    Parameters
    ----------
    t : ndarray, shape (N,)
        Times (s).
    pos, vel, acc : ndarray, shape (N, 3)
        Desired quadrotor position (m), velocity (m/s) and acceleration (m/s^2), world frame.
    yaw, yaw_rate, yaw_acc : ndarray, shape (N,)
        Desired yaw (rad) and its first two derivatives (rad/s, rad/s^2).

    Attributes
    ----------
    block : ndarray, shape (N, 12) or None
        The packed array whose columns the six arrays above are, when :func:`_blank`
        made them so (not a constructor argument: ``dataclasses.replace`` drops it);
        :meth:`packed_view` gives it once it has checked that they still are.
    """

    t: np.ndarray
    pos: np.ndarray
    vel: np.ndarray
    acc: np.ndarray
    yaw: np.ndarray
    yaw_rate: np.ndarray
    yaw_acc: np.ndarray
    block: np.ndarray | None = field(default=None, init=False, repr=False, compare=False)

    def _shapes_checked(self) -> int:
        """N, once every array has its shape: (N,) or (N, 3), N from ``t``."""
        n = self.t.shape[0]
        for name in _COLUMNS:
            want = (n, 3) if name in ("pos", "vel", "acc") else (n,)
            got = np.shape(getattr(self, name))
            if got != want:
                raise ValueError(f"reference: {name} has shape {got}, expected {want} "
                                 f"(the {n} times of t)")
        return n

    def packed_view(self) -> np.ndarray | None:
        """The packed array this reference's arrays are the columns of, shared, not copied.

        Returns
        -------
        ndarray, shape (N, 12) or None
            :attr:`block`, if there is one and the six arrays are still its columns in
            :meth:`packed`'s order (float64, C-ordered, each where its columns are);
            None otherwise (then :meth:`packed` makes the array).
        """
        b = self.block
        n = self.t.shape[0]
        if (b is None or b.dtype != np.float64 or b.shape != (n, REF_WIDTH)
                or not b.flags.c_contiguous):
            return None
        cols = Reference.from_packed(self.t, b)  # b's columns, as packed() orders them
        for name in _COLUMNS:  # the same memory, shape, strides and type
            if (getattr(getattr(self, name), "__array_interface__", None)
                    != getattr(cols, name).__array_interface__):
                return None
        return b

    def packed(self, out: np.ndarray | None = None) -> np.ndarray:
        """All columns in one array (a new one, or ``out``).

        Parameters
        ----------
        out : ndarray, shape (N, 12), optional
            A float64 array to write them into (it is returned).

        Returns
        -------
        ndarray, shape (N, 12)
            Columns pos (m), vel (m/s), acc (m/s^2), yaw (rad), yaw_rate (rad/s) and
            yaw_acc (rad/s^2), in that order (:data:`REF_WIDTH` columns).

        Raises
        ------
        ValueError
            If ``out`` is not a float64 array of shape (N, 12), or an array of this
            reference has not its shape ((N, 3) or (N,), N the number of times).
        """
        n = self._shapes_checked()
        if out is None:
            out = np.empty((n, REF_WIDTH))
        elif out.shape != (n, REF_WIDTH) or out.dtype != np.float64:
            raise ValueError(f"out: expected a float64 array of shape ({n}, {REF_WIDTH}), "
                             f"got {out.dtype} {out.shape}")
        out[:, R_POS:R_POS + 3] = self.pos
        out[:, R_VEL:R_VEL + 3] = self.vel
        out[:, R_ACC:R_ACC + 3] = self.acc
        out[:, R_YAW] = self.yaw
        out[:, R_YAW_RATE] = self.yaw_rate
        out[:, R_YAW_ACC] = self.yaw_acc
        return out

    @classmethod
    def from_packed(cls, t: np.ndarray, a: np.ndarray) -> Reference:
        """Inverse of :meth:`packed`.

        Parameters
        ----------
        t : array_like, shape (N,)
            Times (s).
        a : array_like, shape (N, 12)
            Packed columns, as :meth:`packed` returns them (SI units, rad).

        Returns
        -------
        Reference
            Its arrays are views of ``a`` converted to float.
        """
        a = np.asarray(a, dtype=float)
        return cls(t=np.asarray(t, dtype=float), pos=a[:, R_POS:R_POS + 3],
                   vel=a[:, R_VEL:R_VEL + 3], acc=a[:, R_ACC:R_ACC + 3], yaw=a[:, R_YAW],
                   yaw_rate=a[:, R_YAW_RATE], yaw_acc=a[:, R_YAW_ACC])


class Trajectory:
    """Base class of desired paths; see the module docstring for the contract.

    Subclasses implement :meth:`_evaluate` for an array of times (which may be negative:
    before its start a trajectory holds its initial point at rest) and set
    :attr:`rest_time`, the time after which the reference no longer moves.
    """

    #: Time (s) from which the reference is at rest (inf if it never stops).
    rest_time: float = float("inf")
    #: Suggested duration (s) of a flight along it.
    duration: float = float("inf")

    def _evaluate(self, t: np.ndarray) -> Reference:  # pragma: no cover - abstract
        """Sample at a 1-D float array of finite times ``t`` (s); see the contract."""
        raise NotImplementedError

    def evaluate(self, t: np.ndarray | float) -> Reference:
        """Sample the reference.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s), finite; negative and late times are allowed.

        Returns
        -------
        Reference
            Arrays of length N (N = 1 for a scalar time).

        Raises
        ------
        ValueError
            If ``t`` is not a scalar or a 1-D array, or a time is not finite.
        """
        ta = np.atleast_1d(np.asarray(t, dtype=float))
        if ta.ndim != 1:
            raise ValueError(f"t: must be a scalar or a 1-D array of times, got shape {ta.shape}")
        if not np.all(np.isfinite(ta)):
            raise ValueError("t: times must be finite numbers")
        return self._evaluate(ta)

    @property
    def start(self) -> np.ndarray:
        """Desired position at t = 0.

        Returns
        -------
        ndarray, shape (3,)
            Position (m), world frame.
        """
        return self.evaluate(0.0).pos[0]


# ---------------------------------------------------------------------------- shared helpers
def _vec3(name: str, value: Any, unit: str) -> np.ndarray:
    """Three finite numbers [x, y, z] in ``unit``, or TrajectoryError naming ``name``."""
    return check.array(name, value, (3,), f"three numbers [x, y, z] ({unit})",
                       error=TrajectoryError)


def _reference(
    t: np.ndarray,
    pos: np.ndarray,
    vel: np.ndarray,
    acc: np.ndarray,
    yaw: np.ndarray | None = None,
    yaw_rate: np.ndarray | None = None,
    yaw_acc: np.ndarray | None = None,
) -> Reference:
    """Assemble a :class:`Reference`, filling absent yaw columns with zeros."""
    n = t.shape[0]
    zeros = np.zeros(n)
    return Reference(
        t=t,
        pos=pos,
        vel=vel,
        acc=acc,
        yaw=zeros.copy() if yaw is None else yaw,
        yaw_rate=zeros.copy() if yaw_rate is None else yaw_rate,
        yaw_acc=zeros.copy() if yaw_acc is None else yaw_acc,
    )


#: Instants a trajectory samples at a time when it fills :func:`_blank` chunk by chunk
#: (:func:`_chunked`): its temporaries of 4096 x 3 floats (96 KiB) stay under glibc's mmap
#: threshold, in the heap it reuses, where the whole grid's would be fresh memory (and
#: page faults) each time.
CHUNK = 4096


def _blank(t: np.ndarray) -> Reference:
    """A :class:`Reference` of zeros at the times ``t`` (s), for a trajectory to fill in place.

    Its six sampled arrays are the columns of one packed array (its ``block``), taken
    from :mod:`slungload.buffers`: a trajectory that writes its samples into them
    spares the simulator the copy that packing them would take (3.8 MB for 40 s at
    1 kHz), and spares the samples a round of fresh memory.
    """
    block = buffers.empty((t.shape[0], REF_WIDTH))
    block[...] = 0.0
    ref = Reference.from_packed(t, block)
    object.__setattr__(ref, "block", block)  # (frozen; not a constructor argument)
    return ref


def _chunked(t: np.ndarray, fill: Callable[[np.ndarray, Reference, slice], None]) -> Reference:
    """:func:`_blank` at the times ``t`` (s), filled :data:`CHUNK` instants at a time.

    ``fill(t_chunk, ref, rows)`` writes the samples at the times ``t_chunk`` into the rows
    ``rows`` of ``ref``'s arrays; it must compute them sample by sample, so that the
    chunks give the whole grid's samples float for float.
    """
    ref = _blank(t)
    for a in range(0, t.shape[0], CHUNK):
        fill(t[a:a + CHUNK], ref, slice(a, a + CHUNK))
    return ref


def _moving(t: np.ndarray, t_start: float, t_end: float) -> np.ndarray:
    """Mask of the samples inside the half-open active interval [t_start, t_end) (s)."""
    return (t >= t_start) & (t < t_end)


class _Described(Trajectory):
    """Adds a readable ``repr`` built from the constructor arguments kept in ``_args``."""

    _args: dict[str, Any]

    def __repr__(self) -> str:
        def fmt(v: Any) -> str:
            if isinstance(v, np.ndarray):
                return repr(v.tolist())
            return repr(v)

        inner = ", ".join(f"{k}={fmt(v)}" for k, v in self._args.items())
        return f"{type(self).__name__}({inner})"
