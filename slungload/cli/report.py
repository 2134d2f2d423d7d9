"""``slungload report``: runs' flights as one interactive, self-contained HTML page."""

from __future__ import annotations

import argparse

from slungload import validation as check
from slungload.cli.options import refuse_to_replace
from slungload.report.interactive import (
    DISPLAY_RATE,
    VIEWS,
    check_page_path,
    report_run,
    write_report,
)

__all__ = ["register", "run_command"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``report`` subcommand.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The main parser's subcommands.
    """
    p = sub.add_parser(
        "report",
        help="runs' flights (folders slungload run wrote) as one interactive HTML page",
        description=(
            "Write one self-contained HTML file (it works offline: plotly.js and the data "
            "are embedded) with a 3D animation of each run (the quadrotor turned by its "
            "attitude, the cable, the load, the reference and trails; play, pause, a time "
            "slider, a speed), the runs overlaid or side by side, time plots whose cursor "
            "follows the animation, the metrics table and the runs' parameters."
        ),
    )
    p.add_argument("run_dirs", nargs="+", metavar="RUN_DIR",
                   help="folders slungload run wrote (one or more)")
    p.add_argument("--out", required=True, metavar="FILE", help="the page: NAME.html")
    p.add_argument("--force", action="store_true", help="replace FILE if it exists")
    p.add_argument("--title", default="slungload report", help="the page's title")
    p.add_argument("--rate", type=float, default=DISPLAY_RATE, metavar="HZ",
                   help=f"samples per second on the page (default {DISPLAY_RATE:g} Hz, or "
                        "the files' own rate if lower): every k-th sample of the files, k "
                        "the nearest whole number, and the last. At 100 Hz a run takes "
                        "about 0.8 MB of the page per minute of flight: lower it for long "
                        "flights")
    p.add_argument("--view", choices=VIEWS, default="overlay",
                   help="several runs overlaid in one 3D scene (default) or side by side; "
                        "the page can switch")
    p.set_defaults(func=run_command)


def run_command(args: argparse.Namespace) -> int:
    """Run ``slungload report``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`register`'s parser.

    Returns
    -------
    int
        0.
    """
    out = check_page_path(args.out)
    refuse_to_replace(out, args.force)
    rate = check.positive("--rate", args.rate, "Hz")
    runs = [report_run(folder, rate=rate)  # every folder read before writing
            for folder in args.run_dirs]
    write_report(runs, out, title=args.title, view=args.view)
    print(f"wrote {out} ({len(runs)} run{'s' if len(runs) != 1 else ''})")
    return 0
