"""``slungload verify``: the paper's model verification (section 2.2.4) from the command line."""

from __future__ import annotations

import argparse

from slungload.cli.options import loose
from slungload.paper.verification import (
    CASES,
    DEFAULT_TOLERANCE,
    FIG3_NAME,
    FIG4_NAME,
    JSON_NAME,
    MAX_DURATION,
    check_case,
    check_number,
    check_out_dir,
    run_verification,
    write_outputs,
)

__all__ = ["register", "run"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``verify`` subcommand to the ``slungload`` command line.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The main parser's subparsers.
    """
    sp = subparsers.add_parser(
        "verify",
        help="verify the Newton-Euler model against the Lagrange model (paper 2.2.4)",
        description=(
            "Model verification of the paper's section 2.2.4: the Lagrange model's inverse "
            "dynamics gives the rotor command for a desired path, the command drives the "
            "Newton-Euler model open loop, and the path it flies is compared with the "
            "desired one. Cases: hover (z = 2 m, figure 3), takeoff (eq. 18 over 10 s, "
            "figure 4), replay (a closed-loop circle flown on the Lagrange model, its "
            "command replayed on the Newton-Euler model), winch (the same with the 9-DOF "
            "models and a winch paying out and hauling in, its pull replayed too), hybrid "
            "(the paper's PID gains on the linear path, whose cable goes slack and jerks "
            "taut, replayed through its slack phases). Prints one line per case; exit "
            "status 0 if every case passes, 1 if any exceeds its tolerance, 2 for bad "
            "input."
        ),
    )
    sp.add_argument(
        "--case", dest="cases", action="extend", nargs="+", choices=CASES, metavar="CASE",
        type=loose(CASES),
        help=f"case(s) to run, any of {', '.join(CASES)}; repeatable (default: all)",
    )
    sp.add_argument(
        "--duration", type=float, default=10.0, metavar="S",
        help=f"simulated time of each case in seconds, in (0, {MAX_DURATION:g}] (default 10)",
    )
    sp.add_argument(
        "--tolerance", type=float, default=DEFAULT_TOLERANCE, metavar="M",
        help="largest allowed position discrepancy in metres, >= 0; also the angle "
             "tolerance in radians unless --angle-tolerance is given (default 1e-6)",
    )
    sp.add_argument(
        "--angle-tolerance", type=float, default=None, metavar="RAD",
        help="largest allowed angle discrepancy in radians, >= 0 (default: --tolerance)",
    )
    sp.add_argument(
        "--out", default=None, metavar="DIR",
        help=f"write {FIG3_NAME} (paper figure 3, needs the hover case), {FIG4_NAME} "
             f"(figure 4, needs takeoff) and {JSON_NAME} into DIR (created if missing)",
    )
    sp.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``slungload verify``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`register`'s parser.

    Returns
    -------
    int
        0 if every case passes, 1 if any exceeds its tolerance.
    """
    cases = tuple(args.cases) if args.cases else CASES
    # Validate everything before any work or any file, so bad input writes nothing.
    for c in cases:
        check_case(c)
    duration = check_number("--duration", args.duration, allow_zero=False, unit="s",
                            upper=MAX_DURATION)
    tol = check_number("--tolerance", args.tolerance, allow_zero=True, unit="m")
    atol = None if args.angle_tolerance is None else check_number(
        "--angle-tolerance", args.angle_tolerance, allow_zero=True, unit="rad")
    if duration < 1e-3:
        raise ValueError(f"--duration = {duration!r}: must be at least one control period "
                         "(0.001 s)")
    if args.out is not None:
        check_out_dir(args.out)
    results = run_verification(cases, duration=duration, tolerance=tol, angle_tolerance=atol)
    for r in results:
        print(r.summary_line())
    if args.out is not None:
        for path in write_outputs(results, args.out):
            print(f"wrote {path}")
    return 0 if all(r.passed for r in results) else 1
