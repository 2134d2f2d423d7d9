"""Every registered controller on the 40 s circle (1 kHz, Newton-Euler plant, hybrid
cable): ``run_scenario("circle", controller=NAME)`` warm, the controllers taking turns
run after run so that a drift of the machine's speed hits them alike. Reports each one's
median, times faster than real time, and its ratio to the paper's MBA in the same run.

Target (the control issue): every controller at least 800 times faster than real time.

Run: ``python benchmarks/bench_controllers.py [--repeats N]`` (about 30 s).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(__file__))

from _common import alternated_times, machine  # noqa: E402

import slungload as sl  # noqa: E402
from slungload.control.registry import CONTROLLERS  # noqa: E402

DURATION = 40.0
TARGET = 800.0  # x real time


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=15)
    args = ap.parse_args()
    print(machine())
    fns = {}
    for name in CONTROLLERS:
        def fly(name: str = name) -> None:
            res = sl.run_scenario("circle", controller=name)
            assert res.completed and abs(res.t[-1] - DURATION) < 1e-9
        fly()  # compile, or load the cache
        fns[name] = fly
    times = alternated_times(fns, args.repeats)
    mba = statistics.median(times["mba"])
    for name, ts in times.items():
        med = statistics.median(ts)
        rt = DURATION / med
        print(f"{name:14s} median {1e3 * med:6.1f} ms over {len(ts)} runs (min "
              f"{1e3 * min(ts):.1f}, max {1e3 * max(ts):.1f}) -> {rt:5.0f} x real time; "
              f"{med / mba:.2f} of the MBA's time; >= {TARGET:.0f}x: "
              + ("met" if rt >= TARGET else "NOT met"))


if __name__ == "__main__":
    main()
