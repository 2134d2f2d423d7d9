"""Beyond the paper: the gust response and the hoisting pendulum (figures S5 and S6).

- **Gust** (figure S5): the built-in ``gust`` scenario (hover through a 4 m/s 1-cosine gust,
  a load with drag) flown by both controllers: the swing, the position error and the
  wind against time.
- **Hoisting pendulum** (figure S6): the physics of a winch on its own, the quadrotor held
  (a 10 t body at its hover thrust, so that the pivot does not move) while the winch
  hauls a swinging load in from 2 m to 1 m over 60 s. For a slow change a pendulum keeps
  its adiabatic invariant ``E / omega`` (``omega = sqrt(g / r)``): the swing's energy
  grows as ``r^(-1/2)`` and its angle as ``r^(-3/4)``. :func:`hoisting_pendulum` flies it
  and :func:`adiabatic_invariant` measures it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from slungload.models.state import ALPHA, N_STATE_WINCH, R
from slungload.models.winch_servo import Winch
from slungload.paper.study import CONTROLLERS
from slungload.params import Params

if TYPE_CHECKING:  # pragma: no cover
    from slungload.paper.study import Report
    from slungload.results import SimResult

__all__ = ["section_beyond", "hoisting_pendulum", "adiabatic_invariant", "HOIST"]

#: The hoisting experiment: lengths (m), the move's start and end (s), the run's length
#: (s), the initial swing (rad) and the control period (s).
HOIST = {"r0": 2.0, "r1": 1.0, "start": 5.0, "end": 65.0, "duration": 75.0, "alpha0": 0.08,
         "dt": 2e-3}


def hoisting_pendulum() -> SimResult:
    """Fly the hoisting experiment (:data:`HOIST`; see the module).

    Returns
    -------
    SimResult
        The flight of the Newton-Euler 9-DOF model: the quadrotor (10 t, so held) under
        its constant hover thrust, the load swinging in the y-z plane.
    """
    from slungload.sim import simulate

    h = HOIST
    p = Params.sadr2014(m=1e4, inertia=(1e4, 1e4, 1e4), rotor_speed_max=1e6, k_l=0.0,
                        k_r=0.0)
    y0 = np.zeros(N_STATE_WINCH)
    y0[2], y0[ALPHA], y0[R] = 5.0, h["alpha0"], h["r0"]
    winch = Winch(reference=[[h["start"], h["r0"]], [h["end"], h["r1"]]])
    return simulate(p, [(p.m + p.m_load) * p.g, 0.0, 0.0, 0.0], duration=h["duration"],
                    dt=h["dt"], winch=winch, x0=y0)


def adiabatic_invariant(res: SimResult) -> tuple[np.ndarray, float, float]:
    """The swing's ``E / omega`` along a hoisting flight, and its mean before and after.

    Parameters
    ----------
    res : SimResult
        A flight of :func:`hoisting_pendulum`.

    Returns
    -------
    J : ndarray, shape (N,)
        ``E / sqrt(g / r)`` (J s), E the swing's energy at the current length,
        ``m_L (r^2 alpha_dot^2 / 2 + g r (1 - cos alpha))`` (the hoisting's own kinetic
        energy aside).
    before, after : float
        Its mean before the move and after it (J s).
    """
    p = res.params
    r, a = res.state[:, R], res.state[:, ALPHA]
    ad = res.state[:, N_STATE_WINCH // 2 + ALPHA]
    E = p.m_load * (0.5 * (r * ad) ** 2 + p.g * r * (1.0 - np.cos(a)))
    J = E / np.sqrt(p.g / r)
    before = float(J[res.t < HOIST["start"]].mean())
    after = float(J[res.t > HOIST["end"] + 2.0].mean())
    return J, before, after


def section_beyond(rep: Report) -> None:
    """Figures S5 (gust response) and S6 (hoisting pendulum), with their paragraphs.

    Parameters
    ----------
    rep : Report
        The reproduction being written: receives the figures, each run's files and table
        row, and the paragraphs.
    """
    from slungload.report import figures as plots
    from slungload.scenario import load_scenario, run_scenario

    sc = load_scenario("gust")
    runs = {}
    for ctrl in CONTROLLERS:
        res = run_scenario(sc, controller=ctrl)
        rep.save_run(f"gust_{ctrl}", res)
        runs[ctrl.upper()] = res
    t = next(iter(runs.values())).t
    wind = sum(d.sample(t) for d in sc.disturbances)[:, 0]
    plots.plot_gust_response(runs, t, wind, rep.figure("figS5_gust_response.png"),
                             number="S5", text="hover through a 1-cosine gust")
    m = {k: r.metrics() for k, r in runs.items()}
    end = {k: float(r.swing_deg[r.t > r.t[-1] - 3.0].max()) for k, r in runs.items()}
    rep.say(
        "Figure S5: a 1-cosine gust (beyond the paper)",
        "Hover at (0, 0, 2) m through a 4 m/s gust along x, 3 s long from t = 2 s, the load a "
        "0.2 m sphere with C_d = 0.47. Largest swing "
        + ", ".join(f"{k} {v['max_swing_deg']:.2f} deg" for k, v in m.items())
        + "; largest position error "
        + ", ".join(f"{k} {v['max_position_error_m'] * 1e3:.1f} mm" for k, v in m.items())
        + "; swing at the end of the 15 s run "
        + ", ".join(f"{k} {v:.2f} deg" for k, v in end.items()) + ". "
        + ("The swing the gust excites outlasts it under the MBA, which does not damp the "
           "swing by construction; the PID damps it."
           if end["MBA"] > 2.0 * end["PID"] else
           "Neither controller leaves much swing at the end."),
    )

    res = hoisting_pendulum()
    rep.save_run("hoisting_pendulum", res)
    J, before, after = adiabatic_invariant(res)
    h = HOIST
    plots.plot_hoisting_pendulum(res, h["alpha0"], h["r0"],
                                 rep.figure("figS6_hoisting_pendulum.png"), number="S6",
                                 text="a swinging load hauled in slowly")
    amp0 = np.abs(res.state[res.t < h["start"], ALPHA]).max()
    amp1 = np.abs(res.state[res.t > h["end"] + 2.0, ALPHA]).max()
    rep.say(
        "Figure S6: the hoisting pendulum (beyond the paper)",
        f"The winch hauls a load swinging at {np.degrees(h['alpha0']):.1f} deg in from "
        f"{h['r0']:g} m to {h['r1']:g} m over {h['end'] - h['start']:g} s, the quadrotor "
        "held. A slow change keeps the adiabatic invariant E / omega: measured "
        f"{before:.5f} J s before and {after:.5f} J s after ({100 * (after / before - 1):+.3f} "
        f"%); the swing's amplitude grew by {amp1 / amp0:.3f} against "
        f"(r0 / r1)^(3/4) = {(h['r0'] / h['r1']) ** 0.75:.3f}. Hauling a load in makes it "
        "swing wider in angle (though shorter in metres); paying out does the opposite.",
    )
