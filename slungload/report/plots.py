"""Plots of any flight: the common views of one result or several, as figures to show or save.

``sl.plots`` is this module; ``res.plot(kind)`` calls :func:`plot` on one result. Each
view takes ``results``: a :class:`~slungload.SimResult`, a list of them (labelled by their
controller's name, numbered if two share one) or a dict ``label -> SimResult``, and
returns a :class:`matplotlib.figure.Figure` that pyplot does not hold (in a notebook it
shows itself; :func:`slungload.report.style.save_figure`, or ``plot(..., path=...)``,
writes it atomically). A view stamps nothing of the paper on a user's figure: the title
is what ``title`` says (none by default); the paper's figures
(:mod:`slungload.report.figures`) pass theirs.

The views (:data:`KINDS`), every axis labelled with its unit:

- ``path3d``: the quadrotor's path in 3D with the reference dashed (and the loads');
- ``position``: x, y and z (m) against time, the reference dashed;
- ``error``: the position error, desired minus actual, per axis (m);
- ``swing``: the cable's angle from the vertical (deg);
- ``tension``: the cable's tension (N), slack phases shaded;
- ``commands``: thrust (N) and the three torques (N m), commanded dashed, delivered
  solid (the rotor limits between them).
"""

from __future__ import annotations

import inspect
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backend_bases import FigureCanvasBase
from matplotlib.figure import Figure

from slungload import results as _results
from slungload import validation as check
from slungload.report.style import (
    AXIS_COLORS,
    DESIRED_STYLE,
    RESPONSE_STYLE,
    limits_3d,
    line_color,
    new_figure,
    save_figure,
    style_axes,
)

__all__ = ["KINDS", "plot", "path3d", "position", "error", "swing", "tension", "commands",
           "labelled"]


def labelled(results: Any) -> dict[str, Any]:
    """Results as a dict ``label -> SimResult``.

    Parameters
    ----------
    results : SimResult, sequence of SimResult or mapping of str to SimResult
        One flight or several.

    Returns
    -------
    dict
        A mapping as given; a list labelled by each result's controller and shaper
        (``"mba"``, ``"mba + zvd"``; ``"mba 2"`` for a second one alike); one result
        under the same name.

    Raises
    ------
    ValueError
        If there is no result, or something that is not a flight's result.
    """
    if isinstance(results, Mapping):
        out = dict(results)
    elif isinstance(results, Sequence) and not isinstance(results, str):
        out = {}
        for res in results:
            label, k = _name(res), 2
            while label in out:
                label, k = f"{_name(res)} {k}", k + 1
            out[label] = res
    else:
        out = {_name(results): results}
    if not out:
        raise ValueError("results: no result to plot")
    for label, res in out.items():
        if not all(hasattr(res, a) for a in ("t", "position", "ref_pos")):
            raise ValueError(f"results[{label!r}]: {check.show(res, 40)} is not a flight's "
                             "result (SimResult)")
    return out


def _name(res: Any) -> str:
    """A run's label: its controller, and its shaper if it has one."""
    name = str(getattr(res, "controller", "run"))
    shaper = (getattr(res, "info", None) or {}).get("shaper")
    kind = shaper.get("kind") if isinstance(shaper, dict) else None
    return f"{name} + {kind}" if kind and kind != "none" else name


def _references(runs: dict[str, Any]) -> list[tuple[str, Any, Any]]:
    """The references to draw: one if the runs share it, else each run's own."""
    first = next(iter(runs.values()))
    same = all(r.ref_pos.shape == first.ref_pos.shape and np.allclose(r.ref_pos, first.ref_pos)
               for r in runs.values())
    if same:
        return [("desired", first, DESIRED_STYLE["color"])]
    return [(f"desired, {label}", res, line_color(label, i))
            for i, (label, res) in enumerate(runs.items())]


def _titled(fig: Figure, title: str | None) -> Figure:
    if title:
        fig.suptitle(title)
    return fig


def path3d(results: Any, *, title: str | None = None, show_load: bool = True) -> Figure:
    """The paths in 3D: each quadrotor's (solid), the reference (dashed; each run's if they
    differ), the loads.

    Parameters
    ----------
    results : SimResult, list or dict of them
        The flights (:func:`labelled`).
    title : str, optional
        The figure's title.
    show_load : bool
        Draw each load's path too (thin).

    Returns
    -------
    Figure
    """
    runs = labelled(results)
    fig = Figure(figsize=(7.0, 5.6), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    shown = []
    for label, res, color in _references(runs):
        ref = res.ref_pos
        shown.append(ref)
        ax.plot(ref[:, 0], ref[:, 1], ref[:, 2], label=label.replace("desired", "desired path"),
                **{**DESIRED_STYLE, "color": color}, zorder=3)  # dashed, over the paths
    for i, (label, res) in enumerate(runs.items()):
        pos = res.position
        c = line_color(label, i)
        ax.plot(pos[:, 0], pos[:, 1], pos[:, 2], label=f"quadrotor, {label}", color=c,
                **RESPONSE_STYLE)
        shown.append(pos)
        if show_load:
            lp = res.load_position
            shown.append(lp)
            ax.plot(lp[:, 0], lp[:, 1], lp[:, 2], label=f"load, {label}", color=c,
                    linewidth=0.8, alpha=0.6)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    limits_3d(ax, shown)  # every axis readable: a floor on its span
    ax.legend(loc="upper left", fontsize="small")
    return _titled(fig, title)


def position(results: Any, *, title: str | None = None) -> Figure:
    """x, y and z (m) against time (s), one panel each, the reference dashed (each run's if
    they differ).

    Parameters
    ----------
    results : SimResult, list or dict of them
    title : str, optional

    Returns
    -------
    Figure
    """
    runs = labelled(results)
    fig, axes = new_figure(3, 1, title=title)
    refs = _references(runs)
    for j, ax in enumerate(axes):
        for label, res, color in refs:
            ax.plot(res.t, res.ref_pos[:, j], label=label, **{**DESIRED_STYLE, "color": color})
        for i, (label, res) in enumerate(runs.items()):
            color = AXIS_COLORS[j] if len(runs) == 1 else line_color(label, i)
            ax.plot(res.t, res.position[:, j], label=label, color=color, **RESPONSE_STYLE)
        style_axes(ax, "t (s)" if j == 2 else None, f"{'xyz'[j]} (m)", legend=j == 0)
    return fig


def error(results: Any, *, title: str | None = None, components: str = "xyz") -> Figure:
    """The position error, desired minus actual (m), against time (s), one panel per axis.

    Parameters
    ----------
    results : SimResult, list or dict of them
    title : str, optional
    components : str
        Which axes, e.g. ``"xy"``.

    Returns
    -------
    Figure
    """
    runs = labelled(results)
    if not components or any(c not in "xyz" for c in components):
        raise ValueError(f"components = {components!r}: letters of 'xyz'")
    idx = ["xyz".index(c) for c in components]
    fig, axes = new_figure(len(idx), 1, title=title)
    for j, ax in zip(idx, axes, strict=True):
        for i, (label, res) in enumerate(runs.items()):
            ax.plot(res.t, res.ref_pos[:, j] - res.position[:, j], label=label,
                    color=line_color(label, i), linewidth=1.3)
        style_axes(ax, "t (s)" if ax is axes[-1] else None,
                   f"{'xyz'[j]}_d - {'xyz'[j]} (m)", legend=ax is axes[0])
    return fig


def swing(results: Any, *, title: str | None = None, rest_time: float | None = None,
          rest_label: str = "reference at rest") -> Figure:
    """The cable's angle from the vertical (deg) against time (s).

    Parameters
    ----------
    results : SimResult, list or dict of them
    title : str, optional
    rest_time : float, optional
        Mark the time (s) from which the reference is at rest.
    rest_label : str
        The mark's legend.

    Returns
    -------
    Figure
    """
    runs = labelled(results)
    fig, (ax,) = new_figure(1, 1, title=title)
    for i, (label, res) in enumerate(runs.items()):
        ax.plot(res.t, res.swing_deg, label=label, color=f"C{i}", linewidth=1.2)
    if rest_time is not None:
        ax.axvline(rest_time, color="0.4", linestyle=":", label=rest_label)
    style_axes(ax, "t (s)", "swing angle (deg)")
    return fig


def slack_spans(res: Any) -> list[tuple[float, float]]:
    """The (start, end) times (s) of a run's slack samples, one span per phase.

    Parameters
    ----------
    res : SimResult

    Returns
    -------
    list of (float, float)
    """
    if res.taut is None:
        return []
    return _results.slack_spans(res.t, res.taut)


def tension(results: Any, *, title: str | None = None) -> Figure:
    """The cable's tension (N) against time (s), each run's slack phases shaded.

    Parameters
    ----------
    results : SimResult, list or dict of them
    title : str, optional

    Returns
    -------
    Figure
    """
    runs = labelled(results)
    fig, (ax,) = new_figure(1, 1, title=title)
    for i, (label, res) in enumerate(runs.items()):
        ax.plot(res.t, res.tension, label=label, color=f"C{i}", linewidth=1.2)
        for k, (a, b) in enumerate(slack_spans(res)):
            ax.axvspan(a, b, color=f"C{i}", alpha=0.18, linewidth=0,
                       label=f"{label}: cable slack" if k == 0 else None)
    style_axes(ax, "t (s)", "tension (N)")
    return fig


def commands(results: Any, *, title: str | None = None) -> Figure:
    """Thrust (N) and body torques (N m) against time (s): commanded dashed, delivered solid.

    Parameters
    ----------
    results : SimResult, list or dict of them
    title : str, optional

    Returns
    -------
    Figure
    """
    runs = labelled(results)
    fig, axes = new_figure(4, 1, title=title, figsize=(7.0, 8.0))
    names = ("U1 thrust (N)", "U2 roll torque (N m)", "U3 pitch torque (N m)",
             "U4 yaw torque (N m)")
    for j, ax in enumerate(axes):
        for i, (label, res) in enumerate(runs.items()):
            ax.plot(res.t, res.U_cmd[:, j], color=f"C{i}", linestyle="--", linewidth=1.0,
                    label=f"{label}, commanded")
            ax.plot(res.t, res.U[:, j], color=f"C{i}", linewidth=1.2,
                    label=f"{label}, delivered")
        style_axes(ax, "t (s)" if j == 3 else None, names[j], legend=j == 0)
    return fig


#: The views by name (``res.plot(kind)``).
KINDS: dict[str, Callable[..., Figure]] = {
    "path3d": path3d, "position": position, "error": error, "swing": swing,
    "tension": tension, "commands": commands,
}


def plot(results: Any, kind: str = "path3d", path: str | os.PathLike | None = None,
         **options: Any) -> Figure:
    """One of the views (:data:`KINDS`) of one flight or several, saved if asked.

    Parameters
    ----------
    results : SimResult, list or dict of them
        The flights (:func:`labelled`).
    kind : str
        A key of :data:`KINDS`.
    path : str or os.PathLike, optional
        Also save the figure there (atomically; the format follows the extension).
    **options
        The view's keyword arguments (``title``, ``show_load``, ``components``,
        ``rest_time``).

    Returns
    -------
    Figure

    Raises
    ------
    ValueError
        For an unknown kind (listing the known ones) or an option the view does not take.
    """
    name = check.lookup("plot kind", kind, KINDS)
    view = KINDS[name]
    allowed = [p for p in inspect.signature(view).parameters if p != "results"]
    unknown = [k for k in options if k not in allowed]
    if unknown:
        raise ValueError(f"plot kind {name!r}: no option {unknown[0]!r}; it takes "
                         + ", ".join(allowed))
    if options.get("rest_time") is not None:
        check.real("rest_time", options["rest_time"], "s")
    if path is not None:
        target = Path(path)
        if not target.parent.is_dir():
            raise ValueError(f"path = {check.show(str(target), 200)}: its folder does not "
                             "exist")
        fmt = target.suffix.lstrip(".").lower()
        formats = FigureCanvasBase.get_supported_filetypes()
        if fmt not in formats:
            raise ValueError(f"path = {check.show(str(target), 200)}: the format follows "
                             "the extension, one of " + ", ".join(f".{f}" for f in formats))
    fig = view(results, **options)
    if path is not None:
        save_figure(fig, path)
    return fig


_results.PLOTTERS.append(plot)  # SimResult.plot calls it (results may not import report)
