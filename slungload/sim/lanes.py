"""Many runs flown at once: the runs are the lanes of one compiled loop.

A study flies thousands of runs that differ only in their numbers (the plant's masses, the
gains, the reference). :func:`fly_lanes` flies up to :data:`LANES` of them together: at
each control instant, the controller and the rotor limits, then the model's derivatives
and the RK4 stages, over all the lanes in loops the compiler turns into vector
instructions (the lanes are the columns of one buffer; the sine, cosine, arctangent and
arccosine are :mod:`slungload.trig`'s, arithmetic only). The MBA is flown so
(:func:`_mba_stage`, the lane form of :func:`slungload.control.model_based.mba_core`); the
other compiled controllers lane after lane, as scalar code. The bookkeeping is vector code
too: each period's checks are screened over all lanes (:func:`_screen`, the branch-free
sine with a margin, :data:`slungload.sim.kernels.SURE`; a lane near a limit is checked
exactly, with the C library's), the state and memory of the period's start are saved as rows
(:func:`_advance`), and a study's metrics are gathered as rows of the buffer
(:func:`_take`, through :func:`slungload.metrics.accumulate`, the one body of
:func:`~slungload.metrics.add_sample`), so that the scalar code left is a few lines per
lane: a lane leaving, the reference's row, a record.

**The same floats as a run flown alone.** Each lane performs the operations
:func:`slungload.sim.loop.run_compiled` performs, in the same order: the same controller
and rotor-limit functions, the model's formulas from one place
(:func:`slungload.models.newton_euler.ne_accel`), RK4 written as
:func:`slungload.sim.kernels.rk4_step` writes it. Vector instructions round as scalar
ones do (no contraction into fused multiply-adds without fast-math), so a lane's record is
:func:`slungload.simulate`'s bit for bit; ``tests/test_lanes.py`` checks it.

**The lanes fly the plain case; anything else goes back to the loop of one run.** A lane
flies while its period is plain: the cable taut and on its chart (tension finite and not
negative, ``|sin alpha|`` below the chart's limit), the state finite and away from the
singularities, the angles within :data:`slungload.trig.MEDIUM` (the reference's yaw too,
for the MBA), and for the MBA the angle differences it wraps within [-pi, pi) (its lane
form wraps none: a yaw more than pi from its reference leaves). At the first period that
is not, the lane's state and its controller's memory are put back as they were at the
period's start, and the lane leaves the batch: :func:`~slungload.sim.loop.run_compiled`
flies it from that instant on (a slack cable, an event, a load leaving the chart), into the
rest of the same record (or, for a lane that keeps no record, into a record of the rest
only, which its metrics then take in). The others go on.

Which runs can be lanes (:func:`lane_ready`): the Newton-Euler model on the taut or hybrid
cable, a compiled controller, a calm run (no disturbance), no winch, no quadratic drag
(``k_l2 = c_dl = 0``); the runs of a batch share the control period, the duration, the
substeps and the recording stride (:func:`lane_key`).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np

from slungload._jit import njit
from slungload.control.model_based import G_ACCEL_LIMIT, G_MAX_TILT, mba_core
from slungload.environment.base import ZERO_ROW
from slungload.events import EVENT_NONE
from slungload.frames import cable_direction_sc
from slungload.metrics import N_SUMS, MetricsAccumulator, accumulate
from slungload.models.newton_euler import ne_accel, ne_params
from slungload.models.slack import load_position_sc
from slungload.models.state import ALPHA, BETA, N_STATE, PHI, PSI, THETA, X, Y, Z
from slungload.params import I_CDL, I_KL2, N_PARAM_ARRAY
from slungload.results import SimResult
from slungload.rotors import saturate_tuple
from slungload.sim._dispatch import CONTROLLER_NAMES, MODEL_NAMES, controller_update
from slungload.sim.borrow import borrowed
from slungload.sim.compiling import noticed
from slungload.sim.flight import Flight, empty_record
from slungload.sim.hybrid import CABLE_HYBRID, MODE_CHART
from slungload.sim.kernels import SURE, check_state, saturate_into, sin_reaches
from slungload.sim.limits import check_memory
from slungload.sim.loop import compiled_loop
from slungload.trajectories.base import R_POS, REF_WIDTH
from slungload.trig import MEDIUM, sincos_medium

__all__ = ["LANES", "MIN_LANES", "fly_lanes", "lane_ready", "lane_key", "ne_params_array"]

#: Lanes of the batched loop: its buffer's row length, fixed when it compiles (the compiler
#: vectorises a loop whose length it knows; 32 fills the vector units and stays in cache).
LANES = 32
_L = LANES
#: Fewer runs than this are flown one after the other: the vector loops fly all
#: :data:`LANES` lanes whatever the number in use, and below about half of them one run
#: at a time is as fast (``benchmarks/bench_lanes.py``; ``docs/performance.md``).
MIN_LANES = 16

# the buffer's rows: state, delivered command, three RK4 stages, the model's parameters,
# the tension, the largest angle of the period; for the MBA flown as a vector
# (_mba_stage): the reference sample (gathered for every controller), the gains and the
# tangent of the tilt limit, the controller's model, its memory, its command, whether the
# lane form held, the plant's parameter array (for the rotor limits); and the lanes'
# bookkeeping: the state and the MBA's memory at the period's start, the tension of the
# sample waiting for the metrics and whether one is, a flag (_screen, _post), the
# metrics' accumulator (slungload.metrics, its entries as rows)
# the MBA's gains (read as 16 + 1 rows in _mba_stage), a parameter array, its memory
_N_GAINS, _N_PARAMS, _N_MEM = G_ACCEL_LIMIT + 1, N_PARAM_ARRAY, 6
assert _N_GAINS == 17 and _N_PARAMS == 16, "the rows of _mba_stage follow these sizes"
_N_NE = 11  # the parameters ne_accel reads (ne_params)


def _offsets(*sizes: int) -> tuple[int, ...]:
    """The first row of each block of rows, for blocks of these sizes laid end to end,
    and the row after the last."""
    rows = [0]
    for size in sizes:
        rows.append(rows[-1] + size)
    return tuple(rows)


(_Y, _U, _K1, _K2, _K3, _P, _T, _BIG, _REF, _G, _TAN, _PM, _MEM, _UC, _OK, _PP, _YS, _CS,
 _TP, _PEND, _FL, _M, _ROWS) = _offsets(
    N_STATE, 4, N_STATE, N_STATE, N_STATE, _N_NE, 1, 1, REF_WIDTH, _N_GAINS, 1, _N_PARAMS,
    _N_MEM, 4, 1, _N_PARAMS, N_STATE, _N_MEM, 1, 1, 1, N_SUMS)
_R_ROW = _P + 2  # the cable length, ne_params' third
_NEWTON_EULER = MODEL_NAMES.index("newton_euler")  # the model flown as lanes
_MBA = CONTROLLER_NAMES.index("mba")  # the controller flown as a vector


def lane_ready(flight: Flight) -> bool:
    """Whether a prepared run can fly as a lane (see the module).

    Parameters
    ----------
    flight : Flight
        A run, not flown yet.

    Returns
    -------
    bool
    """
    return (flight.model_code == _NEWTON_EULER and flight.form is not None
            and not flight.disturbances and flight.winch is None
            and flight.model.layout.size == N_STATE
            and flight.p[I_KL2] == 0.0 and flight.p[I_CDL] == 0.0)


def lane_key(flight: Flight) -> tuple:
    """What the runs of one batch share: control period (s), periods, substeps, stride,
    singularity threshold and cable model.

    Parameters
    ----------
    flight : Flight

    Returns
    -------
    tuple
    """
    return (flight.dt, flight.n_steps, flight.substeps, flight.every, flight.lim,
            flight.cable_code)


@njit(cache=True, error_model="numpy", inline="always")
def _lane_accel(B: np.ndarray, i: int, a: float, kb: int) -> tuple:
    """The model at lane i's stage state ``y + a k`` (k at row kb; a = 0 and kb < 0: y
    itself), as :func:`slungload.sim.kernels.rk4_stage` forms it. Returns the stage's
    velocities, accelerations, tension and largest angle."""
    if kb < 0:
        s = (B[0 * _L + i], B[1 * _L + i], B[2 * _L + i], B[3 * _L + i], B[4 * _L + i],
             B[5 * _L + i], B[6 * _L + i], B[7 * _L + i], B[8 * _L + i], B[9 * _L + i],
             B[10 * _L + i], B[11 * _L + i], B[12 * _L + i], B[13 * _L + i],
             B[14 * _L + i], B[15 * _L + i])
    else:
        s = (B[0 * _L + i] + a * B[(kb + 0) * _L + i], B[1 * _L + i] + a * B[(kb + 1) * _L + i],
             B[2 * _L + i] + a * B[(kb + 2) * _L + i], B[3 * _L + i] + a * B[(kb + 3) * _L + i],
             B[4 * _L + i] + a * B[(kb + 4) * _L + i], B[5 * _L + i] + a * B[(kb + 5) * _L + i],
             B[6 * _L + i] + a * B[(kb + 6) * _L + i], B[7 * _L + i] + a * B[(kb + 7) * _L + i],
             B[8 * _L + i] + a * B[(kb + 8) * _L + i], B[9 * _L + i] + a * B[(kb + 9) * _L + i],
             B[10 * _L + i] + a * B[(kb + 10) * _L + i],
             B[11 * _L + i] + a * B[(kb + 11) * _L + i],
             B[12 * _L + i] + a * B[(kb + 12) * _L + i],
             B[13 * _L + i] + a * B[(kb + 13) * _L + i],
             B[14 * _L + i] + a * B[(kb + 14) * _L + i],
             B[15 * _L + i] + a * B[(kb + 15) * _L + i])
    sf, cf = sincos_medium(s[PHI])
    st, ct = sincos_medium(s[THETA])
    sp, cp = sincos_medium(s[PSI])
    sa, ca = sincos_medium(s[ALPHA])
    sb, cb = sincos_medium(s[BETA])
    big = max(abs(s[PHI]), abs(s[THETA]), abs(s[PSI]), abs(s[ALPHA]), abs(s[BETA]))
    pp = (B[(_P + 0) * _L + i], B[(_P + 1) * _L + i], B[(_P + 2) * _L + i],
          B[(_P + 3) * _L + i], B[(_P + 4) * _L + i], B[(_P + 5) * _L + i],
          B[(_P + 6) * _L + i], B[(_P + 7) * _L + i], B[(_P + 8) * _L + i],
          B[(_P + 9) * _L + i], B[(_P + 10) * _L + i])
    u = (B[_U * _L + i], B[(_U + 1) * _L + i], B[(_U + 2) * _L + i], B[(_U + 3) * _L + i])
    acc = ne_accel((sf, cf, st, ct, sp, cp, sa, ca, sb, cb),
                   (s[8], s[9], s[10], s[11], s[12], s[13], s[14], s[15]), u, ZERO_ROW, pp,
                   False)
    return s, acc, big


@njit(cache=True, error_model="numpy", inline="always")
def _put(B: np.ndarray, i: int, row: int, s: tuple, acc: tuple) -> None:
    """A stage's derivative ``[velocities, accelerations]`` into rows row.. of lane i."""
    B[(row + 0) * _L + i] = s[8]
    B[(row + 1) * _L + i] = s[9]
    B[(row + 2) * _L + i] = s[10]
    B[(row + 3) * _L + i] = s[11]
    B[(row + 4) * _L + i] = s[12]
    B[(row + 5) * _L + i] = s[13]
    B[(row + 6) * _L + i] = s[14]
    B[(row + 7) * _L + i] = s[15]
    B[(row + 8) * _L + i] = acc[0]
    B[(row + 9) * _L + i] = acc[1]
    B[(row + 10) * _L + i] = acc[2]
    B[(row + 11) * _L + i] = acc[3]
    B[(row + 12) * _L + i] = acc[4]
    B[(row + 13) * _L + i] = acc[5]
    B[(row + 14) * _L + i] = acc[6]
    B[(row + 15) * _L + i] = acc[7]


@njit(cache=True, error_model="numpy")
def _first_stage(B: np.ndarray) -> None:
    """Every lane's derivative at its state into K1, its tension, its largest angle."""
    B = borrowed(B)  # no reference counting in the loop: it would stop its vectorising
    for i in range(_L):
        s, acc, big = _lane_accel(B, i, 0.0, -1)
        _put(B, i, _K1, s, acc)
        B[_T * _L + i] = acc[8]
        B[_BIG * _L + i] = max(B[_BIG * _L + i], big)


@njit(cache=True, error_model="numpy")
def _other_stages(B: np.ndarray, h: float) -> None:
    """The rest of every lane's RK4 step of length h (s), K1 given: the state advanced."""
    B = borrowed(B)
    for i in range(_L):
        s, acc, big = _lane_accel(B, i, 0.5 * h, _K1)
        _put(B, i, _K2, s, acc)
        B[_BIG * _L + i] = max(B[_BIG * _L + i], big)
    for i in range(_L):
        s, acc, big = _lane_accel(B, i, 0.5 * h, _K2)
        _put(B, i, _K3, s, acc)
        B[_BIG * _L + i] = max(B[_BIG * _L + i], big)
    for i in range(_L):
        s, acc, big = _lane_accel(B, i, h, _K3)
        B[_BIG * _L + i] = max(B[_BIG * _L + i], big)
        c = h / 6.0
        k4 = (s[8], s[9], s[10], s[11], s[12], s[13], s[14], s[15],
              acc[0], acc[1], acc[2], acc[3], acc[4], acc[5], acc[6], acc[7])
        y = (B[0 * _L + i] + c * (B[(_K1 + 0) * _L + i] + 2.0 * B[(_K2 + 0) * _L + i]
                                  + 2.0 * B[(_K3 + 0) * _L + i] + k4[0]),
             B[1 * _L + i] + c * (B[(_K1 + 1) * _L + i] + 2.0 * B[(_K2 + 1) * _L + i]
                                  + 2.0 * B[(_K3 + 1) * _L + i] + k4[1]),
             B[2 * _L + i] + c * (B[(_K1 + 2) * _L + i] + 2.0 * B[(_K2 + 2) * _L + i]
                                  + 2.0 * B[(_K3 + 2) * _L + i] + k4[2]),
             B[3 * _L + i] + c * (B[(_K1 + 3) * _L + i] + 2.0 * B[(_K2 + 3) * _L + i]
                                  + 2.0 * B[(_K3 + 3) * _L + i] + k4[3]),
             B[4 * _L + i] + c * (B[(_K1 + 4) * _L + i] + 2.0 * B[(_K2 + 4) * _L + i]
                                  + 2.0 * B[(_K3 + 4) * _L + i] + k4[4]),
             B[5 * _L + i] + c * (B[(_K1 + 5) * _L + i] + 2.0 * B[(_K2 + 5) * _L + i]
                                  + 2.0 * B[(_K3 + 5) * _L + i] + k4[5]),
             B[6 * _L + i] + c * (B[(_K1 + 6) * _L + i] + 2.0 * B[(_K2 + 6) * _L + i]
                                  + 2.0 * B[(_K3 + 6) * _L + i] + k4[6]),
             B[7 * _L + i] + c * (B[(_K1 + 7) * _L + i] + 2.0 * B[(_K2 + 7) * _L + i]
                                  + 2.0 * B[(_K3 + 7) * _L + i] + k4[7]),
             B[8 * _L + i] + c * (B[(_K1 + 8) * _L + i] + 2.0 * B[(_K2 + 8) * _L + i]
                                  + 2.0 * B[(_K3 + 8) * _L + i] + k4[8]),
             B[9 * _L + i] + c * (B[(_K1 + 9) * _L + i] + 2.0 * B[(_K2 + 9) * _L + i]
                                  + 2.0 * B[(_K3 + 9) * _L + i] + k4[9]),
             B[10 * _L + i] + c * (B[(_K1 + 10) * _L + i] + 2.0 * B[(_K2 + 10) * _L + i]
                                   + 2.0 * B[(_K3 + 10) * _L + i] + k4[10]),
             B[11 * _L + i] + c * (B[(_K1 + 11) * _L + i] + 2.0 * B[(_K2 + 11) * _L + i]
                                   + 2.0 * B[(_K3 + 11) * _L + i] + k4[11]),
             B[12 * _L + i] + c * (B[(_K1 + 12) * _L + i] + 2.0 * B[(_K2 + 12) * _L + i]
                                   + 2.0 * B[(_K3 + 12) * _L + i] + k4[12]),
             B[13 * _L + i] + c * (B[(_K1 + 13) * _L + i] + 2.0 * B[(_K2 + 13) * _L + i]
                                   + 2.0 * B[(_K3 + 13) * _L + i] + k4[13]),
             B[14 * _L + i] + c * (B[(_K1 + 14) * _L + i] + 2.0 * B[(_K2 + 14) * _L + i]
                                   + 2.0 * B[(_K3 + 14) * _L + i] + k4[14]),
             B[15 * _L + i] + c * (B[(_K1 + 15) * _L + i] + 2.0 * B[(_K2 + 15) * _L + i]
                                   + 2.0 * B[(_K3 + 15) * _L + i] + k4[15]))
        B[0 * _L + i] = y[0]
        B[1 * _L + i] = y[1]
        B[2 * _L + i] = y[2]
        B[3 * _L + i] = y[3]
        B[4 * _L + i] = y[4]
        B[5 * _L + i] = y[5]
        B[6 * _L + i] = y[6]
        B[7 * _L + i] = y[7]
        B[8 * _L + i] = y[8]
        B[9 * _L + i] = y[9]
        B[10 * _L + i] = y[10]
        B[11 * _L + i] = y[11]
        B[12 * _L + i] = y[12]
        B[13 * _L + i] = y[13]
        B[14 * _L + i] = y[14]
        B[15 * _L + i] = y[15]


@njit(cache=True, error_model="numpy", inline="always")
def _col6(B: np.ndarray, r: int, i: int) -> tuple:
    """Rows r .. r + 5 of lane i."""
    return (B[r * _L + i], B[(r + 1) * _L + i], B[(r + 2) * _L + i], B[(r + 3) * _L + i],
            B[(r + 4) * _L + i], B[(r + 5) * _L + i])


@njit(cache=True, error_model="numpy", inline="always")
def _col12(B: np.ndarray, r: int, i: int) -> tuple:
    """Rows r .. r + 11 of lane i."""
    return _col6(B, r, i) + _col6(B, r + 6, i)


@njit(cache=True, error_model="numpy", inline="always")
def _col16(B: np.ndarray, r: int, i: int) -> tuple:
    """Rows r .. r + 15 of lane i."""
    return _col12(B, r, i) + (B[(r + 12) * _L + i], B[(r + 13) * _L + i],
                              B[(r + 14) * _L + i], B[(r + 15) * _L + i])


@njit(cache=True, error_model="numpy")
def _mba_stage(B: np.ndarray, dt: float) -> None:
    """Every lane's MBA (:func:`slungload.control.model_based.mba_core`, its lane form)
    and rotor limits: the command, the delivered command, the new memory and whether the
    lane form held, into their rows."""
    B = borrowed(B)
    for i in range(_L):
        gains = _col16(B, _G, i) + (B[(_G + 16) * _L + i],)
        u, m, ok = mba_core(_col16(B, _Y, i), _col12(B, _REF, i), gains, _col6(B, _MEM, i),
                            _col16(B, _PM, i), dt, B[_TAN * _L + i], True)
        a = saturate_tuple(u[0], u[1], u[2], u[3], _col16(B, _PP, i))
        B[_UC * _L + i], B[(_UC + 1) * _L + i] = u[0], u[1]
        B[(_UC + 2) * _L + i], B[(_UC + 3) * _L + i] = u[2], u[3]
        B[_U * _L + i], B[(_U + 1) * _L + i] = a[0], a[1]
        B[(_U + 2) * _L + i], B[(_U + 3) * _L + i] = a[2], a[3]
        B[_MEM * _L + i], B[(_MEM + 1) * _L + i], B[(_MEM + 2) * _L + i] = m[0], m[1], m[2]
        B[(_MEM + 3) * _L + i], B[(_MEM + 4) * _L + i], B[(_MEM + 5) * _L + i] = (
            m[3], m[4], m[5])
        B[_OK * _L + i] = 1.0 if ok else 0.0


@njit(cache=True, error_model="numpy")
def _screen(B: np.ndarray, lim_theta: float, lim_alpha: float) -> None:
    """Whether each lane's state is surely plain, into its flag row (1.0 if so): finite,
    theta, alpha and the period's largest angle within :data:`~slungload.trig.MEDIUM`,
    and ``|sin theta|``, ``|sin alpha|`` below the limits given (the caller's, lowered by
    :data:`~slungload.sim.kernels.SURE`). A lane not surely plain is checked exactly, lane
    by lane."""
    B = borrowed(B)
    for i in range(_L):
        y = _col16(B, _Y, i)
        # 0 exactly if every entry is finite (0 * inf and 0 * NaN are NaN)
        z = (0.0 * y[0] + 0.0 * y[1] + 0.0 * y[2] + 0.0 * y[3] + 0.0 * y[4] + 0.0 * y[5]
             + 0.0 * y[6] + 0.0 * y[7] + 0.0 * y[8] + 0.0 * y[9] + 0.0 * y[10]
             + 0.0 * y[11] + 0.0 * y[12] + 0.0 * y[13] + 0.0 * y[14] + 0.0 * y[15])
        th, al = y[THETA], y[ALPHA]
        ok = ((z == 0.0) & (B[_BIG * _L + i] <= MEDIUM) & (abs(th) <= MEDIUM)
              & (abs(al) <= MEDIUM) & (abs(sincos_medium(th)[0]) < lim_theta)
              & (abs(sincos_medium(al)[0]) < lim_alpha))
        B[_FL * _L + i] = 1.0 if ok else 0.0


@njit(cache=True, error_model="numpy", inline="always")
def _take(B: np.ndarray, t: float) -> None:
    """Each lane's waiting sample, of instant t (s), into its metrics' rows
    (:func:`slungload.metrics.accumulate`), as a record's would be: its state at the
    period's start, the reference and the delivered command of that instant, its
    tension, the load where :func:`~slungload.sim.loop.fill_chart_loads` puts it. A
    lane with none waiting is left as it was."""
    for i in range(_L):
        ys = _col16(B, _YS, i)
        sa, ca = sincos_medium(ys[ALPHA])
        sb, cb = sincos_medium(ys[BETA])
        n = cable_direction_sc(ca, sa, cb, sb)
        accumulate(B, _M * _L + i, _L, B[_PEND * _L + i] != 0.0, t, (ys[X], ys[Y], ys[Z]),
                   (B[(_REF + R_POS) * _L + i], B[(_REF + R_POS + 1) * _L + i],
                    B[(_REF + R_POS + 2) * _L + i]),
                   (ca, cb, sincos_medium(ys[PHI])[1], sincos_medium(ys[THETA])[1]),
                   load_position_sc(ys[X], ys[Y], ys[Z], B[_R_ROW * _L + i], n[0], n[1], n[2]),
                   (B[_U * _L + i], B[(_U + 1) * _L + i], B[(_U + 2) * _L + i],
                    B[(_U + 3) * _L + i]), B[_TP * _L + i])
        B[_PEND * _L + i] = 0.0


@njit(cache=True, error_model="numpy")
def _take_stage(B: np.ndarray, t: float) -> None:
    """:func:`_take` alone (the run's last instant)."""
    B = borrowed(B)
    _take(B, t)


@njit(cache=True, error_model="numpy")
def _advance(B: np.ndarray, t: float, metrics: bool) -> None:
    """A period begins: the samples waiting since instant t (s) taken if metrics
    (:func:`_take`), then every lane's state and MBA memory saved as the period's start,
    its largest angle reset."""
    if metrics:  # (called with the caller's array, as _run_lanes calls it: one compile)
        _take_stage(B, t)
    B = borrowed(B)
    for i in range(_L):
        for j in range(N_STATE):
            B[(_YS + j) * _L + i] = B[(_Y + j) * _L + i]
        for j in range(_N_MEM):
            B[(_CS + j) * _L + i] = B[(_MEM + j) * _L + i]
        B[_BIG * _L + i] = 0.0


@njit(cache=True, error_model="numpy")
def _post(B: np.ndarray) -> None:
    """After the first stage: each lane's flag row 1.0 if its period can go on as a lane
    (its tension finite and not negative, its angles within
    :data:`~slungload.trig.MEDIUM`, the MBA's lane form held), and its tension kept for
    the metrics."""
    B = borrowed(B)
    for i in range(_L):
        T = B[_T * _L + i]
        bad = ((T - T != 0.0) | (T < 0.0) | (B[_BIG * _L + i] > MEDIUM)
               | (B[_OK * _L + i] == 0.0))
        B[_FL * _L + i] = 0.0 if bad else 1.0
        B[_TP * _L + i] = T


@njit(cache=True, error_model="numpy", inline="always")
def _plain_state(y: np.ndarray, lim_theta: float) -> bool:
    """Whether :func:`~slungload.sim.kernels.check_state` with no limit on alpha finds
    nothing: the state finite and the pitch away from its singularity (the caller has
    checked alpha against its own limit)."""
    for j in range(N_STATE):
        if not math.isfinite(y[j]):
            return False
    return not sin_reaches(y[THETA], lim_theta)


@njit(cache=True, error_model="numpy", inline="always")
def _leave(i: int, k: int, restore_y: bool, recorded: bool, B: np.ndarray,
           cstate: np.ndarray, ysave: np.ndarray, csave: np.ndarray, vector: bool,
           sums: np.ndarray, metrics: bool, hand: np.ndarray, active: np.ndarray,
           nrec: np.ndarray) -> None:
    """Lane i leaves the batch at instant k: its state (the period's start if restore_y,
    else its state now, the period not begun) and its controller's memory as they were
    then into ysave and cstate, its metrics so far into sums, and instant k's sample undone
    if it was recorded (the loop of one run records it again; one waiting for the metrics
    is never taken, the lane being out)."""
    r = _YS if restore_y else _Y
    for j in range(N_STATE):
        ysave[i, j] = B[(r + j) * _L + i]
    for j in range(cstate.shape[1]):
        cstate[i, j] = B[(_CS + j) * _L + i] if vector else csave[i, j]
    if metrics:
        for j in range(N_SUMS):
            sums[i, j] = B[(_M + j) * _L + i]
    B[_PEND * _L + i] = 0.0
    if recorded:
        nrec[i] -= 1
    hand[i] = k
    active[i] = False


@njit(cache=True, error_model="numpy")
def _run_lanes(B: np.ndarray, n: int, P: np.ndarray, gains: np.ndarray, cstate: np.ndarray,
               pm: np.ndarray, refs: np.ndarray, ref_of: np.ndarray, kind: int, dt: float,
               n_steps: int, nsub: int, every: int, lim_theta: float, lim_alpha: float,
               hybrid: bool, keep: bool, rec: tuple, sums: np.ndarray, ysave: np.ndarray,
               csave: np.ndarray, hand: np.ndarray, nrec: np.ndarray) -> None:
    """Fly lanes 0 .. n-1 of the buffer B (see the module): their records into rec (the
    index, state, command, delivered command, tension and mode, each a tuple of the
    lanes' arrays) if keep, else their samples into the metrics' rows of B, which start
    as and end in sums (a row per lane); each lane's number of samples into nrec, and
    where one left the batch, the instant into hand (-1 for a lane flown to the end) with
    its state into ysave and its controller's memory into cstate.

    Without a record, instant k's sample waits (the pending row) until period k has been
    flown and found plain, and is taken as period k + 1 begins (:func:`_advance`): a lane
    that leaves before leaves it to the loop of one run, which takes it again."""
    P, gains, cstate, pm, refs = borrowed(P), borrowed(gains), borrowed(cstate), \
        borrowed(pm), borrowed(refs)
    rec_k, rec_y, rec_Uc, rec_Ua, rec_T, rec_mode = (
        borrowed(rec[0]), borrowed(rec[1]), borrowed(rec[2]), borrowed(rec[3]),
        borrowed(rec[4]), borrowed(rec[5]))
    ysave, csave, hand, nrec = borrowed(ysave), borrowed(csave), borrowed(hand), \
        borrowed(nrec)
    sums = borrowed(sums)
    h = dt / nsub
    yc = np.empty(N_STATE)
    Uc = np.empty(4)
    Ua = np.empty(4)
    vector = kind == _MBA
    metrics = not keep
    sure_theta, sure_alpha = lim_theta * (1.0 - SURE), lim_alpha * (1.0 - SURE)
    active = np.zeros(_L, dtype=np.bool_)
    for i in range(n):
        active[i] = True
        hand[i] = -1
        nrec[i] = 0
    for k in range(n_steps + 1):
        # the checks of the period that ended: over all lanes, then exactly for a lane
        # not surely plain
        if k > 0:
            _screen(B, sure_theta, sure_alpha)
        left = 0
        for i in range(n):
            if not active[i]:
                continue
            if k == 0 or B[_FL * _L + i] == 0.0:
                for j in range(N_STATE):
                    yc[j] = B[j * _L + i]
                if k == 0:
                    if check_state(yc, lim_theta, lim_alpha) != EVENT_NONE:
                        _leave(i, 0, False, False, B, cstate, ysave, csave, vector, sums,
                               metrics, hand, active, nrec)
                        continue
                elif (B[_BIG * _L + i] > MEDIUM or sin_reaches(yc[ALPHA], lim_alpha)
                      or not _plain_state(yc, lim_theta)):
                    # (the period that ended reached a state off the chart, or one with
                    # an event: the loop of one run flies that period again, and records
                    # its first instant again)
                    _leave(i, k - 1, True, (k - 1) % every == 0, B, cstate, ysave, csave,
                           vector, sums, metrics, hand, active, nrec)
                    continue
            left += 1
        if left == 0:
            return
        _advance(B, (k - 1) * dt, metrics)
        # lane by lane: the reference's row, and a controller not flown as a vector
        for i in range(n):
            if not active[i]:
                continue
            ref = refs[ref_of[i], k]
            for j in range(ref.shape[0]):
                B[(_REF + j) * _L + i] = ref[j]
            if vector:
                continue
            for j in range(N_STATE):
                yc[j] = B[j * _L + i]
            for j in range(cstate.shape[1]):
                csave[i, j] = cstate[i, j]
            controller_update(kind, k * dt, yc, ref, gains[i], cstate[i], pm[i], dt, Uc)
            saturate_into(Uc, P[i], Ua)
            for j in range(4):
                B[(_UC + j) * _L + i] = Uc[j]
                B[(_U + j) * _L + i] = Ua[j]
        if vector:
            _mba_stage(B, dt)
        _first_stage(B)
        _post(B)
        # lane by lane: a lane whose period cannot go on leaves; the record
        sample = k % every == 0 or k == n_steps
        for i in range(n):
            if not active[i]:
                continue
            if B[_FL * _L + i] == 0.0:
                _leave(i, k, True, False, B, cstate, ysave, csave, vector, sums, metrics,
                       hand, active, nrec)
                continue
            if sample:
                j = nrec[i]
                if keep:
                    out_y, out_Uc, out_Ua = rec_y[i], rec_Uc[i], rec_Ua[i]
                    rec_k[i][j] = k
                    for m in range(N_STATE):
                        out_y[j, m] = B[(_YS + m) * _L + i]
                    for m in range(4):
                        out_Uc[j, m] = B[(_UC + m) * _L + i]
                        out_Ua[j, m] = B[(_U + m) * _L + i]
                    rec_T[i][j] = B[_TP * _L + i]
                    rec_mode[i][j] = MODE_CHART
                else:
                    B[_PEND * _L + i] = 1.0
                nrec[i] = j + 1
            if k == n_steps and vector:  # the memory the run ends with, as alone
                for j in range(_N_MEM):
                    cstate[i, j] = B[(_MEM + j) * _L + i]
        if k == n_steps:  # the last samples taken at once; the lanes flown to the end
            if metrics:
                _take_stage(B, k * dt)
            for i in range(n):
                if active[i]:
                    if metrics:
                        for j in range(N_SUMS):
                            sums[i, j] = B[(_M + j) * _L + i]
                    active[i] = False
            return
        _other_stages(B, h)
        recorded = k % every == 0  # (instant k, not the last: undone by a leave below)
        for _ in range(1, nsub):
            for i in range(n):
                if active[i] and sin_reaches(B[ALPHA * _L + i], lim_alpha):
                    _leave(i, k, True, recorded, B, cstate, ysave, csave, vector, sums,
                           metrics, hand, active, nrec)
            _first_stage(B)
            if hybrid:
                for i in range(n):
                    if active[i] and B[_T * _L + i] < 0.0:
                        _leave(i, k, True, recorded, B, cstate, ysave, csave, vector, sums,
                               metrics, hand, active, nrec)
            _other_stages(B, h)


@functools.cache
def _lanes_for(kind: int) -> Callable:
    """:func:`_run_lanes` for one compiled controller, its code a constant (its kernel
    compiled once, the lanes' loop once per controller; cached on disk)."""

    @njit(cache=True, error_model="numpy")
    def lanes(B: np.ndarray, n: int, P: np.ndarray, gains: np.ndarray, cstate: np.ndarray,
              pm: np.ndarray, refs: np.ndarray, ref_of: np.ndarray, dt: float, n_steps: int,
              nsub: int, every: int, lim_theta: float, lim_alpha: float, hybrid: bool,
              keep: bool, rec: tuple, sums: np.ndarray, ysave: np.ndarray,
              csave: np.ndarray, hand: np.ndarray, nrec: np.ndarray) -> None:
        _run_lanes(B, n, P, gains, cstate, pm, refs, ref_of, kind, dt, n_steps, nsub, every,
                   lim_theta, lim_alpha, hybrid, keep, rec, sums, ysave, csave, hand, nrec)

    return lanes


def fly_lanes(flights: list[Flight], inputs: list[tuple] | None = None,
              record: bool = True) -> list[SimResult] | list[dict]:
    """Fly runs together, as the lanes of one loop (see the module).

    Parameters
    ----------
    flights : list of Flight
        Runs not flown yet, at most :data:`LANES`, each :func:`lane_ready`, all of one
        :func:`lane_key` and one compiled controller kind.
    inputs : list of tuple, optional
        Each run's :meth:`~slungload.sim.flight.Flight.window_inputs` of the whole run, if
        the caller made them (to check each run's input on its own), with a record if
        ``record``; made here if not.
    record : bool
        Keep each run's samples and give its result; else gather its metrics as it is
        flown, in no record (a lane that leaves the batch records the rest of its run
        only), and give them.

    Returns
    -------
    list of SimResult, or list of dict
        Each run's result, as its ``run()`` would give it, float for float; or, without
        a record, its ``run().metrics()``, bit for bit.

    Raises
    ------
    ValueError
        If the flights cannot be one batch (too many, not ready, not alike); if their
        records would not fit in the memory available; for a run's bad input, as
        :meth:`~slungload.sim.flight.Flight.window_inputs` says it.
    RuntimeError
        If one of them was flown already.
    """
    n = len(flights)
    if not 1 <= n <= _L:
        raise ValueError(f"flights: 1 to {_L} runs per batch, got {n}")
    first = flights[0]
    kind = first.form[0] if first.form is not None else -1
    if any(f.flown_once for f in flights):
        raise RuntimeError("flights: a flight is flown once; make another (Flight.from_spec)")
    for f in flights:
        if not lane_ready(f) or lane_key(f) != lane_key(first) or f.form[0] != kind:
            raise ValueError("flights: a batch takes runs that lane_ready() accepts, "
                             "alike by lane_key() and of one controller kind")
    dt, n_steps, nsub, every, lim, _ = lane_key(first)
    n_out = n_steps // every + 2 if record else 0
    check_memory(f"{n} runs flown as lanes", 8.0 * n * (n_out * (N_STATE + 16.125)
                                                     + (n_steps + 1) * 13),
                 "fly fewer runs at a time")
    if inputs is None:
        inputs = [f.window_inputs(0, n_steps, record=record) for f in flights]
    refs, ref_of, seen = [], np.empty(_L, dtype=np.int64), {}
    for i, (f, inp) in enumerate(zip(flights, inputs, strict=True)):
        key = id(f.reference)
        if key not in seen:
            seen[key] = len(refs)
            refs.append(inp[1])
        ref_of[i] = seen[key]
    ref_of[n:] = 0
    comps = [f.form[1] for f in flights]
    # (the unused lanes fly lane 0's numbers, unread)
    pad, pad_comps = [flights[0]] * (_L - n), [comps[0]] * (_L - n)
    B = np.zeros(_ROWS * _L)
    B[_OK * _L:(_OK + 1) * _L] = 1.0
    for i, (f, c) in enumerate(zip(flights + pad, comps + pad_comps, strict=True)):
        B[np.arange(N_STATE) * _L + i] = f.y0
        B[(_P + np.arange(_N_NE)) * _L + i] = ne_params_array(f.p)
        if kind == _MBA:
            B[(_G + np.arange(_N_GAINS)) * _L + i] = c.gains
            B[_TAN * _L + i] = math.tan(c.gains[G_MAX_TILT])  # as mba_update computes it
            B[(_PM + np.arange(_N_PARAMS)) * _L + i] = c.model_params[:_N_PARAMS]
            B[(_MEM + np.arange(_N_MEM)) * _L + i] = c.state
            B[(_CS + np.arange(_N_MEM)) * _L + i] = c.state  # (a lane leaving at once)
            B[(_PP + np.arange(_N_PARAMS)) * _L + i] = f.p[:_N_PARAMS]
    P = np.array([f.p for f in flights])
    gains = np.array([c.gains for c in comps])
    cstate = np.array([c.state for c in comps])
    pm = np.array([c.model_params for c in comps])
    # each run's own record (window_inputs made it): arrays of a few MB, which the
    # allocator recycles from run to run, where one block for the batch would be mapped
    # afresh each time (page faults for every run); the unused lanes are given
    # lane 0's, which they never write (and with no record, all are one of one sample)
    outs = ([inp[4] for inp in inputs] + [inputs[0][4]] * (_L - n) if record
            else [empty_record(1, N_STATE)] * _L)
    rec = tuple(tuple(o[c] for o in outs) for c in (0, 1, 2, 3, 4, 6))
    accs = [MetricsAccumulator() for _ in flights] if not record else []
    sums = (np.array([a.start(f) for a, f in zip(accs, flights, strict=True)]) if accs
            else np.empty((1, N_SUMS)))
    if accs:  # the accumulators as the buffer's rows (the unused lanes: lane 0's)
        for i in range(_L):
            B[(_M + np.arange(N_SUMS)) * _L + i] = sums[i if i < n else 0]
    ysave, csave = np.empty((n, N_STATE)), cstate.copy()
    hand, nrec = np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
    with noticed("the simulator's lanes"):
        _lanes_for(kind)(B, n, P, gains, cstate, pm, np.stack(refs), ref_of, dt, n_steps,
                         nsub, every, lim, lim, first.cable_code == CABLE_HYBRID, record, rec,
                         sums, ysave, csave, hand, nrec)
    results: list = []
    for i, (f, comp, inp) in enumerate(zip(flights, comps, inputs, strict=True)):
        comp.state[:] = cstate[i]
        j, ev, k_end, k = int(nrec[i]), EVENT_NONE, n_steps, int(hand[i])
        k_rest = k if k >= 0 else n_steps + 1  # the instants the loop of one run flies
        # (given its own copy of the reference's rows: they may be shared, read-only)
        ref_rest = np.array(inp[1][k_rest:])
        if record:  # into the rest of the run's record
            win = (None, ref_rest, inp[2], inp[3], tuple(o[j:] for o in inp[4]))
        else:  # into a record of their own (of one unwritten sample if none are left)
            win = f.window_inputs(k_rest, n_steps, ref_rest)
        if k >= 0:
            f._scratch[0][:N_STATE] = ysave[i]
            with noticed():  # (the first lane to leave may compile the loop of one run)
                n_more, ev, k_end = compiled_loop(f.model_code, kind)(
                    f.y0, f.p, dt, n_steps, k, n_steps, nsub, comp.gains, comp.state,
                    comp.model_params, win[1], win[2], lim, lim, f.cable_code,
                    f.restitution, win[3], f.wset, f.hyb, every, win[4], f._scratch)
        else:
            n_more = 0
        if record:
            results.append(f.flown(inp, 0, n_steps, j + n_more, ev, k_end))
        else:
            accs[i].sums = sums[i].copy()
            rest = f.flown(win, k_rest, n_steps, n_more, ev, k_end)
            results.append(accs[i].add(rest).result())
    return results


def ne_params_array(p: np.ndarray) -> np.ndarray:
    """:func:`~slungload.models.newton_euler.ne_params` as an array (the buffer's rows).

    Parameters
    ----------
    p : ndarray
        A parameter array.

    Returns
    -------
    ndarray, shape (11,)
    """
    return np.array(ne_params(p))
