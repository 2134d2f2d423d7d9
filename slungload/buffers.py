"""Memory reused from one flight to the next, for the arrays a flight returns.

A run keeps a record of every control instant: the state, both commands, the tension,
the load, the cable's mode, the times and the packed reference, 45 numbers an instant,
14.4 MB for the 40 s circle at 1 kHz. When its result is dropped, glibc may give that
memory back to the system (whether it does depends on what else lives in the process's
heap), and then the next run faults every page of it in again, a cost that is large on
virtual machines with slow page faults (``docs/performance.md``).

:func:`empty` gives an array, not initialised, as ``numpy.empty`` does. An array of at
least :data:`MIN_BYTES` of a type without Python objects comes from the pool's memory:

- **Handed out under a lease.** Each array the pool gives is a view of a block of memory
  through a *lease*, a small object that the array (and so every view, slice, memoryview
  or buffer export of it, as numpy and Python keep the chain of owners) refers to.
- **Given back by the interpreter, not guessed.** When the last holder of a lease is
  gone, Python finalises it (``weakref.finalize``) and only then does its block return to
  the pool's free list. A block is therefore never given to a second holder while anything
  can still reach the first one's array: the same rule as ``free``, applied by the
  garbage collector. Nothing reads reference counts.
- **Bounded.** The free list holds at most :data:`POOL_BYTES`; a block given back beyond
  that is freed as usual. A result kept alive keeps its own memory and nothing else.

What the interpreter cannot see is a raw address (``a.ctypes.data`` kept as an integer, a
copied ``__array_interface__``): as with plain numpy, that address is not the holder's
after the array is dropped, and with the pool it soon holds another flight's numbers.
:func:`empty` is safe to call from several threads (a block given back by a finalizer
that runs while the pool is busy in the same thread waits on a re-entrant lock), and
across a fork.
"""

from __future__ import annotations

import os
import threading
import weakref

import numpy as np

__all__ = ["empty", "POOL_BYTES", "MIN_BYTES", "held_bytes", "forget"]

#: Bytes of free blocks the pool keeps at most: 64 MiB, four circle flights' records.
POOL_BYTES = 64 * 2**20
#: Arrays smaller than this (bytes) are plain ``numpy.empty``: glibc keeps blocks under its
#: default mmap threshold (128 KiB) in its heap, and reuses them.
MIN_BYTES = 128 * 2**10

_free: dict[int, list[np.ndarray]] = {}  # free blocks by size in bytes, oldest first
_held = 0  # bytes of the free blocks
_lock = threading.RLock()


def _new_lock() -> None:
    global _lock
    _lock = threading.RLock()


if hasattr(os, "register_at_fork"):  # no fork while another thread changes the pool
    os.register_at_fork(before=lambda: _lock.acquire(),
                        after_in_parent=lambda: _lock.release(), after_in_child=_new_lock)


class _Lease:
    """The owner, as numpy sees it, of one array the pool gave (see the module)."""

    __slots__ = ("__array_interface__", "_block", "__weakref__")

    def __init__(self, block: np.ndarray) -> None:
        self._block = block
        self.__array_interface__ = {"data": (block.ctypes.data, False),
                                    "shape": (block.nbytes,), "typestr": "|u1",
                                    "version": 3}


def _give_back(block: np.ndarray) -> None:
    """A lease's finalizer: its block joins the free list, unless that is full."""
    global _held
    with _lock:
        if _held + block.nbytes <= POOL_BYTES:
            _free.setdefault(block.nbytes, []).append(block)
            _held += block.nbytes


def empty(shape: int | tuple[int, ...], dtype: type | np.dtype = float) -> np.ndarray:
    """A C-ordered array, not initialised, its memory reused where it can be.

    Parameters
    ----------
    shape : int or tuple of int
        The array's shape.
    dtype : data-type
        Its type (default float64).

    Returns
    -------
    ndarray
        As ``numpy.empty(shape, dtype)`` gives it, writable; from the pool's memory when
        it holds at least :data:`MIN_BYTES` of a type without Python objects (then a view
        of the pool's block, through a lease).
    """
    global _held
    dt = np.dtype(dtype)
    dims = (shape,) if isinstance(shape, int | np.integer) else tuple(shape)
    nbytes = int(np.prod(dims, dtype=np.int64)) * dt.itemsize
    if dt.hasobject or nbytes < MIN_BYTES:
        return np.empty(dims, dtype=dt)
    with _lock:
        blocks = _free.get(nbytes)
        if blocks:
            block = blocks.pop()  # the most recently given back: likeliest in the cache
            _held -= nbytes
        else:
            block = np.empty(nbytes, dtype=np.uint8)
    lease = _Lease(block)
    weakref.finalize(lease, _give_back, block).atexit = False
    return np.asarray(lease).view(dt).reshape(dims)


def held_bytes() -> int:
    """Bytes of the free blocks the pool keeps for reuse.

    Returns
    -------
    int
        At most :data:`POOL_BYTES`.
    """
    with _lock:
        return _held


def forget() -> None:
    """Free every free block now (blocks in use join the free list when dropped)."""
    global _held
    with _lock:
        _free.clear()
        _held = 0
