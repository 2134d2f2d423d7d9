"""``slungload animate``: a run's flight as a GIF or an MP4."""

from __future__ import annotations

import argparse
from pathlib import Path

from slungload.cli.main import UsageError
from slungload.cli.options import refuse_to_replace
from slungload.report.animation import FORMATS, FPS, MAX_LENGTH, animate

__all__ = ["register", "run_command"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``animate`` subcommand.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The main parser's subcommands.
    """
    p = sub.add_parser(
        "animate",
        help="a run's flight (a folder slungload run wrote) as a GIF or an MP4",
        description=(
            "Animate the flight in RUN_DIR (its trajectory.csv, .parquet or .npz): the "
            "quadrotor turned by its attitude, the cable, the load, the reference path and "
            f"trails, the camera following the vehicle. {FPS:g} frames per second, real "
            f"time, sped up to last at most {MAX_LENGTH:g} s unless --speed says "
            "otherwise. GIF by Pillow; MP4 needs slungload[animate] (ffmpeg)."
        ),
    )
    p.add_argument("run_dir", metavar="RUN_DIR", help="a folder slungload run wrote")
    p.add_argument("--out", required=True, metavar="FILE",
                   help="the animation: " + " or ".join(f"NAME{e}" for e in FORMATS))
    p.add_argument("--force", action="store_true", help="replace FILE if it exists")
    p.add_argument("--fps", type=float, default=FPS, metavar="N",
                   help=f"frames per second (default {FPS:g})")
    p.add_argument("--speed", type=float, default=None, metavar="X",
                   help="seconds of flight per second of video (default: real time, "
                        f"sped up to fit {MAX_LENGTH:g} s)")
    p.add_argument("--view", type=float, default=None, metavar="M",
                   help="side of the view that follows the vehicle in m (default three "
                        "cable lengths, at least 2 m)")
    p.add_argument("--dpi", type=int, default=80, metavar="N",
                   help="resolution of the 8 x 6 inch frame (default 80)")
    p.add_argument("--quiet", action="store_true", help="no progress")
    p.set_defaults(func=run_command)


def run_command(args: argparse.Namespace) -> int:
    """Run ``slungload animate``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`register`'s parser.

    Returns
    -------
    int
        0.
    """
    for option, value in (("--fps", args.fps), ("--speed", args.speed),
                          ("--view", args.view)):
        if value is not None and not value > 0:
            raise UsageError(f"{option} = {value}: must be > 0")
    if not 10 <= args.dpi <= 600:
        raise UsageError(f"--dpi = {args.dpi}: must be in [10, 600]")
    out = Path(args.out)
    if out.is_dir():
        raise UsageError(f"--out {out}: is a folder; give a file NAME.gif or NAME.mp4")
    refuse_to_replace(out, args.force)
    animate(args.run_dir, out, fps=args.fps, speed=args.speed, view=args.view, dpi=args.dpi,
            progress=not args.quiet)
    print(f"wrote {out}")
    return 0
