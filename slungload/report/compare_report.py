"""The controller comparison's files: its runs, its table and its figure.

- ``runs.csv``: one row per run (:func:`slungload.sweep.compare.compare`).
- ``comparison.md``: one line per case, controller and shaper
  (:func:`slungload.sweep.compare.comparison_table`): the quadrotor's and the load's RMS
  position errors, the largest and the RMS swing, the swing's settle time (below 1 deg
  for a pendulum period at least; "never" when no run of the line settled before its
  end, "no rest" when the reference never comes to rest, as on the circle, so that there
  is nothing to count from; the text under the title says so), the slack
  time and the control effort (RMS thrust change from hover, RMS torque).
- ``comparison.png``: per case, each controller's largest swing, the load's RMS
  position error and the swing's settle time, unshaped and with ZVD.

Each file is written to a temporary file and renamed (nothing half-written).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.patches import Patch

from slungload.report.style import new_figure, save_figure, style_axes
from slungload.results import replace_atomically, write_atomic
from slungload.sweep.compare import CASES, HOVER_CASES, comparison_table

__all__ = ["write_comparison", "comparison_text", "FILES", "NEVER", "NO_REST"]

#: The settle-time cells that hold no time: no run of the line settled before its end,
#: and a reference that never comes to rest (nothing to count from).
NEVER = "never"
NO_REST = "no rest"

#: The files :func:`write_comparison` writes, in order.
FILES = ("runs.csv", "comparison.png", "comparison.md")

_COLUMNS = (  # table column -> (header, format)
    ("rms_position_error_m", "RMS error, quadrotor (m)", "{:.4f}"),
    ("rms_load_position_error_m", "RMS error, load (m)", "{:.4f}"),
    ("max_swing_deg", "largest swing (deg)", "{:.2f}"),
    ("rms_swing_deg", "RMS swing (deg)", "{:.2f}"),
    ("swing_settle_time_s", "swing settles (s)", "{:.2f}"),
    ("slack_time_s", "slack (s)", "{:.3f}"),
    ("rms_thrust_change_N", "RMS thrust change (N)", "{:.3f}"),
    ("rms_torque_Nm", "RMS torque (N m)", "{:.4f}"),
)


def _cell(line: Any, key: str, fmt: str) -> str:
    v = line[key]
    if key == "swing_settle_time_s":
        if not line["rests"]:
            return NO_REST  # the reference never rests: nothing to count from
        if line["settled"] == 0:
            return NEVER
        text = fmt.format(v)
        return text if line["settled"] == line["runs"] else f"{text} ({line['settled']} of " \
            f"{line['runs']})"
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return fmt.format(v)


def comparison_text(runs: Any) -> str:
    """The Markdown of ``comparison.md``.

    Parameters
    ----------
    runs : pandas.DataFrame
        The runs' table (:func:`slungload.sweep.compare.compare`).

    Returns
    -------
    str
        A title, how the cases were flown, and the table.
    """
    return _text(runs, comparison_table(runs))


def _text(runs: Any, table: Any) -> str:
    n_seeds = int(runs.loc[runs["case"] == "turbulence", "seed"].nunique()) \
        if "turbulence" in set(runs["case"]) else 0
    lines = [
        "# Controllers compared on the same disturbances",
        "",
        f"{len(runs)} runs. Every controller flies each case; the moving cases unshaped "
        "and with ZVD designed for the nominal cable. A hover's reference does not move, "
        "so shaping leaves it as it is: its cases are flown unshaped only."
        + (f" The turbulence case is flown with {n_seeds} seeds; its line gives the means."
           if n_seeds else ""),
        "",
        "The swing settles when it stays below 1 deg, counted from the end of the "
        "manoeuvre or of the last transient disturbance, and seen calm for a pendulum "
        "period; in steady turbulence it never rests. In that column, \"never\": no run "
        "of the line stayed below 1 deg for a pendulum period before its end; \"no "
        "rest\": the reference never comes to rest (the circle), so there is nothing to "
        "count from. \"-\" elsewhere: a metric that does not apply. Control effort: the "
        "RMS of the thrust's change from hover, and of the body torque.",
        "",
        "| case | controller | shaper | " + " | ".join(h for _, h, _ in _COLUMNS)
        + " | ended early |",
        "|---|---|---|" + "---|" * (len(_COLUMNS) + 1),
    ]
    for _, line in table.iterrows():
        cells = [_cell(line, k, f) for k, _, f in _COLUMNS]
        lines.append(f"| {line['case']} | {line['controller']} | {line['shaper']} | "
                     + " | ".join(cells) + f" | {line['events']} of {line['runs']} |")
    return "\n".join(lines) + "\n"


_ROWS = (("max_swing_deg", "largest swing (deg)"),
         ("rms_load_position_error_m", "RMS load error (m)"),
         ("swing_settle_time_s", "swing settles (s)"))


def _figure(table: Any, path: Path) -> None:
    cases = [c for c in CASES if c in set(table["case"])] + sorted(
        set(table["case"]) - set(CASES))
    ctrls = list(dict.fromkeys(table["controller"]))
    fig, axes = new_figure(len(_ROWS), len(cases), figsize=(2.7 * len(cases), 8.5),
                           sharex=False)
    grid = np.array(axes).reshape(len(_ROWS), len(cases))
    width = 0.38
    x = np.arange(len(ctrls))
    for j, case in enumerate(cases):
        for i, (key, label) in enumerate(_ROWS):
            ax = grid[i, j]
            missing: list[tuple[float, str]] = []
            for k, shaper in enumerate(("none", "zvd")):
                sel = table[(table["case"] == case) & (table["shaper"] == shaper)]
                if sel.empty:
                    continue
                lines = [sel[sel["controller"] == c] for c in ctrls]
                vals = np.array([float(ln[key].iloc[0]) if len(ln) else np.nan
                                 for ln in lines])
                off = (k - 0.5) * width if case not in HOVER_CASES else 0.0
                ax.bar(x + off, vals, width, hatch=None if shaper == "none" else "//",
                       color=f"C{k}", alpha=0.85)
                if key == "swing_settle_time_s":
                    missing.extend((xi, NEVER if ln["rests"].iloc[0] else NO_REST)
                                   for xi, ln in zip(x + off, lines, strict=True)
                                   if len(ln) and not np.isfinite(float(ln[key].iloc[0])))
            if key == "swing_settle_time_s" and missing:  # say why a bar is missing
                if len(missing) == len(ctrls) * (1 if case in HOVER_CASES else 2):
                    text = ("never below 1 deg" if missing[0][1] == NEVER
                            else "no rest before the end")
                    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center")
                    ax.set_yticks([])
                else:
                    top = ax.get_ylim()[1]
                    for xi, text in missing:
                        ax.text(xi, 0.03 * top, text, rotation=90, ha="center",
                                va="bottom", fontsize=9)
            ax.set_xticks(x, ctrls, rotation=30, ha="right")
            style_axes(ax, None, label if j == 0 else None, legend=False)
            if i == 0:
                ax.set_title(case)
    handles = [Patch(facecolor="C0", alpha=0.85, label="unshaped"),
               Patch(facecolor="C1", alpha=0.85, hatch="//", label="ZVD")]
    # beside the panels, not over a bar
    fig.legend(handles=handles, loc="outside lower center", ncols=2)
    fig.suptitle("Controllers compared: each case, unshaped and with ZVD "
                 "(hover cases unshaped only)")
    save_figure(fig, path)


def write_comparison(runs: Any, folder: str | os.PathLike) -> list[Path]:
    """Write :data:`FILES` into a folder.

    Parameters
    ----------
    runs : pandas.DataFrame
        The runs' table (:func:`slungload.sweep.compare.compare`).
    folder : str or os.PathLike
        Where; created if missing (its parent must exist).

    Returns
    -------
    list of Path
        The files written, ``comparison.md`` last.
    """
    folder = Path(folder)
    folder.mkdir(exist_ok=True)
    csv_name, png_name, md_name = FILES
    plain = runs.drop(columns=[c for c in ("trajectory",) if c in runs.columns])
    replace_atomically(folder / csv_name, lambda tmp: plain.to_csv(tmp, index=False))
    table = comparison_table(runs)
    _figure(table, folder / png_name)
    write_atomic(folder / md_name, _text(runs, table))
    return [folder / n for n in FILES]
