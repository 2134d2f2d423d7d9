"""How the package's own functions are compiled: strict arithmetic, and a cache of their own.

Every compiled function of slungload is made by :func:`njit`, numba's ``njit`` with three
differences, none of which reaches outside the package:

1. **Strict IEEE arithmetic, always.** ``fastmath=False`` is given explicitly: numba
   otherwise lets a function called from a ``fastmath=True`` caller inherit the caller's
   flags, and since a dispatcher keeps one compiled form per signature, one user function
   compiled with fast-math would change the package's floats for the rest of the
   process. Functions whose algorithm needs IEEE semantics (the argument reductions of
   :mod:`slungload.trig`, the NaN screens of the lanes) also call :func:`strict`, which
   refuses at compile time to be inlined into a fast-math caller (numba's inlining gives
   the inlined body the caller's flags).
2. **The package's own cache locator.** numba's on-disk cache checks only the source file
   of each compiled function, not the files of the functions it calls, so an edit of one
   module could otherwise run stale machine code of another. The package's functions are
   therefore cached in a folder named by a hash of the sources of the compiled code
   (every module that holds a compiled function or an extension of numba's compiler, and
   every module of the package those import: their constants, such as the state
   indices, are frozen into the machine code), and that hash is also each entry's
   source stamp. Only the package's functions
   use this locator, chosen per function: numba's settings (``CACHE_DIR`` and the rest)
   and a user's own ``@njit(cache=True)`` functions are left as they are.
3. **Nothing at import.** The folder is found (and older ones pruned, keeping the newest
   :data:`KEEP`) the first time a compiled function of the package is loaded or compiled,
   not when the package is imported, and no environment variable is read back into numba
   or written.

The folder's parent is ``$SLUNGLOAD_CACHE_DIR`` if set, else a user's ``$NUMBA_CACHE_DIR``
(read, never written), else ``$XDG_CACHE_HOME/slungload`` (``~/.cache/slungload``).
Pruning removes only folders named as this module names them (``numba-`` and 16 hex
digits) that no process has used for an hour.
"""

from __future__ import annotations

import functools
import hashlib
import os
import re
import shutil
import threading
import time
from collections.abc import Callable
from pathlib import Path

import numba
from numba.core import caching, errors, types
from numba.extending import intrinsic

__all__ = ["njit", "strict", "cache_folder", "compiled_sources", "KEEP"]

#: Cache folders kept besides the current one: the newest this many.
KEEP = 4
#: A folder used this recently (s) is never pruned (another process may be using it).
_IN_USE = 3600.0

_ROOT = Path(__file__).resolve().parent
_IMPORT = re.compile(r"^\s*(?:from\s+(slungload(?:\.\w+)*)\s+import\s+([\w\s,()]+)"
                     r"|import\s+(slungload(?:\.\w+)*))", re.MULTILINE)
#: A module holding compiled code: a function compiled by numba, or an extension of its
#: compiler (an intrinsic, an overload, a boxing or a data model).
_COMPILED = re.compile(r"^\s*(?:@(?:njit|jit|intrinsic|overload|box)\b|register_model\()",
                       re.MULTILINE)
#: The names of the folders this module makes (and so may prune).
_OURS = re.compile(r"numba-[0-9a-f]{16}")
_LOCK = threading.Lock()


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
        Every module that holds compiled code (a compiled function, an extension of
        numba's compiler) and, transitively, the package modules they import, sorted.
    """
    texts = {p: p.read_text(encoding="utf-8") for p in _ROOT.rglob("*.py")}
    todo = [p for p, t in texts.items() if _COMPILED.search(t)]
    seen: set[Path] = set()
    while todo:
        p = todo.pop()
        if p in seen:
            continue
        seen.add(p)
        todo.extend(q for q in _imports(texts.get(p, "")) if q not in seen)
    return sorted(seen)


@functools.cache
def _source_hash() -> str:
    """16 hex digits of the SHA-256 of the compiled sources (their paths and contents)."""
    h = hashlib.sha256()
    for path in compiled_sources():
        h.update(path.relative_to(_ROOT).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


def _parent() -> Path:
    own = os.environ.get("SLUNGLOAD_CACHE_DIR") or os.environ.get("NUMBA_CACHE_DIR")
    if own:
        return Path(own)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "slungload"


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


_FOLDER: list[Path] = []


def cache_folder() -> Path:
    """The folder holding the package's compiled code for these sources.

    Made (and older folders pruned) on the first call in a process; later calls return
    the same path.

    Returns
    -------
    Path
        ``PARENT/numba-HASH`` (see the module).
    """
    with _LOCK:
        if not _FOLDER:
            parent = _parent()
            folder = parent / f"numba-{_source_hash()}"
            try:
                folder.mkdir(parents=True, exist_ok=True)
                os.utime(folder)  # mark it in use
            except OSError:
                pass
            _prune(parent, folder)
            _FOLDER.append(folder)
        return _FOLDER[0]


class PackageCacheLocator(caching._CacheLocator):
    """numba cache locator for the package's own functions (see the module).

    Parameters
    ----------
    py_func : function
        The Python function compiled.
    py_file : str
        Its source file, inside the package.
    """

    def __init__(self, py_func: Callable, py_file: str) -> None:
        self._py_file = py_file
        self._lineno = py_func.__code__.co_firstlineno
        rel = Path(py_file).resolve().relative_to(_ROOT)
        self._cache_path = str(cache_folder() / rel.parent)

    def get_cache_path(self) -> str:
        """The folder this function's entries are kept in."""
        return self._cache_path

    def get_source_stamp(self) -> str:
        """The hash of every compiled source: an edit of any of them makes entries stale."""
        return _source_hash()

    def get_disambiguator(self) -> str:
        """The function's first line, as numba's own locators do."""
        return str(self._lineno)

    @classmethod
    def from_function(cls, py_func: Callable, py_file: str) -> PackageCacheLocator | None:
        """The locator of a package function, or None (not in the package; no folder)."""
        try:
            Path(py_file).resolve().relative_to(_ROOT)
        except ValueError:
            return None
        self = cls(py_func, py_file)
        try:
            self.ensure_cache_path()
        except OSError:
            return None
        return self


class _PackageCacheImpl(caching.CompileResultCacheImpl):
    _locator_classes = [PackageCacheLocator]


class _PackageCache(caching.FunctionCache):
    _impl_class = _PackageCacheImpl


class _LazyCache(caching._Cache):
    """The package's cache of one function, made on its first load or save."""

    def __init__(self, py_func: Callable) -> None:
        self._py_func = py_func
        self._cache: caching._Cache | None = None
        self._enabled = True

    def _real(self) -> caching._Cache:
        if self._cache is None:
            try:
                self._cache = _PackageCache(self._py_func)
            except RuntimeError:  # no locator (a read-only place, a frozen file)
                self._cache = caching.NullCache()
            if not self._enabled:
                self._cache.disable()
        return self._cache

    @property
    def cache_path(self) -> str | None:
        return self._real().cache_path

    def load_overload(self, sig, target_context):
        return self._real().load_overload(sig, target_context)

    def save_overload(self, sig, data):
        return self._real().save_overload(sig, data)

    def enable(self) -> None:
        self._enabled = True
        if self._cache is not None:
            self._cache.enable()

    def disable(self) -> None:
        self._enabled = False
        if self._cache is not None:
            self._cache.disable()

    def flush(self) -> None:
        if self._cache is not None:
            self._cache.flush()


def njit(*, cache: bool = True, error_model: str = "numpy",
         inline: str = "never") -> Callable[[Callable], numba.core.dispatcher.Dispatcher]:
    """numba's ``njit`` for the package's functions (see the module).

    Parameters
    ----------
    cache : bool
        Keep the compiled code on disk, in the package's cache folder.
    error_model : str
        numba's error model: ``"numpy"`` (a division by zero gives inf or NaN, as in
        numpy) or ``"python"`` (it raises).
    inline : str
        ``"always"`` to inline the function into its compiled callers (numba's IR
        inlining), ``"never"`` otherwise.

    Returns
    -------
    callable
        The decorator: a function to its numba dispatcher, compiled with
        ``fastmath=False`` whatever its callers' flags.
    """
    def decorate(fn: Callable) -> numba.core.dispatcher.Dispatcher:
        disp = numba.njit(error_model=error_model, inline=inline, fastmath=False,
                          cache=False)(fn)
        if cache:
            disp._cache = _LazyCache(disp.py_func)
        return disp

    return decorate


@intrinsic
def strict(typingctx):
    """Refuse, when compiling, a caller compiled with fast-math; no code otherwise.

    Call it first in a function whose algorithm needs IEEE arithmetic (an argument
    reduction, a compensated sum, a NaN screen): numba inlines an ``inline="always"``
    function with its caller's flags, and under fast-math such an algorithm silently
    gives other numbers (``sincos_medium(2.0)`` a sine of 0).

    Raises
    ------
    numba.core.errors.UnsupportedError
        When compiled into a function whose ``fastmath`` is set.
    """
    def codegen(context, builder, signature, args):
        if context.fastmath:
            raise errors.UnsupportedError(
                "slungload's compiled functions need IEEE arithmetic: compile the caller "
                "without fastmath (it would change their results, e.g. the argument "
                "reduction of slungload.trig.sincos)")
        return context.get_dummy_value()

    return types.none(), codegen
