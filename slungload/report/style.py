"""The look every figure of the project shares: line styles, colours, and the helpers that
make, label and save a figure.

Every figure is a plain :class:`matplotlib.figure.Figure`, never registered with pyplot: it
needs no display and no global backend (importing this module leaves matplotlib's backend
as it is), nothing stays open after a save, and it is saved atomically by
:func:`save_figure`: rendered to a temporary file in the destination folder, then moved
into place with ``os.replace``, so an interrupted or failed save never leaves a
half-written image.

- :func:`new_figure` makes the figure and its axes; :func:`style_axes` labels an axes with
  units (``"z (m)"``), turns the grid on and adds the legend.
- :func:`paper_title` gives a paper figure's title, ``"Figure 3 (Sadr et al. 2014): ..."``
  (only the paper's figures use it).
- The simulated response is a solid line, the desired (reference) path a dashed one
  (:data:`RESPONSE_STYLE`, :data:`DESIRED_STYLE`), as in the paper; :func:`line_color`
  gives each run its colour.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from matplotlib.axes import Axes
from matplotlib.figure import Figure

from slungload.results import replace_atomically

__all__ = ["PAPER", "FIGSIZE", "DPI", "RESPONSE_STYLE", "DESIRED_STYLE", "ERROR_STYLE",
           "AXIS_COLORS", "CONTROLLER_COLORS", "paper_title", "new_figure", "style_axes",
           "save_figure", "line_color", "limits_3d", "MIN_SPAN_3D", "MIN_SHARE_3D"]

#: Least span (m) of each axis of a 3D view, and least share of its longest axis's span: a
#: path that keeps its height to a millimetre is drawn flat in a box of readable ticks, not
#: as a zigzag on a 2 mm axis.
MIN_SPAN_3D = 0.5
MIN_SHARE_3D = 0.25

#: Short citation used in titles.
PAPER = "Sadr et al. 2014"

#: Default figure size (inches) and resolution (dots per inch).
FIGSIZE = (7.0, 4.5)
DPI = 120

#: Line styles: the simulated response solid, the desired path dashed, errors solid.
RESPONSE_STYLE: dict[str, Any] = {"linestyle": "-", "linewidth": 1.6}
DESIRED_STYLE: dict[str, Any] = {"linestyle": "--", "linewidth": 1.6, "color": "k"}
ERROR_STYLE: dict[str, Any] = {"linestyle": "-", "linewidth": 1.4, "color": "tab:red"}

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
    place with ``os.replace`` (:func:`slungload.results.replace_atomically`); on any
    failure the temporary file is removed and nothing appears at ``path``. The figure is
    not held by pyplot, so nothing is left open.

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
    replace_atomically(path, lambda tmp: fig.savefig(tmp, format=fmt, dpi=dpi))
    return path


#: Colours of the paper's two controllers in the flight figures.
CONTROLLER_COLORS = {"MBA": "tab:blue", "PID": "tab:red"}


def line_color(label: str, i: int) -> str:
    """The colour of the i-th run of a figure: the paper's controllers keep theirs.

    Parameters
    ----------
    label : str
        The run's label (``"MBA"``, ``"PID with ZVD"``, ``"lqr"``...).
    i : int
        Its position among the figure's runs.

    Returns
    -------
    str
        A matplotlib colour.
    """
    for key, c in CONTROLLER_COLORS.items():
        if label.startswith(key):
            return c
    return f"C{i}"


def limits_3d(ax: Any, points: list) -> None:
    """Set a 3D view's axis limits so that every axis can be read.

    Each axis spans the points it shows, widened about their middle to at least
    :data:`MIN_SPAN_3D` (m) and :data:`MIN_SHARE_3D` of the longest axis's span, so that
    the tick labels do not crowd and a path that keeps to a plane is drawn flat.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D
        The view.
    points : list of array_like, each shape (N, 3)
        What it draws (m); non-finite rows are left out.
    """
    import numpy as np

    rows = [np.asarray(p, dtype=float).reshape(-1, 3) for p in points]
    pts = np.vstack(rows) if rows else np.zeros((0, 3))
    pts = pts[np.isfinite(pts).all(axis=1)]
    if not pts.size:
        return
    low, high = pts.min(axis=0), pts.max(axis=0)
    span = np.maximum(high - low, max(MIN_SPAN_3D, MIN_SHARE_3D * float(np.max(high - low))))
    mid = 0.5 * (low + high)
    ax.set_xlim(mid[0] - span[0] / 2, mid[0] + span[0] / 2)
    ax.set_ylim(mid[1] - span[1] / 2, mid[1] + span[1] / 2)
    ax.set_zlim(mid[2] - span[2] / 2, mid[2] + span[2] / 2)
