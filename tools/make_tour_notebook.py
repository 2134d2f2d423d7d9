"""Build ``examples/tour.ipynb``, the tour of slungload's Python API, from the cells below.

The notebook's cells live here as Python strings, so that a change to the tour is reviewed
as a change to this file; the notebook is written with nbformat, outputs empty, cell ids
fixed (``tour-00``, ``tour-01``, ...), so that the same cells give the same file.
``tests/test_notebook.py`` executes the committed notebook and checks that this script
reproduces its cells.

Usage::

    python tools/make_tour_notebook.py           # (re)write examples/tour.ipynb
    python tools/make_tour_notebook.py --check   # exit 1 if examples/tour.ipynb differs
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import nbformat

#: Where the notebook is written.
NOTEBOOK = Path(__file__).resolve().parents[1] / "examples" / "tour.ipynb"

#: The notebook's metadata: a plain Python 3 kernel.
METADATA = {
    "kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"},
    "language_info": {"name": "python"},
}

#: The cells, in order: (cell type, source).
CELLS: list[tuple[str, str]] = [
    ("markdown", """\
# A tour of slungload's Python API

slungload simulates a quadrotor carrying a load on a cable, after Sadr, Moosavian and
Zarafshan, *Dynamics Modeling and Control of a Quadrotor with Swing Load* (2014). This
notebook shows, in five short parts:

1. a built-in scenario flown, its metrics and two of its figures;
2. a controller of your own, written here in a few lines of Python;
3. input shapers (ZV, ZVD, EI) against the load's swing, measured and in theory;
4. a small robustness study (a sweep of the load's mass) as a pandas table;
5. the interactive 3D view of two flights, inline.

Units are SI throughout (m, s, kg, N, N m) and angles are radians, except where a name
ends in `_deg`. The world frame has z up. The state of a flight is
`[x, y, z, phi, theta, psi, alpha, beta]` and their rates (16 numbers); alpha and beta are
the cable's angles, zero when the load hangs straight down. The command is
`U = [U1, U2, U3, U4]`: the total thrust along the body z axis (N) and the torques about
the body x, y and z axes (N m), as in the paper.

The whole notebook runs in well under a minute once numba's compile cache is filled; the
very first run on a machine compiles the simulator first (a few minutes)."""),
    ("code", """\
%matplotlib inline
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import slungload as sl

p = sl.Params.sadr2014()  # the paper's Table 2 and the documented assumptions
print(f"quadrotor {p.m} kg, load {p.m_load} kg, cable {p.cable_length} m, "
      f"hover thrust {p.hover_thrust:.3f} N, g = {p.g} m/s^2")"""),
    ("markdown", """\
## 1. A built-in scenario: the circle

`sl.run_scenario(name)` flies one of the built-in scenarios. The circle has a radius of
2 m about the z axis at a height of 3 m, is flown at 0.2 rad/s for 40 s, and starts at
rest at (2, 0, 3) m. The controller is the paper's model-based controller (MBA) with the
tuned gains. The result holds every control instant (1 kHz): `res.t` (s), `res.q`
(the 8 coordinates), `res.swing_deg` (the cable's angle from the vertical, deg) and more;
`res.metrics()` sums the flight up. Each metric's unit is the end of its name."""),
    ("code", """\
res = sl.run_scenario("circle")
print("samples:", res.t.shape, "coordinates:", res.q.shape, "controller:", res.controller)

m = res.metrics()
for key, unit in [("rms_position_error_m", "m"), ("max_position_error_m", "m"),
                  ("max_swing_deg", "deg"), ("rms_swing_deg", "deg"),
                  ("reach_time_s", "s"), ("min_tension_N", "N")]:
    print(f"{key:22s} {m[key]:8.4f} {unit}")"""),
    ("markdown", """\
The largest position error is at the start, where the circle's reference sets off at
0.4 m/s from rest; after `reach_time_s` the quadrotor stays within 5 cm of it. The load
swings by about 8 degrees while it is carried round.

`res.plot(kind)` draws one of the common views of a flight and returns a matplotlib
Figure, which the notebook shows: `path3d`, `position`, `error`, `swing`, `tension`,
`commands`. First the paths in 3D (the reference dashed, the load's path thin):"""),
    ("code", """\
res.plot("path3d")"""),
    ("markdown", """\
and the swing, the cable's angle from the downward vertical:"""),
    ("code", """\
res.plot("swing")"""),
    ("markdown", """\
## 2. A controller of your own

Any Python function `f(t, state, ref) -> U` is a controller: the simulator calls it once
per control period (1 ms) with the time `t` (s), the measured state (16 numbers, read here
by the names of `slungload.models.state`) and the reference at that instant (`ref.pos` in
m, `ref.vel` in m/s, `ref.acc` in m/s^2, `ref.yaw` in rad, `ref.yaw_rate` in rad/s). It
returns `[U1 (N), U2, U3, U4 (N m)]`, which is held over the period. (A class deriving from
`sl.Controller` with an `update(t, state, ref)` method works the same way and can keep
memory between calls.)

The one below is a cascaded PD with gravity compensation, and no model of the load at all:

- the position loop asks for an acceleration `a = ref.acc + Kp (ref.pos - pos) + Kd
  (ref.vel - vel)`, with Kp = 4 1/s^2 and Kd = 4 1/s (critically damped at 2 rad/s,
  below the pendulum's 3.13 rad/s);
- tilting the thrust gives the horizontal part: for small angles roll and pitch set-points
  `phi_d = (a_x sin psi - a_y cos psi) / g` and `theta_d = (a_x cos psi + a_y sin psi) / g`
  (rad), limited to 30 degrees of tilt;
- the thrust carries the quadrotor **and** the load: `U1 = (m + m_L) (g + a_z) / (cos phi
  cos theta)` (N);
- an attitude PD at 30 rad/s (Kp = 900 1/s^2, Kd = 60 1/s) times the inertia gives the
  torques (N m).

The cable's pull is then a disturbance that the position loop corrects. The same law,
compiled, is `slungload/control/template.py`, the starting point for a built-in controller
(`docs/extending.md`)."""),
    ("code", """\
from slungload.models.state import PHI, PHI_DOT, PSI, PSI_DOT, THETA, THETA_DOT, VX, X

KP, KD = 4.0, 4.0            # position loop: 1/s^2, 1/s
KP_ATT, KD_ATT = 900.0, 60.0  # attitude loop: 1/s^2, 1/s
MAX_TILT = np.radians(30.0)   # rad
M_TOTAL = p.m + p.m_load      # kg: the thrust carries the load too
JX, JY, JZ = p.inertia        # kg m^2


def pd_hover(t, state, ref):
    pos, vel = state[X:X + 3], state[VX:VX + 3]
    phi, theta, psi = state[PHI], state[THETA], state[PSI]
    a = ref.acc + KP * (ref.pos - pos) + KD * (ref.vel - vel)  # m/s^2
    c, s = np.cos(ref.yaw), np.sin(ref.yaw)
    phi_d, theta_d = (a[0] * s - a[1] * c) / p.g, (a[0] * c + a[1] * s) / p.g
    tilt = np.hypot(phi_d, theta_d)
    if tilt > MAX_TILT:
        phi_d, theta_d = phi_d * MAX_TILT / tilt, theta_d * MAX_TILT / tilt
    U1 = M_TOTAL * (p.g + a[2]) / (np.cos(phi) * np.cos(theta))
    U2 = JX * (KP_ATT * (phi_d - phi) - KD_ATT * state[PHI_DOT])
    U3 = JY * (KP_ATT * (theta_d - theta) - KD_ATT * state[THETA_DOT])
    U4 = JZ * (KP_ATT * (ref.yaw - psi) + KD_ATT * (ref.yaw_rate - state[PSI_DOT]))
    return [U1, U2, U3, U4]"""),
    ("markdown", """\
Fly it: from rest at (0, 0, 2) m, the load hanging (`sl.initial_state`), to a hover at
(1, 0.5, 2.5) m, a step of 1.2 m, for 10 s. `sl.simulate(model, controller, reference,
duration)` integrates the plant (here the Newton-Euler model of the paper's system) with
RK4 between control instants. The check: the run completes, and after 10 s the
quadrotor is within 5 cm of the point (a PD with the right weight has no steady error)."""),
    ("code", """\
start, target = (0.0, 0.0, 2.0), (1.0, 0.5, 2.5)  # m
x0 = sl.initial_state(p, start)
hover = sl.trajectories.Hover(position=target)
mine = sl.simulate(sl.NewtonEulerModel(p), pd_hover, hover, 10.0, x0=x0)

final_error = np.linalg.norm(mine.position[-1] - target)
print(f"final position error {100 * final_error:.2f} cm, largest swing "
      f"{mine.swing_deg.max():.1f} deg, swing over the last 2 s "
      f"{mine.swing_deg[mine.t > 8.0].max():.2f} deg")
assert mine.completed, mine.event
assert final_error < 0.05, final_error
print("check passed: the PD controller holds the point to within 5 cm after 10 s")"""),
    ("markdown", """\
The same step flown by the built-in MBA (given by name, with its tuned gains), to compare
the swing. The MBA cancels the cable's pull through its model, so it leaves the swing
undamped (the paper's point: it needs input shaping, part 3); the plain PD, which feels
the pull as an error, damps it through the quadrotor's motion."""),
    ("code", """\
mba = sl.simulate(p, "mba", hover, 10.0, x0=x0)
sl.plots.plot({"my PD": mine, "MBA": mba}, "swing")"""),
    ("markdown", """\
## 3. Input shapers against the swing

An input shaper convolves the reference with a few impulses timed on the pendulum's
period, so that the swing each one excites cancels the others'. The shapers given by name
are designed for the cable the controller believes in (1 m: a pendulum at
sqrt(g / r) = 3.13 rad/s, period 2.006 s). The scenario is the paper's line-curve-line:
from rest at (0, 0, 3) m, 3 m along +x, a quarter circle of radius 1 m, 3 m along +y, at
0.5 m/s, then 15 s of hover. Its velocity steps make the unshaped flight swing hard.

Two residual swings (deg) are in the table: `residual_swing_deg`, the largest swing once
the (shaped) reference is at rest, and `residual_swing_settled_deg`, the same from 5 s
later, once the quadrotor too has caught up with the reference."""),
    ("code", """\
shapers = {"none": None, "ZV": "zv", "ZVD": "zvd", "EI": "ei"}
flights = {label: sl.run_scenario("line_curve_line", shaper=kind)
           for label, kind in shapers.items()}
columns = ["max_swing_deg", "residual_swing_deg", "residual_swing_settled_deg",
           "rms_position_error_m"]
table = pd.DataFrame({label: r.metrics() for label, r in flights.items()}).T[columns]
table = table.astype(float).round(4)
table"""),
    ("code", """\
assert table.loc["ZVD", "residual_swing_deg"] < table.loc["none", "residual_swing_deg"]
assert (table.loc["ZVD", "residual_swing_settled_deg"]
        < 0.05 * table.loc["none", "residual_swing_settled_deg"])
print("check passed: ZVD leaves less residual swing than no shaper "
      f"({table.loc['ZVD', 'residual_swing_settled_deg']:.3f} deg against "
      f"{table.loc['none', 'residual_swing_settled_deg']:.3f} deg once settled)")"""),
    ("code", """\
sl.plots.plot(flights, "swing", rest_time=flights["none"].rest_time,
              rest_label="unshaped reference at rest")"""),
    ("markdown", """\
**In theory.** `sl.shaping.design(kind, cable_length=...)` gives a shaper's impulses
(times in s, amplitudes summing to 1), and `sl.shaping.sensitivity_curve(shaper)` its
residual vibration (paper eqs. 30, 31): the swing left after the shaper, as a fraction of
the unshaped one, against the ratio of the true pendulum frequency to the one it was
designed for. ZV cancels the swing only near a ratio of 1; ZVD and EI keep it low over a
wider band (`sl.shaping.insensitivity`: the band's width where it stays below 5 %), at the
price of a longer shaper (2.006 s against 1.003 s for ZV). The dots are the flights above
(settled residual swing over the unshaped flight's), all at the design frequency, where
ZV and ZVD leave almost nothing and EI the 5 % it is designed to leave there, to widen
its band. Away from it (a cable longer or shorter than believed) ZV degrades fastest."""),
    ("code", """\
zvd = sl.shaping.design("zvd", cable_length=1.0)
print("ZVD impulses at", np.round(zvd.times, 4), "s, amplitudes", zvd.amplitudes)

settled = table["residual_swing_settled_deg"]
fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
for i, label in enumerate(["ZV", "ZVD", "EI"]):
    shaper = sl.shaping.design(shapers[label], cable_length=1.0)
    ratio, V = sl.shaping.sensitivity_curve(shaper)
    width = sl.shaping.insensitivity(shaper)
    ax.plot(ratio, 100 * V, color=f"C{i}", label=f"{label} (band below 5 %: {width:.3f})")
    ax.plot(1.0, 100 * settled[label] / settled["none"], "o", color=f"C{i}")
ax.axhline(5.0, color="0.5", linestyle=":", label="5 %")
ax.set(xlabel="frequency ratio omega / omega_design", ylabel="residual swing (%)",
       xlim=(0, 2), ylim=(0, 100))
ax.legend()
plt.show()"""),
    ("markdown", """\
## 4. A small robustness study: the load's mass

`sl.sweep.run(spec)` flies a scenario many times with some inputs varied and returns a
pandas DataFrame, one row per run, with every metric as a column. The spec is the same
tables as a spec file, as a dict. Here a grid: the MBA and the PID on the circle, each
with six true load masses from 0.24 to 0.36 kg (12 runs of 40 s, on 2 worker processes).
`params.*` changes the true plant only: both controllers keep believing the nominal
0.3 kg (`controller.model.m_load` would change the belief)."""),
    ("code", """\
spec = {"sweep": {"scenario": "circle"},
        "factors": {"controller.kind": {"values": ["mba", "pid"]},
                    "params.m_load": {"values": [0.24, 0.26, 0.28, 0.30, 0.33, 0.36]}}}
df = sl.sweep.run(spec, workers=2)
df[["controller.kind", "params.m_load", "max_swing_deg", "rms_position_error_m",
    "slack_time_s", "completed"]]"""),
    ("markdown", """\
The MBA adds to its thrust the cable force it predicts from its model of the load. A load
lighter than it believes leaves a residual force that its undamped swing does not correct:
the swing grows fast as the load gets lighter (with a load 20 % light the cable even goes
slack for a moment, `slack_time_s`). The PID has no model of the load and hardly notices.
The checks: every run has a row and none raised; the MBA's largest swing falls as the
true load rises towards and past the 0.3 kg it believes, and exceeds 20 deg with 0.24 kg;
the PID's stays within 1 deg over all masses."""),
    ("code", """\
assert len(df) == 12 and df["error"].isna().all()
mba_runs = df[df["controller.kind"] == "mba"].sort_values("params.m_load")
pid_runs = df[df["controller.kind"] == "pid"]
assert np.all(np.diff(mba_runs["max_swing_deg"]) < 0), mba_runs["max_swing_deg"]
assert mba_runs["max_swing_deg"].iloc[0] > 20.0
assert np.ptp(pid_runs["max_swing_deg"]) < 1.0
print("check passed: the MBA's swing grows as the true load gets lighter than believed")

fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
for kind, runs in df.groupby("controller.kind"):
    ax.scatter(runs["params.m_load"], runs["max_swing_deg"], label=kind.upper())
ax.axvline(p.m_load, color="0.5", linestyle=":", label="believed load (0.3 kg)")
ax.set(xlabel="true load mass (kg)", ylabel="largest swing (deg)", yscale="log")
ax.legend()
plt.show()"""),
    ("markdown", """\
## 5. The flights in 3D

`sl.report_page(runs)` builds the interactive report of some flights (it needs plotly,
the `report` extra): a 3D view of the quadrotor, its cable and load with play, pause and a
time slider, time plots whose cursor follows it, and the metrics table. As a cell's last
expression it shows inline; `.save("NAME.html")` writes it as one file that opens offline.
Here the unshaped and the ZVD flights of part 3."""),
    ("code", """\
sl.report_page({"unshaped": flights["none"], "ZVD": flights["ZVD"]}, height=700)"""),
]


def build() -> nbformat.NotebookNode:
    """The notebook of :data:`CELLS`, without outputs.

    Returns
    -------
    nbformat.NotebookNode
        An nbformat 4 notebook, cell ids ``tour-00``, ``tour-01``, ...
    """
    nb = nbformat.v4.new_notebook(metadata=METADATA)
    make = {"markdown": nbformat.v4.new_markdown_cell, "code": nbformat.v4.new_code_cell}
    nb.cells = [make[kind](source, id=f"tour-{i:02d}") for i, (kind, source) in enumerate(CELLS)]
    nbformat.validate(nb)
    return nb


def cells_of(nb: nbformat.NotebookNode) -> list[tuple[str, str]]:
    """A notebook's cells as (cell type, source), to compare with :data:`CELLS`.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        A notebook.

    Returns
    -------
    list of (str, str)
    """
    return [(cell.cell_type, cell.source) for cell in nb.cells]


def main(argv: list[str] | None = None) -> int:
    """Write the notebook, or with ``--check`` compare it with the committed one.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0, or 1 if ``--check`` finds the notebook out of date.
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="exit 1 if examples/tour.ipynb differs from these cells")
    args = parser.parse_args(argv)
    text = nbformat.writes(build()) + "\n"
    if args.check:
        committed = NOTEBOOK.read_text(encoding="utf-8") if NOTEBOOK.exists() else ""
        if committed != text:
            print(f"{NOTEBOOK} is out of date: run python tools/make_tour_notebook.py",
                  file=sys.stderr)
            return 1
        return 0
    NOTEBOOK.parent.mkdir(exist_ok=True)
    NOTEBOOK.write_text(text, encoding="utf-8", newline="\n")
    print(f"wrote {NOTEBOOK}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
