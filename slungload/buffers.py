"""Memory reused from one flight to the next, for the arrays a flight returns.

A run keeps a record of every control instant: the state, both commands, the tension,
the load, the cable's mode, the times and the packed reference, 45 numbers an instant,
14.4 MB for the 40 s circle at 1 kHz. When its result is dropped, glibc may give that
memory back to the system (whether it does depends on what else lives in the process's
heap), and then the next run faults every page of it in again, a cost that the virtual
machines of the benchmarks made a quarter of a warm flight (``benchmarks/README.md``,
"Memory reused from one flight to the next").

:func:`empty` gives an array, not initialised, as ``numpy.empty`` does. An array of at
least :data:`MIN_BYTES` comes from the pool: the memory of an array that the pool gave
before, of the same size in bytes, once nothing refers to it any more (no result, no view,
no buffer export: CPython's reference count of the pool's block tells, as every array
sharing its memory holds a reference to it), or new memory, which the pool then
remembers. What it remembers is bounded by :data:`POOL_BYTES`, the oldest forgotten
first (one block larger than that is remembered alone); memory forgotten while still in
use is freed as usual once its users drop it. So a result kept alive keeps its own memory
and nothing else, and the pool holds at most ``POOL_BYTES`` that nobody uses.

The arrays it gives are views (their ``base`` is the pool's block); they behave, pickle,
copy and save as any array does. What a reference count cannot see is a raw address
(``a.ctypes.data`` kept as an integer, a copied ``__array_interface__``): as with plain
numpy, that address is not the holder's after the array is dropped, and with the pool it
soon holds another flight's numbers. :func:`empty` is safe to call from several threads,
and across a fork. The pool is off, and :func:`empty` is ``numpy.empty``, where reference
counts cannot be read this way: an interpreter without ``sys.getrefcount``, or a
free-threaded build (no GIL), whose counts another thread changes while they are read.
"""

from __future__ import annotations

import os
import sys
import sysconfig
import threading

import numpy as np

__all__ = ["empty", "POOL_BYTES", "MIN_BYTES", "held_bytes", "forget"]

#: Bytes of blocks the pool remembers at most (in use or not): 64 MiB, four circle
#: flights' records.
POOL_BYTES = 64 * 2**20
#: Arrays smaller than this (bytes) are plain ``numpy.empty``: glibc keeps blocks under its
#: default mmap threshold (128 KiB) in its heap, and reuses them.
MIN_BYTES = 128 * 2**10

_ON = hasattr(sys, "getrefcount") and not sysconfig.get_config_var("Py_GIL_DISABLED")
_blocks: list[np.ndarray] = []  # the blocks remembered, oldest first
_held = 0  # bytes of the blocks remembered
_lock = threading.Lock()
_probe = [np.empty(8, dtype=np.uint8)]  # a block that only this list holds


def _new_lock() -> None:
    global _lock
    _lock = threading.Lock()


if hasattr(os, "register_at_fork"):  # no fork while another thread changes the pool
    os.register_at_fork(before=lambda: _lock.acquire(),
                        after_in_parent=lambda: _lock.release(), after_in_child=_new_lock)


def _refs(blocks: list, i: int) -> int:
    """The reference count of ``blocks[i]`` (the one place a count is read)."""
    block = blocks[i]
    return sys.getrefcount(block)


def _take(nbytes: int) -> np.ndarray | None:
    """A remembered, writable block of ``nbytes`` that nobody holds, made the newest.

    None if there is none. The caller holds the lock. A block is free when its count is
    the probe's, read the same way at the same moment: the probe is held by its list
    alone, as a free block is by the pool's.
    """
    free = _refs(_probe, 0)
    for i in range(len(_blocks)):  # (no name bound to a block here: it would count)
        if (_blocks[i].nbytes == nbytes and _blocks[i].flags.writeable
                and _refs(_blocks, i) == free):
            block = _blocks.pop(i)
            _blocks.append(block)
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
        it holds at least :data:`MIN_BYTES` of a type without Python objects (then a view
        of the pool's block).
    """
    global _held
    dt = np.dtype(dtype)
    dims = (shape,) if isinstance(shape, int | np.integer) else tuple(shape)
    nbytes = int(np.prod(dims, dtype=np.int64)) * dt.itemsize
    if not _ON or dt.hasobject or nbytes < MIN_BYTES:
        return np.empty(dims, dtype=dt)
    with _lock:
        block = _take(nbytes)
        if block is None:
            block = np.empty(nbytes, dtype=np.uint8)
            _blocks.append(block)
            _held += nbytes
            while _held > POOL_BYTES and len(_blocks) > 1:
                _held -= _blocks.pop(0).nbytes
        return block.view(dt).reshape(dims)


def held_bytes() -> int:
    """Bytes of the blocks the pool remembers, in use or not.

    Returns
    -------
    int
        At most :data:`POOL_BYTES`, or one block's when a single array is larger.
    """
    with _lock:
        return _held


def forget() -> None:
    """Forget every block: those nobody uses are freed now, the others when dropped."""
    global _held
    with _lock:
        _blocks.clear()
        _held = 0
