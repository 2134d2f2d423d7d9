"""Memory reused from one flight to the next, for the arrays a flight returns.

A run keeps a record of every control instant: the state, both commands, the tension,
the load, the cable's mode, the times and the packed reference, 45 numbers an instant,
some 14 MB for the 40 s circle at 1 kHz. When its result is dropped, the C library gives
that memory back to the system at once (glibc trims the top of its heap), and the next
run faults every page of it in again. A page fault costs about 0.25 us on a bare machine,
but 2 to 3 us on the virtual machines the benchmarks ran on: there the faults took a
quarter of a warm flight (``benchmarks/README.md``, "Memory reused from one flight to the
next").

:func:`empty` gives an array, not initialised, as ``numpy.empty`` does. An array of at
least :data:`MIN_BYTES` comes from the pool: the memory of an array that the pool gave
before, of the same size in bytes, once nothing refers to it any more (no result, no view,
no buffer export: CPython's reference count tells), or new memory, which the pool then
remembers. What the pool remembers is bounded by :data:`POOL_BYTES`, the oldest forgotten
first; memory forgotten while still in use is freed as usual once its user drops it. So a
result kept alive keeps its own memory and nothing else, and the pool holds at most
``POOL_BYTES`` that nobody uses.

The arrays it gives are views (their ``base`` is the pool's block); they behave as any
array does, and pickle, copy and save as any array does. :func:`empty` is safe to call from
several threads, and after a fork the child starts with the parent's pool, its lock new.
Where the interpreter has no reference counts to read (``sys.getrefcount`` missing), the
pool is off and :func:`empty` is ``numpy.empty``.
"""

from __future__ import annotations

import os
import sys
import threading

import numpy as np

__all__ = ["empty", "POOL_BYTES", "MIN_BYTES", "held_bytes", "forget"]

#: Bytes of blocks the pool remembers at most (in use or not): four circle flights' records.
POOL_BYTES = 64 * 2**20
#: Arrays smaller than this (bytes) are plain ``numpy.empty``: glibc keeps blocks under its
#: default mmap threshold (128 KiB) in its heap, and reuses them.
MIN_BYTES = 128 * 2**10

_blocks: list[np.ndarray] = []  # the blocks remembered, oldest first
_sizes: list[int] = []  # their sizes (bytes), for a quick scan
_held = [0]  # bytes of the blocks remembered
_lock = threading.Lock()


def _new_lock() -> None:
    global _lock
    _lock = threading.Lock()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_new_lock)


def _refs(blocks: list, i: int) -> int:
    """The reference count of block i (the one place it is read)."""
    block = blocks[i]
    return sys.getrefcount(block)


def _refs_when_free() -> int | None:
    """What :func:`_refs` reads of a block that only the pool holds (None: no counts)."""
    if not hasattr(sys, "getrefcount"):
        return None
    return _refs([np.empty(8, dtype=np.uint8)], 0)


_FREE = _refs_when_free()


def _take(nbytes: int) -> np.ndarray | None:
    """A remembered block of ``nbytes`` that nobody holds, made the newest; else None.
    The caller holds the lock."""
    for i, size in enumerate(_sizes):
        if size == nbytes and _refs(_blocks, i) == _FREE:
            block = _blocks.pop(i)
            _sizes.pop(i)
            _blocks.append(block)
            _sizes.append(nbytes)
            return block
    return None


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
        it holds at least :data:`MIN_BYTES` (then a view of the pool's block).
    """
    dt = np.dtype(dtype)
    dims = (shape,) if isinstance(shape, int | np.integer) else tuple(shape)
    nbytes = int(np.prod(dims, dtype=np.int64)) * dt.itemsize
    if _FREE is None or nbytes < MIN_BYTES:
        return np.empty(dims, dtype=dt)
    with _lock:
        block = _take(nbytes)
        if block is None:
            block = np.empty(nbytes, dtype=np.uint8)
            _blocks.append(block)
            _sizes.append(nbytes)
            _held[0] += nbytes
            while _held[0] > POOL_BYTES and len(_blocks) > 1:
                _blocks.pop(0)
                _held[0] -= _sizes.pop(0)
        return block.view(dt).reshape(dims)


def held_bytes() -> int:
    """Bytes of the blocks the pool remembers, in use or not.

    Returns
    -------
    int
        At most :data:`POOL_BYTES`, or one block when a single array is larger.
    """
    with _lock:
        return _held[0]


def forget() -> None:
    """Forget every block: those nobody uses are freed now, the others when dropped."""
    with _lock:
        _blocks.clear()
        _sizes.clear()
        _held[0] = 0
