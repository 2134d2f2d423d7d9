"""Before and after in one process: this tree against another checkout of slungload.

Usage (from the repository root)::

    git worktree add /tmp/slungload-old <commit>
    PYTHONPATH=. python benchmarks/bench_ab.py /tmp/slungload-old [--runs 30]

The other checkout's package is copied to a temporary folder under the name
``slungload_old`` (its imports rewritten), so both versions load side by side and their
flights are timed alternately, run after run: a drift of the machine's speed hits both
alike, which separate processes minutes apart cannot promise. Only the public API is
used (``Params``, ``NewtonEulerModel``, ``ModelBasedController``, ``simulate``,
``initial_state``, ``trajectories.Circle``), so any two versions compare.

It prints, for a 30 s open-loop flight and the 40 s MBA circle, the minimum and median
over the runs and the ratio new / old (below 1: the new tree is faster).
"""

from __future__ import annotations

import argparse
import re
import shutil
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import alternated_times, machine  # noqa: E402


def load_old(repo: Path, work: Path):
    """Import the package of ``repo`` as ``slungload_old``."""
    dst = work / "slungload_old"
    shutil.copytree(repo / "slungload", dst, ignore=shutil.ignore_patterns("__pycache__"))
    for f in dst.rglob("*.py"):
        text = f.read_text(encoding="utf-8")
        f.write_text(re.sub(r"\bslungload\b", "slungload_old", text), encoding="utf-8")
    sys.path.insert(0, str(work))
    import slungload_old

    return slungload_old


def flights(sl) -> tuple:
    """The two timed flights of a version, warmed up."""
    p = sl.Params.sadr2014()
    x0 = sl.initial_state(p, [0.0, 0.0, 2.0])
    x0[7] = 0.1  # the load swinging
    plant = sl.NewtonEulerModel(p)
    U = [p.hover_thrust, 0.0, 0.0, 0.0]
    ctrl, circle = sl.ModelBasedController(p), sl.trajectories.Circle()

    def open_loop():
        sl.simulate(plant, U, None, 30.0, x0=x0)

    def closed_loop():
        sl.simulate(plant, ctrl, circle, 40.0)

    open_loop()
    closed_loop()
    return open_loop, closed_loop


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path, help="root of the other checkout (holds slungload/)")
    parser.add_argument("--runs", type=int, default=30, help="alternate runs of each (30)")
    args = parser.parse_args()
    print("machine:", machine())
    with tempfile.TemporaryDirectory() as tmp:
        old = load_old(args.old.resolve(), Path(tmp))
        import slungload as new

        versions = {"old": flights(old), "new": flights(new)}
        fns = {(name, i): f for name, fs in versions.items() for i, f in enumerate(fs)}
        times = alternated_times(fns, args.runs)
    for i, label in enumerate(("open loop, 30 s", "MBA circle, 40 s")):
        o, n = times[("old", i)], times[("new", i)]
        print(f"{label}: old min {min(o) * 1e3:.2f} ms (median {statistics.median(o) * 1e3:.2f}),"
              f" new min {min(n) * 1e3:.2f} ms (median {statistics.median(n) * 1e3:.2f});"
              f" new / old {min(n) / min(o):.3f} (medians "
              f"{statistics.median(n) / statistics.median(o):.3f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
