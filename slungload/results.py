"""Simulation results: the arrays of a run, its metrics, and its files.

Every array is sampled at the control instants; units are SI and radians unless a name
says ``_deg``.
"""

from __future__ import annotations

import importlib
import json
import math
import os
import tempfile
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import numpy as np

from slungload import validation as check
from slungload.events import EVENT_NONE, Event, event_from_code
from slungload.frames import cable_direction_dot
from slungload.metrics import SETTLED_SWING_DEG, MetricsAccumulator
from slungload.models.state import (
    ALPHA,
    ALPHA_DOT,
    BETA,
    BETA_DOT,
    TAUT_CABLE,
    VX,
    VZ,
    StateLayout,
)
from slungload.params import Params
from slungload.rotors import rotor_speeds_of_rows
from slungload.trajectories.base import R_ACC, R_POS, R_VEL, R_YAW

__all__ = ["SimResult", "Event", "event_from_code", "write_atomic", "write_files", "check_folder",
           "make_folder", "remove_made_folders",
           "replace_atomically",
           "EVENT_NONE",
           "CSV_COLUMNS", "csv_columns", "trajectory_columns", "TRAJECTORY_TAIL",
           "WINCH_TAIL", "DEFAULT_SAMPLE_RATE", "default_every",
           "sample_rows", "slack_spans", "csv_header", "write_csv_rows", "CSV_NUMBER",
           "TABLE_CHUNK",
           "METRIC_KINDS", "SETTLED_SWING_DEG"]

#: How trajectory.csv prints a number.
CSV_NUMBER = "%.10g"
#: Rows of the trajectory's table made and written at a time (bounds the memory a long
#: run's file needs).
TABLE_CHUNK = 100_000

#: The columns of a run's trajectory file after the state's, in order, as
#: ``(name, unit, description)``: the one list of them (:func:`trajectory_columns`,
#: :func:`csv_columns` and :meth:`SimResult.table` follow it). The first fourteen are the
#: original columns, whose order outside checks read; later ones are only ever appended.
TRAJECTORY_TAIL: tuple[tuple[str, str, str], ...] = (
    ("x_ref", "m", "reference position, x"),
    ("y_ref", "m", "reference position, y"),
    ("z_ref", "m", "reference position, z"),
    ("yaw_ref", "rad", "reference yaw"),
    ("swing_deg", "deg", "swing: the cable's angle from the downward vertical, "
                         "arccos(cos alpha cos beta)"),
    ("tension_N", "N", "cable tension (0 while slack; with a winch, the winch's pull)"),
    ("U1_N", "N", "delivered thrust: the command after the rotor limits, held over the "
                  "control period"),
    ("U2_Nm", "N m", "delivered roll torque (after the rotor limits)"),
    ("U3_Nm", "N m", "delivered pitch torque (after the rotor limits)"),
    ("U4_Nm", "N m", "delivered yaw torque (after the rotor limits)"),
    ("xL", "m", "load position, x (as flown, taut or slack)"),
    ("yL", "m", "load position, y"),
    ("zL", "m", "load position, z"),
    ("taut", "1", "1 while the cable is taut, 0 while slack"),
    ("vx_ref", "m/s", "reference velocity, x"),
    ("vy_ref", "m/s", "reference velocity, y"),
    ("vz_ref", "m/s", "reference velocity, z"),
    ("ax_ref", "m/s^2", "reference acceleration, x"),
    ("ay_ref", "m/s^2", "reference acceleration, y"),
    ("az_ref", "m/s^2", "reference acceleration, z"),
    ("U1_cmd_N", "N", "the controller's thrust command, before the rotor limits"),
    ("U2_cmd_Nm", "N m", "the controller's roll torque command, before the rotor limits"),
    ("U3_cmd_Nm", "N m", "the controller's pitch torque command, before the rotor limits"),
    ("U4_cmd_Nm", "N m", "the controller's yaw torque command, before the rotor limits"),
    ("w1_rad_s", "rad/s", "speed of rotor 1 (+x arm) for the delivered command (inverse "
                          "mixer, eq. 7)"),
    ("w2_rad_s", "rad/s", "speed of rotor 2 (-y arm) for the delivered command"),
    ("w3_rad_s", "rad/s", "speed of rotor 3 (-x arm) for the delivered command"),
    ("w4_rad_s", "rad/s", "speed of rotor 4 (+y arm) for the delivered command"),
    ("vxL", "m/s", "load velocity, x (as flown, taut or slack)"),
    ("vyL", "m/s", "load velocity, y"),
    ("vzL", "m/s", "load velocity, z"),
)

#: The columns appended after :data:`TRAJECTORY_TAIL` for a winch's layout (one with a
#: cable length ``r`` in its state).
WINCH_TAIL: tuple[tuple[str, str, str], ...] = (
    ("r_ref", "m", "the winch's reference cable length (NaN for a force input, which has "
                   "none)"),
)

#: What each state entry is, for a column's description (a rate's is derived).
_STATE_DESCRIPTIONS = {
    "x": "quadrotor position, x (world frame, z up)",
    "y": "quadrotor position, y",
    "z": "quadrotor position, z",
    "phi": "roll (Z-Y-X Euler angles)",
    "theta": "pitch",
    "psi": "yaw",
    "alpha": "cable angle alpha (the load swings in the y-z plane)",
    "beta": "cable angle beta (the load swings in the x-z plane)",
    "r": "cable length (winch)",
}


def trajectory_columns(layout: StateLayout = TAUT_CABLE) -> tuple[tuple[str, str, str], ...]:
    """The columns of a run's trajectory file for a model's state layout, in order.

    Parameters
    ----------
    layout : StateLayout
        The model's state layout (its names and units).

    Returns
    -------
    tuple of (str, str, str)
        ``(name, unit, description)`` of each column: ``t`` (s), the state's entries
        (``layout.names``, units ``layout.state_units``), then :data:`TRAJECTORY_TAIL`,
        then, for a winch's layout (a state with ``r``), :data:`WINCH_TAIL`.
        Units are written as ``"s"``, ``"m"``, ``"rad"``, ``"m/s"``, ``"rad/s"``,
        ``"m/s^2"``, ``"deg"``, ``"N"``, ``"N m"``, ``"1"`` (no unit).
    """
    state = []
    for name, unit in zip(layout.names, layout.state_units, strict=True):
        base = name[:-4] if name.endswith("_dot") else name
        what = _STATE_DESCRIPTIONS.get(base, f"state entry {base}")
        state.append((name, unit, what if base == name else
                      f"time derivative of {base} ({what.split(' (')[0]})"))
    winch = WINCH_TAIL if "r" in layout.names else ()
    return (("t", "s", "time"), *state, *TRAJECTORY_TAIL, *winch)


def csv_columns(layout: StateLayout = TAUT_CABLE) -> tuple[str, ...]:
    """Column names of trajectory.csv for a model's state layout, in order.

    Parameters
    ----------
    layout : StateLayout
        The model's state layout.

    Returns
    -------
    tuple of str
        The names of :func:`trajectory_columns`: ``t``, the state's names, then the
        reference, swing, tension, delivered command, load and cable-mode columns, then
        (appended) the reference's velocity and acceleration, the controller's command,
        the rotor speeds and the load's velocity; for a winch's layout, ``r_ref`` last.
    """
    return tuple(name for name, _, _ in trajectory_columns(layout))


def csv_header(layout: StateLayout = TAUT_CABLE) -> str:
    """The header line of trajectory.csv: the column names, comma-separated.

    Parameters
    ----------
    layout : StateLayout
        The model's state layout.

    Returns
    -------
    str
        The line, ending in a newline.
    """
    return ",".join(csv_columns(layout)) + "\n"


def write_csv_rows(fh: IO[str], rows: np.ndarray) -> None:
    """Write rows of the trajectory's table to trajectory.csv, as ``%.10g`` numbers.

    Parameters
    ----------
    fh : text file
        The file, open for writing.
    rows : ndarray, shape (N, len(columns))
        Rows of :meth:`SimResult.table`, in its units.
    """
    np.savetxt(fh, rows, delimiter=",", fmt=CSV_NUMBER)


def sample_rows(n: int, every: int = 1) -> np.ndarray:
    """Which of ``n`` samples a file keeps: every ``every``-th from the first, and the last.

    Parameters
    ----------
    n : int
        Number of samples.
    every : int
        Keep one sample in ``every`` (1: all).

    Returns
    -------
    ndarray of int
        ``0, every, 2 every, ...`` and ``n - 1`` if that is not among them (none if
        ``n`` is 0).
    """
    every = min(check.integer("every", every, 1), max(int(n), 1))  # beyond n: first, last
    rows = np.arange(0, n, every)
    if n and rows[-1] != n - 1:
        rows = np.append(rows, n - 1)
    return rows


def slack_spans(t: np.ndarray, taut: np.ndarray) -> list[tuple[float, float]]:
    """The (start, end) times (s) of the slack phases seen on a run's samples.

    Parameters
    ----------
    t : ndarray, shape (N,)
        The samples' times (s).
    taut : ndarray, shape (N,)
        Whether the cable was taut at each (bool, or 1 and 0 as a file holds it).

    Returns
    -------
    list of (float, float)
        One span per phase: from its first slack sample to the next taut one (or the last
        sample, if it never went taut again).
    """
    slack = np.asarray(taut) == 0
    edges = np.flatnonzero(np.diff(np.concatenate([[0], slack.astype(int), [0]])))
    return [(float(t[a]), float(t[min(b, len(t) - 1)]))
            for a, b in zip(edges[::2], edges[1::2], strict=True)]


#: Column names of trajectory.csv for the taut-cable models.
CSV_COLUMNS = csv_columns(TAUT_CABLE)

#: The keys of :meth:`SimResult.metrics` and what each holds: ``"float"`` (None when it
#: does not apply), ``"int"``, ``"bool"``, ``"str"``, or ``"event"`` (a dict or None). A
#: table of many runs (:mod:`slungload.sweep`) takes its columns' types from here.
METRIC_KINDS = {
    "rms_position_error_m": "float", "max_position_error_m": "float",
    "final_position_error_m": "float", "max_swing_deg": "float",
    "residual_swing_deg": "float", "residual_swing_settled_deg": "float",
    "rms_swing_deg": "float", "reach_time_s": "float", "reach_tolerance_m": "float",
    "max_tilt_deg": "float", "min_tension_N": "float", "slack_time_s": "float",
    "slack_phases": "int", "cable": "str", "duration_s": "float", "rest_time_s": "float",
    "completed": "bool", "event": "event", "model": "str", "controller": "str",
    "rms_load_position_error_m": "float", "swing_settle_time_s": "float",
    "rms_thrust_change_N": "float", "rms_torque_Nm": "float",
}

#: The plotting function :meth:`SimResult.plot` calls: :func:`slungload.report.plots.plot`,
#: which puts itself here when its module is imported (this layer sits below the report
#: layer and does not import it; :meth:`SimResult.plot` loads it by name on first use).
PLOTTERS: list[Callable[..., Any]] = []
_PLOTS_MODULE = "slungload.report.plots"
#: The writer of a run's folder, :func:`slungload.run_files.save_run`, loaded by name on
#: first use by :meth:`SimResult.save` (it sits in the layer above this one).
_RUN_FILES_MODULE = "slungload.run_files"

#: Samples per second of a trajectory file by default (Hz): ``slungload run``'s and
#: :meth:`SimResult.to_csv`'s, :meth:`SimResult.save`'s.
DEFAULT_SAMPLE_RATE = 100.0


def default_every(dt: float) -> int:
    """Control periods per written sample at :data:`DEFAULT_SAMPLE_RATE`.

    Parameters
    ----------
    dt : float
        The control period (s).

    Returns
    -------
    int
        ``ceil(1 / (dt 100 Hz))`` (to 1e-9 relative), at least 1: 10 at 1 kHz; below
        100 Hz of control, every instant.
    """
    return max(1, math.ceil(1.0 / dt / DEFAULT_SAMPLE_RATE * (1.0 - 1e-9)))


def write_atomic(path: str | os.PathLike, text: str) -> None:
    """Write text to path through a temporary file, so a failure leaves nothing half-written.

    Parameters
    ----------
    path : str or os.PathLike
        File to write; its directory must exist. Replaced if it exists.
    text : str
        The contents, written as UTF-8 with ``\\n`` line endings.
    """
    replace_atomically(path, lambda tmp: tmp.write_text(text, encoding="utf-8", newline="\n"))


def replace_atomically(path: str | os.PathLike, write: Callable[[Path], object],
                       suffix: str = ".tmp") -> None:
    """Write a file of any kind so that a failure, or a kill, leaves nothing half-written.

    ``write`` writes a hidden temporary file in the same folder, which is then given the
    usual mode and renamed onto ``path`` (``os.replace``, atomic); if ``write`` raises, the
    temporary file is removed and ``path`` is untouched. A kill leaves at most the hidden
    ``.NAME.*.tmp`` file.

    Parameters
    ----------
    path : str or os.PathLike
        The file; its folder must exist. Replaced if it exists.
    write : callable
        Writes the contents at the temporary path it is given.
    suffix : str
        The temporary file's suffix (``".tmp.gif"`` for a writer that takes the format
        from the name).
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix)
    os.close(fd)
    try:
        write(Path(tmp))
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual mode
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def check_folder(out_dir: str | os.PathLike, names: Iterable[str] = ()) -> Path:
    """An output folder that files can be written into, checked before any work.

    Parameters
    ----------
    out_dir : str or os.PathLike
        The folder (it need not exist yet).
    names : iterable of str
        The files that will be written there.

    Returns
    -------
    Path
        ``Path(out_dir)``.

    Raises
    ------
    ValueError
        If ``out_dir`` is empty, exists and is not a folder, or one of ``names`` there is
        a folder.
    """
    if not str(out_dir):
        raise ValueError("output folder '': must name a folder")
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ValueError(f"output folder {check.show(str(out), 240)}: exists and is not a folder")
    for name in names:
        if (out / name).is_dir():
            raise ValueError(f"output folder {check.show(str(out), 240)}: {name} there is a folder")
    return out


def write_files(out_dir: str | os.PathLike,
                writers: dict[str, Callable[[Path], object]]) -> list[Path]:
    """Write a group of files into a folder: all of them, or none.

    Each writer writes its file at the temporary path it is given (same folder, same
    suffix, so that e.g. matplotlib picks the format from it). Only when every writer has
    succeeded are the files moved into place; if any fails, the temporary files are
    removed, and so is ``out_dir`` (and its parents) if this call created it.

    Parameters
    ----------
    out_dir : str or os.PathLike
        The folder; created with its parents if missing.
    writers : dict of str to callable
        File name -> function writing that file at a given path.

    Returns
    -------
    list of Path
        The files written, in the order of ``writers``.

    Raises
    ------
    ValueError
        If ``out_dir`` exists and is not a folder, cannot be created, or a target is a
        folder; the message names it. (A writer's own error propagates.)
    """
    out = check_folder(out_dir, writers)
    created = make_folder(out)
    temps: dict[str, Path] = {}
    try:
        for name, write in writers.items():
            fd, tmp = tempfile.mkstemp(dir=out, prefix=".tmp-", suffix=f"-{name}")
            os.close(fd)
            temps[name] = Path(tmp)
            write(Path(tmp))
            os.chmod(tmp, 0o666 & ~_umask())
        for name, tmp in temps.items():
            os.replace(tmp, out / name)
    except BaseException:
        for tmp in temps.values():
            if tmp.exists():
                tmp.unlink()
        remove_made_folders(created)
        raise
    return [out / name for name in writers]


def make_folder(out: Path) -> list[Path]:
    """Create a folder with its parents, saying which of them it made.

    Parameters
    ----------
    out : Path
        The folder.

    Returns
    -------
    list of Path
        The folders that did not exist and were made, innermost first (for
        :func:`remove_made_folders`).

    Raises
    ------
    ValueError
        If it cannot be created; the message names it.
    """
    created = [p for p in (out, *out.parents) if not p.exists()]
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ValueError(f"output folder {check.show(str(out), 240)}: cannot create it "
                         f"({exc.strerror})") from None
    return created


def remove_made_folders(created: list[Path]) -> None:
    """Remove the folders :func:`make_folder` made, innermost first, as far as they are
    empty.

    Parameters
    ----------
    created : list of Path
        What :func:`make_folder` returned.
    """
    for p in created:
        try:
            p.rmdir()
        except OSError:
            break


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@dataclass(frozen=True)
class SimResult:
    """One simulated flight.

    Parameters
    ----------
    t : ndarray, shape (N,)
        Control instants (s).
    state : ndarray, shape (N, n)
        ``[q, q_dot]`` at each instant, laid out as ``layout`` says.
    U_cmd : ndarray, shape (N, 4)
        Command from the controller (N, N m).
    U : ndarray, shape (N, 4)
        Command the rotors delivered after their limits (N, N m), held until the next
        instant.
    tension : ndarray, shape (N,)
        Cable tension (N).
    reference : ndarray, shape (N, 12)
        Packed reference: position (m), velocity (m/s), acceleration (m/s^2), yaw (rad),
        yaw rate (rad/s), yaw acceleration (rad/s^2).
    params : Params
        The plant's parameters.
    model, controller : str
        Names of the model and controller.
    dt : float
        Control period (s).
    rest_time : float
        Time (s) from which the reference is at rest (inf if never).
    event : Event or None
        Why the run stopped early, if it did.
    info : dict
        What produced the run (scenario, shaper, gains, ...), for files.
    layout : StateLayout
        Names and units of the state (the model's).
    load : ndarray, shape (N, 6), optional
        The load's position (m) and velocity (m/s), as flown (taut or slack); default:
        from the state, ``p - r n`` and ``v - r n_dot``.
    taut : ndarray of bool, shape (N,), optional
        Whether the cable was taut at each sample; default: always.
    cable : str
        The cable model, ``"hybrid"`` or ``"taut"`` (:func:`slungload.simulate`).
    switch_t : ndarray, shape (S,)
        Times (s) of the cable's mode switches (the first
        :data:`slungload.sim.hybrid.SWITCH_LOG` of them).
    switch_taut : ndarray of bool, shape (S,)
        The mode each switch entered: True taut, False slack.
    slack_time : float
        Total time the cable was slack (s), to the RK4 step.
    slack_phases : int
        Number of times the cable went slack.
    switches : int
        Number of mode switches (all of them, logged or not).
    disturbed_until : float
        Until when (s) a transient disturbance acted (a gust, a force, an impulse); 0 if
        none did (:attr:`slungload.environment.Disturbance.transient_until`).
    cable_reference : ndarray, shape (N,), optional
        A winch's reference cable length r_ref (m) at each sample (NaN for a force
        input); None without a winch.
    winch : dict, optional
        The winch's settings (:meth:`slungload.Winch.to_dict`); None without one.
    """

    t: np.ndarray
    state: np.ndarray
    U_cmd: np.ndarray
    U: np.ndarray
    tension: np.ndarray
    reference: np.ndarray
    params: Params
    model: str
    controller: str
    dt: float
    rest_time: float = math.inf
    event: Event | None = None
    info: dict = field(default_factory=dict)
    layout: StateLayout = TAUT_CABLE
    load: np.ndarray | None = None
    taut: np.ndarray | None = None
    cable: str = "hybrid"
    switch_t: np.ndarray = field(default_factory=lambda: np.empty(0))
    switch_taut: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=bool))
    slack_time: float = 0.0
    slack_phases: int = 0
    switches: int = 0
    disturbed_until: float = 0.0
    cable_reference: np.ndarray | None = None
    winch: dict | None = None

    # ------------------------------------------------------------------ views
    @property
    def q(self) -> np.ndarray:
        """Generalized coordinates (N, n_q): x, y, z (m), phi, theta, psi, alpha, beta (rad)."""
        return self.state[:, :self.layout.n_q]

    @property
    def qd(self) -> np.ndarray:
        """Generalized velocities (N, n_q) (m/s, rad/s)."""
        return self.state[:, self.layout.n_q:]

    @property
    def position(self) -> np.ndarray:
        """Quadrotor position (N, 3) (m)."""
        return self.state[:, :3]

    @property
    def ref_pos(self) -> np.ndarray:
        """Desired position (N, 3) (m)."""
        return self.reference[:, R_POS:R_POS + 3]

    @property
    def position_error(self) -> np.ndarray:
        """Position minus desired position (N, 3) (m)."""
        return self.position - self.ref_pos

    @property
    def swing(self) -> np.ndarray:
        """Cable angle from the downward vertical (N,) (rad)."""
        return _swing(self.state[:, ALPHA], self.state[:, BETA])

    @property
    def swing_period(self) -> float:
        """The pendulum's period 2 pi sqrt(r / g) (s): the window a residual swing needs."""
        return 2.0 * math.pi / self.params.pendulum_frequency

    @property
    def swing_deg(self) -> np.ndarray:
        """Cable angle from the downward vertical (N,) (deg)."""
        return np.degrees(self.swing)

    @property
    def load_position(self) -> np.ndarray:
        """Load position (N, 3) (m): as flown, ``p - r n`` while the cable is taut."""
        if self.load is not None:
            return self.load[:, :3]
        a, b = self.state[:, ALPHA], self.state[:, BETA]
        n = np.column_stack([np.cos(a) * np.sin(b), -np.sin(a), np.cos(a) * np.cos(b)])
        return self.position - self.params.cable_length * n

    @property
    def load_velocity(self) -> np.ndarray:
        """Load velocity (N, 3) (m/s): as flown, ``v - r n_dot`` while the cable is taut."""
        if self.load is not None:
            return self.load[:, 3:]
        nd = np.array([cable_direction_dot(a, b, ad, bd) for a, b, ad, bd in
                       self.state[:, [ALPHA, BETA, ALPHA_DOT, BETA_DOT]]]).reshape(-1, 3)
        return self.state[:, VX:VZ + 1] - self.params.cable_length * nd

    @property
    def completed(self) -> bool:
        """True when the run reached its duration with no event."""
        return self.event is None

    # ------------------------------------------------------------------ metrics
    def rms_error_over(self, t_from: float) -> float | None:
        """RMS position error (m) over the samples with ``t >= t_from`` (s).

        Parameters
        ----------
        t_from : float
            Start of the window (s).

        Returns
        -------
        float or None
            RMS of the position error norm (m); None if no sample is in the window or
            the value is not finite.
        """
        sel = self.t >= t_from - 1e-12
        if not sel.any():
            return None
        e = np.linalg.norm(self.position_error[sel], axis=1)
        return _f(np.sqrt(np.mean(e**2)))

    def metrics(self, reach_tolerance: float = 0.05, settle_time: float = 5.0) -> dict:
        """Summary numbers of the run (the keys of metrics.json).

        Parameters
        ----------
        reach_tolerance : float
            Position error (m) below which the quadrotor counts as on the path, for
            ``reach_time_s``.
        settle_time : float
            Time (s) allowed after the reference comes to rest for the vehicle to settle,
            for ``residual_swing_settled_deg``.

        Returns
        -------
        dict
            ``rms_position_error_m``, ``max_position_error_m``, ``final_position_error_m``,
            ``max_swing_deg``, ``residual_swing_deg`` (largest swing once the reference
            has come to rest; None unless the run goes on for at least one pendulum period
            2 pi sqrt(r / g) after that, so that the amplitude is seen),
            ``residual_swing_settled_deg`` (the same from ``settle_time`` later, once the
            vehicle itself has stopped: the swing left for good; None under the same
            rule), ``rms_swing_deg``,
            ``reach_time_s`` (from when the error stays below ``reach_tolerance``; None
            if it never does, or if the run stopped on an event: what came after is
            unknown), ``max_tilt_deg``, ``min_tension_N``, ``slack_time_s``
            (total time the cable was slack, s), ``slack_phases`` (how many times it went
            slack), ``cable`` (the cable model), ``duration_s``, ``completed`` and
            ``event``; ``rms_load_position_error_m`` (RMS distance of the load from the
            point one nominal cable length below the reference, where it hangs when the
            quadrotor hovers there; while the reference accelerates the load trails that
            point by design, and that counts too, m), ``swing_settle_time_s`` (from the later of
            the reference's rest and the end of the last transient disturbance, the time
            after which the swing stays below :data:`SETTLED_SWING_DEG`, s, seen on the
            recorded samples; 0 if it already is; None unless the run completed and
            stayed below for at least one pendulum period 2 pi sqrt(r / g) before its
            end, or if the reference never rests); the control effort:
            ``rms_thrust_change_N`` (RMS of the delivered thrust's departure from the
            plant's hover thrust ``(m + m_L) g``, N) and ``rms_torque_Nm`` (RMS of the
            delivered body torque's magnitude, N m).
        """
        return MetricsAccumulator(reach_tolerance, settle_time).add(self).result()

    # ------------------------------------------------------------------ files
    def table(self, rows: np.ndarray | slice | None = None) -> np.ndarray:
        """The rows of the trajectory file, shape (N, len(columns)).

        Parameters
        ----------
        rows : index array or slice, optional
            Which samples; default all.

        Returns
        -------
        ndarray, shape (N, len(csv_columns(layout)))
            One row per sample, in the order of :func:`trajectory_columns` (whose units
            it has).
        """
        k = slice(None) if rows is None else rows
        st = self.state[k]
        ref = self.reference[k]
        U = self.U[k]
        load = (self.load[k] if self.load is not None else
                np.column_stack([self.load_position, self.load_velocity])[k])
        taut = np.ones(st.shape[0]) if self.taut is None else self.taut[k]
        tail = {
            "x_ref": ref[:, R_POS], "y_ref": ref[:, R_POS + 1], "z_ref": ref[:, R_POS + 2],
            "yaw_ref": ref[:, R_YAW],
            "swing_deg": np.degrees(_swing(st[:, ALPHA], st[:, BETA])),
            "tension_N": self.tension[k],
            "U1_N": U[:, 0], "U2_Nm": U[:, 1], "U3_Nm": U[:, 2], "U4_Nm": U[:, 3],
            "xL": load[:, 0], "yL": load[:, 1], "zL": load[:, 2], "taut": taut,
            "vx_ref": ref[:, R_VEL], "vy_ref": ref[:, R_VEL + 1], "vz_ref": ref[:, R_VEL + 2],
            "ax_ref": ref[:, R_ACC], "ay_ref": ref[:, R_ACC + 1], "az_ref": ref[:, R_ACC + 2],
        }
        cmd = self.U_cmd[k]
        for i, name in enumerate(("U1_cmd_N", "U2_cmd_Nm", "U3_cmd_Nm", "U4_cmd_Nm")):
            tail[name] = cmd[:, i]
        w = rotor_speeds_of_rows(U, self.params)
        for i in range(4):
            tail[f"w{i + 1}_rad_s"] = w[:, i]
        tail.update(vxL=load[:, 3], vyL=load[:, 4], vzL=load[:, 5])
        cols = [self.t[k], st, *(tail[name] for name, _, _ in TRAJECTORY_TAIL)]
        if "r" in self.layout.names:
            cols.append(np.full(st.shape[0], np.nan) if self.cable_reference is None
                        else self.cable_reference[k])
        return np.column_stack(cols)

    def plot(self, kind: str = "path3d", path: str | os.PathLike | None = None,
             **options: Any) -> Any:
        """A view of this flight (:func:`slungload.report.plots.plot`), as a figure.

        Parameters
        ----------
        kind : str
            ``"path3d"``, ``"position"``, ``"error"``, ``"swing"``, ``"tension"`` or
            ``"commands"`` (:data:`slungload.report.plots.KINDS`).
        path : str or os.PathLike, optional
            Also save it there (atomically; the format follows the extension).
        **options
            The view's keyword arguments (``title``, ...).

        Returns
        -------
        matplotlib.figure.Figure
            Not held by pyplot; a notebook shows it.
        """
        if not PLOTTERS:
            importlib.import_module(_PLOTS_MODULE)  # it registers itself in PLOTTERS
        return PLOTTERS[-1](self, kind, path, **options)

    def to_csv(self, path: str | os.PathLike, every: int | None = None) -> None:
        """Write trajectory.csv: a header naming the columns, one row per sample kept.

        Columns (:func:`trajectory_columns` of the model's layout, which gives each one's
        unit and meaning): t (s); the state's entries in the layout's order (x, y, z in m;
        phi, theta, psi, alpha, beta in rad; a winch's r in m; then their rates, per s);
        x_ref, y_ref, z_ref (m); yaw_ref (rad); swing_deg; tension_N; U1_N, U2_Nm, U3_Nm,
        U4_Nm (the command the rotors delivered, after their limits); xL, yL, zL (the
        load's position, m); taut (1 taut, 0 slack); then, appended: vx_ref, vy_ref,
        vz_ref (m/s); ax_ref, ay_ref, az_ref (m/s^2); U1_cmd_N, U2_cmd_Nm, U3_cmd_Nm,
        U4_cmd_Nm (the controller's command, before the limits); w1_rad_s .. w4_rad_s
        (the rotor speeds of the delivered command); vxL, vyL, vzL (the load's velocity,
        m/s); for a winch's run, r_ref (m). Numbers are printed as ``%.10g``.

        Parameters
        ----------
        path : path
            File to write (atomically).
        every : int, optional
            Keep every ``every``-th sample (1: all, at the control rate), and always the
            last one (:func:`sample_rows`). Default :func:`default_every`: the rate
            ``slungload run`` writes, :data:`DEFAULT_SAMPLE_RATE` (100 Hz).
        """
        every = default_every(self.dt) if every is None else every
        if not isinstance(every, int) or isinstance(every, bool) or every < 1:
            raise ValueError(f"every = {every!r}: must be an integer >= 1")
        path = Path(path)
        if not path.parent.is_dir():
            raise ValueError(f"path {check.show(str(path), 240)}: its folder does not exist")
        def write(tmp: Path) -> None:
            with open(tmp, "w", encoding="utf-8", newline="\n") as fh:
                fh.write(csv_header(self.layout))
                rows = sample_rows(self.t.size, every)
                for start in range(0, rows.size, TABLE_CHUNK):  # memory stays flat
                    write_csv_rows(fh, self.table(rows[start:start + TABLE_CHUNK]))
        replace_atomically(path, write)

    def metrics_json(self, **kwargs: float) -> str:
        """metrics() as JSON text.

        Parameters
        ----------
        **kwargs
            Passed to :meth:`metrics` (``reach_tolerance`` in m, ``settle_time`` in s).

        Returns
        -------
        str
            Indented JSON, ending in a newline.
        """
        return json.dumps(self.metrics(**kwargs), indent=2) + "\n"

    def save(self, out_dir: str | os.PathLike, every: int | None = None,
             fmt: str = "csv") -> None:
        """Write the run's folder as ``slungload run`` writes it: the trajectory file,
        ``columns.json`` and ``metrics.json`` (:func:`slungload.run_files.save_run`, the
        one writer of a run's folder), so that ``slungload report`` and ``animate`` read
        it.

        Parameters
        ----------
        out_dir : str or os.PathLike
            Directory to write into; created with its parents if missing. A run there is
            replaced (all its files or none).
        every : int, optional
            One sample written in ``every`` control instants, and the last; default
            :func:`default_every` (100 Hz, as ``slungload run``).
        fmt : {"csv", "parquet", "npz"}
            The trajectory file's format.
        """
        importlib.import_module(_RUN_FILES_MODULE).save_run(self, out_dir, every, fmt)


def _swing(alpha: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """The cable's angle from the downward vertical (rad): arccos(cos alpha cos beta)."""
    return np.arccos(np.clip(np.cos(alpha) * np.cos(beta), -1.0, 1.0))


def _f(x: float) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None
