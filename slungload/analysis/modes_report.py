"""A Markdown report of the closed-loop modes at hover, for ``slungload modes``."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from slungload.analysis.modes import ClosedLoopModes, Mode, closed_loop_modes
from slungload.analysis.poles import loop_poles
from slungload.control.registry import CONTROLLERS, controller_class, make_gains
from slungload.params import Params

__all__ = ["report", "analyse", "presets"]


def _fmt_root(r: complex) -> str:
    r = complex(r)
    if abs(r.imag) <= 1e-9 * abs(r):
        return f"{r.real:.4g}"
    return f"{r.real:.4g}{'+' if r.imag > 0 else '-'}{abs(r.imag):.4g}j"


def _fmt_roots(axes: list[np.ndarray], labels: str) -> str:
    texts = [", ".join(_fmt_root(r) for r in a) for a in axes]
    if all(t == texts[0] for t in texts):
        return texts[0]
    groups: dict[str, list[str]] = {}
    for lab, t in zip(labels, texts, strict=True):
        groups.setdefault(t, []).append(lab)
    return "; ".join(f"{''.join(v)}: {t}" for t, v in groups.items())


def _one_of_each_pair(modes: list[Mode]) -> list[Mode]:
    """The modes with Im s >= 0: one of each conjugate pair."""
    return [m for m in modes if m.s.imag >= -1e-6 * abs(m.s)]


def _dominant(m: Mode) -> str:
    return ", ".join(f"{n} {v:.2f}" for n, v in m.dominant)


def _stability_text(cm: ClosedLoopModes) -> str:
    unst = cm.unstable_modes()
    marg = cm.marginal_modes()
    if unst:
        return f"**no** ({len(unst)} eigenvalues abs(z) > 1)"
    if marg:
        return f"marginal ({len(marg)} eigenvalues abs(z) = 1)"
    return "yes"


def analyse(params: Params, ctrl: str, gname: str, model: str, dt: float) -> dict:
    """The closed-loop modes and the designed loop poles of a registered controller.

    Parameters
    ----------
    params : Params
        The plant (and the controller's model of it).
    ctrl : str
        A registered controller name.
    gname : str
        A gains preset of that controller.
    model : str
        A registered plant model.
    dt : float
        Control period (s).

    Returns
    -------
    dict
        ``"modes"``: :class:`ClosedLoopModes`; ``"poles"``: the :func:`loop_poles`
        dict, or None for a controller whose loops have no closed form here.
    """
    cm = closed_loop_modes(params, ctrl, gname, dt=dt, model=model)
    try:
        poles = loop_poles(make_gains(ctrl, gname), params)
    except ValueError:
        poles = None
    return {"modes": cm, "poles": poles}


def presets(ctrl: str) -> tuple[str, ...]:
    """The gains presets of a registered controller.

    Parameters
    ----------
    ctrl : str
        A registered controller name.

    Returns
    -------
    tuple of str
        Its preset names (``"tuned"`` first).
    """
    return tuple(controller_class(ctrl).gains_class.PRESETS)


def report(
    params: Params | None = None,
    *,
    controllers: Sequence[str] = tuple(CONTROLLERS),
    gains: Sequence[str] | None = None,
    model: str = "newton_euler",
    dt: float = 1e-3,
    list_modes: bool = False,
) -> str:
    """A Markdown report of the closed-loop modes at hover for controllers and presets.

    Parameters
    ----------
    params : Params, optional
        The plant; default the paper's.
    controllers : sequence of str
        Registered controller names (default all).
        Controllers to analyse.
    gains : sequence of str, optional
        Gain presets to analyse; default every preset of each controller.
    model : {"newton_euler", "lagrange"}
        The plant model.
    dt : float
        Control period (s).
    list_modes : bool
        Also list every mode of each closed loop.

    Returns
    -------
    str
        Markdown: a table per (controller, gains) of stability, the largest Re(s) (1/s),
        the x-z swing's w_n (rad/s) and zeta and their ratios to sqrt(g / r) and to
        sqrt(g (m + m_L) / (m r)), the designed loop poles (1/s); then the marginal and
        growing modes.
    """
    p = params if params is not None else Params.sadr2014()
    wp, wf = p.pendulum_frequency, p.free_swing_frequency
    lines = [
        "# Closed-loop modes at hover",
        "",
        f"Sampled closed loop (dt = {dt:g} s, zero-order hold, {model} model) linearized at "
        f"hover; s = log(z) / dt. Pendulum sqrt(g / r) = {wp:.4f} rad/s; free-vehicle swing "
        f"sqrt(g (m + m_L) / (m r)) = {wf:.4f} rad/s. The swing is the x-z plane's mode "
        "with most of its weight on the cable (a zeta below 0 would mean it grows); '-' "
        "where no oscillatory mode has a twentieth of its weight on the cable (a "
        "controller that holds the load under the quadrotor). Designed poles: each loop "
        "on its own, roots of s^2 + Kd s + Kp (the MBA's position loop, the quadrotor's; "
        "for swing_damping without its swing feedback; for geometric the load's, without "
        "its integral) or s^3 + Kd s^2 + Kp s + Ki (PID; perfect attitude for the "
        "position loop); '-' for a controller with one gain on the whole state (lqr).",
        "",
        "| controller | gains | stable | max Re(s) (1/s) | swing w_n (rad/s) | swing zeta "
        "| w_n / sqrt(g/r) | w_n / w_free | position poles (1/s) | attitude poles (1/s) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    notes: list[str] = []
    details: list[str] = []
    for ctrl in controllers:
        for gname in gains if gains is not None else presets(ctrl):
            a = analyse(p, ctrl, gname, model, dt)
            cm: ClosedLoopModes = a["modes"]
            sw = cm.swing_modes()
            xz = sw.get("x-z")
            if xz is not None:
                swing = (f"{xz.frequency:.4f} | {xz.damping:.4g} | {xz.frequency / wp:.4f} | "
                         f"{xz.frequency / wf:.4f}")
                yz = sw.get("y-z")
                if yz is None or abs(yz.frequency - xz.frequency) > 1e-6 * xz.frequency:
                    notes.append(f"- {ctrl}/{gname}: the y-z swing differs from the x-z one "
                                 f"({'none' if yz is None else f'{yz.frequency:.6g} rad/s'}).")
            else:
                swing = "- | - | - | -"
            poles = a["poles"]
            pos = "-" if poles is None else _fmt_roots(poles["position"], "xyz")
            att = "-" if poles is None else _fmt_roots(poles["attitude"], "rpy")
            lines.append(f"| {ctrl} | {gname} | {_stability_text(cm)} | "
                         f"{cm.max_real_s:.4g} | {swing} | {pos} | {att} |")
            for kind, ms in (("growing", cm.unstable_modes()),
                             ("marginal", cm.marginal_modes())):
                for m in _one_of_each_pair(ms):
                    notes.append(f"- {ctrl}/{gname}: {kind} mode s = {_fmt_root(m.s)} 1/s "
                                 f"(abs(z) - 1 = {abs(m.z) - 1:.2e}; {_dominant(m)})")
            if list_modes:
                details += ["", f"## {ctrl} / {gname}: all modes", "",
                            "| s (1/s) | abs(z) | w_n (rad/s) | zeta | dominant states |",
                            "|---|---|---|---|---|"]
                for m in _one_of_each_pair(cm.modes()):
                    details.append(f"| {_fmt_root(m.s)} | {abs(m.z):.9f} | {m.frequency:.4g} "
                                   f"| {m.damping:.4g} | {_dominant(m)} |")
    if notes:
        lines += ["", "Notes (marginal: abs(z) within 1e-9 of 1; the swing is the x-z "
                      "plane's, the y-z one agrees unless noted):", "", *notes]
    return "\n".join(lines + details) + "\n"
