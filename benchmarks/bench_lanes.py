"""Runs as lanes: the paper's square (39 s, MBA, load mass drawn in +-30 %) flown n at a
time by ``slungload.sim.lanes.fly_lanes`` against the same runs flown one after the other
by ``Flight.run()``, in one process.

For each batch size n (default 8, 12, 16, 24, 32), the wall time of the n runs both ways,
the ways taking turns within each repeat (medians of ``--repeats``), the flights prepared
before the clock (their reference sampled once, as a study's are). Reports the time per
run, simulated seconds per wall second, the ratio, and the compiled loop's time alone
(the lanes' kernel against ``run_compiled``), so that the loop's gain shows apart from
what every run costs around it (sampling the reference, building the result); and the
lanes with no record, their metrics gathered as they fly (``record=False``, what a study
does), the whole run and the loop. Checks that the ways give the same records and the
same metrics, bit for bit.

Run: ``python benchmarks/bench_lanes.py`` (about a minute on 2 cores, after the first
compilation).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))

from _common import machine  # noqa: E402

import slungload as sl  # noqa: E402
from slungload.scenario import scenario_spec  # noqa: E402
from slungload.sim import Flight, lanes  # noqa: E402
from slungload.trajectories.memo import Remembered  # noqa: E402

SIM_SECONDS = 39.0


def _timed(module, name: str, spent: list):
    """``module.name`` wrapped so that its wall time adds to spent[0]."""
    fn = getattr(module, name)

    def wrapper(*args):
        t0 = time.perf_counter()
        out = fn(*args)
        spent[0] += time.perf_counter() - t0
        return out

    return fn, wrapper


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[8, 12, 16, 24, 32])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    print(machine())
    sc = sl.load_scenario("square")
    sc = dataclasses.replace(sc, trajectory=Remembered(sc.trajectory))
    rng = np.random.default_rng(11)

    def flights(masses):
        return [Flight.from_spec(scenario_spec(sc, params=sc.params.replace(m_load=float(m))))
                for m in masses]

    lanes.fly_lanes(flights([0.3] * 2))  # compile (or load the cache) here
    flights([0.3])[0].run()
    print(f"{'n':>3s} {'alone ms/run':>13s} {'lanes ms/run':>13s} {'ratio':>6s} "
          f"{'loop alone':>11s} {'loop lanes':>11s} {'ratio':>6s} {'lanes sim s/s':>14s} "
          f"{'metrics only ms/run':>20s} {'its loop':>9s}")
    for n in args.sizes:
        masses = rng.uniform(0.21, 0.39, n)
        # the records, bit for bit
        for a, b in zip(lanes.fly_lanes(flights(masses)), [f.run() for f in flights(masses)],
                        strict=True):
            assert np.array_equal(a.state, b.state) and np.array_equal(a.U, b.U)
        assert (lanes.fly_lanes(flights(masses), record=False)
                == [f.run().metrics() for f in flights(masses)])
        total = {"alone": [], "lanes": [], "metrics": []}
        kernel = {"alone": [], "lanes": [], "metrics": []}
        for _ in range(args.repeats):
            for way in ("alone", "lanes", "metrics"):
                batch = flights(masses)
                spent = [0.0]
                if way == "alone":
                    orig, loop_fn = _timed(sys.modules["slungload.sim.flight"], "run_compiled",
                                           spent)
                    sys.modules["slungload.sim.flight"].run_compiled = loop_fn
                    t0 = time.perf_counter()
                    for f in batch:
                        f.run()
                    t = time.perf_counter() - t0
                    sys.modules["slungload.sim.flight"].run_compiled = orig
                else:  # the lanes' kernel, and the loop of one run for those that leave
                    orig, loop_fn = _timed(lanes, "_run_lanes", spent)
                    orig2, loop_fn2 = _timed(lanes, "run_compiled", spent)
                    lanes._run_lanes, lanes.run_compiled = loop_fn, loop_fn2
                    t0 = time.perf_counter()
                    lanes.fly_lanes(batch, record=way == "lanes")
                    t = time.perf_counter() - t0
                    lanes._run_lanes, lanes.run_compiled = orig, orig2
                total[way].append(t / n)
                kernel[way].append(spent[0] / n)
        med = {w: statistics.median(v) for w, v in total.items()}
        kmed = {w: statistics.median(v) for w, v in kernel.items()}
        print(f"{n:3d} {med['alone'] * 1e3:13.2f} {med['lanes'] * 1e3:13.2f} "
              f"{med['alone'] / med['lanes']:6.2f} {kmed['alone'] * 1e3:9.2f}ms "
              f"{kmed['lanes'] * 1e3:9.2f}ms {kmed['alone'] / kmed['lanes']:6.2f} "
              f"{SIM_SECONDS / med['lanes']:14.0f} {med['metrics'] * 1e3:20.2f} "
              f"{kmed['metrics'] * 1e3:7.2f}ms")
    print(f"(the vector loops fly all {lanes.LANES} lanes whatever n; 'loop' is "
          "run_compiled alone, or the lanes' kernel and run_compiled for the runs that "
          "left the batch)")


if __name__ == "__main__":
    main()
