"""Progress of a study: a bar on a terminal, plain lines otherwise.

On a terminal (and with tqdm installed, the ``sweep`` extra) a bar shows the runs done,
runs per second, the time left and the failures so far; anywhere else (a log, a pipe, a
notebook's captured stream) one line every :data:`INTERVAL` seconds and one at the end::

    sweep: 340/1000 runs (34 %), 25.1 runs/s, 26 s left; 0 errors, 2 events
"""

from __future__ import annotations

import sys
import time
from typing import Any, TextIO

from slungload import validation as check

__all__ = ["Progress", "INTERVAL"]

#: Seconds between plain progress lines.
INTERVAL = 10.0


class Progress:
    """Counts finished runs and shows it.

    Parameters
    ----------
    total : int
        Runs in the study.
    done : int
        Runs already done before this call (a resumed study).
    stream : text stream, optional
        Where to write (default ``sys.stderr``).
    enabled : bool
        Show nothing if False (the counts are still kept).
    interval : float
        Seconds between plain lines (s, >= 0; 0 writes one per chunk).
    label : str
        What the lines and the bar are called.
    """

    def __init__(self, total: int, done: int = 0, stream: TextIO | None = None,
                 enabled: bool = True, interval: float = INTERVAL,
                 label: str = "sweep") -> None:
        self.total, self.done = total, done
        self.label = label
        self.errors = self.events = 0
        self._start_done = done
        self._stream = sys.stderr if stream is None else stream
        self._enabled = enabled
        self._interval = check.nonnegative("interval", interval, "s")
        self._t0 = self._last = time.monotonic()
        self._shown: tuple | None = None  # the counts the last line showed
        self._bar: Any = None
        if enabled and getattr(self._stream, "isatty", lambda: False)():
            try:
                from tqdm import tqdm
            except ImportError:
                tqdm = None
            if tqdm is not None:
                self._bar = tqdm(total=total, initial=done, unit="run", file=self._stream,
                                 desc=label, dynamic_ncols=True)

    def update(self, rows: list[dict]) -> None:
        """Count a chunk of finished rows.

        Parameters
        ----------
        rows : list of dict
            The rows (their ``error`` and ``event`` are counted as failures).
        """
        self.done += len(rows)
        self.errors += sum(r.get("error") is not None for r in rows)
        self.events += sum(r.get("event") is not None for r in rows)
        if self._bar is not None:
            self._bar.update(len(rows))
            self._bar.set_postfix(errors=self.errors, events=self.events, refresh=False)
        elif self._enabled and time.monotonic() - self._last >= self._interval:
            self._line()

    def _line(self) -> None:
        self._last = now = time.monotonic()
        self._shown = (self.done, self.errors, self.events)
        rate = (self.done - self._start_done) / max(now - self._t0, 1e-9)
        left = f"{(self.total - self.done) / rate:.0f} s left" if rate > 0 else "- s left"
        pct = 100.0 * self.done / self.total if self.total else 100.0
        print(f"{self.label}: {self.done}/{self.total} runs ({pct:.0f} %), {rate:.1f} runs/s, "
              f"{left}; {self.errors} errors, {self.events} events", file=self._stream,
              flush=True)

    def close(self) -> None:
        """End the bar, or write the last line (unless the last line written already
        shows the final counts)."""
        if self._bar is not None:
            self._bar.close()
        elif self._enabled and self._shown != (self.done, self.errors, self.events):
            self._line()
