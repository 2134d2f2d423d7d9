"""Saying so when a flight waits for the compiler.

The first flight of a model and controller with a version of the code compiles them
(:mod:`slungload._jit` caches the result; later flights load it in well under a second).
That compile takes from seconds to half a minute or more on a small machine, and nobody should
wait without a word: :func:`noticed` wraps the engine's calls into compiled code
(:class:`slungload.sim.flight.Flight`, :func:`slungload.sim.lanes.fly_lanes`) and, once per
process, when numba has been compiling for more than :data:`AFTER` seconds, logs one line
on the ``slungload`` logger (level WARNING, so that Python prints it on stderr unless the
user configured logging otherwise) saying what compiles and how long the last compile on
this machine took, if one was timed.

It listens to numba's ``numba:compile`` events only while the engine's call runs
(``numba.core.event.install_listener``): nothing is registered with numba otherwise. The
length of each compile that was announced is kept in the cache folder, one file per kind
of compile (``compile-seconds.txt`` for a single flight's, ``compile-seconds-the-
simulator-s-lanes.txt`` for the lanes'), for the next announcement of the same kind.
"""

from __future__ import annotations

import contextlib
import logging
import re
import threading
import time
from collections.abc import Iterator

from numba.core import event

from slungload import _jit

__all__ = ["noticed", "AFTER", "LOGGER"]

#: Seconds of compiling before the notice is given (a load from the cache takes less).
AFTER = 1.0
#: The logger the notice goes to.
LOGGER = logging.getLogger("slungload")

_SAID = threading.Event()  # once per process


def _file(what: str) -> str:
    """The file that keeps how long the last announced compile of ``what`` took (one per
    kind of compile: the lanes' and a single flight's differ several times over)."""
    if what == "the simulator":
        return "compile-seconds.txt"
    return "compile-seconds-" + re.sub(r"[^a-z0-9]+", "-", what.lower()).strip("-") + ".txt"


def _last_seconds(what: str) -> float | None:
    """How long the last announced compile of ``what`` took on this machine (s), if known."""
    try:
        return float((_jit.cache_folder().parent / _file(what)).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def _message(what: str) -> str:
    last = _last_seconds(what)
    how_long = (f"the last compile here took {last:.0f} s" if last is not None
                else "about half a minute on a small machine")
    return (f"slungload: compiling {what} for this version of the code (once: later runs "
            f"load it from the cache; {how_long})")


class _Listener(event.Listener):
    """Starts a timer when numba starts compiling; the timer gives the notice."""

    def __init__(self, what: str, after: float) -> None:
        self._what, self._after = what, after
        self._depth = 0
        self._timer: threading.Timer | None = None
        self._t0 = 0.0
        self._spoke = False

    def _say(self) -> None:
        if not _SAID.is_set():
            _SAID.set()
            self._spoke = True
            LOGGER.warning(_message(self._what))

    def on_start(self, ev: event.Event) -> None:
        if self._depth == 0 and not _SAID.is_set():
            self._t0 = time.perf_counter()
            self._timer = threading.Timer(self._after, self._say)
            self._timer.daemon = True
            if self._after > 0.0:
                self._timer.start()
            else:  # at once (a caller that wants the notice for any compile)
                self._say()
        self._depth += 1

    def on_end(self, ev: event.Event) -> None:
        self._depth -= 1
        if self._depth == 0 and self._timer is not None:
            self._timer.cancel()
            self._timer = None
            if self._spoke:
                self._spoke = False
                seconds = time.perf_counter() - self._t0
                with contextlib.suppress(OSError):
                    (_jit.cache_folder().parent / _file(self._what)).write_text(
                        f"{seconds:.1f}\n", encoding="utf-8")


@contextlib.contextmanager
def noticed(what: str = "the simulator", after: float | None = None) -> Iterator[None]:
    """Within the block, a compile longer than ``after`` seconds is announced (see the module).

    Parameters
    ----------
    what : str
        What compiles, for the notice (``"the simulator"``).
    after : float, optional
        Seconds of compiling before the notice (default :data:`AFTER`).

    Yields
    ------
    None
    """
    if _SAID.is_set():
        yield
        return
    listener = _Listener(what, AFTER if after is None else after)
    with event.install_listener("numba:compile", listener):
        yield
