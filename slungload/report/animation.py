"""Animations of a flight: the quadrotor, its cable and load, swinging, as GIF or MP4.

:func:`animate` draws a run (a folder that ``slungload run`` wrote, or a
:class:`~slungload.SimResult`) with matplotlib's animation machinery: the quadrotor's
body as its four arms turned by its attitude, a disc at each rotor, the cable and the
load, the reference path dashed, and the last seconds of the quadrotor's and the load's
paths as trails. The camera follows the vehicle (the view is centred on it, a fixed
size), and the time is shown.

Defaults: 25 frames per second; played in real time, but never longer than
:data:`MAX_LENGTH` seconds of video (a longer flight is sped up to fit, and the speed-up
is shown). A GIF is written by Pillow (a matplotlib dependency); an MP4 by ffmpeg, which
the ``animate`` extra installs (``pip install "slungload[animate]"``, imageio-ffmpeg's
binary). The file is written to a temporary file beside it and renamed: nothing
half-written.
"""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.animation import FFMpegWriter, FuncAnimation, PillowWriter
from matplotlib.figure import Figure

from slungload import validation as check
from slungload.frames import rotation
from slungload.results import replace_atomically
from slungload.run_files import TRAJECTORY_FILES
from slungload.run_files import read_run as read_run_files

__all__ = ["Flight", "read_run", "flight_of", "animate", "frame_times", "inside_view",
           "FORMATS", "FPS",
           "MAX_LENGTH", "MAX_FPS", "MAX_FRAMES", "TRAIL"]

#: Default frames per second.
FPS = 25.0
#: Longest video by default (s); a longer flight is sped up to fit.
MAX_LENGTH = 20.0
#: Length of the trails (s of flight).
TRAIL = 3.0
#: The formats by file extension.
FORMATS = (".gif", ".mp4")
#: Most frames per second, and most frames, an animation may have.
MAX_FPS = 120.0
MAX_FRAMES = 20_000
_ARM_COLOR, _LOAD_COLOR, _CABLE_COLOR = "0.15", "tab:red", "0.35"


@dataclass(frozen=True)
class Flight:
    """What an animation draws, sampled in time.

    Parameters
    ----------
    t : ndarray, shape (N,)
        Times (s), increasing.
    position : ndarray, shape (N, 3)
        The quadrotor's position (m).
    attitude : ndarray, shape (N, 3)
        Roll, pitch and yaw (rad).
    load : ndarray, shape (N, 3)
        The load's position (m).
    reference : ndarray, shape (N, 3)
        The reference position (m).
    arm_length : float
        The quadrotor's arm (m), for its drawing.
    name : str
        What to call it in the title.
    """

    t: np.ndarray
    position: np.ndarray
    attitude: np.ndarray
    load: np.ndarray
    reference: np.ndarray
    arm_length: float
    name: str


def flight_of(res: Any, name: str | None = None) -> Flight:
    """The :class:`Flight` of a result.

    Parameters
    ----------
    res : SimResult
        A flight.
    name : str, optional
        Its name in the title (default its controller's).

    Returns
    -------
    Flight
    """
    q = res.q
    return Flight(np.asarray(res.t, dtype=float), np.asarray(res.position, dtype=float),
                  np.asarray(q[:, 3:6], dtype=float), np.asarray(res.load_position, dtype=float),
                  np.asarray(res.ref_pos, dtype=float), float(res.params.arm_length),
                  name or str(res.controller))


def read_run(folder: str | os.PathLike) -> Flight:
    """The :class:`Flight` a run's folder holds (its trajectory file and ``metrics.json``).

    The trajectory file may be any of ``trajectory.csv``, ``trajectory.parquet`` or
    ``trajectory.npz`` (:func:`slungload.run_files.read_run` reads it).

    Parameters
    ----------
    folder : str or os.PathLike
        A folder ``slungload run`` wrote.

    Returns
    -------
    Flight

    Raises
    ------
    ValueError
        If the folder or its trajectory file is missing, the file cannot be read, or it
        lacks a column the animation needs (the message names it).
    """
    run = read_run_files(folder)
    need = ("t", "x", "y", "z", "phi", "theta", "psi", "xL", "yL", "zL", "x_ref", "y_ref",
            "z_ref")
    missing = [c for c in need if c not in run.columns]
    if missing:
        path = run.folder / TRAJECTORY_FILES[run.fmt]
        raise ValueError(f"{check.show(str(path), 200)}: no column {missing[0]!r}; it needs "
                         + ", ".join(need))

    def cols(*names: str) -> np.ndarray:
        return np.column_stack([run.columns[n] for n in names])

    arm, name = 0.232, run.folder.name
    m = run.metrics
    try:
        arm = float((m.get("params") or {}).get("arm_length", arm))
        name = f"{m.get('scenario') or run.folder.name} / {m.get('controller', '')}".strip()
    except (ValueError, TypeError, AttributeError):
        pass  # the drawing's arm and the title only; the flight is the trajectory file's
    return Flight(run.columns["t"], cols("x", "y", "z"), cols("phi", "theta", "psi"),
                  cols("xL", "yL", "zL"), cols("x_ref", "y_ref", "z_ref"), arm, name)


def frame_times(t0: float, t1: float, fps: float = FPS, speed: float | None = None,
                max_length: float = MAX_LENGTH) -> tuple[np.ndarray, float]:
    """The flight times the frames show, and the speed-up.

    Parameters
    ----------
    t0, t1 : float
        The flight's first and last time (s).
    fps : float
        Frames per second of video, in (0, :data:`MAX_FPS`].
    speed : float, optional
        Seconds of flight per second of video (> 0); default real time (1), or what
        keeps the video within ``max_length``.
    max_length : float
        Longest video (s) when ``speed`` is not given.

    Returns
    -------
    times : ndarray
        One flight time (s) per frame, from t0, ``speed / fps`` apart, the last at most t1.
    speed : float
        The speed-up used.
    """
    fps = check.in_range("fps", fps, 0.0, MAX_FPS, "1/s", low_open=True)
    span = max(t1 - t0, 0.0)
    if speed is None:
        speed = max(1.0, span / check.positive("max_length", max_length, "s"))
    speed = check.positive("speed", speed)
    n = int(math.floor(span * fps / speed + 1e-9)) + 1
    if n > MAX_FRAMES:
        raise ValueError(f"{n} frames ({span:g} s of flight at {fps:g} frames per second, "
                         f"speed {speed:g}): at most {MAX_FRAMES}; raise --speed or lower "
                         "--fps")
    return t0 + np.arange(n) * (speed / fps), speed


def _sample(fl: Flight, times: np.ndarray) -> dict[str, np.ndarray]:
    """The flight interpolated (linearly) at the frame times."""
    def at(v: np.ndarray) -> np.ndarray:
        return np.column_stack([np.interp(times, fl.t, v[:, i]) for i in range(v.shape[1])])

    return {"pos": at(fl.position), "att": at(fl.attitude), "load": at(fl.load)}


#: The rotors' places in the body frame, per unit of arm: front, left, back, right.
_TIPS = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


def inside_view(points: np.ndarray, centre: np.ndarray, half: float) -> np.ndarray:
    """Points of a path within the view's cube, the others NaN (the line breaks there).

    Parameters
    ----------
    points : ndarray, shape (N, 3)
        The path (m).
    centre : ndarray, shape (3,)
        The view's centre (m).
    half : float
        Half its side (m).

    Returns
    -------
    ndarray, shape (N, 3)
        A copy, NaN where a point lies outside the cube.
    """
    out = np.array(points, dtype=float)
    out[~(np.abs(out - centre) <= half).all(axis=1)] = np.nan
    return out


def _rotor_centres(pos: np.ndarray, att: np.ndarray, arm: float) -> np.ndarray:
    """The four rotor centres (world frame, m): the arms' tips turned by the attitude."""
    R = rotation(float(att[0]), float(att[1]), float(att[2]))
    return pos + arm * (_TIPS @ R.T)


def animate(run: Any, out: str | os.PathLike, *, fps: float = FPS, speed: float | None = None,
            max_length: float = MAX_LENGTH, view: float | None = None, dpi: int = 80,
            progress: bool = True, stream: Any = None) -> Path:
    """Write an animation of a flight.

    Parameters
    ----------
    run : str, os.PathLike, SimResult or Flight
        A run's folder (:func:`read_run`), a result or a :class:`Flight`.
    out : str or os.PathLike
        The file: ``.gif`` or ``.mp4`` (:data:`FORMATS`); its folder must exist.
        Replaced atomically if it exists.
    fps : float
        Frames per second (> 0).
    speed : float, optional
        Seconds of flight per second of video; default real time, sped up so that the
        video lasts at most ``max_length``.
    max_length : float
        Longest video (s) when ``speed`` is not given.
    view : float, optional
        Side of the view that follows the vehicle (m); default three cable lengths (at
        least 2 m).
    dpi : int
        Resolution (the figure is 8 x 6 inches).
    progress : bool
        Show progress (one line per tenth of the frames, or a tqdm bar on a terminal).
    stream : text stream, optional
        Where progress goes (default ``sys.stderr``).

    Returns
    -------
    Path
        ``out``.

    Raises
    ------
    ValueError
        For a bad format, option or run (one line naming it).
    slungload.validation.MissingExtra
        For an MP4 without ffmpeg (the ``animate`` extra).
    """
    out = Path(out)
    ext = out.suffix.lower()
    if ext not in FORMATS:
        raise ValueError(f"--out {check.show(str(out), 200)}: the format follows the "
                         f"extension, one of {', '.join(FORMATS)}")
    if not out.parent.is_dir():
        raise ValueError(f"--out {check.show(str(out), 200)}: its folder does not exist")
    dpi = check.integer("dpi", dpi, 10)
    if isinstance(run, Flight):
        fl = run
    elif isinstance(run, str | os.PathLike):
        fl = read_run(run)
    else:
        fl = flight_of(run)
    times, speed = frame_times(float(fl.t[0]), float(fl.t[-1]), fps, speed, max_length)
    cable = float(np.median(np.linalg.norm(fl.load - fl.position, axis=1)))
    side = check.positive("view", view, "m") if view is not None else max(2.0, 3.0 * cable)
    writer_factory = _writer(ext, fps)
    s = _sample(fl, times)

    fig = Figure(figsize=(8.0, 6.0), dpi=dpi)
    ax = fig.add_subplot(projection="3d")
    (ref_line,) = ax.plot(fl.reference[:, 0], fl.reference[:, 1], fl.reference[:, 2], "--",
                          color="k", linewidth=1.0, label="reference")
    (arm1,) = ax.plot([], [], [], color=_ARM_COLOR, linewidth=2.5)
    (arm2,) = ax.plot([], [], [], color=_ARM_COLOR, linewidth=2.5)
    (rotors,) = ax.plot([], [], [], "o", color="tab:blue", markersize=6, label="rotors")
    (cable_line,) = ax.plot([], [], [], color=_CABLE_COLOR, linewidth=1.2, label="cable")
    (load,) = ax.plot([], [], [], "o", color=_LOAD_COLOR, markersize=8, label="load")
    (trail_q,) = ax.plot([], [], [], color="tab:blue", linewidth=1.0, alpha=0.7,
                         label="quadrotor's path")
    (trail_l,) = ax.plot([], [], [], color=_LOAD_COLOR, linewidth=1.0, alpha=0.7,
                         label="load's path")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend(loc="upper left", fontsize="small")
    label = fig.suptitle("")
    arm = fl.arm_length

    def draw(k: int) -> tuple:
        p, a, ld = s["pos"][k], s["att"][k], s["load"][k]
        tips = _rotor_centres(p, a, arm)
        arm1.set_data_3d(tips[[0, 2], 0], tips[[0, 2], 1], tips[[0, 2], 2])
        arm2.set_data_3d(tips[[1, 3], 0], tips[[1, 3], 1], tips[[1, 3], 2])
        rotors.set_data_3d(tips[:, 0], tips[:, 1], tips[:, 2])
        cable_line.set_data_3d([p[0], ld[0]], [p[1], ld[1]], [p[2], ld[2]])
        load.set_data_3d([ld[0]], [ld[1]], [ld[2]])
        tk = times[k]
        sel = (fl.t >= tk - TRAIL) & (fl.t <= tk)
        trail_q.set_data_3d(fl.position[sel, 0], fl.position[sel, 1], fl.position[sel, 2])
        trail_l.set_data_3d(fl.load[sel, 0], fl.load[sel, 1], fl.load[sel, 2])
        c = 0.5 * (p + ld)  # the camera follows the vehicle and its load
        h = side / 2
        ax.set_xlim(c[0] - h, c[0] + h)
        ax.set_ylim(c[1] - h, c[1] + h)
        ax.set_zlim(c[2] - h, c[2] + h)
        ref = inside_view(fl.reference, c, h)  # matplotlib's 3D axes do not clip lines
        ref_line.set_data_3d(ref[:, 0], ref[:, 1], ref[:, 2])
        label.set_text(f"{fl.name}   t = {tk:6.2f} s" + (f"   (x{speed:.3g})" if speed != 1.0
                                                         else ""))
        return arm1, arm2, rotors, cable_line, load, trail_q, trail_l, ref_line, label

    anim = FuncAnimation(fig, draw, frames=len(times), blit=False)
    report = _progress(len(times), progress, stream)

    def write(tmp: Path) -> None:
        anim.save(str(tmp), writer=writer_factory(), dpi=dpi, progress_callback=report)

    replace_atomically(out, write, suffix=f".tmp{ext}")  # the writers read the format
    report(len(times), len(times), end=True)
    return out


def _writer(ext: str, fps: float) -> Callable[[], Any]:
    if ext == ".gif":
        return lambda: PillowWriter(fps=fps)
    ffmpeg = check.require("imageio_ffmpeg", "animate", "an MP4 animation")
    exe = ffmpeg.get_ffmpeg_exe()

    class _Writer(FFMpegWriter):  # matplotlib's, pointed at imageio-ffmpeg's binary
        @classmethod
        def bin_path(cls) -> str:
            return exe

    return lambda: _Writer(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])


def _progress(total: int, enabled: bool, stream: Any) -> Callable[..., None]:
    """A progress callback ``(i, n)``: a tqdm bar on a terminal, else a line per tenth."""
    out = sys.stderr if stream is None else stream
    if not enabled:
        return lambda i, n, end=False: None
    bar: Any = None
    if getattr(out, "isatty", lambda: False)():
        try:
            from tqdm import tqdm

            bar = tqdm(total=total, unit="frame", file=out, desc="animate")
        except ImportError:
            bar = None
    state = {"last": -1, "t0": time.monotonic()}

    def report(i: int, n: int, end: bool = False) -> None:
        if bar is not None:
            bar.update(max(0, i + 1 - bar.n) if not end else total - bar.n)
            if end:
                bar.close()
            return
        tenth = (10 * (i + 1)) // max(n, 1) if not end else 10
        if tenth > state["last"]:
            state["last"] = tenth
            took = time.monotonic() - state["t0"]
            done = n if end else i + 1
            print(f"animate: {done}/{n} frames ({10 * tenth} %), {took:.0f} s", file=out,
                  flush=True)

    return report
