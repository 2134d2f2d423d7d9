"""``slungload sweep``: a study of many runs, its table, summary and figures."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from slungload.cli.main import UsageError, flush_warnings
from slungload.report.study_report import write_study_report
from slungload.sweep import StudyStopped, builtin_studies, load_study
from slungload.sweep.cluster import dask_executor
from slungload.sweep.execute import fly
from slungload.sweep.store import RUNS, StudyFolder

__all__ = ["register", "run_command"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``sweep`` subcommand.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The main parser's subcommands.
    """
    p = sub.add_parser(
        "sweep",
        help="a robustness study: many runs of a scenario, factors varied (grid, Monte Carlo)",
        description=(
            "Fly every run of a study (a TOML spec: a base scenario and factors, see "
            "docs/sweeps.md) and write DIR/runs.parquet (one row per run: its id, seed, "
            "factors, metrics and event), DIR/summary.md and figures. Built-in studies: "
            + ", ".join(builtin_studies()) + ". Runs fly on every local core unless told "
            "otherwise; each chunk of rows is committed as it comes, so a killed study "
            "finishes with --resume. Exit status: 0 done (runs that ended on an event or "
            "raised are rows of the table), 1 the study stopped before its end (130 on "
            "Ctrl-C), 2 bad input."
        ),
    )
    p.add_argument("spec", metavar="SPEC", help="built-in study name or path of a .toml spec")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output folder (default: sweep-NAME, NAME the spec's)")
    p.add_argument("--resume", action="store_true",
                   help="finish the study a killed run left in DIR (same spec)")
    p.add_argument("--force", action="store_true",
                   help="replace the study in DIR (its table, trajectories and summary)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=None, metavar="N",
                       help="local worker processes (default: every core; 1 flies here)")
    where.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="send the runs to a running Dask scheduler, tcp://HOST:PORT "
                            "(needs slungload[dask])")
    where.add_argument("--dask-local", type=int, default=None, metavar="N",
                       help="start a Dask LocalCluster of N worker processes on 127.0.0.1 "
                            "only (needs slungload[dask])")
    p.add_argument("--chunk-size", type=int, default=None, metavar="N",
                   help="runs sent to a worker at a time (default: 32, one batch of lanes, "
                        "or the runs shared evenly into fewer)")
    p.add_argument("--quiet", action="store_true", help="no progress")
    p.set_defaults(func=run_command)


def _name(spec: str) -> str:
    return spec if spec in builtin_studies() or not spec.endswith(".toml") else Path(spec).stem


def run_command(args: argparse.Namespace) -> int:
    """Run ``slungload sweep``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`register`'s parser.

    Returns
    -------
    int
        0 when every run is in the table, 1 if the study stopped before its end.
    """
    for option, value in (("--workers", args.workers), ("--dask-local", args.dask_local),
                          ("--chunk-size", args.chunk_size)):
        if value is not None and value < 1:
            raise UsageError(f"{option} = {value}: must be an integer >= 1")
    if args.resume and args.force:
        raise UsageError("--resume and --force: give one (finish the study, or replace it)")
    study = load_study(args.spec)
    out = Path(args.out) if args.out is not None else Path(f"sweep-{_name(args.spec)}")
    with StudyFolder(out, study, resume=args.resume, force=args.force) as folder:
        flush_warnings()  # the input is accepted: what it may not mean, before the runs
        common = dict(chunk_size=args.chunk_size, progress=not args.quiet, folder=folder)
        try:
            if args.scheduler is not None or args.dask_local is not None:
                with dask_executor(args.scheduler, args.dask_local) as (executor, n, _):
                    counts = fly(study, folder.write, folder.done(), executor=executor,
                                 workers=n, **common)
            else:
                counts = fly(study, folder.write, folder.done(), workers=args.workers,
                             **common)
        except StudyStopped as exc:
            print(f"slungload: {exc}", file=sys.stderr)
            return 130 if isinstance(exc.__cause__, KeyboardInterrupt) else 1
        files = write_study_report(out)
    print(f"wrote {out}: {study.n_runs} runs ({counts.events} of those flown now ended on an "
          f"event, {counts.errors} raised); {out / RUNS}, "
          + ", ".join(str(f) for f in files))
    return 0
