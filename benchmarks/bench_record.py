"""What recording every control instant costs: a calm 30 s open-loop flight at 1 kHz
(Newton-Euler, hybrid cable, the load swinging) with ``record_every`` = 1, 10 and 1000,
timed alternately in one process, warm. The flight is the same; only the samples kept
differ.

Run: ``python benchmarks/bench_record.py`` (about half a minute after compiling).
"""

from __future__ import annotations

import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(__file__))

from _common import alternated_times, machine  # noqa: E402

import slungload as sl  # noqa: E402

DURATION = 30.0
REPEATS = 20
STRIDES = (1, 10, 1000)


def main() -> int:
    print("machine:", machine())
    p = sl.Params.sadr2014()
    x0 = sl.initial_state(p, [0.0, 0.0, 2.0])
    x0[7] = 0.1
    plant = sl.NewtonEulerModel(p)
    U = [p.hover_thrust, 0.0, 0.0, 0.0]
    flights = {e: (lambda e=e: sl.simulate(plant, U, None, DURATION, x0=x0, record_every=e))
               for e in STRIDES}
    for f in flights.values():
        assert f().completed
    for e, v in alternated_times(flights, REPEATS).items():
        med = statistics.median(v)
        print(f"record_every = {e:>4}: median {med * 1e3:.1f} ms (min {min(v) * 1e3:.1f}) over "
              f"{len(v)} runs -> {DURATION / med:.0f} x real time")
    return 0


if __name__ == "__main__":
    sys.exit(main())
