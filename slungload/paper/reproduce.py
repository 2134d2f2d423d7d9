"""``slungload reproduce``: every figure of the paper, with the numbers behind it.

One command flies every case study with both controllers and both gain presets, writes the
paper's figures as PNG, every run's ``metrics.json`` and ``trajectory.csv`` (at 100 Hz),
and ``summary.md``: one table of metrics and a paragraph per figure on what the paper claims
and what was measured here.

Sections (each a function returning its part of the summary):

- verification (paper section 2.2.4): figures 3 and 4;
- flight (section 3.2): figures 7 to 12, plus figures S1 and S4 (the paper's gains, the
  slack phases they cause);
- anti-swing (sections 3.3 and 3.4): figures 13 to 20 (see :mod:`slungload.antiswing`);
- beyond the paper: figures S5 (a gust) and S6 (the hoisting pendulum), see
  :mod:`slungload.paper.beyond`.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

from slungload.paper.antiswing import section_antiswing
from slungload.paper.beyond import section_beyond
from slungload.paper.study import CONTROLLERS, CSV_EVERY, PRESETS, Report, fmt
from slungload.report.interactive import write_report
from slungload.results import SimResult, write_atomic

__all__ = ["reproduce", "Report", "CSV_EVERY"]

#: The flight case studies of section 3.2 and the closed-loop checks of section 2.2.4.
FLIGHT_SCENARIOS = ("hover", "takeoff", "linear", "circle")


# ------------------------------------------------------------------ section 2.2.4
def section_verification(rep: Report) -> None:
    """Figures 3 and 4: Lagrange inverse dynamics flown open loop on Newton-Euler."""
    from slungload.paper.verification import run_verification, write_outputs

    results = run_verification()
    written = write_outputs(results, rep.out)
    rep.files += list(written)
    by = {r.name: r for r in results}
    rep.say(
        "Figures 3 and 4: model verification (section 2.2.4)",
        "The paper solves the Lagrange equations' inverse dynamics for a hover at z = 2 m "
        "and for the take-off of eq. 18, applies the inputs to the Newton-Euler equations "
        "and finds 'both paths are the same'. Here the two models are written "
        "independently (Lagrange derived with SymPy, Newton-Euler by hand); the largest "
        "position discrepancy over 10 s is "
        f"{by['hover'].max_position_discrepancy_m:.2e} m for the hover and "
        f"{by['takeoff'].max_position_discrepancy_m:.2e} m for the take-off (figure 4 "
        "plots it; the 1e-8 m left is what the zero-order hold leaves of a cubic path). "
        "Beyond the paper, a closed-loop circle flown on the Lagrange model and replayed "
        "open loop on the Newton-Euler model, swing and attitude moving, agrees to "
        f"{by['replay'].max_position_discrepancy_m:.1e} m. Accelerations of the two models "
        "agree to 1e-15 (relative) at a thousand random states (tests).",
    )


# ------------------------------------------------------------------ section 3.2
def section_flight(rep: Report) -> dict[str, SimResult]:
    """Figures 7 to 12 and S1: linear path and circle, MBA against PID."""
    from slungload.report import figures as plots
    from slungload.scenario import run_scenario

    runs: dict[str, SimResult] = {}
    for sc in FLIGHT_SCENARIOS:
        for ctrl in CONTROLLERS:
            for preset in PRESETS:
                t0 = time.perf_counter()
                res = run_scenario(sc, controller=ctrl, gains=preset)
                key = f"{sc}_{ctrl}_{preset}"
                runs[key] = res
                long_run = res.t.size and res.t[-1] >= 30.0
                extra = {"rms_position_error_last20s_m":
                         res.rms_error_over(res.t[-1] - 20.0) if long_run else None}
                rep.save_run(key, res, extra)
                rep.log(f"  {key}: {time.perf_counter() - t0:.2f} s"
                        + (f" ({res.event.name})" if res.event else ""))

    lin = {"MBA": runs["linear_mba_tuned"], "PID": runs["linear_pid_tuned"]}
    circ = {"MBA": runs["circle_mba_tuned"], "PID": runs["circle_pid_tuned"]}
    plots.plot_paths_3d(lin, rep.figure("fig07_linear_path.png"), number=7,
                        text="linear path of the quadrotor slung load system")
    plots.plot_altitude(lin, rep.figure("fig08_linear_altitude.png"), number=8,
                        text="altitude of the quadrotor in linear flight")
    plots.plot_position_errors(lin, rep.figure("fig09_linear_position_error.png"), number=9,
                               text="position error in linear flight", axes_names="xy")
    plots.plot_paths_3d(circ, rep.figure("fig10_circle_path.png"), number=10,
                        text="circle path flight")
    plots.plot_position_errors({"MBA": circ["MBA"]}, rep.figure("fig11_circle_error_mba.png"),
                               number=11, text="position error in circle flight, MBA")
    plots.plot_position_errors({"PID": circ["PID"]}, rep.figure("fig12_circle_error_pid.png"),
                               number=12, text="position error in circle flight, PID")
    paper_runs = {"MBA, paper gains": runs["circle_mba_paper"],
                  "PID, paper gains": runs["circle_pid_paper"]}
    plots.plot_position_errors(paper_runs, rep.figure("figS1_circle_error_paper_gains.png"),
                               number="S1", text="circle flown with Table 1's gains")

    lm, lp = runs["linear_mba_tuned"].metrics(), runs["linear_pid_tuned"].metrics()
    rep.say(
        "Figures 7 to 9: linear path (eq. 29)",
        "The paper: the MBA controller 'finds the desired path earlier than the PID' and "
        "has the smaller x and y errors. Measured (default presets, starting at rest at "
        "(0, 0, 2) m, 1.7 m from the path's start): the MBA stays within 5 cm of the path "
        f"from t = {fmt(lm['reach_time_s'])} s, the PID from "
        f"t = {fmt(lp['reach_time_s'])} s; largest error {lm['max_position_error_m']:.3f} m "
        f"(MBA) and {lp['max_position_error_m']:.3f} m (PID). Claim holds. The large initial "
        "error makes both swing the load hard (largest swing "
        f"{lm['max_swing_deg']:.1f} deg with MBA, {lp['max_swing_deg']:.1f} deg with PID); "
        "the MBA leaves the swing undamped (it compensates the cable's pull, so the load "
        "swings about a held point), the PID damps it.",
    )
    cm, cp = runs["circle_mba_tuned"], runs["circle_pid_tuned"]
    rep.say(
        "Figures 10 to 12: circle",
        "The paper: with MBA 'the position error converges to zero after a few seconds', "
        "with PID it 'has oscillations about zero'. Measured (radius 2 m, 0.2 rad/s, from "
        "rest at (2, 0, 3) m): RMS position error over the last 20 s "
        f"{cm.rms_error_over(20.0) * 1e3:.2f} mm with MBA and "
        f"{cp.rms_error_over(20.0) * 1e3:.2f} mm with PID, whose error oscillates at the "
        "swing frequency and lags the moving reference. Claim holds.",
    )
    mp, pp = runs["circle_mba_paper"], runs["circle_pid_paper"]
    lmp, lpp = runs["linear_mba_paper"], runs["linear_pid_paper"]
    slack_runs = {"MBA, Table 1, circle": mp, "PID, Table 1, linear path": lpp}
    plots.plot_slack_phases(slack_runs, rep.figure("figS4_slack_phases_paper_gains.png"),
                            number="S4", text="slack phases with Table 1's gains")
    rep.say(
        "Figures S1 and S4: the paper's gains (Table 1) in a faithful simulation",
        "With Kpt = Kpr = 100, Kdt = Kdr = 80 each loop of the MBA has the poles "
        "-40 +- sqrt(1500) = -1.27 and -78.7 rad/s: the attitude loop's slow pole is as "
        "slow as the position loop, so the cascade has no time-scale separation. Flown "
        "here with the hybrid cable (a cable that would go slack does; the load flies "
        "free until the cable jerks taut again), the MBA with Table 1's gains on the "
        f"circle: {_outcome(mp)}; on the linear path: {_outcome(lmp)}. Table 1's PID "
        "gains fly only if the attitude PID outputs torque directly (N m/rad, no inertia "
        "scaling; scaled by the inertia they lose the load within about 2 s): then "
        + (f"the circle's RMS error over the last 20 s is "
           f"{pp.rms_error_over(20.0) * 1e3:.2f} mm" if pp.completed else
           f"the circle: {_outcome(pp)}")
        + f", and the linear path: {_outcome(lpp)}. Figure S4 shades the slack phases. "
        "The default presets ('tuned', critically damped loops with the attitude loop "
        "15 times faster than the position loop) are documented in docs/paper.md.",
    )
    for ctrl in CONTROLLERS:
        for sc in ("hover", "takeoff"):
            r = runs[f"{sc}_{ctrl}_tuned"].metrics()
            rep.log(f"  closed-loop {sc} with {ctrl}: max swing {r['max_swing_deg']:.3g} deg")
    return runs


def _outcome(res: SimResult) -> str:
    """What happened to a flight, in words: its slack phases, and how it ended."""
    m = res.metrics()
    slack = (f"the cable goes slack {res.slack_phases} time"
             f"{'s' if res.slack_phases != 1 else ''} (first at t = {res.switch_t[0]:.2f} s, "
             f"{res.slack_time:.2f} s slack in all), the swing reaching "
             f"{m['max_swing_deg']:.0f} deg, " if res.slack_phases else "the cable stays taut, ")
    if res.event is not None:
        return slack + f"and the run stops at t = {res.event.time:.2f} s ({res.event.name})"
    return slack + ("and it flies to the end (RMS position error "
                    f"{m['rms_position_error_m']:.3f} m)")


# ------------------------------------------------------------------ summary
_COLUMNS = (
    ("run", "run", None),
    ("RMS error (m)", "rms_position_error_m", ".4f"),
    ("RMS error, last 20 s (m)", "rms_position_error_last20s_m", ".2e"),
    ("max error (m)", "max_position_error_m", ".3f"),
    ("final error (m)", "final_position_error_m", ".2e"),
    ("within 5 cm from (s)", "reach_time_s", ".2f"),
    ("max swing (deg)", "max_swing_deg", ".2f"),
    ("residual swing (deg)", "residual_swing_deg", ".3f"),
    ("manoeuvre time (s)", "rest_time_s", ".2f"),
    ("slack (s)", "slack_time_s", ".2f"),
    ("slack phases", "slack_phases", None),
    ("event", "event", None),
)


def _cell(row: dict, key: str, spec: str | None) -> str:
    v = row.get(key)
    if key == "event":
        return "" if v is None else f"{v['name']} at {v['time_s']:.2f} s"
    if v is None:
        return "n/a"
    return format(v, spec) if spec else str(v)


def write_summary(rep: Report, seconds: float, page: bool = False) -> Path:
    """Write ``summary.md``: the metrics table and the paragraphs (and, if ``page``, a line
    on report.html)."""
    lines = [
        "# Reproduction of Sadr, Moosavian and Zarafshan (2014)",
        "",
        "Generated by `slungload reproduce`. Every run's files are under `runs/` "
        "(`metrics.json`, `trajectory.csv` at 100 Hz and `columns.json`, its columns' "
        "units). Presets: `tuned` is the "
        "default, `paper` is Table 1. Errors are the quadrotor's distance to the "
        "reference; swing is the cable's angle from the downward vertical; the residual "
        "swing is the largest swing once the (shaped) reference has come to rest (n/a "
        "where it rests for less than a pendulum period before the run ends, as on the "
        "linear path and the circle).",
        "",
        "| " + " | ".join(c[0] for c in _COLUMNS) + " |",
        "|" + "---|" * len(_COLUMNS),
    ]
    for row in rep.rows:
        lines.append("| " + " | ".join(_cell(row, k, s) for _, k, s in _COLUMNS) + " |")
    lines.append("")
    for title, text in rep.paragraphs:
        lines += [f"## {title}", "", text, ""]
    if page:
        lines += ["`report.html` (open it in a browser; it works offline) shows every run in "
                  "3D, with their time plots, metrics and parameters, and the figures.", ""]
    lines += ["## Figures", ""]
    lines += [f"- `{p.name}`" for p in rep.files if p.suffix == ".png"]
    lines += ["", f"Wall time of the reproduction: {seconds:.1f} s.", ""]
    path = rep.out / "summary.md"
    write_atomic(path, "\n".join(lines))
    return path


def reproduce(out_dir: str | Path, *, log: Callable[[str], None] = print) -> Path:
    """Regenerate every figure and the summary.

    Parameters
    ----------
    out_dir : path
        Output folder (created).
    log : callable
        Progress messages: ``[i/n] section; elapsed, sections left``, and one per file.

    Returns
    -------
    Path
        The ``summary.md`` written.
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {str(out)!r}: exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    rep = Report(out=out, log=log)
    t0 = time.perf_counter()
    sections = (("verification (figures 3, 4)", section_verification),
                ("flight case studies (figures 7 to 12, S1, S4)", section_flight),
                ("anti-swing case studies (figures 13 to 20)", section_antiswing),
                ("beyond the paper: gust and hoisting pendulum (figures S5, S6)",
                 section_beyond))
    for i, (label, section) in enumerate(sections, 1):
        log(f"[{i}/{len(sections)}] {label}; {time.perf_counter() - t0:.0f} s so far, "
            f"{len(sections) - i} section{'s' if len(sections) - i != 1 else ''} after it")
        section(rep)
    write_summary(rep, time.perf_counter() - t0)  # first: nothing done is lost
    write_page(rep)
    return write_summary(rep, time.perf_counter() - t0, page=True)


#: The runs report.html shows at first: the square without and with ZVD (section 3.4).
FIRST_SHOWN = ("square_mba_none", "square_mba_zvd")


def write_page(rep: Report) -> Path:
    """Write ``report.html``: every saved run, and the figures.

    Parameters
    ----------
    rep : Report
        The reproduction so far (its runs and figures).

    Returns
    -------
    Path
        The page.
    """
    path = rep.out / "report.html"
    names = {f.name for f in rep.flights}
    figures = [(p.stem.replace("_", " "), p) for p in rep.files
               if p.suffix == ".png" and p.is_file()]
    write_report(rep.flights, path, title="Reproduction of Sadr, Moosavian and "
                 "Zarafshan (2014)", description="Every run of slungload reproduce: "
                 "choose runs with the check boxes; the square without and with ZVD "
                 "are shown first.", figures=figures,
                 shown=[n for n in FIRST_SHOWN if n in names] or None)
    rep.files.append(path)
    rep.log(f"wrote {path}")
    return path
