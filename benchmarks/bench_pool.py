"""Windy circles in one process and in a pool of worker processes (one per core).

The 40 s MBA circle with the hybrid cable, a 3 m/s wind with moderate Dryden turbulence
(a new seed each flight) and the load's drag, as in ``bench_environment.py``: 20 flights
one after the other in this process, then 40 through a ``ProcessPoolExecutor`` with a
worker per core (warmed first), three times. It prints the wall time per flight of each
and the pool's speed-up over one process (at most the number of cores).

Run: ``python benchmarks/bench_pool.py`` (about a minute after compiling).
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor

sys.path.insert(0, os.path.dirname(__file__))

from _common import machine  # noqa: E402

import slungload as sl  # noqa: E402

SERIAL, PARALLEL, REPEATS = 20, 40, 3


def windy(seed: int) -> bool:
    """One windy circle; whether it completed."""
    p = sl.Params.sadr2014(load_drag_coefficient=0.47, load_diameter=0.2)
    wind = [sl.environment.ConstantWind([3.0, 0.0, 0.0]),
            sl.environment.Dryden("moderate", altitude=10.0, airspeed=3.0, seed=seed)]
    res = sl.simulate(sl.NewtonEulerModel(p), sl.ModelBasedController(p),
                      sl.trajectories.Circle(), 40.0, cable="hybrid", disturbances=wind)
    return res.completed


def main() -> int:
    print("machine:", machine())
    workers = os.cpu_count() or 1
    windy(0)
    serial, pooled = [], []
    with ProcessPoolExecutor(workers) as pool:
        assert all(pool.map(windy, range(2 * workers)))  # every worker warm
        for _ in range(REPEATS):
            t0 = time.perf_counter()
            assert all(windy(s) for s in range(SERIAL))
            serial.append((time.perf_counter() - t0) / SERIAL)
            t0 = time.perf_counter()
            assert all(pool.map(windy, range(PARALLEL)))
            pooled.append((time.perf_counter() - t0) / PARALLEL)
    s, p = statistics.median(serial), statistics.median(pooled)
    print(f"one process: {s * 1e3:.1f} ms per flight (median of {REPEATS} x {SERIAL})")
    print(f"pool of {workers}: {p * 1e3:.1f} ms per flight (median of {REPEATS} x {PARALLEL})")
    print(f"speed-up {s / p:.2f} on {workers} cores")
    return 0


if __name__ == "__main__":
    sys.exit(main())
