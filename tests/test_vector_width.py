"""The vector width asked of numba (slungload._vector_width): 512-bit vectors on a
processor with AVX-512, left alone elsewhere and when the user chose; in force for the
code compiled after it, whatever numba reloads."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from numba.core.codegen import get_host_cpu_features

AVX512 = "+avx512f" in get_host_cpu_features().split(",")

# a fresh process: import slungload, compile a loop the compiler vectorises (not cached),
# and report numba's features and whether the machine code holds 512-bit registers
_PROBE = """
import json, numpy as np, numba, slungload
from numba.core import config

@numba.njit(error_model="numpy")
def halve(x):
    for i in range(x.size):
        x[i] = x[i] / 3.0

halve(np.ones(64))
asm = next(iter(halve.inspect_asm().values()))
print(json.dumps({"features": config.CPU_FEATURES, "zmm": "zmm" in asm}))
"""


_OURS = ("NUMBA_CPU_FEATURES", "NUMBA_CPU_NAME", "SLUNGLOAD_CPU_FEATURES",
         "SLUNGLOAD_VECTOR_WIDTH")


def _probe(*flags: str, **env: str) -> tuple[dict, str]:
    """The probe's report in a fresh process, and what it wrote to stderr."""
    e = {k: v for k, v in os.environ.items() if k not in _OURS}
    e.update(env)
    out = subprocess.run([sys.executable, *flags, "-c", _PROBE], env=e, capture_output=True,
                         text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1]), out.stderr


WIDE = f"{get_host_cpu_features()},-prefer-256-bit"


@pytest.mark.skipif(not AVX512, reason="the processor has no AVX-512")
def test_512_bit_vectors_on_a_processor_with_avx512():
    got, _ = _probe()
    assert got == {"features": WIDE, "zmm": True}


def test_the_users_choice_is_kept():
    assert _probe(SLUNGLOAD_VECTOR_WIDTH="256")[0]["features"] is None
    own = get_host_cpu_features()  # numba's variable, set by the user: left as it is
    assert _probe(NUMBA_CPU_FEATURES=own)[0]["features"] == own
    assert _probe(NUMBA_CPU_FEATURES="")[0]["features"] == ""
    assert _probe(NUMBA_CPU_NAME="generic")[0]["features"] == ""  # numba's, for generic


def test_a_setting_inherited_from_a_parent_is_chosen_afresh():
    # (as a worker started on another machine with its parent's environment would be)
    got, _ = _probe(NUMBA_CPU_FEATURES="+sse2", SLUNGLOAD_CPU_FEATURES="+sse2")
    assert got["features"] == (WIDE if AVX512 else None)


def test_a_bad_width_warns_and_takes_the_default():
    got, err = _probe("-W", "always", SLUNGLOAD_VECTOR_WIDTH="1024")
    assert "SLUNGLOAD_VECTOR_WIDTH='1024': allowed are 256 and 512" in err
    assert got["features"] == (WIDE if AVX512 else None)
