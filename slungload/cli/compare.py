"""``slungload compare``: every controller on the same disturbances, with and without ZVD."""

from __future__ import annotations

import argparse
from pathlib import Path

from slungload.cli.main import UsageError
from slungload.cli.options import loose
from slungload.control.registry import CONTROLLERS
from slungload.report.compare_report import FILES, write_comparison
from slungload.sweep.compare import CASES, SEEDS, compare, comparison_specs

__all__ = ["register", "run_command"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``compare`` subcommand.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The main parser's subcommands.
    """
    p = sub.add_parser(
        "compare",
        help="every controller on the same cases (kick, gust, paths, turbulence), "
             "with and without ZVD",
        description=(
            "Fly every registered controller (" + ", ".join(CONTROLLERS) + ") on the "
            "cases " + ", ".join(CASES) + "; the moving cases unshaped and with ZVD, the "
            "turbulence with several seeds. Writes DIR/runs.csv (one row per run, every "
            "metric), DIR/comparison.md (one line per case, controller and shaper: "
            "tracking errors, largest and RMS swing, settle time, slack time, control "
            "effort) and DIR/comparison.png. Needs slungload[sweep]."
        ),
    )
    p.add_argument("--out", default="compare", metavar="DIR",
                   help="output folder (default: compare)")
    p.add_argument("--force", action="store_true", help="replace a comparison in DIR")
    p.add_argument("--controller", action="append", default=None, metavar="NAME",
                   choices=tuple(CONTROLLERS), type=loose(CONTROLLERS),
                   help="only this controller (repeat for several; default all)")
    p.add_argument("--case", action="append", default=None, metavar="NAME",
                   choices=CASES, type=loose(CASES),
                   help="only this case (repeat for several; default all)")
    p.add_argument("--seeds", type=int, default=SEEDS, metavar="N",
                   help=f"turbulence seeds (default {SEEDS})")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="local worker processes (default: every core; 1 flies here)")
    p.add_argument("--quiet", action="store_true", help="no progress")
    p.set_defaults(func=run_command)


def run_command(args: argparse.Namespace) -> int:
    """Run ``slungload compare``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`register`'s parser.

    Returns
    -------
    int
        0.
    """
    for option, value in (("--workers", args.workers), ("--seeds", args.seeds)):
        if value is not None and value < 1:
            raise UsageError(f"{option} = {value}: must be an integer >= 1")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out}: is a file, not a folder")
    if out.parent.exists() and not out.parent.is_dir():
        raise UsageError(f"--out {out}: {out.parent} is a file, not a folder")
    if not out.parent.is_dir():
        raise UsageError(f"--out {out}: its folder {out.parent} does not exist")
    if (out / FILES[-1]).exists() and not args.force:
        raise UsageError(f"--out {out}: holds a comparison already; --force replaces it")
    specs = comparison_specs(args.case or CASES, args.controller, seeds=args.seeds)
    runs = compare(specs, workers=args.workers, progress=not args.quiet)
    files = write_comparison(runs, out)
    plural = "s" if len(runs) != 1 else ""
    print(f"wrote {out}: {len(runs)} run{plural}; " + ", ".join(str(f) for f in files))
    return 0
