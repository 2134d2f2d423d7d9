"""Speed of the circle case study: 40 s simulated, 1 kHz control, Newton-Euler plant.

(a) In process, warm (after a first call, so compilation is excluded), median of 9 runs:

* ``slungload.run_scenario("circle", controller="mba")``: scenario parsing, controller and
  trajectory set-up, reference sampling and the compiled loop;
* the same with ``controller="pid"``;
* the bare loop: ``simulate(plant, controller, trajectory, 40.0)`` with the plant, the
  controller and the trajectory built once;
* (for information) ``run_compiled`` alone, the reference already sampled.

Target: >= 1000 x real time (simulated s per wall s) warm.

(b) The whole command ``python -m slungload.cli run circle --out TMPDIR`` in a new process:
with an empty compile cache (a fresh temporary ``NUMBA_CACHE_DIR``; this first run also
fills it), then median of 5 runs with that cache filled. Target: under 3 s wall.

Run: ``python benchmarks/bench_circle.py`` (about 30 s).
"""

from __future__ import annotations

import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))

from _common import machine, median_time  # noqa: E402

import slungload as sl  # noqa: E402
from slungload.control.registry import compiled_form  # noqa: E402
from slungload.environment.base import zero_rows  # noqa: E402
from slungload.models.registry import model_code  # noqa: E402
from slungload.models.winch_servo import NO_WINCH  # noqa: E402
from slungload.scenario import load_scenario  # noqa: E402
from slungload.sim.hybrid import CABLE_MODELS, hybrid_arrays  # noqa: E402
from slungload.sim.loop import loop_arrays, run_compiled  # noqa: E402

DURATION = 40.0
REPEATS = 9
CLI_REPEATS = 5
RT_TARGET = 1000.0  # x real time, warm
CLI_TARGET = 3.0  # s wall, new process, cache filled


def _verdict(ok: bool) -> str:
    return "target met" if ok else "target NOT met"


def _line(label: str, med: float, times: list[float], sim_s: float | None) -> str:
    s = (f"{label}: median {med * 1e3:.1f} ms over {len(times)} runs "
         f"(min {min(times) * 1e3:.1f}, max {max(times) * 1e3:.1f})")
    if sim_s is not None:
        s += (f" -> {sim_s / med:.0f} x real time "
              f"(min-max {sim_s / max(times):.0f}-{sim_s / min(times):.0f})")
    return s


def _in_process() -> None:
    for ctrl in ("mba", "pid"):
        def run(ctrl: str = ctrl) -> None:
            res = sl.run_scenario("circle", controller=ctrl)
            assert res.completed and abs(res.t[-1] - DURATION) < 1e-9

        run()  # compile or load the cache
        med, times = median_time(run, repeats=REPEATS)
        rt = DURATION / med
        print(_line(f'run_scenario("circle", controller="{ctrl}"), warm', med, times, DURATION)
              + f"; >= {RT_TARGET:.0f}x: {_verdict(rt >= RT_TARGET)}")

    # The bare loop: everything built once, only simulate(...) timed.
    sc = load_scenario("circle")
    p = sc.params
    plant = sl.NewtonEulerModel(p)
    ctrl = sl.ModelBasedController(p)
    traj = sc.trajectory
    x0 = sl.initial_state(p, sc.initial["position"])

    def bare() -> None:
        res = sl.simulate(plant, ctrl, traj, DURATION, x0=x0, dt=sc.dt)
        assert res.completed

    bare()
    med, times = median_time(bare, repeats=REPEATS)
    rt = DURATION / med
    print(_line("simulate(...) only, MBA, reference built once, warm", med, times, DURATION)
          + f"; >= {RT_TARGET:.0f}x: {_verdict(rt >= RT_TARGET)}")

    # For information: the compiled loop alone (reference sampled, arrays allocated once).
    n = int(round(DURATION / sc.dt))
    ref_packed = np.ascontiguousarray(traj.evaluate(np.arange(n + 1) * sc.dt).packed())
    ctrl.set_control_period(sc.dt)
    ctrl.reset()
    code, comp = compiled_form(ctrl)
    state0 = comp.state.copy()
    lim = math.cos(math.radians(5.0))  # simulate's default singularity margin
    outs = (np.empty(n + 1, dtype=np.int64), np.empty((n + 1, 16)), np.empty((n + 1, 4)),
            np.empty((n + 1, 4)), np.empty(n + 1), np.empty((n + 1, 6)),
            np.empty(n + 1, dtype=np.int8))
    d = zero_rows(n + 1)
    mcode = model_code(plant)

    def loop() -> None:
        comp.state[:] = state0
        n_rec, ev, _ = run_compiled(mcode, x0, plant.p, sc.dt, n, 0, n, sc.substeps, code,
                                    comp.gains, comp.state, comp.model_params, ref_packed, d,
                                    lim, lim, CABLE_MODELS["hybrid"], 0.0, np.zeros((1, 3)),
                                    NO_WINCH, hybrid_arrays(), 1, outs, loop_arrays(16))
        assert ev == 0 and n_rec == n + 1

    loop()
    med, times = median_time(loop, repeats=REPEATS)
    print(_line("  (info) run_compiled(...) only, MBA, warm", med, times, DURATION))


def _cli_seconds(env: dict, out: str) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "slungload.cli", "run", "circle", "--out", out],
                   check=True, env=env, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def _new_process() -> None:
    root = os.path.dirname(os.path.dirname(os.path.abspath(sl.__file__)))
    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as out:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache,
                   PYTHONPATH=os.pathsep.join([root, os.environ.get("PYTHONPATH", "")]))
        cold = _cli_seconds(env, out)  # empty cache: compiles and fills it
        times = [_cli_seconds(env, out) for _ in range(CLI_REPEATS)]
    med = statistics.median(times)
    print(f"new process `python -m slungload.cli run circle --out TMPDIR`, cache filled: "
          f"median {med:.2f} s over {len(times)} runs (min {min(times):.2f}, "
          f"max {max(times):.2f}); < {CLI_TARGET:.0f} s: {_verdict(med < CLI_TARGET)}")
    print(f"new process, same command, EMPTY compile cache (fresh NUMBA_CACHE_DIR), once: "
          f"{cold:.2f} s")


def main() -> None:
    print(f"machine: {machine()}")
    with open("/proc/loadavg", encoding="utf-8") as fh:
        print(f"load average at start: {' '.join(fh.read().split()[:3])}")
    _in_process()
    _new_process()


if __name__ == "__main__":
    main()
