"""Peak resident memory of ``slungload run`` against the flight's length and the format.

Usage (from the repository root)::

    PYTHONPATH=. python benchmarks/bench_memory.py [--durations 60 1000 5000]
        [--formats csv parquet npz] [--repeats 3]

Each flight is a fresh process (``python -m slungload run circle --duration S --format F
--quiet`` into a temporary folder) whose peak resident set size is read from
the child's own ``resource.getrusage(RUSAGE_SELF)``; the median over the repeats is printed with the
wall time and the trajectory file's size. Flat memory means the same peak for 60 s and
for 5000 s.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import machine  # noqa: E402

_CHILD = """
import resource, sys
from slungload.cli.main import main
main(["run", "circle", "--duration", sys.argv[1], "--format", sys.argv[2], "--out",
      sys.argv[3], "--quiet"])
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def peak(duration: str, fmt: str) -> tuple[float, float, int]:
    """Peak RSS (MB), wall time (s) and file size (bytes) of one flight in a new process."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run")
        t0 = time.perf_counter()
        res = subprocess.run([sys.executable, "-c", _CHILD, duration, fmt, out],
                             capture_output=True, text=True, check=True)
        wall = time.perf_counter() - t0
        size = os.path.getsize(os.path.join(out, f"trajectory.{fmt}"))
    return int(res.stdout.split()[-1]) / 1024.0, wall, size


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--durations", nargs="+", default=["60", "1000", "5000"])
    ap.add_argument("--formats", nargs="+", default=["csv", "parquet", "npz"])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    print(machine())
    print(f"load average at start: {os.getloadavg()[0]:.2f}")
    print(f"{'format':8} {'duration':>9} {'peak RSS':>10} {'wall':>8} {'file':>10}")
    for fmt in args.formats:
        for duration in args.durations:
            runs = [peak(duration, fmt) for _ in range(args.repeats)]
            rss = statistics.median(r[0] for r in runs)
            wall = statistics.median(r[1] for r in runs)
            print(f"{fmt:8} {duration + ' s':>9} {rss:7.0f} MB {wall:6.1f} s "
                  f"{runs[0][2] / 1e6:7.1f} MB", flush=True)


if __name__ == "__main__":
    main()
