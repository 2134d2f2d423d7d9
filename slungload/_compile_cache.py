"""Where numba keeps the compiled code of this package, and when it is stale.

numba's on-disk cache checks only the source file of each compiled function, not the files
of the functions it calls, so an edit of one module could otherwise run stale machine code
of another. The cache therefore lives in a folder named by a hash of the sources of the
compiled code: every module that imports numba, and every module of the package those
import (their constants, such as the state indices, are frozen into the machine code).
Editing a figure or the command line leaves the hash, and so the cache, as it is; editing
a model, a controller or the simulator gives a fresh folder. Older folders are pruned,
keeping the newest few. It must run before the first compiled function is defined
(``slungload/__init__.py`` calls it first). A user-set ``NUMBA_CACHE_DIR`` is respected as
the parent folder; a child process that inherits the folder set here uses the same parent
(``SLUNGLOAD_CACHE_FOLDER``, ``SLUNGLOAD_CACHE_PARENT``).
Pruning removes only folders named as this module names them (``numba-`` and 16 hex
digits), never anything else in the parent.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import time
from pathlib import Path

__all__ = ["configure", "compiled_sources", "compiled_before", "KEEP"]

#: Cache folders kept besides the current one's predecessors: the newest this many.
KEEP = 4
#: A folder used this recently (s) is never pruned (another process may be using it).
_IN_USE = 3600.0

_ROOT = Path(__file__).resolve().parent
_IMPORT = re.compile(r"^\s*(?:from\s+(slungload(?:\.\w+)*)\s+import\s+([\w\s,()]+)"
                     r"|import\s+(slungload(?:\.\w+)*))", re.MULTILINE)
_NUMBA = re.compile(r"^\s*(?:from\s+numba\b|import\s+numba\b)", re.MULTILINE)
#: The names of the folders this module makes (and so may prune).
_OURS = re.compile(r"numba-[0-9a-f]{16}")


def _module_file(name: str) -> Path | None:
    parts = name.split(".")[1:]
    if not parts:  # the package root imports everything: not a dependency of its own
        return None
    rel = Path(*parts)
    for cand in (_ROOT / rel.with_suffix(".py"), _ROOT / rel / "__init__.py"):
        if cand.is_file():
            return cand
    return None


def _imports(text: str) -> set[Path]:
    out: set[Path] = set()
    for m in _IMPORT.finditer(text):
        mod = m.group(1) or m.group(3)
        f = _module_file(mod)
        if f is not None:
            out.add(f)
        if m.group(2):  # "from slungload.x import y": y may be a module
            for name in re.split(r"[\s,()]+", m.group(2)):
                if name and (g := _module_file(f"{mod}.{name}")) is not None:
                    out.add(g)
    return out


def compiled_sources() -> list[Path]:
    """The files whose content the compiled code depends on.

    Returns
    -------
    list of Path
        Every module that imports numba and, transitively, the package modules they
        import, sorted.
    """
    texts = {p: p.read_text(encoding="utf-8") for p in _ROOT.rglob("*.py")}
    todo = [p for p, t in texts.items() if _NUMBA.search(t)]
    seen: set[Path] = set()
    while todo:
        p = todo.pop()
        if p in seen:
            continue
        seen.add(p)
        todo.extend(q for q in _imports(texts.get(p, "")) if q not in seen)
    return sorted(seen)


def _source_hash() -> str:
    h = hashlib.sha256()
    for path in compiled_sources():
        h.update(path.relative_to(_ROOT).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


def _prune(parent: Path, current: Path) -> None:
    """Remove old ``numba-*`` folders, keeping the newest :data:`KEEP` and any in use."""
    try:
        folders = sorted((p for p in parent.glob("numba-*")
                          if p.is_dir() and p != current and _OURS.fullmatch(p.name)),
                         key=lambda p: p.stat().st_mtime, reverse=True)
    except OSError:
        return
    now = time.time()
    for old in folders[KEEP:]:
        try:
            if now - old.stat().st_mtime > _IN_USE:
                shutil.rmtree(old, ignore_errors=True)
        except OSError:
            pass


def configure() -> Path:
    """Point numba's cache at the folder for these compiled sources; prune old ones.

    Returns
    -------
    Path
        The cache folder.
    """
    numba_dir = os.environ.get("NUMBA_CACHE_DIR")
    if numba_dir and numba_dir == os.environ.get("SLUNGLOAD_CACHE_FOLDER"):
        parent = Path(os.environ["SLUNGLOAD_CACHE_PARENT"])  # inherited from our parent
    else:
        parent = Path(numba_dir or os.path.join(
            os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
            "slungload"))
    folder = parent / f"numba-{_source_hash()}"
    os.environ["NUMBA_CACHE_DIR"] = str(folder)
    os.environ["SLUNGLOAD_CACHE_FOLDER"] = str(folder)  # so that a child process knows
    os.environ["SLUNGLOAD_CACHE_PARENT"] = str(parent)  # it inherited them, not chose them
    import numba.core.config as config

    config.CACHE_DIR = str(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        os.utime(folder)  # mark it in use
    except OSError:
        pass
    _prune(parent, folder)
    return folder


def compiled_before() -> bool:
    """Whether the simulator's loop is in the cache folder already (a run starts at once).

    Returns
    -------
    bool
        True if the folder :func:`configure` chose holds numba's index of the compiled
        closed loop (``loop.run_compiled``); False before the first flight of these
        sources, which then compiles first (a minute or more).
    """
    folder = os.environ.get("SLUNGLOAD_CACHE_FOLDER")
    if not folder:
        return False
    return any(Path(folder).glob("*/loop.run_compiled-*.nbi"))
