"""The interactive report: one self-contained HTML file to watch and compare flights.

``slungload report RUN_DIR ... --out report.html`` and ``slungload reproduce`` write it with
:func:`write_report`. The page needs no network: plotly.js (its ``gl3d`` partial bundle,
which ships in ``assets/``: :data:`PLOTLY_BUNDLE`) and the page's own script
(``assets/report.js``) are embedded, the data as JSON. It holds:

- a 3D view of each flight: the quadrotor's body (its four arms and rotors turned by its
  attitude), the cable, the load, the reference path and both trails, with play, pause, a
  time slider and a speed; several runs overlaid in one scene or side by side, and a
  check box per run;
- time plots (swing angle, position error, tension, thrust, torques) whose cursor follows
  the animation, each run's slack phases shaded in its colour;
- the metrics table, each run's parameters, and figures (the paper's, where a
  reproduction has them).

Every text that comes from a user (run names, scenario names, parameters) is escaped: as
HTML in the page, as JSON inside its data block (``<``, ``>`` and ``&`` written as
``\\u003c`` ...), and as plain text where the script shows it.

The flights are resampled for the page (:data:`DISPLAY_RATE`), and their numbers rounded
to what a view can show (:data:`DECIMALS`); the files of a run keep the full precision.
"""

from __future__ import annotations

import base64
import functools
import html
import json
import math
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from slungload import validation as check
from slungload.params import Params
from slungload.results import (
    SimResult,
    csv_columns,
    replace_atomically,
    sample_rows,
    slack_spans,
)

__all__ = ["ReportRun", "ReportPage", "report_run", "report_page", "report_html",
           "write_report", "check_page_path",
           "DISPLAY_RATE",
           "DECIMALS", "METRIC_ROWS", "VIEWS"]

#: Samples per second of flight kept for the page (at most; the file's own rate if lower):
#: that of a run's files by default, so the time plots show every sample the files hold.
DISPLAY_RATE = 100.0

#: Decimal places kept per quantity: 0.1 ms, 0.1 mm, 1e-5 rad, 1e-3 deg, 0.1 mN,
#: 0.01 mN m; whole numbers for flags (taut).
DECIMALS = {"t": 4, "m": 4, "rad": 5, "deg": 3, "N": 4, "Nm": 5, "1": 0}

#: The columns the page needs from a flight (as trajectory.csv names them), by unit.
_NEEDED = {
    "t": "t",
    "x": "m", "y": "m", "z": "m", "xL": "m", "yL": "m", "zL": "m",
    "x_ref": "m", "y_ref": "m", "z_ref": "m",
    "phi": "rad", "theta": "rad", "psi": "rad",
    "swing_deg": "deg", "tension_N": "N",
    "U1_N": "N", "U2_Nm": "Nm", "U3_Nm": "Nm", "U4_Nm": "Nm", "taut": "1",
}

#: The metrics the table shows, in order, with their labels.
METRIC_ROWS = (
    ("rms_position_error_m", "RMS position error (m)"),
    ("max_position_error_m", "largest position error (m)"),
    ("final_position_error_m", "final position error (m)"),
    ("rms_load_position_error_m", "RMS load position error (m)"),
    ("max_swing_deg", "largest swing (deg)"),
    ("rms_swing_deg", "RMS swing (deg)"),
    ("residual_swing_deg", "residual swing, once the reference rests (deg)"),
    ("residual_swing_settled_deg", "residual swing, 5 s later (deg)"),
    ("swing_settle_time_s", "swing settles below 1 deg after (s)"),
    ("max_tilt_deg", "largest tilt (deg)"),
    ("min_tension_N", "least tension (N)"),
    ("slack_time_s", "time slack (s)"),
    ("rms_thrust_change_N", "RMS thrust change (N)"),
    ("rms_torque_Nm", "RMS torque (N m)"),
    ("duration_s", "simulated (s)"),
)

#: How the 3D view shows several runs.
VIEWS = ("overlay", "side")

#: The runs' colours, in the order they are on view (matplotlib's tab10).
_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
           "#7f7f7f", "#bcbd22", "#17becf")


@dataclass
class ReportRun:
    """One flight as the report shows it.

    Parameters
    ----------
    name : str
        Its label (legend, check box, table column).
    columns : dict of str to ndarray
        Its samples, named as in trajectory.csv (at least ``t``, the position, attitude,
        load, reference, ``swing_deg``, ``tension_N`` and the commands); SI units, angles
        in rad, the swing in deg.
    metrics : dict
        Its metrics (the keys of metrics.json); missing ones show as blank.
    params : dict
        What it was flown with (shown as a table), e.g. the plant's parameters.
    group : str
        Which study it belongs to (a reproduction's case study); "" for none.
    arm_length : float
        The quadrotor's arm (m), for the drawing; default the paper's.
    """

    name: str
    columns: dict[str, np.ndarray]
    metrics: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)
    group: str = ""
    arm_length: float = field(default_factory=lambda: Params.sadr2014().arm_length)


def report_run(source: SimResult | str | os.PathLike, name: str | None = None,
               group: str = "", rate: float = DISPLAY_RATE,
               metrics: dict | None = None) -> ReportRun:
    """A flight for the report, from a result or from a run's folder, resampled for it.

    Parameters
    ----------
    source : SimResult, str or os.PathLike
        A result in memory, or a folder ``slungload run`` wrote (any of its formats,
        :func:`slungload.run_files.read_run`).
    name : str, optional
        Its label; default, for a result, its scenario and controller (and shaper, if
        any), and for a folder its name (which ``slungload run`` makes from what was
        flown).
    group : str
        Which study it belongs to.
    rate : float
        Samples kept per second of flight (Hz, > 0): every k-th sample, k the nearest
        whole number to the samples' rate over ``rate``, and the last. The metrics are the
        whole flight's.
    metrics : dict, optional
        A result's metrics, if they were computed already (default
        :meth:`SimResult.metrics`); a folder's are its metrics.json.

    Returns
    -------
    ReportRun

    Raises
    ------
    ValueError
        If the folder cannot be read, or lacks a column the page needs (the message names
        it).
    """
    rate = check.positive("rate", rate, "Hz")
    if isinstance(source, SimResult):
        table = source.table(_stride(source.t, rate))
        cols = dict(zip(csv_columns(source.layout), table.T, strict=True))
        metrics = dict(source.metrics() if metrics is None else metrics)
        info = source.info
        metrics.setdefault("scenario", info.get("scenario"))
        metrics.setdefault("shaper", info.get("shaper"))
        params = {k: v for k, v in vars(source.params).items()}
        arm = float(source.params.arm_length)
        where = f"result of {source.controller}"
    else:
        from slungload.run_files import read_run

        files = read_run(source)
        cols, metrics = files.columns, dict(files.metrics)
        params = dict(metrics.get("params") or {})
        arm = _number(params.get("arm_length"), Params.sadr2014().arm_length)
        where = check.show(str(source), 200)
    missing = [c for c in _NEEDED if c not in cols]
    if missing:
        raise ValueError(f"{where}: no column {missing[0]!r}; the report needs "
                         + ", ".join(_NEEDED))
    t = np.asarray(cols["t"], dtype=float)
    if t.size < 2:
        raise ValueError(f"{where}: fewer than two samples")
    keep = np.arange(t.size) if isinstance(source, SimResult) else _stride(t, rate)
    label = name if name is not None else (
        _default_name(metrics) if isinstance(source, SimResult)
        else Path(source).resolve().name or str(source))
    return ReportRun(str(label), {c: np.asarray(cols[c], dtype=float)[keep] for c in _NEEDED},
                     metrics, params, str(group), arm)


def _number(x: Any, default: float) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return default
    return v if math.isfinite(v) and v > 0 else default


def _default_name(metrics: dict) -> str:
    parts = [metrics.get("scenario"), metrics.get("controller")]
    shaper = metrics.get("shaper")
    if isinstance(shaper, dict):  # a run's record of its shaper: its kind names it
        shaper = shaper.get("kind")
    if shaper and shaper != "none":
        parts.append(str(shaper))
    return " / ".join(str(p) for p in parts if p) or "run"


# ------------------------------------------------------------------ data for the page
def _stride(t: np.ndarray, rate: float) -> np.ndarray:
    """Indices of the samples kept at about ``rate`` per second (and the last)."""
    step = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    every = max(1, int(round(1.0 / (rate * step)))) if step > 0 else 1
    return sample_rows(t.size, every)


def _rounded(v: np.ndarray, unit: str) -> list:
    """Rounded for the page; a non-finite value becomes null (JSON has no NaN)."""
    r = np.round(np.asarray(v, dtype=float), DECIMALS.get(unit, 0))
    return [float(x) if math.isfinite(x) else None for x in r]


def _run_data(run: ReportRun) -> dict:
    c = run.columns
    data = {name: _rounded(c[name], unit) for name, unit in _NEEDED.items()}
    err = np.sqrt((c["x_ref"] - c["x"]) ** 2 + (c["y_ref"] - c["y"]) ** 2
                  + (c["z_ref"] - c["z"]) ** 2)
    data["error_m"] = _rounded(err, "m")
    slack = slack_spans(c["t"], c["taut"])
    ev = run.metrics.get("event")
    stopped = ({"name": str(ev.get("name", "event")), "t": _number(ev.get("time_s"), 0.0)}
               if isinstance(ev, dict) else None)
    return {"name": run.name, "group": run.group, "arm": run.arm_length,
            "box": _scene_box(run), "stopped": stopped, "slack": slack, "series": data}


def _scene_box(run: ReportRun) -> dict:
    """Axis ranges (m) holding a run's quadrotor, load and reference, with a margin of 1.5
    arms (the page joins those of the runs on view)."""
    c = run.columns
    pts = np.vstack([np.column_stack([c[n] for n in names])
                     for names in (("x", "y", "z"), ("xL", "yL", "zL"),
                                   ("x_ref", "y_ref", "z_ref"))])
    pts = pts[np.isfinite(pts).all(axis=1)]
    if not pts.size:
        return {"min": [-1.0] * 3, "max": [1.0] * 3}
    m = 1.5 * run.arm_length
    return {"min": [float(v) - m for v in pts.min(axis=0)],
            "max": [float(v) + m for v in pts.max(axis=0)]}


def _json_for_script(obj: Any) -> str:
    """JSON that cannot end the ``<script>`` block it sits in, nor start markup."""
    text = json.dumps(obj, separators=(",", ":"), allow_nan=False)
    return (text.replace("&", "\\u0026").replace("<", "\\u003c").replace(">", "\\u003e")
            .replace("\u2028", "\\u2028").replace("\u2029", "\\u2029"))


# ------------------------------------------------------------------ the page's parts
def _esc(x: Any) -> str:
    return html.escape(str(x), quote=True)


def _cell(v: Any) -> str:
    if v is None:
        return "n/a"  # does not apply, or was not seen (metrics.json's null)
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int | float):
        return "" if not math.isfinite(v) else f"{v:.4g}"
    return _esc(v)


def _metrics_table(runs: Sequence[ReportRun]) -> str:
    head = "".join(f"<th>{_esc(r.name)}</th>" for r in runs)
    rows = [f"<tr><th>{_esc(label)}</th>"
            + "".join(f"<td>{_cell(r.metrics.get(key))}</td>" for r in runs) + "</tr>"
            for key, label in METRIC_ROWS if any(key in r.metrics for r in runs)]
    events = [r.metrics.get("event") for r in runs]
    if any(events):
        rows.append("<tr><th>stopped on an event</th>" + "".join(
            f"<td>{_esc(e.get('name', e)) if isinstance(e, dict) else _cell(e)}</td>"
            for e in events) + "</tr>")
    return (f"<div class='wide'><table class='metrics'><thead><tr><th>metric</th>{head}"
            f"</tr></thead><tbody>{''.join(rows)}</tbody></table></div>"
            "<p class='meta'>n/a: does not apply or was not seen (a residual swing needs a "
            "pendulum period of flight after the reference rests; a settle time needs the "
            "swing seen below 1 deg for a period).</p>")


def _params_block(run: ReportRun) -> str:
    if not run.params:
        return ""
    rows = "".join(f"<tr><th>{_esc(k)}</th><td>{_esc(_show(v))}</td></tr>"
                   for k, v in run.params.items())
    return (f"<details><summary>{_esc(run.name)}</summary>"
            f"<table class='params'>{rows}</table></details>")


def _show(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, list | tuple | np.ndarray):
        return "[" + ", ".join(_show(x) for x in v) + "]"
    return str(v)


def _figures_block(figures: Iterable[tuple[str, str | os.PathLike]]) -> str:
    parts = []
    for caption, path in figures:
        data = base64.b64encode(Path(path).read_bytes()).decode("ascii")
        parts.append(f"<figure><img alt='{_esc(caption)}' src='data:image/png;base64,{data}'>"
                     f"<figcaption>{_esc(caption)}</figcaption></figure>")
    return "".join(parts)


def _asset(name: str) -> str:
    return resources.files("slungload.report").joinpath("assets", name).read_text("utf-8")


#: The plotly.js the page embeds: its gl3d partial bundle (the core, ``scatter`` and the 3D
#: traces; MIT), shipped in ``assets/`` (``tools/vendor_plotly.py`` fetches and checks it).
PLOTLY_BUNDLE = "plotly-gl3d.min.js"


@functools.cache
def _plotly_js() -> str:
    return _asset(PLOTLY_BUNDLE).replace("</script", "<\\/script")


# ------------------------------------------------------------------ the page
def report_html(runs: Sequence[ReportRun], *, title: str = "slungload report",
                description: str = "", figures: Iterable[tuple[str, str | os.PathLike]] = (),
                view: str = "overlay", shown: Iterable[str] | None = None) -> str:
    """The report's page as text (:func:`write_report` writes it).

    Parameters
    ----------
    runs : sequence of ReportRun
        The flights, at least one (:func:`report_run`).
    title : str
        The page's title (escaped).
    description : str
        A paragraph under the title (plain text, escaped).
    figures : iterable of (str, path)
        PNG figures to embed, each with its caption.
    view : {"overlay", "side"}
        How the 3D view shows several runs at first (the page can switch).
    shown : iterable of str, optional
        The names of the runs on view at first (the page has a check box per run);
        default all of them when there are at most four, else the first group's.

    Returns
    -------
    str
        The HTML document.

    Raises
    ------
    ValueError
        For no runs or an unknown view.
    """
    runs = list(runs)
    if not runs:
        raise ValueError("runs: the report needs at least one flight")
    view = check.lookup("view", view, {v: v for v in VIEWS})
    for r in runs:
        if not isinstance(r, ReportRun):
            raise ValueError(f"runs: expected ReportRun (report_run(...)), got "
                             f"{type(r).__name__}")
    runs = _distinct_names(runs)
    if shown is None:
        on = _initially_shown(runs)
    else:
        names = set(shown)
        unknown = names - {r.name for r in runs}
        if unknown:
            raise ValueError(f"shown: no run named {check.show(sorted(unknown)[0], 80)}")
        on = [r.name in names for r in runs]
    plotly_js = _plotly_js()
    data = {"runs": [_run_data(r) for r in runs], "colors": list(_COLORS), "view": view,
            "shown": on}
    groups = sorted({r.group for r in runs if r.group})
    figs = _figures_block(figures)
    params = "".join(_params_block(r) for r in runs)
    return _asset("report.html").format(
        title=_esc(title),
        description=f"<p class='description'>{_esc(description)}</p>" if description else "",
        n_runs=len(runs),
        groups=_esc(", ".join(groups)) if groups else "",
        metrics=_metrics_table(runs),
        params=params or "<p>No parameters recorded.</p>",
        figures=(f"<section id='figures'><h2>Figures</h2>{figs}</section>" if figs else ""),
        css=_asset("report.css"),
        plotly_js=plotly_js,
        data=_json_for_script(data),
        app_js=_asset("report.js").replace("</script", "<\\/script"),
    )


def _distinct_names(runs: list[ReportRun]) -> list[ReportRun]:
    """The runs, a label that two share numbered ``(2)``, ``(3)``... after the first."""
    seen: dict[str, int] = {}
    out = []
    for r in runs:
        n = seen.get(r.name, 0)
        seen[r.name] = n + 1
        out.append(replace(r, name=f"{r.name} ({n + 1})") if n else r)
    return out


def _initially_shown(runs: Sequence[ReportRun], most: int = 4) -> list[bool]:
    """All runs when few; else the first group's (or the first ``most``)."""
    if len(runs) <= most:
        return [True] * len(runs)
    first = runs[0].group
    if first:
        shown = [r.group == first for r in runs]
        if sum(shown) <= 2 * most:
            return shown
    return [i < most for i in range(len(runs))]


def check_page_path(out: str | os.PathLike) -> Path:
    """The report's file, checked before any work.

    Parameters
    ----------
    out : str or os.PathLike
        Where the page goes: ``NAME.html`` (or ``.htm``) in a folder that exists.

    Returns
    -------
    Path

    Raises
    ------
    ValueError
        If it is a folder, has another extension or its folder does not exist.
    """
    out = Path(out)
    if out.is_dir():
        raise ValueError(f"--out {check.show(str(out), 200)}: is a folder; give NAME.html")
    if out.suffix.lower() not in (".html", ".htm"):
        raise ValueError(f"--out {check.show(str(out), 200)}: must be a NAME.html file")
    if not out.parent.is_dir():
        raise ValueError(f"--out {check.show(str(out), 200)}: its folder does not exist")
    return out


def _as_runs(runs: Any) -> list[ReportRun]:
    """Runs given as one, a sequence, or a mapping ``label -> result or folder``."""
    if isinstance(runs, ReportRun | SimResult | str | os.PathLike):
        runs = [runs]
    if isinstance(runs, dict):
        return [r if isinstance(r, ReportRun) else report_run(r, name=str(label))
                for label, r in runs.items()]
    return [r if isinstance(r, ReportRun) else report_run(r) for r in runs]


@dataclass
class ReportPage:
    """The report's page in memory: shown inline by a notebook, or saved.

    Parameters
    ----------
    html : str
        The page (:func:`report_html`).
    height : int
        Its height inline (pixels).
    """

    html: str
    height: int = 900

    def _repr_html_(self) -> str:
        """The page in an iframe (its own document, scripts and all) for a notebook."""
        return (f"<iframe srcdoc=\"{html.escape(self.html, quote=True)}\" "
                f"style=\"width: 100%; height: {int(self.height)}px; border: 0\"></iframe>")

    def save(self, path: str | os.PathLike) -> Path:
        """Write the page, atomically.

        Parameters
        ----------
        path : str or os.PathLike
            ``NAME.html`` in a folder that exists (:func:`check_page_path`).

        Returns
        -------
        Path
        """
        out = check_page_path(path)
        replace_atomically(out, lambda tmp: tmp.write_text(self.html, encoding="utf-8",
                                                           newline="\n"))
        return out


def report_page(runs: Any, *, height: int = 900, **options: Any) -> ReportPage:
    """The report of some flights, to show in a notebook (``sl.report_page``) or save.

    Parameters
    ----------
    runs : SimResult, run folder, ReportRun, a sequence of them, or a mapping
        The flights; a mapping ``label -> result`` names them.
    height : int
        Its height inline (pixels, >= 200).
    **options
        :func:`report_html`'s ``title``, ``description``, ``figures``, ``view``,
        ``shown``.

    Returns
    -------
    ReportPage

    Raises
    ------
    ValueError
        For a bad run or option.
    """
    height = check.integer("height", height, 200)
    return ReportPage(report_html(_as_runs(runs), **options), height)


def write_report(runs: Sequence[ReportRun | SimResult | str | os.PathLike],
                 out: str | os.PathLike, **options: Any) -> Path:
    """Write the report's page, atomically.

    Parameters
    ----------
    runs : sequence of ReportRun, SimResult or run folders, or a mapping
        The flights (results and folders go through :func:`report_run`); a mapping
        ``label -> result`` names them.
    out : str or os.PathLike
        The HTML file; its folder must exist. Replaced atomically if it exists.
    **options
        :func:`report_html`'s ``title``, ``description``, ``figures``, ``view``,
        ``shown``.

    Returns
    -------
    Path
        ``out``.

    Raises
    ------
    ValueError
        For a bad run, option or path (one line naming it).
    """
    out = check_page_path(out)
    return ReportPage(report_html(_as_runs(runs), **options)).save(out)
