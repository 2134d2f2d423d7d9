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
the folder never keeps two. A long run's folder is written while it is flown, window
after window, in flat memory (:class:`RunWriter`, :class:`TrajectoryStream`: the same
files, the same rows, whatever the windows). :func:`read_run` reads any of the three
formats back.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import warnings
import zipfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from slungload import validation as check
from slungload.models.state import StateLayout
from slungload.results import (
    TABLE_CHUNK,
    SimResult,
    check_folder,
    csv_header,
    default_every,
    make_folder,
    remove_made_folders,
    replace_atomically,
    trajectory_columns,
    write_csv_rows,
    write_files,
)

__all__ = ["FORMATS", "TRAJECTORY_FILES", "COLUMNS_FILE", "METRICS_FILE", "RUN_FILES",
           "BYTES_PER_VALUE", "RunFiles", "trajectory_file", "require_format",
           "columns_json", "write_trajectory", "write_run", "held_run_files", "read_run",
           "TrajectoryStream", "RunWriter", "ROW_GROUP", "INFO_KEYS", "run_metrics",
           "save_run"]

#: What a run's metrics.json holds beside the metrics, from its
#: :attr:`~slungload.SimResult.info` (a scenario's run has them all): the scenario, the
#: shaper and its tuning, the gains, the plant's and the controller's parameters (all that
#: is needed to fly it again), the trajectory, the ``[environment]`` table and the
#: ``[[disturbance]]`` tables as the file gives them, and the winch's settings (None
#: without one).
INFO_KEYS = ("scenario", "shaper", "gains", "shaper_tuning", "identified_swing_mode",
             "params", "controller_params", "trajectory", "environment", "disturbance",
             "winch")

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
#: Rows of a Parquet row group, at most (a run of 81 s at 100 Hz is one group). Small, so
#: that a long run's groups stay flat in memory: ``run circle --duration 5000 --format
#: parquet`` peaked at 303 MB resident for 60 s and 318 MB for 5000 s (pyarrow's own
#: libraries take about 90 MB of it); with groups of 65,536 rows at 384 MB.
ROW_GROUP = 8_192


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


def columns_json(res: SimResult | StateLayout) -> str:
    """The text of columns.json for a flight: every column of its trajectory file, in order.

    Parameters
    ----------
    res : SimResult or StateLayout
        The flight, or its model's state layout (which names the state's columns).

    Returns
    -------
    str
        A JSON list of ``{"name", "unit", "description"}``, indented, ending in a newline.
    """
    layout = res if isinstance(res, StateLayout) else res.layout
    cols = [{"name": n, "unit": u, "description": d} for n, u, d in trajectory_columns(layout)]
    return json.dumps(cols, indent=2) + "\n"


class TrajectoryStream:
    """A trajectory file written piece after piece of a run, in any of the formats.

    The pieces are consecutive samples of one run (:meth:`slungload.sim.flight.Flight.
    windows`, or a whole run as one piece). Of them it keeps every ``every``-th sample of
    the run, counted from its first, and the run's last (:func:`slungload.results.
    sample_rows`, whatever the pieces): a piece's last sample is held back until the next
    piece shows it was not the run's last. Memory stays that of a piece: CSV rows are
    appended, Parquet rows go out in row groups of :data:`ROW_GROUP` rows, NPZ columns are
    appended to one temporary file each beside ``path`` and zipped (deflated, as
    ``numpy.savez_compressed`` does) by :meth:`close`.

    Parameters
    ----------
    path : str or os.PathLike
        The file, written in place (give a temporary path; :func:`write_trajectory` and
        :class:`RunWriter` do); its folder must exist.
    layout : StateLayout
        The model's state layout (the state's columns).
    fmt : str
        ``"csv"``, ``"parquet"`` or ``"npz"``.
    every : int
        Keep every ``every``-th sample (>= 1) and the last.

    Raises
    ------
    ValueError
        An unknown format or ``every`` not an integer >= 1.
    slungload.validation.MissingExtra
        For Parquet without pyarrow.
    """

    def __init__(self, path: str | os.PathLike, layout: StateLayout, fmt: str = "csv",
                 every: int = 1) -> None:
        self.fmt = require_format(fmt)
        self.every = check.integer("every", every, 1)
        self.path = Path(path)
        self.columns = trajectory_columns(layout)
        self.samples = 0  # of the run, seen so far
        self.rows = 0  # written
        self._held: np.ndarray | None = None
        self._buffer: list[np.ndarray] = []
        self._buffered = 0
        self._parts: list[Path] = []
        self._fh: Any = None
        if self.fmt == "csv":
            self._fh = open(self.path, "w", encoding="utf-8", newline="\n")  # noqa: SIM115
            self._fh.write(csv_header(layout))
        elif self.fmt == "parquet":
            pa = check.require("pyarrow", _EXTRA, "--format parquet")
            pq = check.require("pyarrow.parquet", _EXTRA, "--format parquet")
            self._schema = pa.schema([pa.field(name, pa.float64(), nullable=False,
                                               metadata={"unit": unit, "description": what})
                                      for name, unit, what in self.columns])
            # floats split by byte before zstd: a third smaller than a dictionary of them
            self._fh = pq.ParquetWriter(self.path, self._schema, compression="zstd",
                                        use_dictionary=False, use_byte_stream_split=True)
        else:
            for i in range(len(self.columns)):
                part = self.path.with_name(f"{self.path.name}.{i}.part")
                self._parts.append(part)
                part.write_bytes(b"")

    def add(self, piece: SimResult) -> None:
        """Append the samples of the next piece of the run that are kept.

        Parameters
        ----------
        piece : SimResult
            The samples that follow those already added.
        """
        m = piece.t.size
        if m == 0:
            return
        first = (-self.samples) % self.every  # the piece's first sample that is kept
        keep = np.arange(min(first, m), m, min(self.every, m), dtype=np.int64)
        self._held = None  # this piece shows that a held sample was not the run's last
        for start in range(0, keep.size, TABLE_CHUNK):  # the memory of a chunk of rows
            self._write(piece.table(keep[start:start + TABLE_CHUNK]))
        if not keep.size or keep[-1] != m - 1:
            self._held = piece.table(np.array([m - 1]))
        self.samples += m

    def close(self) -> None:
        """Write the run's last sample if it is held, and finish the file."""
        if self._held is not None:
            self._write(self._held)
            self._held = None
        if self.fmt == "parquet":
            self._flush()
        elif self.fmt == "npz":
            self._zip()
        if self._fh is not None:
            self._fh.close()
            self._fh = None

    def discard(self) -> None:
        """Stop, and remove what was written (the file and any temporary parts)."""
        if self._fh is not None:
            try:
                self._fh.close()
            finally:
                self._fh = None
        for f in (self.path, *self._parts):
            if f.exists():
                f.unlink()

    def _write(self, rows: np.ndarray) -> None:
        self.rows += rows.shape[0]
        if self.fmt == "csv":
            write_csv_rows(self._fh, rows)
        elif self.fmt == "parquet":
            self._buffer.append(rows)
            self._buffered += rows.shape[0]
            if self._buffered >= ROW_GROUP:
                data = np.concatenate(self._buffer)
                whole = data.shape[0] - data.shape[0] % ROW_GROUP
                for start in range(0, whole, ROW_GROUP):  # groups of ROW_GROUP rows
                    self._group(data[start:start + ROW_GROUP])
                self._buffer = [data[whole:].copy()]  # the rest waits for the next rows
                self._buffered = data.shape[0] - whole
        else:
            for i, part in enumerate(self._parts):
                with open(part, "ab") as fh:
                    fh.write(np.ascontiguousarray(rows[:, i], dtype="<f8").tobytes())

    def _flush(self) -> None:
        """The rows left in the buffer, as the last row group."""
        if self._buffered:
            self._group(np.concatenate(self._buffer))
        self._buffer, self._buffered = [], 0

    def _group(self, data: np.ndarray) -> None:
        """One Parquet row group of these rows."""
        pa = check.require("pyarrow", _EXTRA, "--format parquet")
        self._fh.write_table(pa.Table.from_arrays(
            [pa.array(data[:, i], type=pa.float64()) for i in range(len(self.columns))],
            schema=self._schema))

    def _zip(self) -> None:
        header = {"descr": np.lib.format.dtype_to_descr(np.dtype("<f8")),
                  "fortran_order": False, "shape": (self.rows,)}
        with zipfile.ZipFile(self.path, "w", compression=zipfile.ZIP_DEFLATED,
                             allowZip64=True) as zf:
            for (name, _, _), part in zip(self.columns, self._parts, strict=True):
                with zf.open(f"{name}.npy", "w", force_zip64=True) as out, \
                        open(part, "rb") as src:
                    np.lib.format.write_array_header_1_0(out, header)
                    shutil.copyfileobj(src, out, 1 << 20)
                part.unlink()
        self._parts = []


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
        ``"csv"``, ``"parquet"`` or ``"npz"`` (:class:`TrajectoryStream`, the flight as
        one piece).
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
    if not path.parent.is_dir():
        raise ValueError(f"path {check.show(str(path), 240)}: its folder does not exist")

    def write(tmp: Path) -> None:
        stream = TrajectoryStream(tmp, res.layout, fmt, every)
        try:
            stream.add(res)
            stream.close()
        except BaseException:
            stream.discard()
            raise

    replace_atomically(path, write)


class RunWriter:
    """A run's folder written while the run is flown, all its files or none.

    The trajectory is streamed (:class:`TrajectoryStream`) into a hidden temporary file in
    the folder; :meth:`finish` then puts it in place together with columns.json and
    metrics.json (:func:`slungload.results.write_files`) and removes a trajectory file of
    another format that an earlier run left there. Used as a context manager, anything
    that goes wrong before :meth:`finish` (an error, Ctrl-C) removes the temporary file,
    and the folder if it made it: the folder is never left half-written.

    Parameters
    ----------
    out_dir : str or os.PathLike
        The folder; created with its parents if missing.
    layout : StateLayout
        The model's state layout.
    fmt : str
        The trajectory file's format (:data:`FORMATS`).
    every : int
        Keep every ``every``-th sample and the last.

    Raises
    ------
    ValueError
        If the folder cannot hold the files, or cannot be created.
    slungload.validation.MissingExtra
        For Parquet without pyarrow.

    Examples
    --------
    >>> import tempfile, slungload as sl
    >>> spec = sl.flight_spec(controller="mba", duration=2.0)
    >>> with tempfile.TemporaryDirectory() as tmp, RunWriter(tmp, spec.model.layout,
    ...                                                      every=10) as w:
    ...     for piece in sl.windows(spec, 500):
    ...         w.add(piece)
    ...     names = [p.name for p in w.finish("{}\\n")]
    >>> names
    ['trajectory.csv', 'columns.json', 'metrics.json']
    """

    def __init__(self, out_dir: str | os.PathLike, layout: StateLayout, fmt: str = "csv",
                 every: int = 1) -> None:
        self.fmt = require_format(fmt)
        self.name = TRAJECTORY_FILES[self.fmt]
        self.out = check_folder(out_dir, RUN_FILES)
        self.layout = layout
        self._created = make_folder(self.out)
        self._stream: TrajectoryStream | None = None
        fd, tmp = tempfile.mkstemp(dir=self.out, prefix=".tmp-", suffix=f"-{self.name}")
        os.close(fd)
        self._tmp = Path(tmp)
        try:
            self._stream = TrajectoryStream(self._tmp, layout, self.fmt, every)
        except BaseException:
            self.abort()
            raise
        self._done = False

    def add(self, piece: SimResult) -> None:
        """Append the next piece of the run (:meth:`TrajectoryStream.add`).

        Parameters
        ----------
        piece : SimResult
            The samples that follow those already added.
        """
        self._stream.add(piece)

    def finish(self, metrics_text: str) -> list[Path]:
        """Put the files in place: the trajectory, columns.json and metrics.json.

        Parameters
        ----------
        metrics_text : str
            metrics.json's text.

        Returns
        -------
        list of Path
            The files written: the trajectory file, columns.json, metrics.json.
        """
        self._stream.close()
        cols = columns_json(self.layout)
        written = write_files(self.out, {  # each writer is given write_files' own temporary
            self.name: lambda path: os.replace(self._tmp, path),
            COLUMNS_FILE: lambda path: path.write_text(cols, encoding="utf-8", newline="\n"),
            METRICS_FILE: lambda path: path.write_text(metrics_text, encoding="utf-8",
                                                       newline="\n"),
        })
        self._done = True
        for other in TRAJECTORY_FILES.values():
            stale = self.out / other
            if other != self.name and stale.is_file():
                stale.unlink()
        return written

    def abort(self) -> None:
        """Remove what was written, and the folder (and parents) if this writer made it."""
        if self._stream is not None:
            self._stream.discard()
        if self._tmp.exists():
            self._tmp.unlink()
        remove_made_folders(self._created)

    def __enter__(self) -> RunWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        if not self._done:
            self.abort()


def run_metrics(metrics: dict, res: SimResult, fmt: str, every: int) -> dict:
    """metrics.json's content: the metrics, the run's info and its files.

    Parameters
    ----------
    metrics : dict
        The run's metrics (:meth:`SimResult.metrics`, or those gathered window by window).
    res : SimResult
        The run (or its last window): its ``info``, ``params``, ``winch`` and ``dt``.
    fmt : str
        The trajectory file's format.
    every : int
        One sample written in ``every`` control instants.

    Returns
    -------
    dict
        ``metrics``, then :data:`INFO_KEYS` (those ``info`` holds; ``params`` and
        ``winch`` from the run itself when ``info`` has none), then ``files``: the
        trajectory file, its format, its sample rate (Hz), ``every`` and columns.json.
    """
    out = dict(metrics)
    info = res.info
    for key in INFO_KEYS:
        if key in info:
            out[key] = info[key]
    out.setdefault("params", res.params.as_dict())
    out.setdefault("winch", res.winch)
    out["files"] = {"trajectory": trajectory_file(fmt), "format": fmt,
                    "sample_rate_Hz": float(f"{1.0 / res.dt / every:.12g}"),
                    "every": every, "columns": COLUMNS_FILE}
    return out


def save_run(res: SimResult, out_dir: str | os.PathLike, every: int | None = None,
             fmt: str = "csv") -> list[Path]:
    """Write a flight's run folder as ``slungload run`` writes it (:meth:`SimResult.save`).

    Parameters
    ----------
    res : SimResult
        The flight.
    out_dir : str or os.PathLike
        The folder; created with its parents if missing. The files a run there left are
        replaced (all or none).
    every : int, optional
        One sample written in ``every`` control instants, and the last; default the
        run's default sample rate (:func:`slungload.results.default_every`, 100 Hz).
    fmt : str
        The trajectory file's format (:data:`FORMATS`).

    Returns
    -------
    list of Path
        The files written: the trajectory file, columns.json, metrics.json.
    """
    fmt = require_format(fmt)
    every = default_every(res.dt) if every is None else every
    if not isinstance(every, int) or isinstance(every, bool) or every < 1:
        raise ValueError(f"every = {every!r}: must be an integer >= 1")
    text = json.dumps(run_metrics(res.metrics(), res, fmt, every), indent=2) + "\n"
    return write_run(res, out_dir, text, fmt, every)


def write_run(res: SimResult, out_dir: str | os.PathLike, metrics_text: str,
              fmt: str = "csv", every: int = 1) -> list[Path]:
    """Write a run's folder: its trajectory file, columns.json and metrics.json.

    All three or none (:class:`RunWriter`, the flight as one piece); then a trajectory
    file of another format that an earlier run left there is removed, so that the folder
    holds one trajectory. Whether an earlier run may be replaced at all is the caller's
    decision (``slungload run --force``).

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
    with RunWriter(out_dir, res.layout, fmt, every) as writer:
        writer.add(res)
        return writer.finish(metrics_text)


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
