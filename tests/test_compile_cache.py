"""The compile cache is keyed by the sources of compiled code only, and old folders pruned."""

from __future__ import annotations

import importlib.util
import os
import shutil
import time
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "slungload"


def _load_copy(tmp_path: Path):
    """The cache module of a copy of the package (its sources are the copy's)."""
    dst = tmp_path / "slungload"
    shutil.copytree(PKG, dst, ignore=shutil.ignore_patterns("__pycache__"))
    spec = importlib.util.spec_from_file_location("cc_copy", dst / "_compile_cache.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod, dst


def test_only_compiled_sources_key_the_cache(tmp_path):
    cc, dst = _load_copy(tmp_path)
    files = {p.relative_to(dst).as_posix() for p in cc.compiled_sources()}
    # the compiled kernels and what they import (constants frozen into machine code)
    for f in ("models/newton_euler.py", "models/state.py", "control/pid.py",
              "sim/_dispatch.py", "sim/loop.py", "params.py", "frames.py"):
        assert f in files, f
    # figures, the command line, the paper's study and scenarios are not compiled code
    for f in ("report/figures.py", "cli/run.py", "paper/reproduce.py", "scenario.py"):
        assert f not in files, f
    h0 = cc._source_hash()
    with open(dst / "report" / "figures.py", "a", encoding="utf-8") as fh:
        fh.write("\n# an edit of a figure\n")
    assert cc._source_hash() == h0
    with open(dst / "models" / "state.py", "a", encoding="utf-8") as fh:
        fh.write("\n# an edit of the state layout\n")
    assert cc._source_hash() != h0


def test_old_cache_folders_are_pruned_keeping_the_newest(tmp_path):
    cc, _ = _load_copy(tmp_path)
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
    cc._prune(parent, current)
    left = sorted(p.name for p in parent.iterdir())
    kept_old = [name(i) for i in range(cc.KEEP - 1)]  # the recent one counts as newest
    assert left == sorted([name(200), name(100), "numba-otherproject", *kept_old])
    assert (foreign / "keep.txt").read_text() == "x"


def test_a_user_cache_folder_is_the_parent_and_a_child_inherits_it(tmp_path, monkeypatch):
    cc, _ = _load_copy(tmp_path)
    user = tmp_path / "numba-mycache"  # a user's folder, whatever its name
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(user))
    monkeypatch.delenv("SLUNGLOAD_CACHE_FOLDER", raising=False)
    monkeypatch.delenv("SLUNGLOAD_CACHE_PARENT", raising=False)
    import numba.core.config

    monkeypatch.setattr(numba.core.config, "CACHE_DIR", numba.core.config.CACHE_DIR)
    sibling = tmp_path / "numba-otherproject1"
    sibling.mkdir()
    folder = cc.configure()
    assert folder.parent == user and sibling.exists()
    # a child process inherits NUMBA_CACHE_DIR = folder: it must use the same folder
    assert cc.configure() == folder
