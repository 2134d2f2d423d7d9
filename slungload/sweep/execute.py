"""Running a whole study: where its runs fly, how their rows are kept, and its progress.

:func:`run` takes a spec, sends its runs in chunks to an executor (by default a process
pool on every local core; any :class:`concurrent.futures.Executor`, Dask's
``client.get_executor()`` among them, plugs in the same way), and gives the table. With
``out`` each chunk's rows are committed to the folder as soon as they come back
(:class:`~slungload.sweep.store.StudyFolder`), so the flight's memory stays flat with the
number of runs and a killed study resumes (``resume=True``) with no run lost and none
repeated; the table :func:`run` then returns is read back from the folder. :func:`fly`
is the same without the table (what ``slungload sweep`` uses).

At most :data:`IN_FLIGHT` chunks per worker are out at a time: enough to keep every
worker busy, few enough that a study of millions of runs never holds its runs in memory.
"""

from __future__ import annotations

import math
import multiprocessing
import os
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from typing import Any, TextIO

import numpy as np

from slungload import _vector_width
from slungload import validation as check
from slungload.sim.lanes import LANES
from slungload.sweep.progress import Progress
from slungload.sweep.runs import run_chunk, run_spec
from slungload.sweep.spec import Study, StudyStopped, SweepError, load_study
from slungload.sweep.store import StudyFolder, frame, load

__all__ = ["run", "fly", "send_chunks", "local_pool", "default_chunk_size", "IN_FLIGHT",
           "MAX_CHUNK"]

#: Chunks out per worker at a time.
IN_FLIGHT = 4
#: The largest chunk a default chunk size makes (runs): one batch of lanes
#: (:data:`slungload.sim.lanes.LANES`).
MAX_CHUNK = LANES


def _workers(workers: int | None) -> int:
    """Worker processes: as given (>= 1), or every core."""
    return (os.cpu_count() or 1) if workers is None else check.integer("workers", workers, 1)


def local_pool(workers: int | None = None) -> ProcessPoolExecutor:
    """A process pool on this machine's cores.

    Worker processes are forked where the platform allows it (they start at once and
    share the compiled code already loaded), spawned elsewhere; each asks numba for the
    vector width of ``SLUNGLOAD_VECTOR_WIDTH`` if the user set it
    (:func:`slungload._vector_width.request`).

    Parameters
    ----------
    workers : int, optional
        Worker processes (>= 1); default ``os.cpu_count()``.

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
    """
    n = _workers(workers)
    method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
    # a spawned worker asks for the vector width the user set, as the command line does
    return ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context(method),
                               initializer=_vector_width.request)


def default_chunk_size(n_runs: int, workers: int) -> int:
    """Runs per chunk: the fewest chunks of at most :data:`MAX_CHUNK` (one batch of lanes)
    that give every worker as many, the runs shared evenly among them (100 runs on 2
    workers: 4 chunks of 25; 1000: 32 of 32).

    A chunk's runs fly together as the lanes of one loop when there are at least
    :data:`slungload.sim.lanes.MIN_LANES` of them (:func:`slungload.scenario.run_scenarios`),
    which is why chunks are not made smaller to spread a study over more of them.

    Parameters
    ----------
    n_runs : int
        Runs to fly.
    workers : int
        Workers flying them.

    Returns
    -------
    int
        At least 1.
    """
    w = max(workers, 1)
    n_chunks = w * max(1, math.ceil(n_runs / (MAX_CHUNK * w)))
    return max(1, math.ceil(n_runs / n_chunks))


def _chunks(study: Study, pending: np.ndarray, size: int) -> Iterator[list]:
    for i in range(0, pending.size, size):
        yield [run_spec(study, int(k)) for k in pending[i:i + size]]


def run(spec: Any, out: str | os.PathLike | None = None, *, executor: Executor | None = None,
        workers: int | None = None, chunk_size: int | None = None, resume: bool = False,
        force: bool = False, progress: bool = False, stream: TextIO | None = None) -> Any:
    """Fly a study and give its table.

    Parameters
    ----------
    spec : str, Path, dict or Study
        The study: a built-in study's name, a spec file, a spec dict
        (:func:`~slungload.sweep.spec.load_study`) or a parsed :class:`Study`.
    out : str or os.PathLike, optional
        A folder to commit the rows to as they come (:mod:`slungload.sweep.store`);
        default none, the rows are kept in memory.
    executor : concurrent.futures.Executor, optional
        Where to fly the runs: a process pool, Dask's ``client.get_executor()``...
        Default: a pool of ``workers`` local processes (here, in this process, for one
        worker or one run).
    workers : int, optional
        Local worker processes when no ``executor`` is given (default every core); with
        an executor, how many workers it has (for the default chunk size).
    chunk_size : int, optional
        Runs sent to a worker at a time (default :func:`default_chunk_size`).
    resume : bool
        With ``out``: fly only the runs that a killed study did not finish.
    force : bool
        With ``out``: replace the study there.
    progress : bool
        Show progress on ``stream`` (:mod:`slungload.sweep.progress`).
    stream : text stream, optional
        Where progress goes (default ``sys.stderr``).

    Returns
    -------
    pandas.DataFrame
        One row per run, sorted by ``run_id``, as :func:`~slungload.sweep.store.load`
        gives it; without ``out``, the kept runs' trajectories are in
        ``attrs["trajectories"]`` (run id to ``{"columns", "table"}``).

    Raises
    ------
    SweepError
        For a bad spec or folder (one line).
    StudyStopped
        With ``out``, if the study stopped before its end (a worker died, an interrupt):
        how many runs are kept and how to finish it.
    """
    check.require("pandas", "sweep", "a study's results table")
    study = spec if isinstance(spec, Study) else load_study(spec)
    if (resume or force) and out is None:
        raise SweepError("resume and force need an output folder (out)")
    if out is not None:
        with StudyFolder(out, study, resume=resume, force=force) as folder:
            fly(study, folder.write, folder.done(), executor=executor, workers=workers,
                chunk_size=chunk_size, progress=progress, stream=stream, folder=folder)
        return load(folder.path)
    rows: list[dict] = []
    fly(study, rows.extend, executor=executor, workers=workers, chunk_size=chunk_size,
        progress=progress, stream=stream)
    kept = {r["run_id"]: r.pop("trajectory") for r in rows if "trajectory" in r}
    table = frame(rows, study)
    if kept:
        table.attrs["trajectories"] = kept
    return table


def fly(study: Study, keep: Callable[[list[dict]], object], done: np.ndarray | None = None,
        *, executor: Executor | None = None, workers: int | None = None,
        chunk_size: int | None = None, progress: bool = False, stream: TextIO | None = None,
        folder: StudyFolder | None = None) -> Progress:
    """Fly the runs of a study not yet done, handing each chunk's rows to ``keep``.

    What :func:`run` does below the table; memory stays flat with the number of runs when
    ``keep`` stores the rows away (:meth:`StudyFolder.write`).

    Parameters
    ----------
    study : Study
        The study.
    keep : callable
        Takes each chunk's rows as they come back (in any order of chunks).
    done : ndarray of bool, shape (n_runs,), optional
        Runs to leave out (default none).
    executor, workers, chunk_size, progress, stream
        As for :func:`run`.
    folder : StudyFolder, optional
        Where ``keep`` commits the rows, for the message of :class:`StudyStopped`.

    Returns
    -------
    Progress
        The counts: ``done``, ``errors``, ``events``.

    Raises
    ------
    StudyStopped
        With ``folder``, if the study stopped before its end.
    """
    n_workers = _workers(workers)
    done = np.zeros(study.n_runs, dtype=bool) if done is None else done
    pending = np.flatnonzero(~done)
    size = (default_chunk_size(pending.size, n_workers) if chunk_size is None
            else check.integer("chunk_size", chunk_size, 1))
    bar = Progress(study.n_runs, int(done.sum()), stream=stream, enabled=progress)
    own = None
    if executor is None and n_workers > 1 and pending.size > 1:
        executor = own = local_pool(n_workers)
    try:
        if executor is None:
            for chunk in _chunks(study, pending, size):
                got = run_chunk(chunk)
                bar.update(got)
                keep(got)
        else:
            send_chunks(executor, _chunks(study, pending, size), IN_FLIGHT * n_workers, keep,
                        bar)
    except BaseException as exc:
        if own is not None:
            own.shutdown(wait=False, cancel_futures=True)
            own = None
        if folder is not None and not isinstance(exc, SweepError):
            kept = int(folder.done().sum())
            why = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
            raise StudyStopped(f"the study stopped ({why}); {kept} of {study.n_runs} runs "
                               f"are kept in {check.show(str(folder.path), 240)}; finish it "
                               "with --resume (resume=True)") from exc
        raise
    finally:
        bar.close()
        if own is not None:
            own.shutdown()
    return bar


def send_chunks(executor: Executor, chunks: Iterable[list], window: int, keep: Any,
                bar: Progress) -> None:
    """Fly chunks of runs through an executor, ``window`` of them out at a time.

    Parameters
    ----------
    executor : concurrent.futures.Executor
        Where (a process pool, Dask's executor).
    chunks : iterable of list of RunSpec
        The chunks, drawn as room frees up (so a large study's specs are never all made).
    window : int
        Chunks in flight at most (>= 1): memory stays flat, the workers stay busy.
    keep : callable
        Takes each chunk's rows (:func:`~slungload.sweep.runs.run_chunk`) as it comes
        back, in any order of chunks.
    bar : Progress
        Counts the rows.
    """
    out: set[Future] = set()
    for chunk in chunks:
        out.add(executor.submit(run_chunk, chunk))
        if len(out) >= window:
            out = _collect(out, keep, bar)
    while out:
        out = _collect(out, keep, bar)


def _collect(out: set[Future], keep: Any, bar: Progress) -> set[Future]:
    finished, still = wait(out, return_when=FIRST_COMPLETED)
    for f in finished:
        got = f.result()
        bar.update(got)
        keep(got)
    return still

