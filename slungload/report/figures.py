"""Figures of the project: shared style and helpers, then one function per figure.

Every figure is a plain :class:`matplotlib.figure.Figure`, never registered with pyplot: it
needs no display and no global backend (importing this module leaves matplotlib's backend
as it is), nothing stays open after a save, and it is saved atomically by
:func:`save_figure`: rendered to a temporary file in the destination folder, then moved
into place with ``os.replace``, so an interrupted or failed save never leaves a
half-written image.

Conventions, so that all figures look alike:

- :func:`new_figure` makes the figure and its axes; :func:`style_axes` labels an axes with
  units (``"z (m)"``), turns the grid on and adds the legend.
- Titles name the paper's figure: :func:`paper_title` gives
  ``"Figure 3 (Sadr et al. 2014): ..."``.
- The simulated response is a solid line, the desired (reference) path a dashed one
  (:data:`RESPONSE_STYLE`, :data:`DESIRED_STYLE`), as in the paper.

Figure functions take a result object and a path, draw, save and return nothing. Add new
ones in the section of their paper section below, using the helpers.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

__all__ = [
    "PAPER",
    "RESPONSE_STYLE",
    "DESIRED_STYLE",
    "ERROR_STYLE",
    "AXIS_COLORS",
    "paper_title",
    "new_figure",
    "style_axes",
    "save_figure",
    "plot_hover_position",
    "plot_takeoff_error",
]

#: Short citation used in titles.
PAPER = "Sadr et al. 2014"

#: Default figure size (inches) and resolution (dots per inch).
FIGSIZE = (7.0, 4.5)
DPI = 120

#: Line styles: the simulated response solid, the desired path dashed, errors solid.
RESPONSE_STYLE: dict[str, Any] = {"linestyle": "-", "linewidth": 1.6}
DESIRED_STYLE: dict[str, Any] = {"linestyle": "--", "linewidth": 1.6, "color": "k"}
ERROR_STYLE: dict[str, Any] = {"linestyle": "-", "linewidth": 1.4, "color": "tab:red"}

#: Permissions of a new image file (rw-r--r--).
_FILE_MODE = 0o644

#: One colour per world axis x, y, z.
AXIS_COLORS = ("tab:blue", "tab:green", "tab:orange")


# ---------------------------------------------------------------------------- helpers
def paper_title(number: int | str, text: str) -> str:
    """A title naming the paper's figure, ``"Figure 3 (Sadr et al. 2014): text"``.

    Parameters
    ----------
    number : int or str
        The paper's figure number.
    text : str
        What the figure shows.

    Returns
    -------
    str
    """
    if str(number).startswith("S"):  # figures beyond the paper
        return f"Figure {number} (beyond {PAPER}): {text}"
    return f"Figure {number} ({PAPER}): {text}"


def new_figure(
    nrows: int = 1,
    ncols: int = 1,
    *,
    title: str | None = None,
    figsize: tuple[float, float] | None = None,
    sharex: bool = True,
) -> tuple[Figure, list[Axes]]:
    """A new figure with a grid of axes.

    Parameters
    ----------
    nrows, ncols : int
        Number of rows and columns of axes, >= 1.
    title : str, optional
        Figure title (see :func:`paper_title`).
    figsize : (float, float), optional
        Width and height (inches); default :data:`FIGSIZE`, taller for several rows.
    sharex : bool
        Share the x axis between the axes (time axes usually are).

    Returns
    -------
    fig : Figure
    axes : list of Axes
        Row by row, ``nrows * ncols`` of them.
    """
    if nrows < 1 or ncols < 1:
        raise ValueError(f"nrows = {nrows!r}, ncols = {ncols!r}: must both be >= 1")
    if figsize is None:
        figsize = (FIGSIZE[0], max(FIGSIZE[1], 2.2 * nrows + 0.8))
    fig = Figure(figsize=figsize, layout="constrained")  # no pyplot: no global backend
    ax = fig.subplots(nrows, ncols, sharex=sharex, squeeze=False)
    if title:
        fig.suptitle(title)
    return fig, list(ax.ravel())


def style_axes(ax: Axes, xlabel: str | None = None, ylabel: str | None = None, *,
               legend: bool = True, sci: bool = False) -> Axes:
    """Apply the common style: grid, axis labels (with units) and legend.

    Parameters
    ----------
    ax : Axes
    xlabel, ylabel : str, optional
        Labels with units, e.g. ``"t (s)"``, ``"z (m)"``.
    legend : bool
        Add a legend when some line has a label.
    sci : bool
        Scientific notation on the y axis (for errors of order 1e-9).

    Returns
    -------
    Axes
        ``ax``.
    """
    ax.grid(True, alpha=0.4)
    if xlabel:
        ax.set_xlabel(xlabel)
    if ylabel:
        ax.set_ylabel(ylabel)
    if sci:
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3), useOffset=False)
    if legend and any(not h.get_label().startswith("_") for h in ax.get_lines()):
        ax.legend(loc="best", fontsize="small")
    return ax


def save_figure(fig: Figure, path: str | os.PathLike, *, dpi: int = DPI) -> Path:
    """Save a figure atomically.

    The image is rendered to a temporary file in the destination folder and moved into
    place with ``os.replace``; on any failure the temporary file is removed and nothing
    appears at ``path``. The figure is not held by pyplot, so nothing is left open.

    Parameters
    ----------
    fig : Figure
    path : path
        Destination; the format follows the extension (``.png``, ``.pdf``, ``.svg``).
        Its folder must exist.
    dpi : int
        Resolution (dots per inch) of raster formats.

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    fmt = path.suffix.lstrip(".").lower() or "png"
    tmp: str | None = None
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            fig.savefig(fh, format=fmt, dpi=dpi)
        # mkstemp creates the file private (0600); give it an ordinary file's mode.
        os.chmod(tmp, path.stat().st_mode & 0o777 if path.exists() else _FILE_MODE)
        os.replace(tmp, path)
        tmp = None
    finally:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)
    return path


def _plot_components(axes: Sequence[Axes], t: Any, values: Any, labels: Sequence[str],
                     style: dict[str, Any], legend_label: str,
                     colors: Sequence[str] | None = None) -> None:
    """One component of ``values`` (N, k) per axes, against ``t`` (N,)."""
    for i, ax in enumerate(axes):
        kw = dict(style)
        if colors is not None and "color" not in kw:
            kw["color"] = colors[i]
        ax.plot(t, values[:, i], label=legend_label, **kw)
        ax.set_ylabel(labels[i])


# ---------------------------------------------------------------------------- section 2.2.4
def plot_hover_position(result: Any, path: str | os.PathLike) -> Path:
    """Paper figure 3: the quadrotor's position in hover flight.

    x, y and z (m) against time (s): the Newton-Euler response to the Lagrange
    inverse-dynamics command (solid) and the desired position (dashed).

    Parameters
    ----------
    result : VerifyResult
        The ``"hover"`` case of :func:`slungload.paper.verification.verify_case`
        (any object with the arrays ``t``, ``ne`` and ``desired``).
    path : path
        Image file to write (atomically).

    Returns
    -------
    Path
        ``path``.
    """
    fig, axes = new_figure(3, 1, title=paper_title(3, "position of the quadrotor in hover "
                                                      "flight"))
    labels = ("x (m)", "y (m)", "z (m)")
    _plot_components(axes, result.t, result.ne, labels, RESPONSE_STYLE,
                     "position of quadrotor (Newton-Euler)", AXIS_COLORS)
    _plot_components(axes, result.t, result.desired, labels, DESIRED_STYLE,
                     "desired position of quadrotor")
    for i, ax in enumerate(axes):
        style_axes(ax, "t (s)" if i == len(axes) - 1 else None, labels[i], legend=i == 0)
    return save_figure(fig, path)


def plot_takeoff_error(result: Any, path: str | os.PathLike) -> Path:
    """Paper figure 4: error of the responses in the vertical take-off (eq. 18).

    ``z_NE - z_desired`` (m) against time (s), where z_NE is the Newton-Euler response to
    the Lagrange inverse-dynamics command.

    Parameters
    ----------
    result : VerifyResult
        The ``"takeoff"`` case of :func:`slungload.paper.verification.verify_case`
        (any object with the arrays ``t``, ``ne`` and ``desired``).
    path : path
        Image file to write (atomically).

    Returns
    -------
    Path
        ``path``.
    """
    fig, (ax,) = new_figure(1, 1, title=paper_title(4, "error of responses in vertical "
                                                       "take-off flight"))
    err = result.ne[:, 2] - result.desired[:, 2]
    ax.plot(result.t, err, label="z (quadrotor, Newton-Euler) - z (desired path)",
            **ERROR_STYLE)
    style_axes(ax, "t (s)", "z error (m)", sci=True)
    return save_figure(fig, path)


# ---------------------------------------------------------------------------- sections 3.2, 3.4
#: Colours of the controllers compared in the flight figures.
CONTROLLER_COLORS = {"MBA": "tab:blue", "PID": "tab:red"}


def _color(label: str, i: int) -> str:
    for key, c in CONTROLLER_COLORS.items():
        if label.startswith(key):
            return c
    return f"C{i}"


def plot_paths_3d(results: dict[str, Any], path: str | os.PathLike, *, number: int | str,
                  text: str, show_load: bool = False) -> Path:
    """A 3D view of flown paths and the desired one.

    Parameters
    ----------
    results : dict of str to SimResult
        Label (e.g. ``"MBA"``) to result; the first result's reference is drawn dashed.
    path : path
        Image file to write.
    number : int or str
        The paper's figure number, for the title.
    text : str
        What the figure shows.
    show_load : bool
        Also draw each load's path (thin).

    Returns
    -------
    Path
    """
    fig = Figure(figsize=(7.0, 5.6), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    first = next(iter(results.values()))
    ref = first.ref_pos
    ax.plot(ref[:, 0], ref[:, 1], ref[:, 2], label="desired path", **DESIRED_STYLE)
    for i, (label, res) in enumerate(results.items()):
        c = _color(label, i)
        pos = res.position
        ax.plot(pos[:, 0], pos[:, 1], pos[:, 2], label=f"quadrotor, {label}", color=c,
                **RESPONSE_STYLE)
        if show_load:
            lp = res.load_position
            ax.plot(lp[:, 0], lp[:, 1], lp[:, 2], label=f"load, {label}", color=c,
                    linewidth=0.8, alpha=0.6)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend(loc="upper left", fontsize="small")
    fig.suptitle(paper_title(number, text))
    return save_figure(fig, path)


def plot_altitude(results: dict[str, Any], path: str | os.PathLike, *, number: int | str,
                  text: str) -> Path:
    """Altitude z (m) against time (s) for each result, with the desired altitude.

    Parameters
    ----------
    results : dict of str to SimResult
    path : path
    number : int or str
        The paper's figure number.
    text : str

    Returns
    -------
    Path
    """
    fig, (ax,) = new_figure(1, 1, title=paper_title(number, text))
    first = next(iter(results.values()))
    ax.plot(first.t, first.ref_pos[:, 2], label="desired altitude", **DESIRED_STYLE)
    for i, (label, res) in enumerate(results.items()):
        ax.plot(res.t, res.position[:, 2], label=label, color=_color(label, i),
                **RESPONSE_STYLE)
    style_axes(ax, "t (s)", "z (m)")
    return save_figure(fig, path)


def plot_position_errors(results: dict[str, Any], path: str | os.PathLike, *,
                         number: int | str, text: str, axes_names: str = "xyz") -> Path:
    """Position error (desired minus actual, m) against time (s), one panel per axis.

    Parameters
    ----------
    results : dict of str to SimResult
    path : path
    number : int or str
        The paper's figure number.
    text : str
    axes_names : str
        Which components, e.g. ``"xy"``.

    Returns
    -------
    Path
    """
    idx = ["xyz".index(a) for a in axes_names]
    fig, axes = new_figure(len(idx), 1, title=paper_title(number, text))
    for j, ax in zip(idx, axes, strict=True):
        for i, (label, res) in enumerate(results.items()):
            err = res.ref_pos[:, j] - res.position[:, j]
            ax.plot(res.t, err, label=label, color=_color(label, i), linewidth=1.3)
        style_axes(ax, "t (s)" if ax is axes[-1] else None,
                   f"{'xyz'[j]}_d - {'xyz'[j]} (m)", legend=ax is axes[0])
    return save_figure(fig, path)


def plot_swing(results: dict[str, Any], path: str | os.PathLike, *, number: int | str,
               text: str, rest_time: float | None = None) -> Path:
    """Swing angle of the load from the vertical (deg) against time (s).

    Parameters
    ----------
    results : dict of str to SimResult
    path : path
    number : int or str
        The paper's figure number (or a label such as ``"S1"`` for figures beyond it).
    text : str
    rest_time : float, optional
        Mark the time (s) from which the reference is at rest.

    Returns
    -------
    Path
    """
    fig, (ax,) = new_figure(1, 1, title=paper_title(number, text))
    for i, (label, res) in enumerate(results.items()):
        ax.plot(res.t, res.swing_deg, label=label, color=f"C{i}", linewidth=1.2)
    if rest_time is not None:
        ax.axvline(rest_time, color="0.4", linestyle=":", label="unshaped reference at rest")
    style_axes(ax, "t (s)", "swing angle (deg)")
    return save_figure(fig, path)


def _slack_spans(res: Any) -> list[tuple[float, float]]:
    """The (start, end) times (s) of a run's slack samples, one span per phase."""
    if res.taut is None or res.taut.all():
        return []
    slack = ~res.taut
    edges = np.flatnonzero(np.diff(np.concatenate([[0], slack.astype(int), [0]])))
    return [(float(res.t[a]), float(res.t[min(b, res.t.size - 1)]))
            for a, b in zip(edges[::2], edges[1::2], strict=True)]


def plot_slack_phases(results: dict[str, Any], path: str | os.PathLike, *,
                      number: int | str, text: str) -> Path:
    """Swing angle (deg) and cable tension (N) against time (s), slack phases shaded.

    Parameters
    ----------
    results : dict of str to SimResult
        Flights with the hybrid cable; each run's slack phases are shaded in its colour.
    path : path
    number : int or str
        The figure's number (``"S4"`` for figures beyond the paper).
    text : str

    Returns
    -------
    Path
    """
    fig, axes = new_figure(2, 1, title=paper_title(number, text))
    for i, (label, res) in enumerate(results.items()):
        color = f"C{i}"
        axes[0].plot(res.t, res.swing_deg, label=label, color=color, linewidth=1.1)
        axes[1].plot(res.t, res.tension, color=color, linewidth=1.1)
        for k, (a, b) in enumerate(_slack_spans(res)):
            for ax in axes:
                ax.axvspan(a, b, color=color, alpha=0.18, linewidth=0,
                           label=f"{label}: cable slack" if ax is axes[0] and k == 0 else None)
    axes[0].legend(loc="best", fontsize="small")
    style_axes(axes[0], None, "swing angle (deg)", legend=False)
    style_axes(axes[1], "t (s)", "tension (N)", legend=False)
    return save_figure(fig, path)


def plot_gust_response(results: dict[str, Any], t: Any, wind: Any,
                       path: str | os.PathLike, *, number: int | str, text: str) -> Path:
    """Swing (deg), position error (m) and the wind (m/s) against time (s).

    Parameters
    ----------
    results : dict of str to SimResult
        Hover flights through the same wind.
    t : array_like, shape (N,)
        Times of the wind samples (s).
    wind : array_like, shape (N,)
        The wind's speed along its direction (m/s).
    path : path
    number : int or str
        The figure's number (``"S5"``).
    text : str

    Returns
    -------
    Path
    """
    fig, axes = new_figure(3, 1, title=paper_title(number, text))
    for i, (label, res) in enumerate(results.items()):
        color = _color(label, i)
        axes[0].plot(res.t, res.swing_deg, label=label, color=color, linewidth=1.2)
        err = np.linalg.norm(res.ref_pos - res.position, axis=1)
        axes[1].plot(res.t, err, color=color, linewidth=1.2)
    axes[2].plot(t, wind, color="0.3", linewidth=1.2)
    style_axes(axes[0], None, "swing angle (deg)")
    style_axes(axes[1], None, "position error (m)", legend=False)
    style_axes(axes[2], "t (s)", "wind (m/s)", legend=False)
    return save_figure(fig, path)


def plot_hoisting_pendulum(res: Any, alpha0: float, r0: float, path: str | os.PathLike, *,
                           number: int | str, text: str) -> Path:
    """Cable angle (deg) with the adiabatic envelope, and cable length (m), against time.

    The envelope is ``alpha0 (r0 / r)^(3/4)``: the amplitude a slowly hoisted pendulum
    keeps by its adiabatic invariant.

    Parameters
    ----------
    res : SimResult
        A flight of a 9-DOF model (the cable length ``r`` in its state).
    alpha0 : float
        The swing's amplitude at the length r0 (rad).
    r0 : float
        The initial length (m).
    path : path
    number : int or str
        The figure's number (``"S6"``).
    text : str

    Returns
    -------
    Path
    """
    r = res.state[:, res.layout.index("r")]
    alpha = res.state[:, res.layout.index("alpha")]
    env = np.degrees(alpha0) * (r0 / r) ** 0.75
    fig, axes = new_figure(2, 1, title=paper_title(number, text))
    axes[0].plot(res.t, np.degrees(alpha), color="C0", linewidth=0.8, label="alpha")
    axes[0].plot(res.t, env, color="C3", linestyle="--", linewidth=1.2,
                 label="adiabatic envelope alpha0 (r0 / r)^(3/4)")
    axes[0].plot(res.t, -env, color="C3", linestyle="--", linewidth=1.2)
    axes[1].plot(res.t, r, color="C2", linewidth=1.3)
    style_axes(axes[0], None, "cable angle alpha (deg)")
    style_axes(axes[1], "t (s)", "cable length r (m)", legend=False)
    return save_figure(fig, path)
