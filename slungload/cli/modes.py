"""``slungload modes``: linearise the closed loop at hover and print its modes."""

from __future__ import annotations

import argparse
import json

import numpy as np

from slungload import validation as check
from slungload.analysis.modes_report import analyse, presets, report
from slungload.cli.options import as_option, loose
from slungload.control.registry import CONTROLLERS
from slungload.models.registry import MODELS
from slungload.params import Params
from slungload.sim.limits import MAX_CONTROL_RATE

__all__ = ["register", "run"]


def register(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``modes`` subcommand.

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
        "modes",
        help="linearize the closed loop at hover: stability, swing mode, loop poles",
        description="Linearize the sampled closed loop (controller, rotor limits, plant "
                    "over one control period) at hover and print its modes: stability, "
                    "the load's swing mode (natural frequency in rad/s, damping ratio) "
                    "against sqrt(g / r), and the loops' designed poles (1/s).",
    )
    p.add_argument("--controller", choices=tuple(CONTROLLERS), default=None,
                   type=loose(CONTROLLERS),
                   help="controller (default: all)")
    gains = sorted({g for c in CONTROLLERS for g in presets(c)})
    p.add_argument("--gains", choices=gains, default=None, type=loose(gains),
                   help="gain preset (default: every preset of each controller)")
    p.add_argument("--model", choices=tuple(MODELS), default="newton_euler", type=loose(MODELS),
                   help="plant model (default newton_euler)")
    p.add_argument("--dt", type=float, default=1e-3, metavar="S",
                   help="control period in s (default 0.001)")
    p.add_argument("--cable-length", type=float, default=None, metavar="M",
                   help="cable length in m (default the paper's 1 m)")
    p.add_argument("--list", action="store_true", dest="list_modes",
                   help="also list every mode")
    p.add_argument("--json", action="store_true",
                   help="print JSON: a list of {controller, gains, stable, max_real_s, "
                        "swing, loop_poles, modes, ...}")
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Run ``slungload modes``; returns the exit status (ValueErrors propagate to main).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`register`'s parser.

    Returns
    -------
    int
        0 on success.
    """
    params = Params.sadr2014()
    if args.cable_length is not None:
        with as_option("--cable-length", "cable_length"):
            params = params.replace(cable_length=args.cable_length)
    # any sampling a study may want to look at, unstable ones included (up to 1 s)
    dt = check.in_range("--dt", args.dt, 1.0 / MAX_CONTROL_RATE, 1.0, "s")
    # without --controller: every controller, or those that have the --gains preset
    ctrls = ((args.controller,) if args.controller else
             tuple(c for c in CONTROLLERS if args.gains is None or args.gains in presets(c)))
    if args.json:
        out = []
        for c in ctrls:
            for g in (args.gains,) if args.gains else presets(c):
                a = analyse(params, c, g, args.model, dt)
                d = a["modes"].as_dict()
                d["loop_poles"] = None if a["poles"] is None else {
                    k: [[[float(r.real), float(r.imag)] for r in np.atleast_1d(ax)] for ax in v]
                    for k, v in a["poles"].items()}
                out.append(d)
        print(json.dumps(out[0] if len(out) == 1 else out, indent=2))
        return 0
    print(report(params, controllers=ctrls, gains=(args.gains,) if args.gains else None,
                 model=args.model, dt=dt, list_modes=args.list_modes), end="")
    return 0
