"""Limits that keep a run meaningful and the machine safe, in one place.

- ``SINGULARITY_MARGIN_DEG``: the default margin to the coordinates' singularities (pitch
  and the cable angle alpha at +-90 deg) at which a run stops.
- ``INITIAL_ANGLE_MAX`` (rad): a scenario's initial cable angles alpha and beta lie in
  (-85 deg, 85 deg): alpha within the singularity margin, beta so that the load hangs
  below the quadrotor (a taut cable at rest).
- ``MIN_CONTROL_RATE`` (Hz): the slowest control rate a scenario accepts, 50 Hz. The
  tuned loops' fastest designed poles are the attitude loops' double pole at -30 rad/s.
  Sampled with a zero-order hold, the linearised closed loop at hover (tuned PID) is
  still stable at 50 Hz (dt = 0.02 s, 30 dt = 0.6) and unstable at 25 Hz (``slungload
  modes --dt 0.04``); a slower rate cannot fly them. (The paper's gains need faster
  still: its PID's attitude poles reach -1057 rad/s.)
- ``MAX_CONTROL_RATE`` (Hz): the fastest, 100 kHz, a hundred times the default and beyond
  any flight controller; finer integration is what ``substeps`` is for.
- ``MAX_SUBSTEPS``: RK4 steps per control period (1000 is far finer than any stiffness
  of the plant needs; the default, 1, is verified in the tests).
- ``MAX_RK4_STEPS``: RK4 steps per run (about a quarter of an hour of wall time).
- ``MAX_POSITION`` (m): a reference stays within 1000 km of the origin on each axis (the
  model is a flat, local world; beyond, the numbers stop meaning anything long before
  they overflow).
- :func:`check_memory`: a run whose arrays would not fit in the memory available is
  refused before anything is allocated, naming what it would need.
"""

from __future__ import annotations

import math
import os

__all__ = [
    "SINGULARITY_MARGIN_DEG",
    "INITIAL_ANGLE_MAX",
    "MIN_CONTROL_RATE",
    "MAX_CONTROL_RATE",
    "MAX_SUBSTEPS",
    "MAX_RK4_STEPS",
    "MAX_POSITION",
    "available_memory",
    "check_memory",
]

SINGULARITY_MARGIN_DEG = 5.0
INITIAL_ANGLE_MAX = math.radians(90.0 - SINGULARITY_MARGIN_DEG)
MIN_CONTROL_RATE = 50.0
MAX_CONTROL_RATE = 100_000.0
MAX_SUBSTEPS = 1000
MAX_RK4_STEPS = 10**9
MAX_POSITION = 1e6

_GIB = 1024.0**3


def available_memory() -> int | None:
    """Memory the system can give without swapping (bytes), or None if unknown.

    Returns
    -------
    int or None
        ``MemAvailable`` of ``/proc/meminfo`` where there is one, else the physical
        memory, and at most the process's address-space limit (``ulimit -v``); None if
        none of these can be read.
    """
    found: list[int] = []
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    found.append(int(line.split()[1]) * 1024)
    except (OSError, ValueError, IndexError):
        pass
    if not found:
        try:
            found.append(int(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")))
        except (ValueError, OSError, AttributeError):
            pass
    try:
        import resource

        soft, _ = resource.getrlimit(resource.RLIMIT_AS)
        if soft != resource.RLIM_INFINITY:
            found.append(int(soft))
    except (ImportError, OSError, ValueError):
        pass
    return min(found) if found else None


def check_memory(what: str, n_bytes: float, hint: str) -> None:
    """Refuse a run whose arrays need more memory than is available.

    Parameters
    ----------
    what : str
        The input that decides the size, for the message (e.g. ``"duration = 1e9 s"``).
    n_bytes : float
        Bytes the run would allocate.
    hint : str
        What the user can change, for the message.

    Raises
    ------
    ValueError
        If ``n_bytes`` exceeds the available memory.
    """
    avail = available_memory()
    if avail is not None and n_bytes > avail:
        raise ValueError(f"{what}: the run would need {n_bytes / _GIB:.3g} GiB of memory and "
                         f"{avail / _GIB:.3g} GiB are available; {hint}")
