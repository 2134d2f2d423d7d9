"""How the package compiles (slungload._jit): its own cache, keyed by the compiled sources,
strict arithmetic whatever the caller's flags, and nothing changed in the user's process."""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numba
import numpy as np
import pytest

PKG = Path(__file__).resolve().parents[1] / "slungload"


def _load_copy(tmp_path: Path):
    """The _jit module of a copy of the package (its sources are the copy's)."""
    dst = tmp_path / "slungload"
    shutil.copytree(PKG, dst, ignore=shutil.ignore_patterns("__pycache__"))
    spec = importlib.util.spec_from_file_location("jit_copy", dst / "_jit.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod, dst


def test_only_compiled_sources_key_the_cache(tmp_path):
    jit, dst = _load_copy(tmp_path)
    files = {p.relative_to(dst).as_posix() for p in jit.compiled_sources()}
    # the compiled kernels and what they import (constants frozen into machine code)
    for f in ("models/newton_euler.py", "models/state.py", "control/pid.py",
              "sim/_dispatch.py", "sim/loop.py", "params.py", "frames.py", "_jit.py"):
        assert f in files, f
    # figures, the command line, the paper's study and scenarios are not compiled code
    for f in ("report/figures.py", "cli/run.py", "paper/reproduce.py", "scenario.py"):
        assert f not in files, f
    h0 = jit._source_hash()
    with open(dst / "report" / "figures.py", "a", encoding="utf-8") as fh:
        fh.write("\n# an edit of a figure\n")
    jit._source_hash.cache_clear()
    assert jit._source_hash() == h0
    with open(dst / "models" / "state.py", "a", encoding="utf-8") as fh:
        fh.write("\n# an edit of the state layout\n")
    jit._source_hash.cache_clear()
    assert jit._source_hash() != h0


def test_old_cache_folders_are_pruned_keeping_the_newest(tmp_path):
    jit, _ = _load_copy(tmp_path)
    parent = tmp_path / "cache"
    now = time.time()
    name = "numba-{:016x}".format
    for i in range(8):  # name(0) newest ... name(7) oldest, all unused for days
        d = parent / name(i)
        d.mkdir(parents=True)
        os.utime(d, (now - 86400 * (i + 2), now - 86400 * (i + 2)))
    recent = parent / name(100)  # in use by another process ten minutes ago
    recent.mkdir()
    os.utime(recent, (now - 600, now - 600))
    foreign = parent / "numba-otherproject"  # not a folder of ours: never touched
    foreign.mkdir()
    (foreign / "keep.txt").write_text("x")
    os.utime(foreign, (now - 86400 * 30, now - 86400 * 30))
    current = parent / name(200)
    current.mkdir()
    jit._prune(parent, current)
    left = sorted(p.name for p in parent.iterdir())
    kept_old = [name(i) for i in range(jit.KEEP - 1)]  # the recent one counts as newest
    assert left == sorted([name(200), name(100), "numba-otherproject", *kept_old])
    assert (foreign / "keep.txt").read_text() == "x"


# A fresh process with numba's settings chosen by its user: in the environment, in
# numba's config module after import, and a cached function of the user's own. It
# imports slungload, flies a run and a small study, and reports what it then finds.
_USER = textwrap.dedent("""
    import json, os, sys
    import numba, numpy as np
    from numba.core import config
    config.FULL_TRACEBACKS = 1      # set in Python after numba's import: must stay
    config.COLOR_SCHEME = "light_bg"
    before_env = dict(os.environ)
    names = ["THREADING_LAYER", "FULL_TRACEBACKS", "COLOR_SCHEME", "CACHE_DIR", "CPU_NAME",
             "CPU_FEATURES", "BOUNDSCHECK", "OPT", "DISABLE_JIT", "CACHE_LOCATOR_CLASSES"]
    before = {n: getattr(config, n, None) for n in names}
    import slungload as sl
    after_import = {n: getattr(config, n, None) for n in names}
    res = sl.run_scenario("hover", duration=0.2)
    df = sl.sweep.run({"sweep": {"scenario": "hover"},
                       "factors": {"duration": {"values": [0.1, 0.2]}}}, workers=1)

    @numba.njit(cache=True)
    def users_own(x):
        return 2.0 * x

    users_own(1.5)
    after = {n: getattr(config, n, None) for n in names}
    print(json.dumps({"before": before, "after_import": after_import, "after": after,
                      "env_same": dict(os.environ) == before_env,
                      "users_cache": users_own.stats.cache_path,
                      "flew": bool(res.completed), "rows": int(len(df))}, default=str))
""")


def test_nothing_in_the_users_process_changes(tmp_path):
    script = tmp_path / "user.py"
    script.write_text(_USER, encoding="utf-8")
    users_cache = tmp_path / "users-numba-cache"
    env = {k: v for k, v in os.environ.items()
           if not k.startswith("NUMBA_") and k != "SLUNGLOAD_VECTOR_WIDTH"}
    # (settings that leave the machine code as it is: what compiles here is cached for all)
    env.update(NUMBA_THREADING_LAYER="workqueue", NUMBA_CACHE_DIR=str(users_cache))
    from slungload import _jit

    env["SLUNGLOAD_CACHE_DIR"] = str(_jit.cache_folder().parent)  # the package's, warm
    out = subprocess.run([sys.executable, str(script)], env=env, capture_output=True,
                         text=True, check=True, cwd=tmp_path)
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got["flew"] and got["rows"] == 2
    assert got["before"]["THREADING_LAYER"] == "workqueue"
    assert got["before"]["FULL_TRACEBACKS"] == 1
    assert got["before"]["COLOR_SCHEME"] == "light_bg"
    assert got["after_import"] == got["before"]
    assert got["after"] == got["before"]
    assert got["env_same"]
    # the user's own cached function is where numba puts it, under the user's folder,
    # not in the package's folder
    assert Path(got["users_cache"]).is_relative_to(users_cache)
    assert any(users_cache.glob("*/user.users_own-*.nbi"))


def test_the_package_caches_its_own_functions_in_its_folder():
    from slungload import _jit
    from slungload.frames import rotation

    rotation(0.1, 0.2, 0.3)  # compiled or loaded
    assert Path(rotation.stats.cache_path).is_relative_to(_jit.cache_folder())
    assert _jit.cache_folder().name == f"numba-{_jit._source_hash()}"
    entries = list(_jit.cache_folder().glob("frames.rotation-*.nbi"))
    assert entries, "the package's function is cached in the package's folder"


_TO_INT = 1.5 / 2.220446049250313e-16


def _round(x):
    return (x * 0.6366197723675814 + _TO_INT) - _TO_INT  # nearest integer of 2x/pi


def test_a_package_function_keeps_strict_arithmetic_under_a_fast_math_caller():
    """numba lets a callee inherit its caller's fast-math unless told: the package tells."""
    from slungload._jit import njit

    strict_round = njit(cache=False)(_round)
    plain_round = numba.njit(_round)

    @numba.njit(fastmath=True)
    def fast_caller(x):
        return strict_round(x), plain_round(x)

    a, b = fast_caller(2.0)  # compiled first from the fast caller
    assert a == 1.0 and strict_round(2.0) == 1.0
    assert b != 1.0  # what the guard prevents: numba's default inherits fast-math


def test_trig_refuses_to_be_inlined_into_a_fast_math_caller():
    from numba.core.errors import UnsupportedError

    from slungload.trig import sincos_medium

    @numba.njit(fastmath=True)
    def fast(x):
        return sincos_medium(x)

    with pytest.raises(UnsupportedError, match="need IEEE arithmetic"):
        fast(2.0)
    s, c = sincos_medium(2.0)  # and the package's own stays right
    assert abs(s - np.sin(2.0)) <= 2e-16 and abs(c - np.cos(2.0)) <= 2e-16
