"""Speed of a flight in the real world: the 40 s MBA circle with the hybrid cable, a steady
wind with moderate Dryden turbulence, and the load's drag, against the same circle calm
with the paper's taut cable, timed alternately in one process; and the calm circle flown
by the 9-DOF model with a winch paying out half a metre and hauling it back.

Both are ``slungload.simulate(plant, controller, circle, 40.0, ...)`` at 1 kHz, warm (after
a first call, so compilation is excluded), Newton-Euler plant; the environment's flight
includes generating the turbulence for the run (its rows are made per call). Median of 15
alternate runs each. Target: the environment's flight at least 800 times faster than real
time; the ratio of the two is printed.

Run: ``python benchmarks/bench_environment.py`` (about a minute after compiling).
``--before OTHER_CHECKOUT`` also times the calm circle of another checkout (loaded beside
this one as in ``bench_ab.py``, e.g. the tree before the real-world physics), alternated
with the others, and prints the environment's flight as a multiple of it.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, os.path.dirname(__file__))

from _common import alternated_times, machine  # noqa: E402
from bench_ab import load_old  # noqa: E402

import slungload as sl  # noqa: E402

DURATION = 40.0
REPEATS = 15
RT_TARGET = 800.0  # x real time, warm


def flights() -> dict:
    """The timed flights, warmed up."""
    calm_p = sl.Params.sadr2014()
    windy_p = sl.Params.sadr2014(load_drag_coefficient=0.47, load_diameter=0.2)
    circle = sl.trajectories.Circle()

    def calm() -> sl.SimResult:
        return sl.simulate(sl.NewtonEulerModel(calm_p), sl.ModelBasedController(calm_p),
                           circle, DURATION, cable="taut")

    def windy() -> sl.SimResult:
        wind = [sl.environment.ConstantWind([3.0, 0.0, 0.0]),
                sl.environment.Dryden("moderate", altitude=10.0, airspeed=3.0, seed=1)]
        return sl.simulate(sl.NewtonEulerModel(windy_p), sl.ModelBasedController(windy_p),
                           circle, DURATION, cable="hybrid", disturbances=wind)

    def winch() -> sl.SimResult:  # the 9-DOF model, the winch paying out and hauling in
        w = sl.Winch(reference=[[5.0, 1.0], [15.0, 1.5], [30.0, 1.0]])
        return sl.simulate(sl.NewtonEulerModel(calm_p), sl.ModelBasedController(calm_p),
                           circle, DURATION, winch=w)

    for f in (calm, windy, winch):
        res = f()
        assert res.completed, res.event
    return {"calm, taut cable": calm, "hybrid cable, wind + Dryden + load drag": windy,
            "calm, a winch (9-DOF model)": winch}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", type=Path, help="another checkout: time its calm circle too")
    args = ap.parse_args()
    print("machine:", machine())
    with tempfile.TemporaryDirectory() as tmp:
        return _timed(flights(), args.before, Path(tmp))


def _timed(fs: dict, before: Path | None, tmp: Path) -> int:
    """Time the flights alternately (and the other checkout's calm circle); print."""
    old_name = None
    if before is not None:
        old = load_old(before.resolve(), tmp)
        p, circle = old.Params.sadr2014(), old.trajectories.Circle()

        def old_calm() -> None:  # the public API every version has
            old.simulate(old.NewtonEulerModel(p), old.ModelBasedController(p), circle,
                         DURATION)

        old_calm()
        old_name = f"calm, {before.name} (the other checkout)"
        fs = {**fs, old_name: old_calm}
    times = alternated_times(fs, REPEATS)
    med = {k: statistics.median(v) for k, v in times.items()}
    for name, v in times.items():
        print(f"{name}: median {med[name] * 1e3:.1f} ms over {len(v)} runs (min "
              f"{min(v) * 1e3:.1f}, max {max(v) * 1e3:.1f}) -> "
              f"{DURATION / med[name]:.0f} x real time")
    calm, windy, winch = (med[k] for k in list(fs)[:3])
    if old_name is not None:
        print(f"environment / calm of the other checkout: {windy / med[old_name]:.2f} x the time")
    print(f"winch / calm: {winch / calm:.2f} x the time")
    rt = DURATION / windy
    print(f"environment / calm: {windy / calm:.2f} x the time; "
          f"{rt:.0f} x real time, >= {RT_TARGET:.0f}x: "
          + ("target met" if rt >= RT_TARGET else "target NOT met"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
