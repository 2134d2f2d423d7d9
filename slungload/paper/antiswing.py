"""The paper's anti-swing case studies (sections 3.3 and 3.4, figures 13 to 20).

Line-curve-line and square, each flown by the default model-based controller with and
without input shaping. The shapers are designed for sqrt(g / r) (eq. 33), the paper's
choice, and, beyond the paper, for the swing mode identified from the linearised closed
loop (:mod:`slungload.analysis`).

Metrics per run: largest swing, residual swing once the reference has come to rest (the
CONVENTIONS.md definition) and once the vehicle has settled too (5 s later), RMS tracking
error, and the time the shaper adds to the manoeuvre (its duration).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from slungload.paper.study import CONTROLLERS
from slungload.params import Params

if TYPE_CHECKING:  # pragma: no cover
    from slungload.paper.study import Report
    from slungload.results import SimResult

__all__ = ["section_antiswing", "ANTISWING_SCENARIOS", "COMPARED_SHAPERS", "shaper_study"]

ANTISWING_SCENARIOS = ("line_curve_line", "square")
#: Shapers flown in the study (designed for sqrt(g / r)).
COMPARED_SHAPERS = ("zv", "zvd", "ei", "ei2")


def _ratio(a: float | None, b: float | None) -> float | None:
    if a is None or b is None or b == 0.0:
        return None
    return 100.0 * a / b


def shaper_study(scenario: str, controller: str = "mba",
                 shapers: tuple[str, ...] = COMPARED_SHAPERS,
                 params: Params | None = None) -> dict[str, SimResult]:
    """Fly a scenario without shaping and with each shaper.

    Parameters
    ----------
    scenario : str
        Built-in scenario name or TOML path.
    controller : str
        A registered controller name (``"mba"``, ``"pid"``).
    shapers : tuple of str
        Shaper names (options allowed).
    params : Params, optional
        Plant parameters (the plant only: the controller keeps the scenario's model);
        default the scenario's.

    Returns
    -------
    dict of str to SimResult
        ``"none"`` and each shaper name.
    """
    from slungload.scenario import run_scenario

    out = {"none": run_scenario(scenario, controller=controller, shaper="none", params=params)}
    for name in shapers:
        out[name] = run_scenario(scenario, controller=controller, shaper=name, params=params)
    return out


def section_antiswing(rep: Report) -> None:
    """Figures 13 to 20 and S2, S3, with the metrics table rows and the paragraphs.

    Flies the anti-swing scenarios with and without shaping (and with shapers tuned to
    the identified closed-loop swing mode) and writes everything through ``rep``.

    Parameters
    ----------
    rep : Report
        The reproduction being written: receives the figures, each run's files and table
        row, and the paragraphs.
    """
    from slungload.report import figures as plots
    from slungload.scenario import run_scenario
    from slungload.shaping import design

    p = Params.sadr2014()
    w0 = p.pendulum_frequency

    # ---- figures 13 and 14: the idea of input shaping
    zv = design("zv", cable_length=p.cable_length)
    _figure13(rep.figure("fig13_two_impulses.png"), zv, w0)
    _figure14(rep.figure("fig14_shaping_a_step.png"), zv)

    # ---- figures 15 to 20: the two manoeuvres, with and without shaping
    studies: dict[str, dict[str, SimResult]] = {}
    for sc in ANTISWING_SCENARIOS:
        runs = shaper_study(sc)
        studies[sc] = runs
        for name, res in runs.items():
            rep.save_run(f"{sc}_mba_{name}", res, _extras(res, runs["none"]))
    lcl, sq = studies["line_curve_line"], studies["square"]
    both = {"without shaper": lcl["none"], "with ZVD": lcl["zvd"]}
    plots.plot_paths_3d({"MBA with ZVD": lcl["zvd"]}, rep.figure("fig15_lcl_with_zvd.png"),
                        number=15, text="3D flight with input shaping", show_load=True)
    plots.plot_paths_3d({"MBA without shaper": lcl["none"]},
                        rep.figure("fig16_lcl_without_shaper.png"), number=16,
                        text="3D flight without input shaping", show_load=True)
    plots.plot_position_errors(both, rep.figure("fig17_lcl_position_error.png"), number=17,
                               text="position error without / with ZVD", axes_names="xy")
    plots.plot_paths_3d({"MBA with ZVD": sq["zvd"]}, rep.figure("fig18_square_with_zvd.png"),
                        number=18, text="square path with input shaping", show_load=True)
    plots.plot_paths_3d({"MBA without shaper": sq["none"]},
                        rep.figure("fig19_square_without_shaper.png"), number=19,
                        text="square path without input shaping", show_load=True)
    plots.plot_position_errors({"with ZVD": sq["zvd"]},
                               rep.figure("fig20_square_position_error.png"), number=20,
                               text="position error with input shaping", axes_names="xy")
    for sc, runs in studies.items():
        plots.plot_swing({k: v for k, v in runs.items() if k in ("none", "zvd", "ei")},
                         rep.figure(f"figS2_{sc}_swing.png"), number="S2",
                         text=f"load swing, {sc.replace('_', '-')}",
                         rest_time=runs["none"].rest_time)
    from slungload.report.shaper_figures import write_sensitivity_plot

    sens = [(k, design(k, cable_length=p.cable_length)) for k in ("zv", "mzv", "zvd", "zvdd",
                                                                  "ei", "ei2", "ei3")]
    write_sensitivity_plot(rep.figure("figS3_shaper_sensitivity.png"), sens)

    # ---- beyond the paper: shapers tuned to the identified closed-loop swing mode
    cl_lines = []
    for ctrl in CONTROLLERS:
        line = ""
        for sc in ANTISWING_SCENARIOS:
            if ctrl == "mba":  # flown and saved in the study above
                base, pend = studies[sc]["none"], studies[sc]["zvd"]
                new = {}
            else:
                base = run_scenario(sc, controller=ctrl, shaper="none")
                pend = run_scenario(sc, controller=ctrl, shaper="zvd")
                new = {"none": base, "zvd": pend}
            tuned = run_scenario(sc, controller=ctrl, shaper="zvd",
                                 shaper_tuning="closed-loop")
            new["zvd_closed_loop"] = tuned
            mode = tuned.info["identified_swing_mode"]
            w, zeta = mode["frequency_rad_s"], mode["damping"]
            for name, res in new.items():
                rep.save_run(f"{sc}_{ctrl}_{name}", res, _extras(res, base))
            mb, mp, mt = (r.metrics() for r in (base, pend, tuned))
            if not line:
                line = (f"{ctrl.upper()}: identified swing mode {w:.4f} rad/s "
                        f"({100 * (w / w0 - 1):+.1f} % from sqrt(g / r) = {w0:.4f}), "
                        f"damping {zeta:.3f}.")
            line += (f" {sc.replace('_', '-')}: settled residual swing "
                     f"{_pct(mb['residual_swing_settled_deg'])} deg unshaped, "
                     f"{_pct(mp['residual_swing_settled_deg'])} deg with ZVD at "
                     f"sqrt(g / r), {_pct(mt['residual_swing_settled_deg'])} deg with ZVD "
                     "at the identified mode;")
        cl_lines.append(line.rstrip(";") + ".")

    # ---- paragraphs
    def pct_line(runs: dict[str, SimResult], key: str) -> str:
        base = runs["none"].metrics()[key]
        parts = []
        for name in COMPARED_SHAPERS:
            r = _ratio(runs[name].metrics()[key], base)
            parts.append(f"{name.upper()} {_pct(r)} %")
        return ", ".join(parts)

    for sc, runs in studies.items():
        m0, mz = runs["none"].metrics(), runs["zvd"].metrics()
        rep.say(
            f"Anti-swing, {sc.replace('_', '-')} (figures "
            + ("15 to 17" if sc == "line_curve_line" else "18 to 20") + ")",
            "The paper: the ZVD shaper 'can effectively cancel the oscillation of the "
            "suspended load', at the price of a longer manoeuvre. Measured with the default "
            f"MBA: largest swing {m0['max_swing_deg']:.2f} deg without shaping, "
            f"{mz['max_swing_deg']:.2f} deg with ZVD; residual swing once the reference is at "
            f"rest {m0['residual_swing_deg']:.3f} -> {mz['residual_swing_deg']:.3f} deg; "
            "once the vehicle has settled too (5 s later) "
            f"{m0['residual_swing_settled_deg']:.3f} -> "
            f"{mz['residual_swing_settled_deg']:.3f} deg. Residual swing with each shaper, "
            "in % of the unshaped one, at rest: " + pct_line(runs, "residual_swing_deg")
            + "; settled: " + pct_line(runs, "residual_swing_settled_deg")
            + f". ZVD adds {runs['zvd'].info['shaper']['times'][-1]:.3f} s to the "
            f"manoeuvre; RMS tracking error {m0['rms_position_error_m']:.4f} m without, "
            f"{mz['rms_position_error_m']:.4f} m with ZVD (the error against the shaped "
            "reference).",
        )
    rep.say(
        "Why the residual right at rest is not smaller",
        "The reference of these paths has velocity steps (corners, start and stop), which "
        "no vehicle follows exactly: the position loop lags each step by about 2 / w_pos "
        "= 1 s. The residual swing 'after the reference has come to rest' therefore still "
        "contains the swing forced by the vehicle's own last deceleration, about the last "
        "shaper impulse's share of an unshaped stop; a second or two later that forced part "
        "is gone and only the free swing remains (the 'settled' numbers). The superposition "
        "of the unshaped run's swing, delayed and weighted by the shaper's impulses, "
        "predicts the shaped run's swing to within 2 % of its largest value (a test "
        "checks it): the closed loop is linear "
        "enough for shaping theory, the limit is the definition of 'residual'. The "
        "square's 6 s sides are almost exactly 3 pendulum periods (2.006 s), so even "
        "unshaped its corners nearly cancel each other's swing once it has settled.",
    )
    if cl_lines:
        rep.say("Beyond the paper: shapers tuned to the closed loop", " ".join(cl_lines))


def _pct(x: float | None) -> str:
    return "n/a" if x is None else f"{x:.3g}"


def _extras(res: SimResult, base: SimResult) -> dict:
    m, b = res.metrics(), base.metrics()
    sh = res.info.get("shaper")
    return {
        "shaper_time_added_s": 0.0 if sh is None else sh["times"][-1],
        "residual_swing_pct_of_unshaped": _ratio(m["residual_swing_deg"],
                                                 b["residual_swing_deg"]),
        "residual_swing_settled_pct_of_unshaped": _ratio(m["residual_swing_settled_deg"],
                                                         b["residual_swing_settled_deg"]),
    }


def _figure13(path, zv, w: float) -> None:  # noqa: ANN001
    """Paper figure 13: the response to two impulses, the second cancelling the first."""
    from slungload.report import figures as plots

    t = np.linspace(0.0, 4.0 * 2 * np.pi / w, 2000)
    fig, (ax,) = plots.new_figure(1, 1, title=plots.paper_title(
        13, "response of an undamped mode to two impulses (ZV timing)"))
    A1, A2 = zv.amplitudes
    t2 = zv.times[1]
    r1 = A1 * np.sin(w * t)
    r2 = np.where(t >= t2, A2 * np.sin(w * (t - t2)), 0.0)
    ax.plot(t, r1, label=f"response to impulse 1 ({A1:.2f} at 0 s)", linestyle="--")
    ax.plot(t, r2, label=f"response to impulse 2 ({A2:.2f} at {t2:.3f} s)", linestyle="--")
    ax.plot(t, r1 + r2, label="total response", color="k", linewidth=2.0)
    plots.style_axes(ax, "t (s)", "response (per unit impulse)")
    plots.save_figure(fig, path)


def _figure14(path, zv) -> None:  # noqa: ANN001
    """Paper figure 14: a step command convolved with the ZV shaper's impulses."""
    from slungload.report import figures as plots

    t = np.linspace(-0.5, 3.0, 1400)
    fig, axes = plots.new_figure(3, 1, title=plots.paper_title(
        14, "input shaping process with the ZV shaper"))
    axes[0].plot(t, (t >= 0).astype(float), color="tab:blue", label="command (unit step)")
    axes[1].stem(zv.times, zv.amplitudes, basefmt=" ", label="ZV impulses")
    shaped = sum(A * (t >= ti) for ti, A in zip(zv.times, zv.amplitudes, strict=True))
    axes[2].plot(t, shaped, color="tab:green", label="shaped command")
    for ax, lab in zip(axes, ("command", "impulse amplitude", "shaped command"), strict=True):
        plots.style_axes(ax, "t (s)" if ax is axes[-1] else None, lab)
    plots.save_figure(fig, path)
