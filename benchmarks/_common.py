"""Helpers shared by the benchmarks: machine description and repeated timing."""

from __future__ import annotations

import os
import platform
import statistics
import subprocess
import sys
import time
from collections.abc import Callable


def machine() -> str:
    """One line describing the machine and the software versions."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    import numba
    import numpy

    return (f"{cpu}; {os.cpu_count()} logical cores; {platform.system()} {platform.release()}; "
            f"Python {platform.python_version()}, numpy {numpy.__version__}, "
            f"numba {numba.__version__}")


def median_time(fn: Callable[[], object], repeats: int = 7) -> tuple[float, list[float]]:
    """Median wall time (s) of ``fn()`` over ``repeats`` calls, and all the times."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), times


def alternated_times(fns: dict, repeats: int) -> dict:
    """Wall times (s) of each ``fns[key]()``, called in turn, ``repeats`` rounds.

    Alternating the calls, run after run, lets a drift of the machine's speed hit every
    function alike.
    """
    times: dict = {k: [] for k in fns}
    for _ in range(repeats):
        for key, fn in fns.items():
            t0 = time.perf_counter()
            fn()
            times[key].append(time.perf_counter() - t0)
    return times


def fresh_process_seconds(code: str, env: dict | None = None) -> float:
    """Wall time (s) of a new Python process running ``code``."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True, env=env)
    return time.perf_counter() - t0
