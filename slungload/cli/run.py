"""``slungload run``: fly a scenario and write its trajectory, columns.json and metrics.json."""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import re
import shutil
import sys
from pathlib import Path

from slungload import validation as check
from slungload.cli.main import flush_warnings
from slungload.cli.options import as_option, loose
from slungload.cli.progress import FlightProgress
from slungload.control.registry import controller_class
from slungload.metrics import MetricsAccumulator
from slungload.models.state import TAUT_CABLE, WINCH_CABLE
from slungload.results import DEFAULT_SAMPLE_RATE, check_folder, csv_columns, default_every
from slungload.run_files import (
    BYTES_PER_VALUE,
    FORMATS,
    RUN_FILES,
    RunWriter,
    held_run_files,
    require_format,
    run_metrics,
    trajectory_file,
)
from slungload.scenario import (
    CONTROLLERS,
    MODELS,
    SHAPER_TUNINGS,
    Scenario,
    ScenarioError,
    builtin_scenarios,
    load_scenario,
    scenario_spec,
)
from slungload.shaping.registry import KINDS
from slungload.sim.engine import windows
from slungload.sim.hybrid import CABLE_MODELS

__all__ = ["register", "run", "summary_line", "default_out", "sample_every",
           "DEFAULT_SAMPLE_RATE"]

#: The relative tolerance within which the control rate over the sample rate is whole.
_WHOLE = 1e-9
#: Longest default folder name (characters); a longer one ends in a hash of the whole.
_MAX_NAME = 120
#: Control periods of a run flown in one window (60 s at 1 kHz: every built-in scenario),
#: its metrics bit for bit those of ``run_scenario(...).metrics()``; a longer run is flown
#: window after window of :data:`WINDOW` periods in flat memory, its metrics gathered
#: window by window (:mod:`slungload.metrics`: the same bit for bit).
#: A window of 20,000 periods keeps a long run's peak memory close to that of a short run,
#: whose own is mostly numpy, numba and the compiled loop (``docs/performance.md``).
WHOLE = 60_000
#: Control periods per window of a longer run (20 s at 1 kHz).
WINDOW = 20_000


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
        help="fly a scenario (built-in or TOML) and write its trajectory and metrics.json",
        description=(
            "Fly a scenario and write DIR/trajectory.csv (or .parquet, .npz: --format; one "
            "row per sample, --sample-rate of them per second, the last sample always; "
            "time in s, positions in m, angles in rad, swing in deg, tension in N, inputs "
            "in N and N m, rotor speeds in rad/s), DIR/columns.json (every column's name, "
            "unit and meaning, in order) and DIR/metrics.json (computed from the flight at "
            "its full control rate). A flight of more than 60,000 control periods (60 s "
            "at 1 kHz) is flown and written window after window, in flat memory, showing "
            "its progress on stderr once it has taken 2 s. The default DIR is out/NAME: "
            "the scenario (a TOML file's name without .toml), the "
            "controller, the shaper (given or the scenario's) unless none, then each "
            "flight option given on the command line in alphabetical order (cable, "
            "cable-length, duration, gains, model, restitution, shaper-tuning), a number "
            "after its option's name, a name after a hyphen; joined by '_', any "
            "character but letters, digits and ._-+ made '-': out/square_mba_zvd, "
            "out/circle_pid_cable-length1.2_duration20, "
            "out/square_mba_model-lagrange. A folder that holds a run (the default one "
            "or --out DIR) is never overwritten without --force (with it: all files or "
            "none). Built-in "
            "scenarios: "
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
    p.add_argument("--shaper-tuning", choices=SHAPER_TUNINGS, default=None,
                   type=loose(SHAPER_TUNINGS),
                   help="design the shaper for the pendulum sqrt(g / r) (default, the paper's "
                        "choice) or for the swing mode identified from the linearised closed "
                        "loop (frequency and damping)")
    p.add_argument("--model", choices=MODELS, default=None, type=loose(MODELS),
                   help="plant model (default newton_euler)")
    p.add_argument("--duration", type=float, default=None, metavar="S",
                   help="simulated time in s (default: the scenario's); past the end of "
                        "its path the reference holds the path's last point, at rest")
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
    p.add_argument("--sample-rate", type=float, default=None, metavar="HZ",
                   help="samples per second in the trajectory file (default "
                        f"{DEFAULT_SAMPLE_RATE:g} Hz, or below it the fastest rate that "
                        "divides the control rate); the control rate over HZ must be whole "
                        "(1000, 500, 250, 200, 125, 100, 50, ... Hz at 1 kHz). The flight "
                        "and metrics.json are the same whatever it is")
    p.add_argument("--format", choices=FORMATS, default="csv", type=loose(FORMATS),
                   help="trajectory file: csv (default; %%.10g), parquet (needs "
                        "slungload[sweep]: pyarrow; units in its field metadata) or npz "
                        "(numpy, one array per column)")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output folder (default out/NAME, named as above)")
    p.add_argument("--quiet", action="store_true",
                   help="no progress and no notice of a first compilation (shown on "
                        "stderr for a flight flown in windows once it has taken 2 s: a bar "
                        "on a terminal, a line every 10 s otherwise)")
    p.add_argument("--force", action="store_true",
                   help="replace the run that the folder (out/NAME or --out DIR) already "
                        "holds (its trajectory file of any format, columns.json, "
                        "metrics.json); without it such a folder is refused before the "
                        "flight, as every command refuses to replace its output")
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
    every = sample_every(1.0 / sc.dt, args.sample_rate)
    fmt = require_format(args.format)  # pyarrow for parquet, before the flight
    out = Path(args.out) if args.out is not None else default_out(sc, args, gains)
    # nothing is written on bad input; a folder that holds a run is replaced with --force
    _check_out(out, sc, args.duration, every, fmt, args.force, model=args.model,
               named=args.out is not None)

    spec = scenario_spec(
        sc, controller=args.controller, shaper=args.shaper, params=params,
        controller_params=cparams, gains=gains, duration=args.duration, model=args.model,
        shaper_tuning=args.shaper_tuning or "pendulum", cable=args.cable,
        restitution=args.restitution)
    flush_warnings()  # the input is accepted: what it may not mean, before the flight
    # (a first flight that compiles says so itself: slungload.sim.compiling)
    # flown window after window: the files and the metrics grow with it, memory stays flat
    acc = MetricsAccumulator()
    progress = FlightProgress(spec.n_steps * spec.dt, enabled=not args.quiet)
    with RunWriter(out, spec.model.layout, fmt, every) as writer:
        for piece in windows(spec, spec.n_steps + 1 if spec.n_steps <= WHOLE else WINDOW):
            acc.add(piece)
            writer.add(piece)
            if piece.t.size:
                progress.update(piece.t[-1])
        progress.close()
        # (the spec's info is in every piece: params, everything needed to fly it again)
        metrics = run_metrics(acc.result(), piece, fmt, every)
        writer.finish(json.dumps(metrics, indent=2) + "\n")
    print(summary_line(metrics, out))
    if piece.event is not None:
        print(f"slungload: event: {piece.event.message}", file=sys.stderr)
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
        ``SCENARIO / CONTROLLER: ... -> OUT``, ``SCENARIO / CONTROLLER / SHAPER: ...`` for
        a shaped run.
    """
    ev = metrics["event"]
    span = (f"{metrics['duration_s']:.3f} s simulated" if ev is None else
            f"stopped at t = {ev['time_s']:.4g} s ({ev['name']}), last sample at "
            f"{metrics['duration_s']:.3f} s")
    slack = (f", cable slack {metrics['slack_time_s']:.3g} s in {metrics['slack_phases']} "
             f"phase{'s' if metrics['slack_phases'] != 1 else ''}"
             if metrics.get("slack_phases") else "")
    shaper = metrics.get("shaper")
    kind = f" / {shaper['kind']}" if isinstance(shaper, dict) and shaper.get("kind") else ""
    return (f"{metrics['scenario']} / {metrics['controller']}{kind}: {span}, "
            f"RMS position error {_fmt(metrics['rms_position_error_m'], '.4g', ' m')}, "
            f"max swing {_fmt(metrics['max_swing_deg'], unit=' deg')}, "
            f"residual swing {_fmt(metrics['residual_swing_deg'], unit=' deg')}{slack} "
            f"-> {out}")


def sample_every(control_rate: float, sample_rate: float | None = None) -> int:
    """Control periods per written sample, from ``--sample-rate``.

    Parameters
    ----------
    control_rate : float
        The flight's control rate 1 / dt (Hz).
    sample_rate : float, optional
        The samples per second asked for (Hz): > 0, finite, and ``control_rate /
        sample_rate`` a whole number (to 1e-9 relative). Default
        :data:`DEFAULT_SAMPLE_RATE`, or, where the control rate is not a multiple of
        it, the fastest rate below it that divides the control rate.

    Returns
    -------
    int
        ``every``: one sample kept in ``every`` control instants (and the last one).

    Raises
    ------
    ScenarioError
        ``--sample-rate`` not a number > 0, or not dividing the control rate into whole
        steps; the message lists the rates that do.
    """
    if sample_rate is None:
        return default_every(1.0 / control_rate)
    hz = check.positive("--sample-rate", sample_rate, "Hz", error=ScenarioError)
    ratio = control_rate / hz
    k = round(ratio)
    if k >= 1 and abs(ratio - k) <= _WHOLE * ratio:
        return int(k)
    whole = [control_rate / n for n in range(1, 10_000)
             if abs(control_rate / n - round(control_rate / n)) <= _WHOLE * control_rate / n]
    rates = (whole if len(whole) >= 3 else [control_rate / n for n in range(1, 8)])[:7]
    raise ScenarioError(
        f"--sample-rate = {hz:g}: must divide the control rate {control_rate:g} Hz into "
        f"whole steps ({', '.join(f'{r:g}' for r in rates)}, ... Hz)")


def default_out(sc: Scenario, args: argparse.Namespace, gains: str | None = None) -> Path:
    """The default output folder of a run: ``out/NAME``, named by what was flown.

    NAME is the scenario's name (a TOML file's: the file's name without ``.toml``), the
    controller, the shaper (given or the scenario's,
    unless none; its options after its kind), then each flight option given on the
    command line, in alphabetical order: a number straight after its option's name
    (``cable-length1.2``), a name after a hyphen (``model-lagrange``); the parts joined
    by ``_``. Only letters, digits and ``._-+`` are kept (any other run of characters
    becomes ``-``); a name longer than 120 characters is cut and ends in a hash of the
    whole. ``--out``, ``--force``, ``--format`` and ``--sample-rate`` do not change the
    flight and are not part of it.

    Parameters
    ----------
    sc : Scenario
        The scenario flown.
    args : argparse.Namespace
        The parsed arguments of ``slungload run``.
    gains : str, optional
        The gain preset's canonical name, if ``--gains`` was given.

    Returns
    -------
    Path
        ``out/NAME``, e.g. ``out/square_mba_zvd``,
        ``out/circle_pid_cable-length1.2_duration20``.
    """
    given = Path(args.scenario)
    first = given.stem if given.suffix.lower() == ".toml" and given.is_file() else sc.name
    parts = [first, args.controller or sc.controller]
    shaper = args.shaper if args.shaper is not None else (sc.shaper or {}).get("kind")
    if isinstance(shaper, str) and check.name_key(shaper) != "none":
        parts.append(_shaper_part(shaper))
    options = {"cable": args.cable, "cable-length": args.cable_length,
               "duration": args.duration, "gains": gains if gains is not None else args.gains,
               "model": args.model, "restitution": args.restitution,
               "shaper-tuning": args.shaper_tuning}
    for option, value in sorted(options.items()):
        if value is None:
            continue
        parts.append(f"{option}{value:.10g}" if isinstance(value, float)
                     else f"{option}-{value}")
    name = "_".join(_safe(str(x)) for x in parts)
    if len(name) > _MAX_NAME:
        digest = hashlib.sha256(name.encode("utf-8", "surrogatepass")).hexdigest()[:16]
        name = name[:_MAX_NAME - 17].rstrip("-._") + "-" + digest
    return Path("out") / name


def _shaper_part(text: str) -> str:
    """A shaper spec as a folder name's part: ``ei(v_tol=0.02)`` -> ``ei-v_tol0.02``."""
    from slungload.shaping.registry import parse_spec

    try:
        kind, options = parse_spec(text)
    except ValueError:
        return text.lower()  # the flight refuses it; the name is never used
    return "-".join([kind, *(f"{k}{v:.10g}" for k, v in options.items())])


def _safe(text: str) -> str:
    """Only letters, digits and ``._-+``: any other run of characters becomes ``-``."""
    text = re.sub(r"[^A-Za-z0-9._+-]+", "-", text).strip("-.")
    return text or "x"


def _check_out(out: Path, sc: Scenario, duration: float | None, every: int = 1,
               fmt: str = "csv", force: bool = False, model: str | None = None,
               named: bool = False) -> None:
    """Refuse an output folder that cannot take the files, holds a run (unless ``force``,
    ``--force``; ``named``: the folder was given by ``--out``, for the message), or whose
    disk cannot hold the trajectory file."""
    shown = check.show(str(out), 240)
    base = next(p for p in (out, *out.parents) if os.path.lexists(p))
    if base != out and not base.is_dir():
        raise ScenarioError(f"--out {shown}: {check.show(str(base), 240)} is a file, not a "
                            "folder")
    check_folder(out, RUN_FILES)
    held = held_run_files(out) if not force else []
    if held:
        if named:
            raise ScenarioError(f"--out {shown}: already holds a run ({', '.join(held)}); "
                                "give --force to replace it")
        raise ScenarioError(f"the default folder {shown} already holds a run "
                            f"({', '.join(held)}); give --force to overwrite it, or --out DIR")

    dur = duration if duration is not None else sc.duration
    if dur is None:
        dur = sc.trajectory.duration
    if not math.isfinite(dur):
        return  # run_scenario refuses it
    rows = math.floor(dur / sc.dt / every) + 2  # the last sample too
    winch = sc.winch is not None or (model or sc.model).endswith("_winch")
    layout = WINCH_CABLE if winch else TAUT_CABLE
    need = rows * len(csv_columns(layout)) * BYTES_PER_VALUE[fmt]
    if not os.access(base, os.W_OK | os.X_OK):
        raise ScenarioError(f"--out {shown}: cannot write under "
                            f"{check.show(str(base), 240)}")
    free = shutil.disk_usage(base).free
    if free == 0:
        raise ScenarioError(f"--out {shown}: no space is free under "
                            f"{check.show(str(base), 240)}")
    if need > free:
        raise ScenarioError(f"duration = {dur:g} s: {trajectory_file(fmt)} would take about "
                            f"{need / 1e9:.3g} GB and {free / 1e9:.3g} GB are free under "
                            f"{check.show(str(base), 240)}; shorten the duration or lower "
                            "--sample-rate")


def _fmt(x: float | None, spec: str = ".3g", unit: str = "") -> str:
    return "n/a" if x is None else format(x, spec) + unit
