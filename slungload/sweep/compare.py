"""The controllers compared on the same disturbances, with and without input shaping.

Every registered controller flies the same cases (:data:`CASES`): a hover with the load
kicked, a hover through a gust, a hover with the load released 20 deg out (for 15 s),
the paper's line-curve-line, square and circle, the square's corners joined by a
minimum-snap path, the circle with a load 20 % lighter than the controller believes
(0.24 kg for 0.3 kg), and a hover in Dryden turbulence (:data:`SEEDS` seeds, the
turbulence seeded by each). The moving cases are flown unshaped and with ZVD designed
for the nominal cable; a hover's reference does not move, so shaping leaves it as it is
and its cases are flown unshaped only. Every run is a
:class:`~slungload.sweep.runs.RunSpec` flown by :func:`~slungload.sweep.runs.run_one`
(the same path as a study's), so its row holds every metric; :func:`comparison_table`
gives one line per case, controller and shaper (means over the turbulence seeds).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from concurrent.futures import Executor
from typing import Any

from slungload import validation as check
from slungload.control.registry import CONTROLLERS
from slungload.scenario import load_scenario
from slungload.sweep.execute import local_pool, send_chunks
from slungload.sweep.progress import Progress
from slungload.sweep.runs import RunSpec, run_chunk

__all__ = ["CASE_SPECS", "CASES", "HOVER_CASES", "SHAPERS", "SEEDS", "TABLE_METRICS",
           "comparison_specs", "compare", "comparison_table"]

#: The cases, in the table's order: name -> (built-in scenario, factor values of
#: :mod:`slungload.sweep.spec` applied to it).
CASE_SPECS: dict[str, tuple[str, tuple]] = {
    "kick": ("kick", ()),
    "gust": ("gust", ()),
    "release": ("hover", (("initial.alpha", math.radians(20.0)), ("duration", 15.0))),
    "line_curve_line": ("line_curve_line", ()),
    "square": ("square", ()),
    "smooth_square": ("smooth_square", ()),
    "circle": ("circle", ()),
    "circle_light_load": ("circle", (("params.m_load", 0.24),)),
    "turbulence": ("turbulence", ()),
}
#: The case names, in the table's order.
CASES = tuple(CASE_SPECS)
#: The cases whose reference does not move (flown unshaped only).
HOVER_CASES = frozenset({"kick", "gust", "release", "turbulence"})
#: The shapers of the moving cases.
SHAPERS = ("none", "zvd")
#: Seeds of the turbulence case.
SEEDS = 5
#: The metrics of the comparison table, in its order.
TABLE_METRICS = ("rms_position_error_m", "rms_load_position_error_m", "max_swing_deg",
                 "rms_swing_deg", "swing_settle_time_s", "slack_time_s",
                 "rms_thrust_change_N", "rms_torque_Nm")
_TURBULENT = "turbulence"


def comparison_specs(cases: Sequence[str] = CASES, controllers: Sequence[str] | None = None,
                     shapers: Sequence[str] = SHAPERS, seeds: int = SEEDS) -> list[RunSpec]:
    """The runs of the comparison.

    Parameters
    ----------
    cases : sequence of str
        Case names of :data:`CASE_SPECS` (default all).
    controllers : sequence of str, optional
        Registered controllers (default every one, in the registry's order).
    shapers : sequence of str
        Shaper kinds of the moving cases (``"none"`` unshaped).
    seeds : int
        Seeds of the turbulence case (>= 1): 0, 1, ...

    Returns
    -------
    list of RunSpec
        Ids 0, 1, ... in the order case, controller, shaper, seed.
    """
    seeds = check.integer("seeds", seeds, 1)
    ctrls = list(CONTROLLERS) if controllers is None else [
        check.lookup("controller", c, CONTROLLERS) for c in controllers]
    specs: list[RunSpec] = []
    for name in cases:
        case = check.lookup("case", name, CASE_SPECS)
        scenario, extra = CASE_SPECS[case]
        for ctrl in ctrls:
            for shaper in (("none",) if case in HOVER_CASES else shapers):
                for seed in (range(seeds) if case == _TURBULENT else (None,)):
                    values: tuple = (("case", case), ("scenario", scenario),
                                     ("controller.kind", ctrl), ("shaper.kind", shaper),
                                     *extra)
                    if seed is not None:
                        values += (("environment.seed", seed),)
                    specs.append(RunSpec(scenario, values, seed=seed or 0,
                                         run_id=len(specs)))
    return specs


def compare(specs: Sequence[RunSpec] | None = None, executor: Executor | None = None,
            workers: int | None = None, progress: bool = True) -> Any:
    """Fly the comparison and give its runs' table.

    Parameters
    ----------
    specs : sequence of RunSpec, optional
        The runs (default :func:`comparison_specs`).
    executor : concurrent.futures.Executor, optional
        Where to fly them; default a local process pool on ``workers`` cores (one
        worker flies them here).
    workers : int, optional
        Local worker processes (>= 1); default every core.
    progress : bool
        Show progress (:class:`~slungload.sweep.progress.Progress`).

    Returns
    -------
    pandas.DataFrame
        One row per run (:func:`~slungload.sweep.runs.run_one`), in id order: ``case``
        (its name in :data:`CASE_SPECS`), ``scenario``, ``controller_kind``, ``shaper``
        (the shaper kind), the case's factor values, ``seed`` (the turbulence seed, 0
        elsewhere), every metric and the event.
    """
    pd = check.require("pandas", "sweep", "the controller comparison")
    specs = comparison_specs() if specs is None else list(specs)
    bar = Progress(len(specs), enabled=progress, label="compare")
    rows: list[dict] = []
    chunks = [specs[i:i + 2] for i in range(0, len(specs), 2)]  # a run is long: small chunks
    try:
        if executor is None and (workers is None or workers > 1):
            with local_pool(workers) as pool:
                send_chunks(pool, chunks, len(chunks), rows.extend, bar)
        elif executor is None:
            for chunk in chunks:
                got = run_chunk(chunk)
                bar.update(got)
                rows.extend(got)
        else:
            send_chunks(executor, chunks, len(chunks), rows.extend, bar)
    finally:
        bar.close()
    df = pd.DataFrame(sorted(rows, key=lambda r: r["run_id"]))
    return df.rename(columns={"controller.kind": "controller_kind", "shaper.kind": "shaper"})


def _seen_at_rest(case: str, g: Any) -> bool:
    """Whether the runs go on a pendulum period after their reference rests."""
    rest = g["rest_time_s"].astype(float)
    left = g["duration_s"].astype(float) - rest
    period = _pendulum_period(CASE_SPECS[case][0] if case in CASE_SPECS else case)
    return bool((rest.notna() & (left >= period - 1e-9)).any())


@functools.lru_cache(maxsize=32)
def _pendulum_period(scenario: str) -> float:
    """A scenario's pendulum period 2 pi sqrt(r / g) (s), read once; 0 if unreadable."""
    try:
        return 2.0 * math.pi / load_scenario(scenario).params.pendulum_frequency
    except (ValueError, OSError):
        return 0.0


def comparison_table(runs: Any) -> Any:
    """One line per case, controller and shaper: the means of :data:`TABLE_METRICS`.

    Parameters
    ----------
    runs : pandas.DataFrame
        The runs' table (:func:`compare`).

    Returns
    -------
    pandas.DataFrame
        Columns ``case``, ``controller``, ``shaper``, ``runs``, ``events`` (runs that
        ended on an event or raised), ``settled`` (runs whose swing settled below
        1 deg), ``rests`` (whether the reference comes to rest a pendulum period before
        the end at least, so that a settle time can be counted: not on the circle), then
        the metrics (means over the line's runs; a settle time is the mean
        of the runs that settled, missing if none did).
    """
    pd = check.require("pandas", "sweep", "the controller comparison")
    order = {c: i for i, c in enumerate(CASES)}
    lines = []
    for (case, ctrl, shaper), g in runs.groupby(["case", "controller_kind", "shaper"],
                                                sort=False):
        line: dict = {"case": case, "controller": ctrl, "shaper": shaper, "runs": len(g),
                      "events": int((g["event"].notna() | g["error"].notna()).sum()),
                      "settled": int(g["swing_settle_time_s"].notna().sum()),
                      "rests": _seen_at_rest(case, g)}
        for m in TABLE_METRICS:
            line[m] = pd.to_numeric(g[m], errors="coerce").mean()
        lines.append(line)
    out = pd.DataFrame(lines)
    ctrl_order = {c: i for i, c in enumerate(CONTROLLERS)}
    key = out.apply(lambda r: (order.get(r["case"], len(order)),
                               ctrl_order.get(r["controller"], len(ctrl_order)),
                               SHAPERS.index(r["shaper"]) if r["shaper"] in SHAPERS else 9),
                    axis=1)
    return out.iloc[sorted(range(len(out)), key=lambda i: key.iloc[i])].reset_index(drop=True)
