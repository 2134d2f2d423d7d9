"""Progress of one long flight: a bar on a terminal, plain lines otherwise.

Nothing is shown for a flight that is over within :data:`DELAY` seconds of wall time.
After that, on a terminal (with tqdm installed, the ``sweep`` extra) a bar counts the
simulated seconds; anywhere else (a log, a pipe) one line every :data:`INTERVAL` seconds
and one at the end::

    run: 1200/5000 s simulated (24 %), 310x real time, 12 s left

(the rate counts the wall time since the flight began, a first compilation included).
"""

from __future__ import annotations

import sys
import time
from typing import Any, TextIO

from slungload import validation as check

__all__ = ["FlightProgress", "DELAY", "INTERVAL"]

#: Seconds of wall time before anything is shown.
DELAY = 2.0
#: Seconds between plain lines.
INTERVAL = 10.0


class FlightProgress:
    """Shows how much of a flight is flown.

    Parameters
    ----------
    duration : float
        The flight's simulated time (s), > 0.
    stream : text stream, optional
        Where to write (default ``sys.stderr``).
    enabled : bool
        Show nothing if False.
    delay, interval : float, optional
        Seconds of wall time before anything is shown, and between plain lines (s, >= 0);
        default :data:`DELAY` and :data:`INTERVAL`.
    label : str
        What the lines and the bar are called.
    """

    def __init__(self, duration: float, stream: TextIO | None = None, enabled: bool = True,
                 delay: float | None = None, interval: float | None = None,
                 label: str = "run") -> None:
        self.duration = check.positive("duration", duration, "s")
        self.delay = check.nonnegative("delay", DELAY if delay is None else delay, "s")
        self.interval = check.nonnegative("interval", INTERVAL if interval is None
                                          else interval, "s")
        self.label = label
        self.flown = 0.0
        self.lines = 0
        self._stream = sys.stderr if stream is None else stream
        self._enabled = enabled
        self._t0 = time.monotonic()
        self._last = -float("inf")
        self._said: float | None = None  # how far the last line said
        self._bar: Any = None
        self._tty = enabled and getattr(self._stream, "isatty", lambda: False)()

    def update(self, flown: float) -> None:
        """Note how far the flight has come.

        Parameters
        ----------
        flown : float
            Simulated time reached (s).
        """
        self.flown = float(flown)
        now = time.monotonic()
        if not self._enabled or now - self._t0 < self.delay:
            return
        if self._tty and self._bar is None:
            try:
                from tqdm import tqdm
            except ImportError:
                self._tty = False
            else:
                self._bar = tqdm(total=round(self.duration, 3), unit="s", file=self._stream,
                                 desc=self.label, dynamic_ncols=True,
                                 bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/"
                                            "{total:.1f} s simulated [{elapsed}<{remaining}]")
        if self._bar is not None:
            self._bar.update(round(self.flown, 3) - self._bar.n)
        elif now - self._last >= self.interval:
            self._line(now)

    def _line(self, now: float) -> None:
        self._last = now
        self._said = self.flown
        self.lines += 1
        wall = max(now - self._t0, 1e-9)
        rate = self.flown / wall
        left = f"{(self.duration - self.flown) / rate:.0f} s left" if rate > 0 else "- s left"
        pct = 100.0 * self.flown / self.duration
        print(f"{self.label}: {self.flown:.0f}/{self.duration:.0f} s simulated ({pct:.0f} %), "
              f"{rate:.3g}x real time, {left}", file=self._stream, flush=True)

    def close(self) -> None:
        """End the bar, or write the last line if any was written."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None
        elif self.lines and self._said != self.flown:  # the end, unless just said
            self._line(time.monotonic())
