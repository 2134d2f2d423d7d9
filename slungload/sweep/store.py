"""A study's results folder: what study it holds, its rows, the trajectories it kept.

::

    DIR/study.json               the spec, the scenario file's SHA-256, the number of runs
    DIR/runs.parquet/            a Parquet dataset, one part per chunk of runs:
        part-000000000-000000031.parquet   runs 0 to 31 (any order of ids within)
    DIR/trajectories/run-000000100.npz    a kept run's trajectory (``columns``, ``table``)

Every file is written under a hidden temporary name in its folder and renamed into place
when complete, so each part is committed atomically: a study killed at any instant leaves
whole parts and, at worst, a hidden temporary file (ignored by Parquet readers and
removed when the folder is opened again). The runs done are the ids in the parts, so
``--resume`` flies exactly the others; each row depends on its run alone (its seed comes
from the study's seed and its id), so the table of a resumed study equals an
uninterrupted one's, row for row, once sorted by ``run_id`` (:func:`load` sorts and
refuses a table with a run twice). ``study.json`` records the SHA-256 of every scenario
file the study flies: a resume with a changed file is refused. A writer holds an
exclusive lock on ``DIR/.lock`` (``fcntl.flock``), so two processes never write one study.
``force`` removes only the files this package writes there, never others.

The table's columns have fixed types, whatever the rows of a part: ``run_id``, ``seed``
(int64), each factor's (float64, int64 for ``environment.seed``, string for a name), each
metric's (:data:`slungload.results.METRIC_KINDS`: float64, int64, bool, string), ``event``
(string), ``event_time_s`` (float64) and ``error`` (string); a missing value is null.

pyarrow and pandas are the ``sweep`` extra (``pip install "slungload[sweep]"``); xarray too,
for :func:`to_xarray`.
"""

from __future__ import annotations

import json
import os
import re
from hashlib import sha256
from pathlib import Path
from typing import Any

import numpy as np

from slungload import validation as check
from slungload.results import METRIC_KINDS, check_folder, replace_atomically, write_atomic
from slungload.scenario import scenario_text
from slungload.sweep.spec import Study, SweepError, load_study

__all__ = ["StudyFolder", "columns", "schema", "frame", "load", "to_xarray", "read_manifest",
           "FORMAT", "MANIFEST", "RUNS", "REPORT_FILES"]

#: The folder's layout version (in study.json): 2 since the load-tracking metrics' columns.
FORMAT = 2
#: The versions :func:`load` reads.
READABLE = (1, 2)
MANIFEST = "study.json"
RUNS = "runs.parquet"
TRAJECTORIES = "trajectories"
LOCK = ".lock"
#: What the report layer writes beside the table (replaced with it by ``force``).
REPORT_FILES = ("summary.md", "shaper-residual.png", "monte-carlo.png")
_PART = re.compile(r"part-(\d{9})-(\d{9})\.parquet")
_KEPT = re.compile(r"run-\d{9}\.npz")
#: The hidden temporary file of a name written through replace_atomically.
_TEMP = re.compile(r"\.(.+)\.[^.]+\.tmp")


def _pa() -> Any:
    return check.require("pyarrow", "sweep", "a study's results table")


def columns(study: Study) -> list[tuple[str, str]]:
    """The table's columns and their types, in order.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    list of (name, kind)
        ``kind`` one of ``"int"``, ``"float"``, ``"bool"``, ``"str"``.
    """
    out = [("run_id", "int"), ("seed", "int")]
    for f in study.factors:
        out.append((f.name, f.value_type))
    out += [(k, v) for k, v in METRIC_KINDS.items() if k != "event"]
    return out + [("event", "str"), ("event_time_s", "float"), ("error", "str")]


def schema(study: Study) -> Any:
    """The table's Arrow schema (:func:`columns`).

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    pyarrow.Schema
    """
    pa = _pa()
    types = {"int": pa.int64(), "float": pa.float64(), "bool": pa.bool_(), "str": pa.string()}
    return pa.schema([(name, types[kind]) for name, kind in columns(study)])


def _digests(study: Study) -> dict:
    """SHA-256 of the TOML text of every scenario the study can fly."""
    names = [study.scenario] + [v for f in study.factors if f.name == "scenario"
                                for v in f.args]
    return {n: sha256(scenario_text(n).encode("utf-8")).hexdigest()
            for n in dict.fromkeys(names)}


def _manifest(study: Study, digest: bool = True) -> dict:
    return {"format": FORMAT, "spec": study.spec,
            "scenario_sha256": _digests(study) if digest else None,
            "n_runs": study.n_runs, "runs_per_cell": study.runs,
            "grid": [f.name for f in study.factors if f.is_grid]}


def read_manifest(folder: str | os.PathLike) -> dict:
    """The ``study.json`` of a study's folder.

    Parameters
    ----------
    folder : str or os.PathLike
        The study's folder.

    Returns
    -------
    dict
        ``format``, ``spec``, ``scenario_sha256``, ``n_runs``, ``runs_per_cell``, ``grid``.

    Raises
    ------
    SweepError
        If there is none, or it is not a study's (one line naming the file).
    """
    path = Path(folder) / MANIFEST
    shown = check.show(str(path), 240)
    if not path.is_file():
        raise SweepError(f"{check.show(str(folder), 240)}: not a study's folder (no "
                         f"{MANIFEST})")
    try:
        info = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise SweepError(f"{shown}: cannot be read as a study's record ({exc})") from None
    keys = ("format", "spec", "n_runs", "runs_per_cell", "grid")
    if not isinstance(info, dict) or any(k not in info for k in keys):
        raise SweepError(f"{shown}: not a study's record (it needs " + ", ".join(keys) + ")")
    if info["format"] not in READABLE:
        raise SweepError(f"{shown}: format {check.show(info['format'])}; this version reads "
                         "formats " + ", ".join(map(str, READABLE)))
    return info


def _parts(folder: Path) -> list[Path]:
    runs = folder / RUNS
    return sorted(p for p in runs.iterdir() if _PART.fullmatch(p.name)) if runs.is_dir() \
        else []


def _ours(folder: Path, p: Path) -> bool:
    """Whether ``p`` in a study's folder is a file this package writes there."""
    if p.parent == folder / RUNS:
        return bool(_PART.fullmatch(p.name) or _TEMP.fullmatch(p.name))
    if p.parent == folder / TRAJECTORIES:
        return bool(_KEPT.fullmatch(p.name) or _TEMP.fullmatch(p.name))
    m = _TEMP.fullmatch(p.name)
    return p.name in (*REPORT_FILES, MANIFEST, LOCK) or bool(
        m and m.group(1) in (*REPORT_FILES, MANIFEST))


def _same_json(a: Any, b: Any) -> bool:
    return json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


class StudyFolder:
    """The results folder of one study, opened to write (or to add to, on resume).

    While it is open it holds an exclusive lock on ``DIR/.lock``: a second writer is
    refused, so no run is flown twice. Close it (or use it as a context manager) to
    release the lock; the process's end releases it too.

    Parameters
    ----------
    path : str or os.PathLike
        The folder (created if missing).
    study : Study
        The study it holds.
    resume : bool
        Add to the runs a killed study left there (the same study: the same spec, the
        same scenario files).
    force : bool
        Replace the table, the kept trajectories and the summary of a study there (only
        the files this package writes).

    Raises
    ------
    SweepError
        One line: the folder holds another study, or one already (say ``resume`` or
        ``force``), holds files that are not a study's (never deleted), or another
        process is writing it.
    """

    def __init__(self, path: str | os.PathLike, study: Study, *, resume: bool = False,
                 force: bool = False) -> None:
        self.path = check_folder(path, (MANIFEST,))
        if (self.path / RUNS).exists() and not (self.path / RUNS).is_dir():
            raise SweepError(f"output folder {check.show(str(self.path), 240)}: {RUNS} there "
                             "is a file, not a study's table")
        self.study = study
        self._schema = schema(study)
        self._lock: Any = None
        shown = check.show(str(self.path), 240)
        want = json.dumps(_manifest(study), indent=2) + "\n"  # before anything is made
        have = read_manifest(self.path) if (self.path / MANIFEST).is_file() else None
        if have is None:
            if resume:
                raise SweepError(f"output folder {shown}: no study to resume (no {MANIFEST})")
            if self.path.is_dir() and not self._only_ours():
                raise SweepError(f"output folder {shown}: not empty and holds no study (no "
                                 f"{MANIFEST}); give a new or empty folder")
        elif not force:
            if have["format"] != FORMAT:
                raise SweepError(f"output folder {shown}: written by another version of "
                                 f"slungload (format {have['format']}, this one writes "
                                 f"{FORMAT}); finish it with that version, or --force")
            if not resume:
                raise SweepError(f"output folder {shown}: holds a study already "
                                 f"({self.done().sum()} of {have['n_runs']} runs done); "
                                 "resume it (--resume) or start again (--force)")
            if not _same_json(have, json.loads(want)):
                what = ("a scenario file has changed since" if _same_json(
                    have["spec"], study.spec) else "its spec differs")
                raise SweepError(f"output folder {shown}: holds another study ({what}); "
                                 "give another folder, or --force to start again")
        created = not self.path.exists()
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise SweepError(f"output folder {shown}: cannot create it ({exc.strerror})") \
                from None
        try:
            self._take_lock()
            if have is not None and force:
                self._clear(keep_temp=False)
            self._clear(keep_temp=True)  # what a killed writer left: temporary files
            write_atomic(self.path / MANIFEST, want)
            (self.path / RUNS).mkdir(exist_ok=True)
        except BaseException:
            self.close()
            if created:  # leave no trace of a folder this call made
                for p in self.path.iterdir():
                    if _ours(self.path, p) and p.is_file():
                        p.unlink()
                for p in (self.path / RUNS, self.path):
                    try:
                        p.rmdir()
                    except OSError:
                        pass
            raise

    def _only_ours(self) -> bool:
        """Whether the folder holds nothing but an opened study's leftovers (a lock, an
        empty table folder): a study killed before its record was written."""
        for p in self.path.iterdir():
            if p.name == LOCK:
                continue
            if p.name == RUNS and p.is_dir() and not any(p.iterdir()):
                continue
            return False
        return True

    def _take_lock(self) -> None:
        import fcntl

        self._lock = open(self.path / LOCK, "a")  # noqa: SIM115 - held while open
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            self._lock.close()
            self._lock = None
            raise SweepError(f"output folder {check.show(str(self.path), 240)}: another "
                             "process is writing this study") from None

    def close(self) -> None:
        """Release the folder's lock."""
        if self._lock is not None:
            self._lock.close()
            self._lock = None

    def __enter__(self) -> StudyFolder:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _clear(self, keep_temp: bool) -> None:
        """Remove the temporary files (``keep_temp``) or every file of ours but the lock."""
        for folder in (self.path / RUNS, self.path / TRAJECTORIES, self.path):
            if not folder.is_dir():
                continue
            for p in folder.iterdir():
                if not p.is_file() or not _ours(self.path, p) or p.name == LOCK:
                    continue
                if _TEMP.fullmatch(p.name) or not keep_temp:
                    p.unlink()

    def parts(self) -> list[Path]:
        """The committed parts, sorted by name.

        Returns
        -------
        list of Path
        """
        return _parts(self.path)

    def done(self) -> np.ndarray:
        """Which runs are in the table.

        Returns
        -------
        ndarray of bool, shape (n_runs,)
        """
        pq = check.require("pyarrow.parquet", "sweep", "a study's results table")
        mask = np.zeros(self.study.n_runs, dtype=bool)
        for p in self.parts():
            ids = pq.read_table(p, columns=["run_id"]).column("run_id").to_numpy()
            mask[ids] = True
        return mask

    def write(self, rows: list[dict]) -> None:
        """Commit one chunk of rows as a part (and the trajectories their rows carry).

        Parameters
        ----------
        rows : list of dict
            Rows of :func:`~slungload.sweep.runs.run_one`, each run not yet in the table.

        Raises
        ------
        SweepError
            If the folder is not open for writing (closed), or a part of these runs
            exists already.
        """
        if not rows:
            return
        if self._lock is None:
            raise SweepError(f"output folder {check.show(str(self.path), 240)}: closed; "
                             "open it again to write")
        pq = check.require("pyarrow.parquet", "sweep", "a study's results table")
        pa = _pa()
        for row in rows:
            traj = row.pop("trajectory", None)
            if traj is not None:
                self._keep(row["run_id"], traj)
        ids = [r["run_id"] for r in rows]
        table = pa.Table.from_pylist(rows, schema=self._schema)
        path = self.path / RUNS / f"part-{min(ids):09d}-{max(ids):09d}.parquet"
        if path.exists():  # the lock makes this the only writer
            raise SweepError(f"{path.name}: exists already; runs would be repeated")
        replace_atomically(path, lambda tmp: pq.write_table(table, tmp))

    def _keep(self, run_id: int, traj: dict) -> None:
        folder = self.path / TRAJECTORIES
        folder.mkdir(exist_ok=True)
        path = folder / f"run-{run_id:09d}.npz"

        def save(tmp: Path) -> None:
            with open(tmp, "wb") as fh:
                np.savez_compressed(fh, columns=np.array(traj["columns"]), table=traj["table"])
        replace_atomically(path, save)


def _frame(table: Any, manifest: dict) -> Any:
    df = table.to_pandas().sort_values("run_id", kind="stable").reset_index(drop=True)
    df.attrs.update(grid=list(manifest["grid"]), runs_per_cell=manifest["runs_per_cell"],
                    n_runs=manifest["n_runs"])
    return df


def frame(rows: list[dict], study: Study) -> Any:
    """Rows as the table :func:`load` would give for them (same columns, same types).

    Parameters
    ----------
    rows : list of dict
        Rows of :func:`~slungload.sweep.runs.run_one` (a ``trajectory`` is left out).
    study : Study
        Their study.

    Returns
    -------
    pandas.DataFrame
        Sorted by ``run_id``, with :func:`load`'s ``attrs``.
    """
    check.require("pandas", "sweep", "a study's results table")
    table = _pa().Table.from_pylist(rows, schema=schema(study))
    return _frame(table, _manifest(study, digest=False))


def load(path: str | os.PathLike, partial: bool = False,
         columns: list[str] | None = None) -> Any:
    """The results table of a study's folder.

    Parameters
    ----------
    path : str or os.PathLike
        The study's folder (``slungload sweep ... --out DIR``).
    partial : bool
        Give the rows of an unfinished study too (default: refuse it, saying how to
        finish it).
    columns : list of str, optional
        Read only these columns (``run_id`` always), to keep a large study's table small.

    Returns
    -------
    pandas.DataFrame
        One row per run, sorted by ``run_id``; ``attrs`` holds ``grid`` (the grid factors'
        names), ``runs_per_cell`` and ``n_runs``.

    Raises
    ------
    SweepError
        If the folder holds no study, or an unfinished one and not ``partial``.
    """
    check.require("pandas", "sweep", "a study's results table")
    pq = check.require("pyarrow.parquet", "sweep", "a study's results table")
    folder = Path(path)
    shown = check.show(str(folder), 240)
    info = read_manifest(folder)
    parts = _parts(folder)
    wanted = None if columns is None else ["run_id", *[c for c in columns if c != "run_id"]]
    if parts:
        table = pq.ParquetDataset(parts).read(columns=wanted)
    else:
        table = schema(load_study(info["spec"], quiet=True)).empty_table()
        table = table if wanted is None else table.select(wanted)
    ids = table.column("run_id").to_numpy()
    unique = np.unique(ids)
    if unique.size != ids.size:
        raise SweepError(f"{shown}: run {int(ids[np.argmax(np.bincount(ids))])} is in the "
                         "table more than once; the folder was written by two processes at "
                         "once: fly the study again (--force)")
    if unique.size and (unique[0] < 0 or unique[-1] >= info["n_runs"]):
        raise SweepError(f"{shown}: run ids beyond [0, {info['n_runs']}): not this study's "
                         "table")
    if ids.size < info["n_runs"] and not partial:
        raise SweepError(f"{shown}: the study is unfinished ({ids.size} of "
                         f"{info['n_runs']} runs); finish it with: slungload sweep SPEC --out "
                         f"{shown} --resume")
    return _frame(table, info)


def to_xarray(results: Any) -> Any:
    """A grid study's table as an ``xarray.Dataset``, one dimension per grid factor.

    Parameters
    ----------
    results : pandas.DataFrame or str or os.PathLike
        A table of :func:`load` or :func:`slungload.sweep.run`, or a study's folder.

    Returns
    -------
    xarray.Dataset
        Dimensions: the grid factors (coordinates: their levels) and, with more than one
        run per cell, ``sample`` (0 to runs - 1); every other column a variable.

    Raises
    ------
    SweepError
        For a folder that holds no finished study (:func:`load`).
    MissingExtra
        Without xarray installed.
    """
    xr = check.require("xarray", "sweep", "to_xarray")
    del xr  # pandas' to_xarray imports it; required here for the message
    df = load(results) if isinstance(results, str | os.PathLike) else results
    grid = list(df.attrs.get("grid", []))
    per_cell = int(df.attrs.get("runs_per_cell", 1))
    frame = df.copy()
    dims = list(grid)
    if per_cell > 1 or not dims:
        frame["sample"] = frame["run_id"] % per_cell if dims else frame["run_id"]
        dims.append("sample")
    return frame.set_index(dims).to_xarray()
