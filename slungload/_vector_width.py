"""How wide the vector instructions are that numba compiles the lanes' loops into.

LLVM's tuning for Intel's processors with AVX-512 prefers 256-bit vectors
(``prefer-256-bit``: on the first of them, 512-bit instructions lowered the clock), so
numba compiles the loops over the lanes of :mod:`slungload.sim.lanes` to AVX2, 4 lanes an
instruction, even where 8 would fit. On such a processor this module asks for the
512-bit ones: numba's target features are set to the host's with ``-prefer-256-bit``.
On the 2-core Intel Xeon (Ice Lake) VM of ``benchmarks/README.md``, the lanes' loop of a
study of squares takes about 235 ns a lane and period so, against about 300 with 256-bit
vectors (``benchmarks/README.md``, "The bookkeeping as a vector, and 512-bit vectors").

- **The same floats.** The width sets how many lanes an instruction takes, not the
  arithmetic: numba contracts nothing into fused multiply-adds and reassociates nothing
  without fast-math (slungload uses none), so every result is the same bit for bit
  either way (``tests/test_lanes.py`` checks the lanes against runs alone under the width
  in force). Code compiled with ``fastmath=True`` may sum in another order.
- **Nothing else changes.** A processor without AVX-512 is left as it is, and so is a
  process whose user chose numba's target (``NUMBA_CPU_FEATURES``, ``NUMBA_CPU_NAME`` or
  numba's config file: the user's choice wins). A process that inherits the setting from
  a parent (a worker, perhaps on another machine) chooses afresh for its own processor.
  ``SLUNGLOAD_VECTOR_WIDTH=256`` keeps LLVM's choice (for a processor that slows down
  with 512-bit instructions); ``512``, the default, asks for the wide ones.
- **Once per process.** numba reads its features when it compiles or loads its first
  function, so this must run before (``slungload/__init__.py`` calls it first, beside the
  compile cache); a process that compiled numba code of its own before importing
  slungload keeps numba's default. numba keys its cached code by the features, so code
  cached under one width is compiled anew, not reused, under the other.
- It sets numba's features for the whole process, the user's own numba code included, and
  for the processes it starts: ``NUMBA_CPU_FEATURES`` is set in the environment
  (``SLUNGLOAD_CPU_FEATURES`` records that this module set it), and numba's settings are
  reloaded from it at once.
"""

from __future__ import annotations

import os
import warnings

__all__ = ["configure", "WIDE"]

#: The feature string's change that asks LLVM for 512-bit vectors.
WIDE = "-prefer-256-bit"
_CHOICES = ("256", "512")


def configure() -> str | None:
    """Ask numba for 512-bit vectors on a processor with AVX-512 (see the module).

    Returns
    -------
    str or None
        The feature string given to numba, or None where it was left as it was (no
        AVX-512; the user's ``NUMBA_CPU_FEATURES``, ``NUMBA_CPU_NAME`` or numba's config
        file; ``SLUNGLOAD_VECTOR_WIDTH=256``).
    """
    width = os.environ.get("SLUNGLOAD_VECTOR_WIDTH", "512")
    if width not in _CHOICES:
        warnings.warn(f"SLUNGLOAD_VECTOR_WIDTH={width!r}: allowed are 256 and 512; "
                      "using 512", stacklevel=2)
        width = "512"
    import numba.core.config as config
    from numba.core.codegen import get_host_cpu_features

    own = os.environ.get("NUMBA_CPU_FEATURES")
    if own is not None and own == os.environ.get("SLUNGLOAD_CPU_FEATURES"):
        # set here in a parent process, perhaps on another machine: chosen afresh
        del os.environ["NUMBA_CPU_FEATURES"], os.environ["SLUNGLOAD_CPU_FEATURES"]
        config.reload_config()
    if config.CPU_NAME is not None or config.CPU_FEATURES is not None:
        return None  # the user's choice (numba's variables or its config file)
    features = get_host_cpu_features()
    if width == "256" or "+avx512f" not in features.split(","):
        return None
    wide = f"{features},{WIDE}"
    # in the environment, which numba reads its settings from (reloaded now, so that it
    # holds at every compile and the settings made after this stay), and which a child
    # process, a worker of a study, inherits
    os.environ["NUMBA_CPU_FEATURES"] = os.environ["SLUNGLOAD_CPU_FEATURES"] = wide
    config.reload_config()
    return wide
