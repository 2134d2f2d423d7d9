"""``slungload run``: fly a scenario and write trajectory.csv and metrics.json."""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import sys
from pathlib import Path

from slungload import validation as check
from slungload.cli.options import as_option, loose
from slungload.control.registry import controller_class
from slungload.results import check_folder, csv_columns, write_atomic, write_files
from slungload.scenario import (
    CONTROLLERS,
    MODELS,
    SHAPER_TUNINGS,
    Scenario,
    ScenarioError,
    builtin_scenarios,
    load_scenario,
    run_scenario,
)
from slungload.shaping.registry import KINDS
from slungload.sim.hybrid import CABLE_MODELS

__all__ = ["register", "run", "summary_line"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``run`` subcommand.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``slungload`` parser; the new parser's ``func`` is
        :func:`run`.
    """
    p = sub.add_parser(
        "run",
        help="fly a scenario (built-in or TOML) and write trajectory.csv and metrics.json",
        description=(
            "Fly a scenario and write DIR/trajectory.csv (one row per control instant: time "
            "in s, positions in m, angles in rad, swing in deg, tension in N, inputs in N "
            "and N m) and DIR/metrics.json. Built-in scenarios: "
            + ", ".join(builtin_scenarios())
            + ". Exit status: 0 on success, 1 if the flight stopped on an event (a slack "
              "cable with the taut cable model, divergence, singularity; the files are "
              "still written), 2 on bad input."
        ),
    )
    p.add_argument("scenario", metavar="SCENARIO", help="built-in name or path of a .toml file")
    p.add_argument("--controller", choices=CONTROLLERS, default=None, type=loose(CONTROLLERS),
                   help="controller (default: the scenario's)")
    p.add_argument("--gains", default=None, metavar="PRESET",
                   help="gain preset: tuned (default) or paper (Table 1, for mba and pid)")
    p.add_argument("--shaper", default=None, metavar="KIND",
                   help="input shaper for the reference: none, " + ", ".join(KINDS)
                        + ", options allowed as in 'ei(v_tol=0.02)'; designed for "
                        "sqrt(g / r) (default: the scenario's, usually none)")
    p.add_argument("--shaper-tuning", choices=SHAPER_TUNINGS, default="pendulum",
                   type=loose(SHAPER_TUNINGS),
                   help="design the shaper for the pendulum sqrt(g / r) (default, the paper's "
                        "choice) or for the swing mode identified from the linearised closed "
                        "loop (frequency and damping)")
    p.add_argument("--model", choices=MODELS, default=None, type=loose(MODELS),
                   help="plant model (default newton_euler)")
    p.add_argument("--duration", type=float, default=None, metavar="S",
                   help="simulated time in s (default: the scenario's)")
    p.add_argument("--cable-length", type=float, default=None, metavar="M",
                   help="override the cable length in m (a shaper is designed for it, unless "
                        "the scenario's [shaper] gives a frequency)")
    p.add_argument("--cable", choices=tuple(CABLE_MODELS), default=None,
                   type=loose(tuple(CABLE_MODELS)),
                   help="cable model: hybrid (a slack cable lets the load fly free until it "
                        "jerks taut) or taut (a slack cable stops the run); default the "
                        "scenario's [cable], hybrid")
    p.add_argument("--restitution", type=float, default=None, metavar="E",
                   help="Newton's restitution of the hybrid cable's jerks, in [0, 1] (0: "
                        "inelastic); default the scenario's [cable], 0")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output folder (default out/SCENARIO_CONTROLLER)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the ``run`` subcommand; returns the exit status.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of :func:`register`'s parser.

    Returns
    -------
    int
        Exit status: 0 if the flight completed, 1 if it stopped on an event (the files are
        still written). Bad input raises :class:`~slungload.scenario.ScenarioError`,
        which :func:`slungload.cli.main.main` reports with exit status 2.
    """
    sc = load_scenario(args.scenario)
    if args.duration is not None:
        check.positive("--duration", args.duration, "s", error=ScenarioError)
    if args.restitution is not None:
        check.in_range("--restitution", args.restitution, 0.0, 1.0, error=ScenarioError)
    params = cparams = None
    if args.cable_length is not None:  # the cable, and the controller knows it
        with as_option("--cable-length", "cable_length"):
            params = sc.params.replace(cable_length=args.cable_length)
            cparams = sc.controller_params.replace(cable_length=args.cable_length)
    gains = args.gains
    if gains is not None:
        presets = controller_class(args.controller or sc.controller).gains_class.PRESETS
        gains = check.lookup("--gains", gains, presets, error=ScenarioError)
    if args.out is not None and not args.out:
        raise ScenarioError("--out '': must name a folder")
    ctrl_name = args.controller or sc.controller
    out = Path(args.out) if args.out is not None else Path("out") / f"{sc.name}_{ctrl_name}"
    _check_out(out, sc, args.duration)  # before the flight: nothing is written on bad input
    res = run_scenario(sc, controller=args.controller, shaper=args.shaper, params=params,
                       controller_params=cparams, gains=gains, duration=args.duration,
                       model=args.model, shaper_tuning=args.shaper_tuning, cable=args.cable,
                       restitution=args.restitution)
    metrics = res.metrics()
    metrics["scenario"] = res.info.get("scenario")
    metrics["shaper"] = res.info.get("shaper")
    metrics["gains"] = res.info.get("gains")
    metrics["shaper_tuning"] = res.info.get("shaper_tuning")
    metrics["identified_swing_mode"] = res.info.get("identified_swing_mode")
    metrics["params"] = res.info.get("params")  # everything needed to fly it again
    metrics["controller_params"] = res.info.get("controller_params")
    metrics["trajectory"] = res.info.get("trajectory")
    metrics["environment"] = res.info.get("environment")
    text = json.dumps(metrics, indent=2) + "\n"
    write_files(out, {"trajectory.csv": res.to_csv,
                      "metrics.json": lambda path: write_atomic(path, text)})
    print(summary_line(metrics, out))
    if res.event is not None:
        print(f"slungload: event: {res.event.message}", file=sys.stderr)
        return 1
    return 0


def summary_line(metrics: dict, out: Path) -> str:
    """The line ``run`` prints: every number from ``metrics`` (so it agrees with metrics.json).

    Parameters
    ----------
    metrics : dict
        The run's metrics.json content.
    out : Path
        The output folder.

    Returns
    -------
    str
        ``SCENARIO / CONTROLLER: ... -> OUT``.
    """
    ev = metrics["event"]
    span = (f"{metrics['duration_s']:.3f} s simulated" if ev is None else
            f"stopped at t = {ev['time_s']:.4g} s ({ev['name']}), last sample at "
            f"{metrics['duration_s']:.3f} s")
    slack = (f", cable slack {metrics['slack_time_s']:.3g} s in {metrics['slack_phases']} "
             f"phase{'s' if metrics['slack_phases'] != 1 else ''}"
             if metrics.get("slack_phases") else "")
    return (f"{metrics['scenario']} / {metrics['controller']}: {span}, "
            f"RMS position error {_fmt(metrics['rms_position_error_m'], '.4g')} m, "
            f"max swing {_fmt(metrics['max_swing_deg'])} deg, "
            f"residual swing {_fmt(metrics['residual_swing_deg'])} deg{slack} -> {out}")


#: Bytes per value in trajectory.csv (``%.10g`` and a separator), for the size estimate.
_CSV_BYTES_PER_VALUE = 18


def _check_out(out: Path, sc: Scenario, duration: float | None) -> None:
    """Refuse an output folder that cannot take the files, and a file the disk cannot hold."""
    check_folder(out, ("trajectory.csv", "metrics.json"))
    dur = duration if duration is not None else sc.duration
    if dur is None:
        dur = sc.trajectory.duration
    if not math.isfinite(dur):
        return  # run_scenario refuses it
    rows = dur / sc.dt + 1
    need = rows * len(csv_columns()) * _CSV_BYTES_PER_VALUE
    base = next(p for p in (out, *out.parents) if p.exists())
    if not os.access(base, os.W_OK | os.X_OK):
        raise ScenarioError(f"--out {check.show(str(out), 240)}: cannot write under "
                            f"{check.show(str(base), 240)}")
    free = shutil.disk_usage(base).free
    if free == 0:
        raise ScenarioError(f"--out {check.show(str(out), 240)}: no space is free under "
                            f"{check.show(str(base), 240)}")
    if need > free:
        raise ScenarioError(f"duration = {dur:g} s: trajectory.csv would take about "
                            f"{need / 1e9:.3g} GB and {free / 1e9:.3g} GB are free under "
                            f"{check.show(str(base), 240)}; shorten the duration")


def _fmt(x: float | None, spec: str = ".3g") -> str:
    return "n/a" if x is None else format(x, spec)
