"""Before and after in two warm processes taking turns: this tree against another checkout.

Usage (from the repository root)::

    git worktree add /tmp/slungload-old <commit>
    PYTHONPATH=. python benchmarks/bench_turns.py /tmp/slungload-old [--runs 31]

Each tree runs in a process of its own, started once and warmed up (compiled, or its
compile cache loaded), and the two take turns: ``run_scenario(SCENARIO, controller=...)``
in one, then in the other, the order swapped every round, so that a drift of the
machine's speed hits both alike. Unlike ``bench_ab.py``, which loads both trees into one
process, each tree here has the C library's heap to itself: what one tree allocates and
frees does not change what the other's memory costs. Each flight's minor page faults
(``getrusage``) are counted too (what they cost: ``benchmarks/README.md``, "Memory reused
from one flight to the next").

Each tree compiles into its own cache: ``NUMBA_CACHE_DIR`` if set, suffixed ``-this`` and
``-other``, else temporary folders (then the first start compiles, a few minutes).

It prints the median and minimum wall time of each tree's flights, the faults of a
flight, and the ratio this / other (below 1: this tree is faster).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import machine  # noqa: E402

_WORKER = r"""
import json, resource, sys, time
import slungload as sl
scenario, controller = sys.argv[1], sys.argv[2]
def fly():
    return sl.run_scenario(scenario, controller=controller)
fly(); fly()  # compiled or loaded, and the memory of a flight once dropped
print("ready", flush=True)
for _ in sys.stdin:
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    t0 = time.perf_counter()
    res = fly()
    wall = time.perf_counter() - t0
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt - faults
    out = [wall, faults, bool(res.completed), float(res.t[-1])]
    del res
    print(json.dumps(out), flush=True)
"""


def _start(tree: Path, cache: str, scenario: str, controller: str) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(tree), NUMBA_CACHE_DIR=cache)
    proc = subprocess.Popen([sys.executable, "-c", _WORKER, scenario, controller],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, env=env)
    line = proc.stdout.readline().strip()
    if line != "ready":
        raise SystemExit(f"the worker of {tree} did not start (it printed {line!r})")
    return proc


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("other", type=Path, help="the other checkout's root")
    ap.add_argument("--runs", type=int, default=31, help="flights of each tree")
    ap.add_argument("--scenario", default="circle")
    ap.add_argument("--controller", default="mba")
    args = ap.parse_args()
    this = Path(__file__).resolve().parent.parent
    print(f"machine: {machine()}")
    base = os.environ.get("NUMBA_CACHE_DIR")
    with tempfile.TemporaryDirectory() as tmp:
        caches = {name: (f"{base}-{name}" if base else os.path.join(tmp, name))
                  for name in ("this", "other")}
        procs = {"this": _start(this, caches["this"], args.scenario, args.controller),
                 "other": _start(args.other.resolve(), caches["other"], args.scenario,
                                 args.controller)}
        walls: dict = {k: [] for k in procs}
        simulated = 0.0
        faults: dict = {k: [] for k in procs}
        for r in range(args.runs):
            for name in (("this", "other") if r % 2 == 0 else ("other", "this")):
                proc = procs[name]
                proc.stdin.write("fly\n")
                proc.stdin.flush()
                wall, fault, ok, simulated = json.loads(proc.stdout.readline())
                if not ok:
                    raise SystemExit(f"the flight of {name} did not complete")
                walls[name].append(wall)
                faults[name].append(fault)
        for proc in procs.values():
            proc.stdin.close()
            proc.wait()
    print(f'run_scenario("{args.scenario}", controller="{args.controller}"), '
          f"{args.runs} flights each, taking turns:")
    for name, tree in (("this", this), ("other", args.other)):
        w = walls[name]
        print(f"  {name:5s} ({tree}): median {statistics.median(w) * 1e3:.2f} ms, "
              f"min {min(w) * 1e3:.2f}, max {max(w) * 1e3:.2f} "
              f"({simulated / statistics.median(w):.0f} x real time at the median); "
              f"{statistics.median(faults[name]):.0f} page faults a flight")
    ratio = statistics.median(walls["this"]) / statistics.median(walls["other"])
    print(f"  this / other: {ratio:.3f} (medians), "
          f"{min(walls['this']) / min(walls['other']):.3f} (minima)")


if __name__ == "__main__":
    main()
