"""Study throughput: the paper's square (39 s, MBA, metrics only) flown N times by
``slungload.sweep.run``, with the load mass drawn uniformly within +-30 %.

For each N (default 10, 100, 1000; ``--runs`` to choose, e.g. ``--runs 10000``) and each
way of flying (one process; the local pool of every core; a Dask ``LocalCluster`` of as
many worker processes, if Dask is installed), the wall time of the whole study with rows
kept in memory, its median over ``--repeats`` repeats, the ways taking turns within each
repeat so that a drift of the machine's speed hits them alike (the pool and the cluster
are started before the clock, as a user's would be for many studies; each is warmed by
one small study first). Reports flights per second, simulated seconds per wall second, the
cost per run against N, the pool's speed-up over one process, Dask's time against the
pool's, and the ratio to the target of 6,500 simulated seconds per wall second (10,000
squares in 60 s). Checks that every way gives the same table.

Run: ``python benchmarks/bench_sweep.py`` (about 15 minutes on 2 cores; the tables are
flown once more first, to check them).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(__file__))

from _common import alternated_times, machine  # noqa: E402

import slungload as sl  # noqa: E402
from slungload.sweep.execute import local_pool  # noqa: E402

SIM_SECONDS = 39.0
TARGET = 6500.0  # simulated s per wall s


def spec(n: int) -> dict:
    return {"sweep": {"scenario": "square", "runs": n, "seed": 1},
            "factors": {"params.m_load": {"uniform": [0.21, 0.39]}}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, nargs="+", default=[10, 100, 1000])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-dask", action="store_true")
    args = ap.parse_args()
    workers = os.cpu_count() or 1
    print(machine())
    sl.sweep.run(spec(2), workers=1)  # compile (or load the cache) here
    ways = {"one process": lambda n: sl.sweep.run(spec(n), workers=1)}
    pool = local_pool(workers)
    sl.sweep.run(spec(2 * workers), executor=pool, workers=workers)
    ways[f"pool of {workers}"] = lambda n: sl.sweep.run(spec(n), executor=pool, workers=workers)
    cluster = None
    if not args.no_dask:
        try:
            from slungload.sweep.cluster import dask_executor
            cluster = dask_executor(local_workers=workers)
            dask_ex, n_dask, _ = cluster.__enter__()
            sl.sweep.run(spec(2 * workers), executor=dask_ex, workers=n_dask)
            ways[f"Dask LocalCluster of {n_dask}"] = lambda n: sl.sweep.run(
                spec(n), executor=dask_ex, workers=n_dask)
        except ImportError as exc:
            print(f"(no Dask: {exc})")
    results: dict = {}
    try:
        for n in args.runs:
            fns = {name: (lambda fly=fly, n=n: fly(n)) for name, fly in ways.items()
                   if not (name == "one process" and n > 1000)}  # an hour of one core
            tables = {name: fn() for name, fn in fns.items()}  # also checks the tables
            first = next(iter(tables.values()))
            for name, table in tables.items():
                assert table.equals(first), f"{name} gave another table"
            times = alternated_times(fns, args.repeats)
            for name, ts in times.items():
                t = statistics.median(ts)
                results[(n, name)] = t
                rate = n * SIM_SECONDS / t
                print(f"N = {n:6d}  {name:28s} {t:8.2f} s  {n / t:7.1f} flights/s  "
                      f"{rate:7.0f} sim s/s  {1e3 * t / n:6.1f} ms/run  "
                      f"{rate / TARGET:5.2f} of the target  (runs: "
                      + ", ".join(f"{x:.2f}" for x in ts) + ")", flush=True)
            one, pooled = results.get((n, "one process")), results[(n, f"pool of {workers}")]
            if one:
                print(f"           pool speed-up over one process: {one / pooled:.2f}")
            dask = [v for (m, k), v in results.items() if m == n and k.startswith("Dask")]
            if dask:
                print(f"           Dask time / pool time: {dask[0] / pooled:.2f}")
    finally:
        pool.shutdown()
        if cluster is not None:
            cluster.__exit__(None, None, None)


if __name__ == "__main__":
    main()
