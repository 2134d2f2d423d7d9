"""What a study shows: ``summary.md`` and its figures, written beside the study's table.

- ``summary.md``: the study (scenario, factors, runs, seed); how many runs ended on each
  event or raised; for each grid factor's levels, the mean, p5, p50 and p95 of the key
  metrics (:data:`KEY_METRICS`) over the runs at that level; for a Monte Carlo study the
  same over all runs.
- ``shaper-residual.png``, for a study that varies ``shaper.kind`` (with ``"none"`` among
  its values) against the true cable length or the length the shaper is designed for: each
  shaper's measured residual swing, as a fraction of the unshaped run's in the same cell,
  against the frequency ratio omega / omega_design = sqrt(r_design / r) (the pendulum's
  frequency sqrt(g / r), the shaper's design rule), with the shaper's theoretical residual
  vibration (paper eqs. 30 and 31) drawn over it. The measured swing is
  ``residual_swing_settled_deg``, the swing left once the vehicle has stopped.
- ``monte-carlo.png``, for a study with a numeric distribution factor: histograms of the
  largest swing and the RMS position error, and each run's against the first such factor,
  one colour per level of the first grid factor.

The percentiles are numpy's default (linear interpolation between order statistics).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from slungload.report.style import new_figure, save_figure, style_axes
from slungload.results import write_atomic
from slungload.scenario import load_scenario
from slungload.shaping.base import sensitivity_curve
from slungload.shaping.registry import design_from_spec
from slungload.sweep import Study, load, load_study
from slungload.sweep.store import REPORT_FILES, read_manifest

__all__ = ["write_study_report", "summary_text", "KEY_METRICS"]

#: The metrics the summary tabulates: column -> (label, unit).
KEY_METRICS = {
    "rms_position_error_m": ("RMS position error", "m"),
    "max_swing_deg": ("largest swing", "deg"),
    "residual_swing_settled_deg": ("residual swing (settled)", "deg"),
    "slack_time_s": ("slack time", "s"),
    "max_tilt_deg": ("largest tilt", "deg"),
}
_STATS = ("mean", "p5", "p50", "p95")


def _fmt(x: Any) -> str:
    """A cell of a Markdown table: 4 significant digits, text escaped and cut."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    if isinstance(x, float | np.floating):
        return f"{float(x):.4g}"
    text = " ".join(str(x).split())
    text = text if len(text) <= 80 else text[:77] + "..."
    return text.replace("\\", "\\\\").replace("|", "\\|").replace("`", "'")


def _stats(values: Any) -> list[str]:
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return ["-"] * len(_STATS)
    return [_fmt(float(v.mean()))] + [_fmt(float(np.percentile(v, q))) for q in (5, 50, 95)]


def _table(df: Any, by: str | None) -> list[str]:
    groups = [("all runs", df)] if by is None else list(df.groupby(by, sort=False))
    lines = [f"| {by or ''} | metric | runs | " + " | ".join(_STATS) + " |",
             "|---|---|---|" + "---|" * len(_STATS)]
    for level, part in groups:
        for m, (label, unit) in KEY_METRICS.items():
            n = int(np.isfinite(np.asarray(part[m], dtype=float)).sum())
            lines.append(f"| {_fmt(level)} | {label} ({unit}) | {n} | "
                         + " | ".join(_stats(part[m])) + " |")
    return lines


def _failures(df: Any) -> list[str]:
    n = len(df)
    lines = ["| outcome | runs | share |", "|---|---|---|"]
    ended = df["event"].dropna()
    raised = df["error"].dropna()
    ok = n - len(ended) - len(raised)
    lines.append(f"| completed | {ok} | {ok / n:.1%} |" if n else "| completed | 0 | - |")
    for name, count in ended.value_counts().items():
        lines.append(f"| event `{_fmt(name)}` | {count} | {count / n:.1%} |")
    if len(raised):
        first = _fmt(str(raised.iloc[0]))
        lines.append(f"| raised (first: {first}) | {len(raised)} | {len(raised) / n:.1%} |")
    return lines


def summary_text(df: Any, study: Study, figures: list[str] = ()) -> str:
    """The text of ``summary.md``.

    Parameters
    ----------
    df : pandas.DataFrame
        The study's table (:func:`slungload.sweep.load`).
    study : Study
        The study.
    figures : list of str
        Figure files written beside it, to link.

    Returns
    -------
    str
        Markdown.
    """
    out = [f"# Study of `{_fmt(Path(study.scenario).stem)}`: {study.n_runs} runs", "",
           f"Scenario `{_fmt(study.scenario)}`, {study.runs} run(s) per grid cell, seed "
           f"{study.seed}. Factors:", ""]
    for f in study.factors:
        unit = f" ({f.unit})" if f.unit else ""
        out.append(f"- `{_fmt(f.name)}`{unit}: {f.kind} {_fmt(list(f.args))}")
    if not study.factors:
        out.append("- none")
    out += ["", "## Outcomes", "", *_failures(df), ""]
    grids = [f.name for f in study.factors if f.is_grid]
    out += ["## Key metrics", "",
            "Mean, 5th, 50th and 95th percentiles over the runs (runs that raised left out)."
            + (" Each table groups the runs by one grid factor's level." if grids else ""), ""]
    for name in grids:
        out += [f"### By `{_fmt(name)}`", "", *_table(df, name), ""]
    if not grids or study.runs > 1:
        out += ["### All runs", "", *_table(df, None), ""]
    if figures:
        out += ["## Figures", ""] + [f"![{f}]({f})" for f in figures] + [""]
    return "\n".join(out)


def _lengths(df: Any, study: Study) -> tuple[Any, Any] | None:
    """True and design cable lengths (m) of each row, if the study varies either."""
    names = {f.name for f in study.factors if f.is_grid}
    if "shaper.kind" not in names or not names & {"params.cable_length",
                                                  "shaper.design_cable_length"}:
        return None
    if "scenario" in df:
        base = {s: load_scenario(s) for s in df["scenario"].unique()}
        nominal = df["scenario"].map(lambda s: base[s].params.cable_length)
        design0 = df["scenario"].map(lambda s: base[s].controller_params.cable_length)
    else:
        sc = load_scenario(study.scenario)
        nominal = np.full(len(df), sc.params.cable_length)
        design0 = np.full(len(df), sc.controller_params.cable_length)
    true = df["params.cable_length"] if "params.cable_length" in df else nominal
    design = df["shaper.design_cable_length"] if "shaper.design_cable_length" in df \
        else design0
    return np.asarray(true, dtype=float), np.asarray(design, dtype=float)


def _shaper_figure(df: Any, study: Study, path: Path) -> bool:
    lengths = _lengths(df, study)
    if lengths is None or "none" not in set(df["shaper.kind"]):
        return False
    frame = df.assign(_r=np.sqrt(lengths[1] / lengths[0]), _design=lengths[1])
    others = [f.name for f in study.factors if f.is_grid and f.name not in ("shaper.kind",)]
    panels = list(frame["scenario"].unique()) if "scenario" in frame else [None]
    fig, axes = new_figure(1, len(panels), sharex=False,
                           figsize=(5.0 * len(panels) + 1.0, 4.5),
                           title="Residual swing against the frequency ratio: measured "
                                 "(dots) and theory (lines)")
    kinds = [k for k in dict.fromkeys(frame["shaper.kind"]) if k != "none"]
    colors = {k: f"C{i}" for i, k in enumerate(kinds)}
    g = load_scenario(study.scenario).controller_params.g
    for ax, panel in zip(axes, panels, strict=True):
        part = frame if panel is None else frame[frame["scenario"] == panel]
        ref = part[part["shaper.kind"] == "none"].set_index(others)["residual_swing_settled_deg"]
        for kind in kinds:
            mine = part[part["shaper.kind"] == kind].set_index(others)
            ratio = mine["residual_swing_settled_deg"] / ref.reindex(mine.index).to_numpy()
            ax.plot(mine["_r"], ratio, "o", color=colors[kind], ms=4, label=f"{kind} measured")
            shaper = design_from_spec(kind, cable_length=float(mine["_design"].iloc[0]), g=g)
            r, v = sensitivity_curve(shaper, np.linspace(0.0, 2.0, 401))
            ax.plot(r, v, "-", color=colors[kind], lw=1.2, label=f"{kind} theory")
        ax.set_xlim(0.4, 1.6)
        ax.set_ylim(0.0, 1.2)
        ax.set_title(Path(panel).stem if panel is not None else Path(study.scenario).stem)
        style_axes(ax, "frequency ratio ω/ω_design = √(r_design / r)",
                   "residual swing, shaped / unshaped")
    save_figure(fig, path)
    return True


def _monte_carlo_figure(df: Any, study: Study, path: Path) -> bool:
    drawn = [f for f in study.factors if not f.is_grid and f.value_type == "float"]
    if not drawn:
        return False
    grids = [f.name for f in study.factors if f.is_grid]
    by = grids[0] if grids else None
    groups = [(None, df)] if by is None else list(df.groupby(by, sort=False))
    metrics = ["max_swing_deg", "rms_position_error_m"]
    fig, axes = new_figure(2, len(metrics), sharex=False, figsize=(10.0, 7.5),
                           title=f"{study.n_runs} runs: the outcomes' distributions (top) "
                                 f"and against {drawn[0].name} (bottom)")
    for col, m in enumerate(metrics):
        label, unit = KEY_METRICS[m]
        v_all = np.asarray(df[m], dtype=float)
        v_all = v_all[np.isfinite(v_all)]
        bins = np.histogram_bin_edges(v_all, bins=30) if v_all.size else 10
        for i, (level, part) in enumerate(groups):
            name = None if level is None else f"{by} = {_fmt(level)}"
            v = np.asarray(part[m], dtype=float)
            axes[col].hist(v[np.isfinite(v)], bins=bins, alpha=0.55, color=f"C{i}", label=name)
            axes[len(metrics) + col].plot(part[drawn[0].name], part[m], ".", ms=3, color=f"C{i}",
                                          label=name)
        style_axes(axes[col], f"{label} ({unit})", "runs", legend=False)
        style_axes(axes[len(metrics) + col], drawn[0].label, f"{label} ({unit})", legend=False)
        if by is not None:
            axes[col].legend(fontsize="small")
    save_figure(fig, path)
    return True


def write_study_report(folder: str | os.PathLike) -> list[Path]:
    """Write ``summary.md`` and the figures of a finished study into its folder.

    Parameters
    ----------
    folder : str or os.PathLike
        The study's folder (:func:`slungload.sweep.run` with ``out``).

    Returns
    -------
    list of Path
        The files written (each atomically), ``summary.md`` last.
    """
    folder = Path(folder)
    study = load_study(read_manifest(folder)["spec"], quiet=True)
    df = load(folder, columns=[f.name for f in study.factors] + list(KEY_METRICS)
              + ["event", "error"])  # what it shows: a large study's table stays small
    written = []
    summary_name, shaper_name, mc_name = REPORT_FILES
    for name, draw in ((shaper_name, _shaper_figure), (mc_name, _monte_carlo_figure)):
        if draw(df, study, folder / name):
            written.append(folder / name)
    summary = folder / summary_name
    write_atomic(summary, summary_text(df, study, [p.name for p in written]))
    return [*written, summary]
