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


def _probe(**env: str) -> dict:
    e = {k: v for k, v in os.environ.items()
         if k not in ("NUMBA_CPU_FEATURES", "SLUNGLOAD_CPU_FEATURES",
                      "SLUNGLOAD_VECTOR_WIDTH")}
    e.update(env)
    out = subprocess.run([sys.executable, "-c", _PROBE], env=e, capture_output=True,
                         text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.mark.skipif(not AVX512, reason="the processor has no AVX-512")
def test_512_bit_vectors_on_a_processor_with_avx512():
    got = _probe()
    assert got["features"].endswith(",-prefer-256-bit") and got["zmm"]


def test_the_users_choice_is_kept():
    assert _probe(SLUNGLOAD_VECTOR_WIDTH="256") == {"features": None, "zmm": False}
    own = get_host_cpu_features()  # numba's variable, set by the user: left as it is
    got = _probe(NUMBA_CPU_FEATURES=own)
    assert got["features"] == own and not got["zmm"]


def test_a_bad_width_warns_and_takes_the_default():
    e = {k: v for k, v in os.environ.items() if k != "NUMBA_CPU_FEATURES"}
    e["SLUNGLOAD_VECTOR_WIDTH"] = "1024"
    out = subprocess.run([sys.executable, "-W", "always", "-c", "import slungload"], env=e,
                         capture_output=True, text=True, check=True)
    assert "SLUNGLOAD_VECTOR_WIDTH='1024': allowed are 256 and 512" in out.stderr
