"""The runs of a study: what one run is, how it is flown, and how many are sent out.

A :class:`RunSpec` is plain data (the scenario, the factor values, the seed, the id): it
pickles, so any :class:`concurrent.futures.Executor` can carry it to a worker, a local
process pool or a Dask cluster (``client.get_executor()``). :func:`run_one` flies it and
gives its row: the id, the seed, each factor's value under its own name, each metric of
:meth:`slungload.SimResult.metrics`, and ``event`` and ``error``. A run that raises is a row
with the error's message, and the study goes on. :func:`run_many` sends the runs in chunks,
so that scheduling costs stay small against the flights, and gives the rows back in the
order of the specs, whatever the executor.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Iterable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any

from slungload import validation as check
from slungload.control import registry as controllers
from slungload.results import METRIC_KINDS, SimResult, csv_columns
from slungload.scenario import (
    Scenario,
    build_disturbances,
    load_scenario,
    run_scenario,
    run_scenarios,
)
from slungload.shaping.registry import design_from_spec
from slungload.sweep.spec import Study, run_seed, with_environment
from slungload.trajectories.memo import Remembered

__all__ = ["RunSpec", "run_specs", "run_spec", "run_one", "run_chunk", "run_many"]


@dataclass(frozen=True)
class RunSpec:
    """One run of a study.

    Parameters
    ----------
    scenario : str
        A built-in scenario name or a scenario file's path.
    values : tuple of (str, value) pairs
        The factors' values (see :mod:`slungload.sweep.spec`), in the study's order.
    seed : int
        The run's seed (:func:`~slungload.sweep.spec.run_seed`).
    run_id : int
        The run's id in its study.
    keep : bool
        Whether its row carries the full trajectory (``trajectory``).
    seed_turbulence : bool
        Whether the scenario's Dryden turbulence is seeded by ``seed``.
    """

    scenario: str
    values: tuple = ()
    seed: int = 0
    run_id: int = 0
    keep: bool = False
    seed_turbulence: bool = False


def run_specs(study: Study) -> list[RunSpec]:
    """Every run of a study, in the order of their ids.

    Parameters
    ----------
    study : Study
        A parsed study (:func:`~slungload.sweep.spec.load_study`).

    Returns
    -------
    list of RunSpec
    """
    return [run_spec(study, i) for i in range(study.n_runs)]


def run_spec(study: Study, run_id: int) -> RunSpec:
    """Run ``run_id`` of a study.

    Parameters
    ----------
    study : Study
        A parsed study.
    run_id : int
        In [0, ``study.n_runs``).

    Returns
    -------
    RunSpec
    """
    return RunSpec(study.scenario, tuple(study.values(run_id).items()),
                   run_seed(study.seed, run_id), run_id, study.kept(run_id),
                   study.seed_turbulence)


@functools.lru_cache(maxsize=16)
def _scenario(name: str) -> Scenario:
    """The scenario, read once per process and never changed: its trajectory remembers
    its samplings, so that the runs that fly it on the same grid sample it once."""
    sc = load_scenario(name)
    return dataclasses.replace(sc, trajectory=Remembered(sc.trajectory))


def _call(spec: RunSpec) -> dict:
    """The run's arguments of run_scenario; raises on bad input, as run_scenario does."""
    values = dict(spec.values)
    sc = _scenario(values.get("scenario", spec.scenario))
    plant, believed, initial, gains, env = {}, {}, {}, {}, sc.environment_spec
    kind = values.get("controller.kind", sc.controller)
    shaper = values.get("shaper.kind")
    for name, v in values.items():
        if name.startswith("params."):
            plant[name[len("params."):]] = v
        elif name.startswith("controller.model."):
            believed[name[len("controller.model."):]] = v
        elif name.startswith("initial."):
            initial[name[len("initial."):]] = v
        elif name.startswith("gains."):
            gains[name[len("gains."):]] = v
        elif name.startswith(("environment.", "disturbance.")):
            env = with_environment(env, name, v)
    p = sc.params.replace(**plant)
    pc = sc.controller_params.replace(**believed)
    gains_arg: Any = None
    if gains:  # the preset's table with the factors' values (a number: all three axes)
        base = controllers.make_gains(kind, sc.gains if kind == sc.controller else "tuned")
        gains_arg = {**base.as_dict(), **gains}  # checked, names too, by the registry
    if spec.seed_turbulence:
        env = with_environment(env, "environment.seed", spec.seed)
    spec_kind = shaper if shaper is not None else (sc.shaper or {}).get("kind")
    if ("shaper.design_cable_length" in values and spec_kind is not None
            and check.name_key(spec_kind) != "none"):
        # (a run with no shaper has nothing to design: the unshaped reference of the cell)
        damping = (sc.shaper or {}).get("damping", 0.0)
        shaper = design_from_spec(spec_kind, cable_length=values["shaper.design_cable_length"],
                                  damping=damping, g=pc.g)
    if initial:
        sc = dataclasses.replace(sc, initial={**sc.initial, **initial})
    disturbances = None
    if env is not sc.environment_spec:
        disturbances = build_disturbances(env, src=f"{sc.source} (run {spec.run_id})")
    return dict(scenario=sc, controller=kind, shaper=shaper, params=p, controller_params=pc,
                gains=gains_arg, disturbances=disturbances, duration=values.get("duration"))


def run_one(spec: RunSpec) -> dict:
    """Fly one run and give its row.

    Parameters
    ----------
    spec : RunSpec
        The run.

    Returns
    -------
    dict
        ``run_id``, ``seed``, each factor's value under its name, each metric of
        :data:`~slungload.results.METRIC_KINDS` but ``event`` (None for a run that raised),
        ``event`` (the event's name, None if the run completed), ``event_time_s`` (s),
        ``error`` (the message of what it raised, None if nothing); and, if ``spec.keep``
        and the run flew, ``trajectory``: ``{"columns": names, "table": array}`` as
        :meth:`~slungload.SimResult.table` gives them.
    """
    try:
        res: SimResult | Exception = run_scenario(**_call(spec))
    except Exception as exc:  # a failed run is a row; the study goes on
        res = exc
    return _row(spec, res)


def _row(spec: RunSpec, res: SimResult | dict | Exception) -> dict:
    """The run's row, from its result (or its metrics) or what it raised
    (:func:`run_one`)."""
    row: dict = {"run_id": spec.run_id, "seed": spec.seed, **dict(spec.values)}
    try:
        if isinstance(res, Exception):
            raise res
        metrics = dict(res) if isinstance(res, dict) else res.metrics()
    except Exception as exc:  # a failed run is a row; the study goes on
        row.update({k: None for k in METRIC_KINDS if k != "event"})
        row.update(event=None, event_time_s=None, error=f"{type(exc).__name__}: {exc}")
        return row
    event = metrics.pop("event", None)
    row.update(metrics)
    row.update(event=None if event is None else event["name"],
               event_time_s=None if event is None else event["time_s"], error=None)
    if spec.keep:
        row["trajectory"] = {"columns": csv_columns(res.layout), "table": res.table()}
    return row


def run_chunk(specs: Sequence[RunSpec]) -> list[dict]:
    """Fly a chunk of runs one after the other (what a worker is sent).

    Parameters
    ----------
    specs : sequence of RunSpec
        The runs.

    Returns
    -------
    list of dict
        Their rows (:func:`run_one`), in order: the same rows, but the runs that can
        fly together flown as the lanes of one loop
        (:func:`slungload.scenario.run_scenarios`), their metrics gathered as they fly
        unless a run of the chunk keeps its trajectory.
    """
    rows: list[dict | None] = [None] * len(specs)
    calls: list[dict] = []
    flown: list[int] = []
    for i, spec in enumerate(specs):
        try:
            call = _call(spec)
        except Exception as exc:  # a failed run is a row; the study goes on
            rows[i] = _row(spec, exc)
            continue
        calls.append(call)
        flown.append(i)
    keep = any(specs[i].keep for i in flown)
    for n, res in run_scenarios(calls, metrics=not keep):
        rows[flown[n]] = _row(specs[flown[n]], res)  # each result dropped once it is a row
    return rows  # type: ignore[return-value]


def run_many(specs: Iterable[RunSpec], executor: Executor | None = None,
             chunk_size: int = 16) -> list[dict]:
    """Fly many runs, here or through an executor, and give their rows in order.

    Parameters
    ----------
    specs : iterable of RunSpec
        The runs.
    executor : concurrent.futures.Executor, optional
        Where to fly them: a ``ProcessPoolExecutor``, Dask's ``client.get_executor()``...
        Default: here, one after the other.
    chunk_size : int
        Runs sent to a worker at a time (>= 1): large enough that sending them costs
        little against flying them.

    Returns
    -------
    list of dict
        One row per run (:func:`run_one`), in the order of ``specs``.
    """
    chunk_size = check.integer("chunk_size", chunk_size, 1)
    specs = list(specs)
    if not all(isinstance(s, RunSpec) for s in specs):
        raise ValueError("specs: expected RunSpec objects (slungload.sweep.RunSpec)")
    if executor is None:
        return run_chunk(specs)
    chunks = [specs[i:i + chunk_size] for i in range(0, len(specs), chunk_size)]
    return [row for rows in executor.map(run_chunk, chunks) for row in rows]
