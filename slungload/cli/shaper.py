"""``slungload shaper``: design input shapers, print their impulses, plot their sensitivity.

Examples
--------
``slungload shaper zvd --cable-length 1`` prints the paper's eq. 39 shaper;
``slungload shaper zv zvd ei --frequency 3.13 --plot sens.png`` compares three shapers;
``slungload shaper "ei(v_tol=0.02)" --frequency 3.13 --damping 0.05 --json``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from slungload import validation as check
from slungload.cli.main import UsageError
from slungload.cli.options import as_option, refuse_to_replace
from slungload.report.shaper_figures import TOL, format_insensitivity, write_sensitivity_plot
from slungload.shaping.base import G_STANDARD, Shaper, insensitivity
from slungload.shaping.registry import KINDS, REGISTRY, design_from_spec

__all__ = ["register", "run", "format_table"]


_ALIAS_LIST = ", ".join(a for k in REGISTRY.values() for a in k.aliases[:2])
_EPILOG = f"""\
kinds: {", ".join(KINDS)} (case-insensitive; also {_ALIAS_LIST}).
EI-family kinds take an option in the name: ei(v_tol=0.02) (tolerated vibration, fraction
in (0, 0.25], default 0.05). Damping must be below 1 for the closed-form kinds and below a
v_tol-dependent limit for the numerically designed damped EI family (0.6, 0.43 and 0.30 for
ei, ei2, ei3 at v_tol = 0.05).

The table gives, for each shaper, the duration in damped periods T_d = 2 pi / omega_d and
the insensitivity: the width of the band of omega / omega_design around 1 where the
residual vibration stays at or below 5 % (ZV 0.064, ZVD 0.287 undamped).

examples:
  slungload shaper zvd --cable-length 1            # paper eq. 39: 0, 1.0032, 2.0064 s
  slungload shaper zv zvd ei --frequency 3.13 --plot sensitivity.png
  slungload shaper "ei(v_tol=0.02)" --frequency 3.13 --damping 0.05 --json
"""


def register(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``shaper`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The main parser's subcommands.

    Returns
    -------
    argparse.ArgumentParser
        The new subparser (its ``func`` default is :func:`run`).
    """
    p = subparsers.add_parser(
        "shaper",
        help="design input shapers: impulse times (s) and amplitudes, sensitivity plot",
        description="Design input shapers for a swing mode and print their impulse times (s)\n"
                    "and amplitudes (unitless, summing to 1).",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("kinds", nargs="+", metavar="KIND",
                   help="shaper kind, optionally with options, e.g. zvd or 'ei(v_tol=0.02)'")
    mode = p.add_mutually_exclusive_group(required=True)
    mode.add_argument("--frequency", type=float, metavar="W",
                      help="design natural frequency of the mode (rad/s, > 0)")
    mode.add_argument("--cable-length", type=float, metavar="L",
                      help="cable length (m, > 0); design frequency sqrt(g / L) (paper eq. 33)")
    p.add_argument("--damping", type=float, default=0.0, metavar="Z",
                   help="design damping ratio of the mode (unitless, >= 0; default 0)")
    p.add_argument("--gravity", type=float, default=G_STANDARD, metavar="G",
                   help=f"gravitational acceleration used with --cable-length (m/s^2; "
                        f"default {G_STANDARD})")
    p.add_argument("--json", action="store_true",
                   help='print JSON instead of the table: {"times": [s...], "amplitudes": '
                        '[...]} for one KIND, a list of such objects with "kind" for several')
    p.add_argument("--plot", metavar="FILE.png",
                   help="also write the sensitivity curves (residual vibration against "
                        "omega / omega_design) of all shapers to this image file")
    p.add_argument("--force", action="store_true", help="replace the --plot file if it exists")
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Run ``slungload shaper``; returns the exit status (ValueErrors propagate to main).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`register`'s parser.

    Returns
    -------
    int
        0 on success.
    """
    for option, value, unit in (("--cable-length", args.cable_length, "m"),
                                ("--frequency", args.frequency, "rad/s"),
                                ("--gravity", args.gravity, "m/s^2")):
        if value is not None:
            check.positive(option, value, unit)
    shapers = []
    for spec in args.kinds:
        with as_option("--damping", "damping"):
            shapers.append((spec, design_from_spec(
                spec, cable_length=args.cable_length, frequency=args.frequency,
                damping=args.damping, g=args.gravity)))
    if args.plot is not None:
        if not args.plot.strip():
            raise UsageError(f"--plot {check.show(args.plot)}: must name a file, "
                             "NAME.png (or another format matplotlib writes, by its suffix)")
        refuse_to_replace(Path(args.plot), args.force, "--plot")
        write_sensitivity_plot(args.plot, shapers)
    if args.json:
        if len(shapers) == 1:
            out: object = _impulses(shapers[0][1])
        else:
            out = [{"kind": sh.kind, **({"options": sh.options} if sh.options else {}),
                    **_impulses(sh)} for _, sh in shapers]
        print(json.dumps(out))
    else:
        print(format_table(shapers, cable_length=args.cable_length, g=args.gravity))
    return 0


def _impulses(sh: Shaper) -> dict[str, list[float]]:
    return {"times": sh.times.tolist(), "amplitudes": sh.amplitudes.tolist()}


def _aligned(rows: list[list[str]], right: set[int]) -> list[str]:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return [
        "  ".join(c.rjust(w) if i in right else c.ljust(w)
                  for i, (c, w) in enumerate(zip(r, widths, strict=True))).rstrip()
        for r in rows
    ]


def format_table(shapers: list[tuple[str, Shaper]], cable_length: float | None = None,
                 g: float = G_STANDARD) -> str:
    """The text report of ``slungload shaper``.

    Parameters
    ----------
    shapers : list of (str, Shaper)
        Each shaper with the name it was asked for.
    cable_length : float, optional
        Cable length (m) the design frequency came from, if any (shown in the header).
    g : float, optional
        Gravitational acceleration (m/s^2) used with the cable length.

    Returns
    -------
    str
        A header line, a summary table (kind, impulses, duration in s and in damped periods,
        insensitivity at 5 %) and one impulse table per shaper (times in s, amplitudes).
    """
    first = shapers[0][1]
    source = (f" (cable length {cable_length:g} m, g = {g:g} m/s^2)"
              if cable_length is not None else "")
    lines = [
        f"design frequency {first.frequency:.6g} rad/s{source}, damping {first.damping:g}, "
        f"damped period T_d = {first.period:.6g} s",
        "",
    ]
    head = ["kind", "impulses", "duration (s)", "duration (T_d)",
            f"insensitivity (V <= {TOL * 100:g} %)"]
    rows = [head] + [
        [spec, str(sh.n_impulses), f"{sh.duration:.4f}", f"{sh.duration_periods:.3f}",
         format_insensitivity(insensitivity(sh, TOL))]
        for spec, sh in shapers
    ]
    lines += _aligned(rows, right={1, 2, 3, 4})
    for spec, sh in shapers:
        lines += ["", f"{spec}:"]
        rows = [["i", "time (s)", "amplitude"]] + [
            [str(i + 1), f"{t:.6f}", f"{a:.6f}"]
            for i, (t, a) in enumerate(zip(sh.times, sh.amplitudes, strict=True))
        ]
        lines += ["  " + line for line in _aligned(rows, right={0, 1, 2})]
    return "\n".join(lines)
