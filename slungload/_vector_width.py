"""The width of the vector instructions numba compiles the lanes' loops into, on request.

The package never changes numba's target by itself: a Python process that imports
slungload compiles with numba's own choice. LLVM's choice depends on the processor: for
AMD's Zen 4 and Zen 5 it uses 512-bit vectors where AVX-512 exists; for Intel's
processors with AVX-512 its tuning prefers 256-bit ones (``prefer-256-bit``: on the first
of them, 512-bit instructions lowered the clock). ``docs/performance.md`` gives the
lanes' speed both ways on the machines measured.

``SLUNGLOAD_VECTOR_WIDTH=512`` (or ``256``) asks for a width in the processes that are the
project's own: the ``slungload`` command's process and the workers of a study's local
pool call :func:`request` before they compile anything. In a Python session of one's own,
numba's ``NUMBA_CPU_FEATURES`` does the same (the host's features with
``-prefer-256-bit`` appended for 512-bit vectors).

- **The same floats.** The width sets how many lanes an instruction takes, not the
  arithmetic: the package compiles nothing with fast-math, so no sum is reordered and
  nothing is contracted either way (``tests/test_lanes.py`` checks the lanes against runs
  alone under the width in force).
- **The user's choice wins.** numba's own ``NUMBA_CPU_FEATURES``, ``NUMBA_CPU_NAME`` or
  its config file leave the width as the user set it; only numba's ``CPU_FEATURES``
  setting is written, nothing else of numba's configuration and no environment variable.
- **Before the first compiled function.** numba reads its target's features when the
  first compiled function is defined (``import slungload`` defines none: its names are
  imported on first use); a request after that does nothing and says so by returning
  None. numba keys its cached
  code by the features, so code cached under one width is compiled anew, not reused,
  under the other.
"""

from __future__ import annotations

import os

__all__ = ["request", "features", "WIDE", "NARROW", "CHOICES"]

#: The feature string's change that asks LLVM for 512-bit vectors ...
WIDE = "-prefer-256-bit"
#: ... and for 256-bit ones.
NARROW = "+prefer-256-bit"
#: The values ``SLUNGLOAD_VECTOR_WIDTH`` takes.
CHOICES = ("256", "512")


def features(width: str) -> str | None:
    """numba's feature string for vectors of a width on this processor.

    Parameters
    ----------
    width : {"256", "512"}
        Bits a vector.

    Returns
    -------
    str or None
        The host's features with the width's tuning appended; None for ``"512"`` on a
        processor without AVX-512 (there is nothing to ask).

    Raises
    ------
    ValueError
        For another width.
    """
    if width not in CHOICES:
        raise ValueError(f"SLUNGLOAD_VECTOR_WIDTH = {width!r}: allowed are 256 and 512 (bits)")
    from numba.core.codegen import get_host_cpu_features

    host = get_host_cpu_features()
    if width == "512" and "+avx512f" not in host.split(","):
        return None
    return f"{host},{WIDE if width == '512' else NARROW}"


def request(width: str | None = None) -> str | None:
    """Ask numba for vectors of a width, in a process that is the project's own.

    Parameters
    ----------
    width : {"256", "512"}, optional
        Bits a vector; default ``$SLUNGLOAD_VECTOR_WIDTH``, and nothing is done where
        that is unset or empty.

    Returns
    -------
    str or None
        The feature string given to numba, or None where nothing was asked, numba's
        target was the user's choice already, or numba has made its target already (a
        compiled function was defined in this process: too late to ask).

    Raises
    ------
    ValueError
        For a width other than 256 and 512.
    """
    width = width if width is not None else os.environ.get("SLUNGLOAD_VECTOR_WIDTH", "")
    if not width:
        return None
    wanted = features(width)
    import numba.core.config as config
    from numba.core.registry import cpu_target

    if wanted is None or config.CPU_NAME is not None or config.CPU_FEATURES is not None:
        return None  # nothing to ask, or the user's choice (numba's variables, its file)
    if "_toplevel_target_context" in vars(cpu_target):
        return None  # too late: numba made its target (a compiled function was defined)
    config.CPU_FEATURES = wanted
    return wanted
