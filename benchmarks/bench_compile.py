"""The first flight's compile, on an empty cache, against the number of registered
controllers: a tree compiles what a flight uses, so the time should not grow with them.

For each count of extra controllers (default 0 and 4), a copy of the tree registers that
many more compiled controllers (copies of the template controller, each its own module and
registry line), regenerates the dispatch, and a fresh process with an empty compile cache
flies ``run_scenario(SCENARIO)``; the wall time of that process (import, compile, flight)
is printed, then the same flight again in a second fresh process (the cache warm). With
``--old PATH`` the tree at PATH (holding ``slungload/``) is timed the same way, once per
count, in turns with this one.

Run: ``python benchmarks/bench_compile.py [--extra 0 4] [--scenario hover] [--old PATH]``
(each cold process takes from tens of seconds to minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(__file__))

from _common import machine  # noqa: E402

HERE = Path(__file__).resolve().parents[1]
_FLY = ("import slungload as sl; r = sl.run_scenario({scenario!r}); "
        "assert r.completed, r.event")


def _copy(tree: Path, extra: int, work: Path) -> Path:
    """A copy of ``tree`` with ``extra`` more compiled controllers registered."""
    dst = work / "src"
    shutil.copytree(tree / "slungload", dst / "slungload",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    if extra:
        control = dst / "slungload" / "control"
        template = (control / "template.py").read_text(encoding="utf-8")
        reg = control / "registry.py"
        text = reg.read_text(encoding="utf-8")
        entry = '    "pid": "slungload.control.pid:PIDController",\n'
        lines = []
        for i in range(extra):
            name = f"extra{i}"
            src = (template.replace('name = "template"', f'name = "{name}"')
                   .replace("template_update", f"{name}_update"))
            (control / f"{name}.py").write_text(src, encoding="utf-8")
            lines.append(f'    "{name}": "slungload.control.{name}:TemplateController",\n')
        reg.write_text(text.replace(entry, entry + "".join(lines)), encoding="utf-8")
        subprocess.run([sys.executable, "-m", "slungload.sim.dispatch"], cwd=dst, check=True,
                       env=dict(os.environ, PYTHONPATH=str(dst)), capture_output=True)
    return dst


def _time(src: Path, cache: Path, scenario: str) -> float:
    """Wall time (s) of a fresh process flying the scenario with the cache given."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("NUMBA_")}
    env.update(PYTHONPATH=str(src), SLUNGLOAD_CACHE_DIR=str(cache),
               NUMBA_CACHE_DIR=str(cache))
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", _FLY.format(scenario=scenario)], cwd=src, env=env,
                   check=True, capture_output=True)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--extra", type=int, nargs="+", default=[0, 4])
    ap.add_argument("--scenario", default="hover")
    ap.add_argument("--old", type=Path, help="another tree to time in turns")
    args = ap.parse_args()
    print(machine())
    trees = [("this", HERE)] + ([("old", args.old.resolve())] if args.old else [])
    for extra in args.extra:
        for label, tree in trees:
            with tempfile.TemporaryDirectory() as tmp:
                work = Path(tmp)
                src = _copy(tree, extra, work)
                cold = _time(src, work / "cache", args.scenario)
                warm = _time(src, work / "cache", args.scenario)
            print(f"{label:5s} +{extra} controllers: first flight of {args.scenario!r} on an "
                  f"empty cache {cold:6.1f} s; again, cache warm {warm:5.1f} s", flush=True)


if __name__ == "__main__":
    main()
