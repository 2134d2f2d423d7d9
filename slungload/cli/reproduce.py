"""``slungload reproduce``: every figure of the paper, with the numbers behind it."""

from __future__ import annotations

import argparse

from slungload.paper.reproduce import reproduce

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``reproduce`` subcommand.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The main parser's subcommands.
    """
    p = sub.add_parser(
        "reproduce",
        help="regenerate every figure of the paper with summary.md and the numbers",
        description="Fly every case study of the paper with both controllers and both gain "
                    "presets; write the paper's figures (PNG), each run's metrics.json and "
                    "trajectory.csv, and summary.md into DIR.",
    )
    p.add_argument("--out", default="reproduction", metavar="DIR",
                   help="output folder (default: reproduction)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``slungload reproduce``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`register`'s parser.

    Returns
    -------
    int
        0.
    """
    path = reproduce(args.out)
    print(f"wrote {path}")
    return 0
