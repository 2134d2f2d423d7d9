"""The vector width asked of numba (slungload._vector_width): nothing unless asked, the
user's own choice kept, and in force for the code compiled after the request."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from numba.core.codegen import get_host_cpu_features

from slungload import _vector_width

AVX512 = "+avx512f" in get_host_cpu_features().split(",")

# a fresh process: import slungload, maybe request a width (as the command line and a
# study's workers do), compile a loop the compiler vectorises (not cached), and report
# numba's features and which registers the machine code uses
_PROBE = """
import json, sys, numpy as np, numba, slungload
from numba.core import config
from slungload import _vector_width
asked = _vector_width.request() if sys.argv[1:] == ["request"] else None

@numba.njit(error_model="numpy")
def halve(x):
    for i in range(x.size):
        x[i] = x[i] / 3.0

halve(np.ones(64))
asm = next(iter(halve.inspect_asm().values()))
print(json.dumps({"features": config.CPU_FEATURES, "asked": asked, "zmm": "zmm" in asm}))
"""

_OURS = ("NUMBA_CPU_FEATURES", "NUMBA_CPU_NAME", "SLUNGLOAD_VECTOR_WIDTH")


def _probe(*args: str, **env: str) -> dict:
    """The probe's report in a fresh process."""
    e = {k: v for k, v in os.environ.items() if k not in _OURS}
    e.update(env)
    out = subprocess.run([sys.executable, "-c", _PROBE, *args], env=e, capture_output=True,
                         text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_importing_the_package_leaves_numbas_target_alone():
    assert _probe()["features"] is None
    assert _probe(SLUNGLOAD_VECTOR_WIDTH="512")["features"] is None  # not asked for


@pytest.mark.skipif(not AVX512, reason="the processor has no AVX-512")
def test_a_request_for_512_bits_gives_512_bit_vectors():
    wide = f"{get_host_cpu_features()},-prefer-256-bit"
    assert _probe("request", SLUNGLOAD_VECTOR_WIDTH="512") == {
        "features": wide, "asked": wide, "zmm": True}
    narrow = _probe("request", SLUNGLOAD_VECTOR_WIDTH="256")
    assert narrow["features"].endswith(",+prefer-256-bit") and not narrow["zmm"]


def test_the_users_choice_is_kept():
    assert _probe("request")["asked"] is None  # nothing asked
    own = get_host_cpu_features()  # numba's variable, set by the user: left as it is
    got = _probe("request", NUMBA_CPU_FEATURES=own, SLUNGLOAD_VECTOR_WIDTH="512")
    assert got["features"] == own and got["asked"] is None
    got = _probe("request", NUMBA_CPU_NAME="generic", SLUNGLOAD_VECTOR_WIDTH="512")
    assert got["asked"] is None


def test_a_bad_width_is_refused_in_one_line(monkeypatch, capsys):
    with pytest.raises(ValueError, match=r"^SLUNGLOAD_VECTOR_WIDTH = '1024': allowed are "
                                         r"256 and 512 \(bits\)$"):
        _vector_width.request("1024")
    from slungload.cli import main

    monkeypatch.setenv("SLUNGLOAD_VECTOR_WIDTH", "wide")
    assert main(["shaper", "zv", "--frequency", "3"]) == 2
    err = capsys.readouterr().err
    assert err == ("slungload: error: SLUNGLOAD_VECTOR_WIDTH = 'wide': allowed are 256 and "
                   "512 (bits)\n")
