"""A study's results folder: what study it holds, its rows, the trajectories it kept.

::

    DIR/study.json               the spec, the scenario file's SHA-256, the number of runs
    DIR/runs.parquet/            a Parquet dataset, one part per chunk of runs:
        part-000000000-000000031.parquet   runs 0 to 31 (any order of ids within)
    DIR/trajectories/run-000000100.npz    a kept run's trajectory (``columns``, ``table``)

Every file is written under a hidden temporary name in its folder and renamed into place
when complete, so each part is committed atomically: a study killed at any instant leaves
whole parts and, at worst, a hidden temporary file (ignored by Parquet readers and
removed on resume). The runs done are the ids in the parts, so ``--resume`` flies exactly
the others; each row depends on its run alone (its seed comes from the study's seed and its
id), so the table of a resumed study equals an uninterrupted one's, row for row, once
sorted by ``run_id`` (:func:`load` sorts).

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

__all__ = ["StudyFolder", "columns", "schema", "frame", "load", "to_xarray", "FORMAT"]

#: The folder's layout version (in study.json).
FORMAT = 1
MANIFEST = "study.json"
RUNS = "runs.parquet"
TRAJECTORIES = "trajectories"
_PART = re.compile(r"part-(\d{9})-(\d{9})\.parquet")
_KEPT = re.compile(r"run-\d{9}\.npz")
#: What the report layer writes beside the table (removed with the table by ``force``).
REPORT_FILES = re.compile(r"summary\.md|[\w-]+\.png")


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


def _digest(scenario: str) -> str:
    return sha256(scenario_text(scenario).encode("utf-8")).hexdigest()


def _manifest(study: Study, digest: bool = True) -> dict:
    return {"format": FORMAT, "spec": study.spec,
            "scenario_sha256": _digest(study.scenario) if digest else None,
            "n_runs": study.n_runs, "runs_per_cell": study.runs,
            "grid": [f.name for f in study.factors if f.is_grid]}


def _same_json(a: Any, b: Any) -> bool:
    return json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


class StudyFolder:
    """The results folder of one study, opened to write (or to add to, on resume).

    Parameters
    ----------
    path : str or os.PathLike
        The folder (created if missing).
    study : Study
        The study it holds.
    resume : bool
        Add to the runs a killed study left there (the same study: same spec, same
        scenario file).
    force : bool
        Replace the table, the kept trajectories and the summary of a study there.

    Raises
    ------
    SweepError
        One line: the folder holds another study, or one already (say ``resume`` or
        ``force``), or it holds files that are not a study's (never deleted).
    """

    def __init__(self, path: str | os.PathLike, study: Study, *, resume: bool = False,
                 force: bool = False) -> None:
        self.path = check_folder(path, (MANIFEST,))
        self.study = study
        self._schema = schema(study)
        shown = check.show(str(self.path), 240)
        manifest = self.path / MANIFEST
        want = _manifest(study)
        if manifest.is_file():
            have = json.loads(manifest.read_text(encoding="utf-8"))
            if force:
                self._clear()
            elif not resume:
                raise SweepError(f"output folder {shown}: holds a study already "
                                 f"({self.done().sum()} of {have.get('n_runs')} runs done); "
                                 "resume it (--resume) or start again (--force)")
            elif not _same_json(have, want):
                what = ("its scenario file has changed" if _same_json(
                    have.get("spec"), want["spec"]) else "its spec differs")
                raise SweepError(f"output folder {shown}: holds another study ({what}); "
                                 "give another folder, or --force to start again")
        else:
            if resume:
                raise SweepError(f"output folder {shown}: no study to resume (no {MANIFEST})")
            if self.path.is_dir() and any(self.path.iterdir()):
                raise SweepError(f"output folder {shown}: not empty and holds no study (no "
                                 f"{MANIFEST}); give a new or empty folder")
        (self.path / RUNS).mkdir(parents=True, exist_ok=True)
        for p in (self.path / RUNS).iterdir():  # what a killed writer left
            if p.name.startswith(".") and p.name.endswith(".tmp"):
                p.unlink()
        write_atomic(manifest, json.dumps(want, indent=2) + "\n")

    def _clear(self) -> None:
        runs, kept = self.path / RUNS, self.path / TRAJECTORIES
        for folder, names in ((runs, _PART), (kept, _KEPT), (self.path, REPORT_FILES)):
            if folder.is_dir():
                for p in folder.iterdir():
                    if names.fullmatch(p.name) or p.name.endswith(".tmp"):
                        p.unlink()

    def parts(self) -> list[Path]:
        """The committed parts, sorted by name.

        Returns
        -------
        list of Path
        """
        runs = self.path / RUNS
        return sorted(p for p in runs.iterdir() if _PART.fullmatch(p.name)) \
            if runs.is_dir() else []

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
        """
        if not rows:
            return
        pq = check.require("pyarrow.parquet", "sweep", "a study's results table")
        pa = _pa()
        for row in rows:
            traj = row.pop("trajectory", None)
            if traj is not None:
                self._keep(row["run_id"], traj)
        ids = [r["run_id"] for r in rows]
        table = pa.Table.from_pylist(rows, schema=self._schema)
        path = self.path / RUNS / f"part-{min(ids):09d}-{max(ids):09d}.parquet"
        if path.exists():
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


def load(path: str | os.PathLike, partial: bool = False) -> Any:
    """The results table of a study's folder.

    Parameters
    ----------
    path : str or os.PathLike
        The study's folder (``slungload sweep ... --out DIR``).
    partial : bool
        Give the rows of an unfinished study too (default: refuse it, saying how to
        finish it).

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
    manifest = folder / MANIFEST
    if not manifest.is_file():
        raise SweepError(f"{shown}: not a study's folder (no {MANIFEST})")
    info = json.loads(manifest.read_text(encoding="utf-8"))
    runs = folder / RUNS
    parts = sorted(p for p in runs.iterdir() if _PART.fullmatch(p.name)) if runs.is_dir() \
        else []
    if parts:
        table = pq.ParquetDataset(parts).read()
    else:
        table = schema(load_study(info["spec"])).empty_table()
    if table.num_rows < info["n_runs"] and not partial:
        raise SweepError(f"{shown}: the study is unfinished ({table.num_rows} of "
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
