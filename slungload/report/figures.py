"""The paper's figures (and those beyond it): one function per figure.

Each takes its results and a path, draws, saves atomically and returns the path; its title
names the figure (:func:`~slungload.report.style.paper_title`). The flight figures are
the common views of :mod:`slungload.report.plots` with the paper's title, so a user's own
flights get the same views without it (``sl.plots``, ``res.plot(kind)``). The shared look
(styles, colours, :func:`new_figure`, :func:`style_axes`, :func:`save_figure`) is in
:mod:`slungload.report.style`, re-exported here. Add a new figure in the section of its
paper section below.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes

from slungload.report import plots
from slungload.report.style import (
    AXIS_COLORS,
    CONTROLLER_COLORS,
    DESIRED_STYLE,
    DPI,
    ERROR_STYLE,
    FIGSIZE,
    PAPER,
    RESPONSE_STYLE,
    line_color,
    new_figure,
    paper_title,
    save_figure,
    style_axes,
)

__all__ = [
    "PAPER",
    "FIGSIZE",
    "DPI",
    "RESPONSE_STYLE",
    "DESIRED_STYLE",
    "ERROR_STYLE",
    "AXIS_COLORS",
    "CONTROLLER_COLORS",
    "paper_title",
    "new_figure",
    "style_axes",
    "save_figure",
    "line_color",
    "plot_hover_position",
    "plot_takeoff_error",
    "plot_paths_3d",
    "plot_altitude",
    "plot_position_errors",
    "plot_swing",
    "plot_slack_phases",
    "plot_gust_response",
    "plot_hoisting_pendulum",
]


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
_color = line_color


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
    fig = plots.path3d(results, title=paper_title(number, text), show_load=show_load)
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
    fig = plots.error(results, title=paper_title(number, text), components=axes_names)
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
    fig = plots.swing(results, title=paper_title(number, text), rest_time=rest_time,
                      rest_label="unshaped reference at rest")
    return save_figure(fig, path)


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
        for k, (a, b) in enumerate(plots.slack_spans(res)):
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
