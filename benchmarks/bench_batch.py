"""Monte Carlo throughput: N = 200 circle flights (MBA, 40 s at 1 kHz each), load mass drawn
uniformly in [0.1, 0.5] kg (``Params.sadr2014(m_load=...)``, fixed seed).

(a) serially in this process (warm: one flight first), (b) with
``concurrent.futures.ProcessPoolExecutor(max_workers=os.cpu_count())``, each worker warmed
by one flight in its initializer before the clock starts (the pool is created and warmed,
then the batch is timed). Reports runs per second, simulated seconds per wall second, and
the speed-up of (b) over (a); checks that both give the same results.

Run: ``python benchmarks/bench_batch.py`` (about 20 s on 2 cores).
"""

from __future__ import annotations

import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))

from _common import machine  # noqa: E402

import slungload as sl  # noqa: E402

N = 200
DURATION = 40.0
M_LOAD = (0.1, 0.5)  # kg
SEED = 2014


def fly(m_load: float) -> tuple[bool, float]:
    """One circle flight with the given load mass; (completed, RMS position error in m)."""
    p = sl.Params.sadr2014(m_load=float(m_load))
    res = sl.run_scenario("circle", controller="mba", params=p, controller_params=p)
    err = res.state[:, :3] - res.reference[:, :3]
    return bool(res.completed), float(np.sqrt(np.mean(np.sum(err**2, axis=1))))


def _warm() -> None:
    fly(0.3)  # compile or load the cache in this worker


def _pid_after(delay: float) -> int:
    time.sleep(delay)
    return os.getpid()


def _warm_pool(pool: ProcessPoolExecutor, workers: int) -> None:
    """Wait until every worker process has started and run its initializer."""
    seen: set[int] = set()
    for _ in range(100):
        seen.update(pool.map(_pid_after, [0.05] * workers))
        if len(seen) >= workers:
            return


def _report(label: str, wall: float) -> None:
    print(f"{label}: {N} runs in {wall:.2f} s -> {N / wall:.1f} runs/s, "
          f"{N * DURATION / wall:.0f} simulated s per wall s")


def main() -> None:
    print(f"machine: {machine()}")
    with open("/proc/loadavg", encoding="utf-8") as fh:
        print(f"load average at start: {' '.join(fh.read().split()[:3])}")
    masses = np.random.default_rng(SEED).uniform(*M_LOAD, size=N)

    _warm()
    t0 = time.perf_counter()
    serial = [fly(m) for m in masses]
    t_serial = time.perf_counter() - t0
    _report("(a) serial, one process, warm", t_serial)

    workers = os.cpu_count() or 1
    with ProcessPoolExecutor(max_workers=workers, initializer=_warm) as pool:
        _warm_pool(pool, workers)
        t0 = time.perf_counter()
        parallel = list(pool.map(fly, masses, chunksize=max(1, N // (4 * workers))))
        t_par = time.perf_counter() - t0
    _report(f"(b) ProcessPoolExecutor, {workers} workers, warm", t_par)
    print(f"speed-up (b) over (a): {t_serial / t_par:.2f}x on {workers} logical cores")

    assert serial == parallel, "serial and parallel results differ"
    done = sum(c for c, _ in serial)
    rms = np.array([e for _, e in serial])
    print(f"check: {done}/{N} flights completed; RMS position error "
          f"{rms.min():.5f}-{rms.max():.5f} m over m_load in [{masses.min():.3f}, "
          f"{masses.max():.3f}] kg; serial and parallel results identical")


if __name__ == "__main__":
    main()
