"""A run's folder: its trajectory file in one of three formats, the columns' units, its
metrics; written and read back here, the one place that knows their layout.

A folder that ``slungload run`` writes holds:

- ``trajectory.csv``, ``trajectory.parquet`` or ``trajectory.npz`` (one of them, by
  ``--format``): one row per sample kept, the columns of
  :func:`slungload.results.trajectory_columns` in their order, every value a float64
  (``taut`` is 1.0 or 0.0). CSV: a header row, then ``%.10g`` numbers. Parquet
  (pyarrow, the ``sweep`` extra): one float64 column each, its field metadata holding
  ``unit`` and ``description``, byte-stream-split and zstd-compressed. NPZ (numpy): one
  array per column, named as the column, ``np.savez_compressed``;
- ``columns.json``: ``[{"name", "unit", "description"}, ...]`` for every column in order;
- ``metrics.json``: the run's metrics (computed from the full-rate flight).

:func:`write_run` writes them all or none (:func:`slungload.results.write_files`), and
only then removes a trajectory file of another format left from an earlier run, so that
the folder never keeps two. :func:`read_run` reads any of the three formats back.
"""

from __future__ import annotations

import json
import os
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from slungload import validation as check
from slungload.results import (
    SimResult,
    replace_atomically,
    sample_rows,
    trajectory_columns,
    write_atomic,
    write_files,
)

__all__ = ["FORMATS", "TRAJECTORY_FILES", "COLUMNS_FILE", "METRICS_FILE", "RUN_FILES",
           "BYTES_PER_VALUE", "RunFiles", "trajectory_file", "require_format",
           "columns_json", "write_trajectory", "write_run", "held_run_files", "read_run"]

#: The trajectory file's formats, in the order ``--format`` lists them.
FORMATS = ("csv", "parquet", "npz")
#: The trajectory file of each format.
TRAJECTORY_FILES = {fmt: f"trajectory.{fmt}" for fmt in FORMATS}
#: The sidecar naming each column's unit, and the metrics.
COLUMNS_FILE = "columns.json"
METRICS_FILE = "metrics.json"
#: Every file a run's folder may hold; a folder holding one of them holds a run.
RUN_FILES = (*TRAJECTORY_FILES.values(), COLUMNS_FILE, METRICS_FILE)
#: Largest bytes per value of each format, for an estimate of a file's size: ``%.10g``
#: with a sign, an exponent and a separator; a float64 before compression.
BYTES_PER_VALUE = {"csv": 18, "parquet": 8, "npz": 8}
_EXTRA = "sweep"  # the extra that brings pyarrow


@dataclass(frozen=True)
class RunFiles:
    """What a run's folder holds, read back.

    Parameters
    ----------
    columns : dict of str to ndarray
        Each column of the trajectory file by name, in the file's order; each a float64
        array of shape (N,), N >= 2, in the column's unit.
    metrics : dict
        metrics.json's content; ``{}`` if the folder has none.
    folder : Path
        The folder.
    fmt : str
        The trajectory file's format: ``"csv"``, ``"parquet"`` or ``"npz"``.
    units : dict of str to str
        Each column's unit, from columns.json (or, for Parquet, the file's own field
        metadata); ``{}`` if neither says.
    """

    columns: dict[str, np.ndarray]
    metrics: dict
    folder: Path
    fmt: str
    units: dict[str, str] = field(default_factory=dict)


def trajectory_file(fmt: str) -> str:
    """The trajectory file's name for a format.

    Parameters
    ----------
    fmt : str
        ``"csv"``, ``"parquet"`` or ``"npz"`` (case, spaces and hyphens aside).

    Returns
    -------
    str
        ``trajectory.csv``, ``trajectory.parquet`` or ``trajectory.npz``.

    Raises
    ------
    ValueError
        If ``fmt`` is none of them.
    """
    return TRAJECTORY_FILES[check.lookup("format", fmt, FORMATS)]


def require_format(fmt: str) -> str:
    """Check that a format can be written here (Parquet needs pyarrow), before any work.

    Parameters
    ----------
    fmt : str
        The format.

    Returns
    -------
    str
        Its canonical name.

    Raises
    ------
    ValueError
        If ``fmt`` is no format.
    slungload.validation.MissingExtra
        For ``"parquet"`` without pyarrow; the message says ``pip install
        "slungload[sweep]"``.
    """
    fmt = check.lookup("format", fmt, FORMATS)
    if fmt == "parquet":
        check.require("pyarrow.parquet", _EXTRA, "--format parquet")
    return fmt


def columns_json(res: SimResult) -> str:
    """The text of columns.json for a flight: every column of its trajectory file, in order.

    Parameters
    ----------
    res : SimResult
        The flight (its state layout names the state's columns).

    Returns
    -------
    str
        A JSON list of ``{"name", "unit", "description"}``, indented, ending in a newline.
    """
    cols = [{"name": n, "unit": u, "description": d} for n, u, d in
            trajectory_columns(res.layout)]
    return json.dumps(cols, indent=2) + "\n"


def write_trajectory(res: SimResult, path: str | os.PathLike, fmt: str = "csv",
                     every: int = 1) -> None:
    """Write a flight's trajectory file in a format, atomically.

    Parameters
    ----------
    res : SimResult
        The flight.
    path : str or os.PathLike
        The file; its folder must exist. Replaced if it exists.
    fmt : str
        ``"csv"`` (:meth:`SimResult.to_csv`), ``"parquet"`` or ``"npz"``.
    every : int
        Keep every ``every``-th sample, and always the last one
        (:func:`slungload.results.sample_rows`); 10 keeps 100 Hz of a 1 kHz flight.

    Raises
    ------
    ValueError
        An unknown format, ``every`` not an integer >= 1, or a missing folder.
    slungload.validation.MissingExtra
        For Parquet without pyarrow.
    """
    fmt = require_format(fmt)
    every = check.integer("every", every, 1)
    path = Path(path)
    if fmt == "csv":
        res.to_csv(path, every=every)
        return
    if not path.parent.is_dir():
        raise ValueError(f"path {check.show(str(path), 240)}: its folder does not exist")
    cols = trajectory_columns(res.layout)
    data = res.table(sample_rows(res.t.size, every))
    replace_atomically(path, lambda tmp: _WRITERS[fmt](tmp, cols, data))


def _write_npz(tmp: Path, cols: tuple, data: np.ndarray) -> None:
    with open(tmp, "wb") as fh:  # a file object: numpy adds no ".npz" to the name
        np.savez_compressed(fh, **{name: np.ascontiguousarray(data[:, i], dtype=np.float64)
                                   for i, (name, _, _) in enumerate(cols)})


def _write_parquet(tmp: Path, cols: tuple, data: np.ndarray) -> None:
    pa = check.require("pyarrow", _EXTRA, "--format parquet")
    pq = check.require("pyarrow.parquet", _EXTRA, "--format parquet")
    schema = pa.schema([pa.field(name, pa.float64(), nullable=False,
                                 metadata={"unit": unit, "description": what})
                        for name, unit, what in cols])
    table = pa.Table.from_arrays([pa.array(data[:, i], type=pa.float64())
                                  for i in range(len(cols))], schema=schema)
    # floats split by byte before zstd: a third smaller than a dictionary of them
    pq.write_table(table, tmp, compression="zstd", use_dictionary=False,
                   use_byte_stream_split=True)


_WRITERS: dict[str, Callable[[Path, tuple, np.ndarray], None]] = {
    "npz": _write_npz, "parquet": _write_parquet}


def write_run(res: SimResult, out_dir: str | os.PathLike, metrics_text: str,
              fmt: str = "csv", every: int = 1) -> list[Path]:
    """Write a run's folder: its trajectory file, columns.json and metrics.json.

    All three or none (:func:`slungload.results.write_files`: temporary files first, then
    renamed); then a trajectory file of another format that an earlier run left there is
    removed, so that the folder holds one trajectory. Whether an earlier run may be
    replaced at all is the caller's decision (``slungload run --force``).

    Parameters
    ----------
    res : SimResult
        The flight.
    out_dir : str or os.PathLike
        The folder; created with its parents if missing.
    metrics_text : str
        metrics.json's text.
    fmt : str
        The trajectory file's format (:data:`FORMATS`).
    every : int
        Keep every ``every``-th sample and the last (:func:`write_trajectory`).

    Returns
    -------
    list of Path
        The files written: the trajectory file, columns.json, metrics.json.
    """
    fmt = require_format(fmt)
    name = TRAJECTORY_FILES[fmt]
    cols = columns_json(res)
    written = write_files(out_dir, {
        name: lambda path: write_trajectory(res, path, fmt, every),
        COLUMNS_FILE: lambda path: write_atomic(path, cols),
        METRICS_FILE: lambda path: write_atomic(path, metrics_text),
    })
    for other in TRAJECTORY_FILES.values():
        stale = Path(out_dir) / other
        if other != name and stale.is_file():
            stale.unlink()
    return written


def held_run_files(folder: str | os.PathLike) -> list[str]:
    """The run files (:data:`RUN_FILES`) a folder already holds.

    Parameters
    ----------
    folder : str or os.PathLike
        The folder (it need not exist).

    Returns
    -------
    list of str
        Their names, in the order of :data:`RUN_FILES`; empty if none (or no folder).
    """
    folder = Path(folder)
    if not folder.is_dir():
        return []
    return [name for name in RUN_FILES if os.path.lexists(folder / name)]


def read_run(folder: str | os.PathLike) -> RunFiles:
    """Read a run's folder back, whatever the trajectory file's format.

    Parameters
    ----------
    folder : str or os.PathLike
        A folder that ``slungload run`` wrote: one of ``trajectory.csv``,
        ``trajectory.parquet``, ``trajectory.npz``, and optionally metrics.json and
        columns.json.

    Returns
    -------
    RunFiles
        The columns by name (float64 arrays), the metrics (``{}`` without metrics.json),
        the folder, the format and the units.

    Raises
    ------
    ValueError
        In one line naming the folder or the file: the folder is missing or is a file;
        it holds no trajectory file, or two of different formats; a file cannot be read
        (not the format its name says, columns of different lengths, not numbers, a
        metrics.json or columns.json that is not the JSON it should be); fewer than two
        samples.
    slungload.validation.MissingExtra
        For a Parquet file without pyarrow.
    """
    folder = Path(folder)
    where = f"run folder {check.show(str(folder), 200)}"
    if folder.is_file():
        raise ValueError(f"{where}: is a file; give the folder that holds it")
    if not folder.is_dir():
        raise ValueError(f"{where}: no such folder")
    found = [fmt for fmt, name in TRAJECTORY_FILES.items() if (folder / name).exists()]
    if not found:
        raise ValueError(f"{where}: holds no trajectory file ("
                         + ", ".join(TRAJECTORY_FILES.values())
                         + "; a folder that slungload run wrote)")
    if len(found) > 1:
        raise ValueError(f"{where}: holds two trajectories, "
                         + " and ".join(TRAJECTORY_FILES[f] for f in found)
                         + "; remove the one that is stale")
    fmt = found[0]
    path = folder / TRAJECTORY_FILES[fmt]
    what = check.show(str(path), 200)
    units: dict[str, str] = {}
    try:
        columns = _READERS[fmt](path, units)
    except check.MissingExtra:
        raise
    except Exception as exc:  # whatever a damaged file makes the format's reader raise
        raise ValueError(f"{what}: cannot be read as {fmt.upper()} ("
                         f"{_reason(exc)})") from None
    if not columns:
        raise ValueError(f"{what}: holds no columns")
    sizes = {c.shape for c in columns.values()}
    if len(sizes) != 1 or len(next(iter(sizes))) != 1:
        raise ValueError(f"{what}: cannot be read as {fmt.upper()} (columns of different "
                         "lengths or not one-dimensional)")
    if next(iter(columns.values())).size < 2:
        raise ValueError(f"{what}: fewer than two samples")
    metrics = _read_json(folder / METRICS_FILE, dict) or {}
    listed = _read_json(folder / COLUMNS_FILE, list)
    if listed is not None:
        try:
            units = {str(c["name"]): str(c["unit"]) for c in listed}
        except (TypeError, KeyError):
            raise ValueError(f"{check.show(str(folder / COLUMNS_FILE), 200)}: not a list of "
                             "{name, unit, description}") from None
    return RunFiles(columns, metrics, folder, fmt, units)


def _reason(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text if len(text) <= 120 else text[:117] + "..."


def _read_json(path: Path, kind: type) -> Any:
    """A JSON file's content of the given kind; None if there is no such file."""
    if not path.exists():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ValueError(f"{check.show(str(path), 200)}: cannot be read as JSON "
                         f"({_reason(exc)})") from None
    if not isinstance(data, kind):
        raise ValueError(f"{check.show(str(path), 200)}: holds {type(data).__name__}, "
                         f"not a JSON {'object' if kind is dict else 'list'}")
    return data


def _read_csv(path: Path, units: dict[str, str]) -> dict[str, np.ndarray]:
    with open(path, encoding="utf-8") as fh:
        header = fh.readline().strip().split(",")
    if header == [""]:
        raise ValueError("no header row")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # "input contained no data"
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2, dtype=np.float64)
    if data.size and data.shape[1] != len(header):
        raise ValueError(f"{data.shape[1]} values a row, {len(header)} names in the header")
    data = data.reshape(-1, len(header))
    return {name: data[:, i].copy() for i, name in enumerate(header)}


def _read_npz(path: Path, units: dict[str, str]) -> dict[str, np.ndarray]:
    z = np.load(path, allow_pickle=False)
    if not isinstance(z, np.lib.npyio.NpzFile):
        raise ValueError("a single array, not an archive of named columns")
    with z:
        return {name: np.asarray(z[name], dtype=np.float64) for name in z.files}


def _read_parquet(path: Path, units: dict[str, str]) -> dict[str, np.ndarray]:
    pq = check.require("pyarrow.parquet", _EXTRA, "reading trajectory.parquet")
    table = pq.read_table(path)
    for f in table.schema:
        meta = f.metadata or {}
        if b"unit" in meta:
            units[f.name] = meta[b"unit"].decode("utf-8", "replace")
    return {name: np.asarray(table.column(name).to_numpy(), dtype=np.float64)
            for name in table.column_names}


_READERS: dict[str, Callable[[Path, dict], dict[str, np.ndarray]]] = {
    "csv": _read_csv, "npz": _read_npz, "parquet": _read_parquet}
