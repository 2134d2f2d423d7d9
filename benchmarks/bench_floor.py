"""The floor the C library's trigonometry puts under a flight: the paper's square (39 s, MBA).

Every control period of the compiled loop calls the C library (libm) for the sines and
cosines of the model's kernel (four RK4 stages, five angles each), the controller's and
the state checks'. Those calls are scalar whatever the batching: flying runs as lanes of
a vector can only share out the rest of the arithmetic. This script measures both halves:

1. **How many calls per period.** It builds a small interposer of ``sincos``, ``sin``,
   ``cos``, ``tan``, ``asin``, ``acos`` and ``atan2`` with the system's C compiler, and
   flies the square's compiled loop once in a child process with it preloaded
   (``LD_PRELOAD``): the compiled code resolves its libm calls through it, and it counts
   them while the flight runs.
2. **What a call costs.** In compiled loops over the angles the flight recorded (so the
   arguments are the flight's own sizes), the median over several runs of each
   function's time per call.

It reports the trigonometry's time per period, the speed it alone allows (simulated
seconds per wall second, per core), the loop's own time per period in the same process,
and what 10,000 squares would take on 2 cores if nothing but the trigonometry were left.

Run: ``python benchmarks/bench_floor.py`` (about a minute; needs ``cc``).
"""

from __future__ import annotations

import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(__file__))

import numpy as np  # noqa: E402
from _common import machine  # noqa: E402
from numba import njit  # noqa: E402

FUNCS = ("sincos", "sin", "cos", "tan", "asin", "acos", "atan2")

_INTERPOSER = r"""
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
static unsigned long n[7];
static int on = 0;
void count_on(void) { int i; for (i = 0; i < 7; i++) n[i] = 0; on = 1; }
void count_report(void) {
    on = 0;
    printf("%lu %lu %lu %lu %lu %lu %lu\n", n[0], n[1], n[2], n[3], n[4], n[5], n[6]);
    fflush(stdout);
}
#define ONE(name, i) double name(double x) { static double (*f)(double); \
    if (!f) f = (double (*)(double))dlsym(RTLD_NEXT, #name); if (on) n[i]++; return f(x); }
ONE(sin, 1)
ONE(cos, 2)
ONE(tan, 3)
ONE(asin, 4)
ONE(acos, 5)
double atan2(double y, double x) { static double (*f)(double, double);
    if (!f) f = (double (*)(double, double))dlsym(RTLD_NEXT, "atan2");
    if (on) n[6]++; return f(y, x); }
void sincos(double x, double *s, double *c) { static void (*f)(double, double *, double *);
    if (!f) f = (void (*)(double, double *, double *))dlsym(RTLD_NEXT, "sincos");
    if (on) n[0]++; f(x, s, c); }
"""

_CHILD = r"""
import ctypes, sys
lib = ctypes.CDLL(sys.argv[1])
sys.path.insert(0, sys.argv[2])
from bench_floor import square_loop
fly, n = square_loop()
fly()  # compile or load the cache outside the count
lib.count_on()
fly()
lib.count_report()
print(n)
"""


def square_loop():
    """The square's compiled loop, ready to fly again and again, and its periods."""
    from slungload.scenario import scenario_spec
    from slungload.sim.flight import Flight
    from slungload.sim.hybrid import hybrid_arrays
    from slungload.sim.loop import loop_arrays, run_compiled

    f = Flight.from_spec(scenario_spec("square", controller="mba"))
    n = f.n_steps
    t = np.arange(n + 1) * f.dt
    ref = np.ascontiguousarray(f.reference.evaluate(t).packed())
    d = f._rows(0, n)
    code, comp = f.form

    def fly():
        outs = (np.empty(n + 1, dtype=np.int64), np.empty((n + 1, 16)),
                np.empty((n + 1, 4)), np.empty((n + 1, 4)), np.empty(n + 1),
                np.empty((n + 1, 6)), np.empty(n + 1, dtype=np.int8))
        res = run_compiled(f.model_code, f.y0, f.p.copy(), f.dt, n, 0, n, f.substeps, code,
                           comp.gains, comp.state.copy(), comp.model_params, ref, d, f.lim,
                           f.lim, f.cable_code, f.restitution, np.zeros((1, 3)), f.wset,
                           hybrid_arrays(), f.every, outs, loop_arrays(16))
        assert res[1] == 0 and res[0] == n + 1
        return outs

    return fly, n


def counts_per_period() -> dict:
    """libm calls per control period of the square, counted by the interposer."""
    with tempfile.TemporaryDirectory() as tmp:
        src, lib = Path(tmp) / "count.c", Path(tmp) / "libcount.so"
        src.write_text(_INTERPOSER)
        subprocess.run(["cc", "-O2", "-shared", "-fPIC", str(src), "-o", str(lib), "-ldl"],
                       check=True)
        env = {**os.environ, "LD_PRELOAD": str(lib)}
        out = subprocess.run([sys.executable, "-c", _CHILD, str(lib),
                              os.path.dirname(os.path.abspath(__file__))],
                             env=env, check=True, capture_output=True, text=True).stdout
    counts, periods = out.split("\n")[0].split(), int(out.split("\n")[1])
    return {name: int(c) / periods for name, c in zip(FUNCS, counts, strict=True)}


@njit
def _sincos(x, reps):
    s = 0.0
    for _ in range(reps):
        for v in x:
            s += math.sin(v) * math.cos(v)
    return s


@njit
def _one(x, reps, which):
    s = 0.0
    for _ in range(reps):
        for v in x:
            if which == 0:
                s += math.sin(v)
            elif which == 1:
                s += math.tan(v)
            elif which == 2:
                s += math.asin(v)
            else:
                s += math.atan2(v, 9.0)
    return s


@njit
def _empty(x, reps):
    s = 0.0
    for _ in range(reps):
        for v in x:
            s += v * 1.000001
    return s


def _ns_per_call(fn, x: np.ndarray, *args, repeats: int = 7, reps: int = 20) -> float:
    fn(x[:10], 1, *args)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(x, reps, *args)
        times.append(time.perf_counter() - t0)
    return statistics.median(times) / (reps * x.size) * 1e9


def main() -> None:
    from slungload.models.state import ALPHA, BETA, PHI, THETA

    print(machine())
    counts = counts_per_period()
    print("libm calls per control period (counted): "
          + ", ".join(f"{k} {v:g}" for k, v in counts.items() if v))
    fly, n = square_loop()
    fly()
    loop_times = []
    for _ in range(9):
        t0 = time.perf_counter()
        outs = fly()
        loop_times.append(time.perf_counter() - t0)
    loop_ns = statistics.median(loop_times) / n * 1e9
    state = outs[1]
    angles = np.ascontiguousarray(state[:, [PHI, THETA, ALPHA, BETA]].ravel())
    base = _ns_per_call(_empty, angles)
    cost = {"sincos": _ns_per_call(_sincos, angles) - base,
            "sin": _ns_per_call(_one, angles, 0) - base,
            "tan": _ns_per_call(_one, np.full(1000, 1.2), 1) - base,
            "asin": _ns_per_call(_one, np.clip(angles, -1, 1), 2) - base,
            "atan2": _ns_per_call(_one, angles, 3) - base}
    cost["cos"] = cost["sin"]
    cost["acos"] = cost["asin"]
    print("cost per call (ns, median, the flight's own angles): "
          + ", ".join(f"{k} {v:.1f}" for k, v in cost.items() if counts.get(k)))
    floor_ns = sum(counts[k] * cost[k] for k in counts)
    rate = 1.0 / (floor_ns * 1e-9) * 1e-3  # periods of 1 ms per wall second
    print(f"trigonometry per period: {floor_ns:.0f} ns -> at most {rate:,.0f} simulated s "
          "per wall s per core, were it all that is left")
    print(f"the compiled loop (same process, median of 9): {loop_ns:.0f} ns per period, "
          f"{1e6 / loop_ns:,.0f} x real time; trigonometry {floor_ns / loop_ns:.0%} of it")
    print(f"10,000 squares on 2 cores, nothing but the trigonometry: "
          f"{10_000 * n * floor_ns * 1e-9 / 2:.0f} s (target 60 s)")


if __name__ == "__main__":
    main()
