"""A prepared run, flown whole or window after window.

:meth:`Flight.from_spec` makes the :class:`Flight` of a checked
:class:`~slungload.sim.spec.FlightSpec`; :func:`~slungload.simulate` flies it whole
(:meth:`Flight.run`, one window of all the instants ``0 .. n_steps``). A long run is
flown window after window (:meth:`Flight.windows`): each window's reference, input rows
and winch rows are sampled for its own instants only, and its samples come back as a
:class:`~slungload.SimResult` of their own, so that memory stays flat however long the
run; the state, the controller's memory and the cable's record are carried from one
window to the next (:mod:`slungload.sim.loop`). The windows' samples, put end to end,
are the whole run's float for float (a test holds them to it); the metrics of a run
flown in windows are accumulated window by window
(:class:`slungload.metrics.MetricsAccumulator`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np

from slungload import buffers
from slungload import validation as check
from slungload.control.base import Controller, ReferenceSample
from slungload.control.registry import compiled_form
from slungload.environment.base import N_D, Disturbance, zero_rows
from slungload.events import EV_NONFINITE, EVENT_NONE, event_from_code
from slungload.models.base import Model
from slungload.models.winch_servo import NO_WINCH, Winch
from slungload.params import Params
from slungload.results import SimResult
from slungload.sim.compiling import noticed
from slungload.sim.hybrid import (
    H_PHASES,
    H_SLACK_TIME,
    H_SWITCHES,
    MODE_CHART,
    MODE_SLACK,
    SWITCH_LOG,
    hybrid_arrays,
)
from slungload.sim.limits import MAX_POSITION, check_memory
from slungload.sim.loop import compiled_loop, fill_chart_loads, loop_arrays, run_python
from slungload.sim.spec import FlightSpec
from slungload.trajectories import Trajectory
from slungload.trajectories.base import REF_WIDTH

__all__ = ["Flight", "WINDOW", "empty_record"]

#: Control periods per window of :meth:`Flight.windows` by default (10 s at 1 kHz).
WINDOW = 10_000


def _bytes_needed(n_steps: int, n_out: int, n_state: int) -> float:
    """Bytes the run allocates: the time grid and packed reference at every control
    instant, and the recorded samples (state, two commands, tension, index, the load's
    position and velocity, cable mode) and the hybrid cable's switch log."""
    return 8.0 * ((n_steps + 1) * 13 + n_out * (n_state + 16.125) + 1.125 * SWITCH_LOG)


def _check_positions(t: np.ndarray, pos: np.ndarray) -> None:
    """Refuse a reference that leaves the flat, local world the model is."""
    if pos.size and np.abs(pos).max() <= MAX_POSITION:  # the usual case, at a glance
        return
    far = np.flatnonzero(~(np.abs(pos) <= MAX_POSITION).all(axis=1))
    if far.size:
        raise ValueError(f"reference: the position {check.show(pos[far[0]])} m at t = "
                         f"{t[far[0]]:g} s is beyond {MAX_POSITION:g} m from the origin on "
                         "an axis (the model is a flat, local world)")


def empty_record(n_out: int, n_state: int) -> tuple:
    """A record of n_out samples, not written yet (see :mod:`slungload.sim.loop`).

    Parameters
    ----------
    n_out : int
        Samples it holds.
    n_state : int
        The state's length.

    Returns
    -------
    tuple of 7 ndarray
        Index, state, command, delivered command, tension, load, cable mode.
    """
    return (buffers.empty(n_out, np.int64), buffers.empty((n_out, n_state)),
            buffers.empty((n_out, 4)), buffers.empty((n_out, 4)), buffers.empty(n_out),
            buffers.empty((n_out, 6)), buffers.empty(n_out, np.int8))


def _initial_sample(outs: tuple, y0: np.ndarray) -> int:
    """Record the initial state as sample 0 of a run whose first command was not finite:
    the state at rest, the command, the delivered command and the tension NaN (none was
    delivered). Returns the number of samples, 1."""
    out_k, out_y, out_Uc, out_Ua, out_T, _, out_mode = outs
    out_k[0] = 0
    out_y[0] = y0
    out_Uc[0] = out_Ua[0] = out_T[0] = np.nan
    out_mode[0] = MODE_CHART
    return 1


@dataclass
class Flight:
    """A run whose inputs are checked, ready to fly (made by
    :meth:`from_spec`; the fields are its pieces, SI units).

    Parameters
    ----------
    model : Model
        The plant.
    controller : Controller
        The controller, reset for this run.
    form : tuple (int, CompiledController) or None
        Its compiled form, or None to call it from Python.
    reference : Trajectory
        The desired path.
    dt : float
        Control period (s).
    n_steps : int
        Control periods; instants ``0 .. n_steps``.
    substeps : int
        RK4 steps per period.
    every : int
        Record every ``every``-th instant (and the last).
    lim : float
        Singularity threshold (:func:`slungload.sim.kernels.check_state`).
    cable : str
        The cable model's name.
    cable_code : int
        Its code.
    restitution : float
        The hybrid cable's restitution.
    y0 : ndarray
        Initial state.
    p : ndarray
        The plant's parameter array (a winch writes its pull into it).
    winch : Winch or None
        The winch of a 9-DOF run.
    wset : ndarray, shape (5,)
        The winch's settings.
    disturbances : list of Disturbance
        What pushes from outside.
    model_code : int
        The model's code in the dispatch.
    hyb : tuple
        The hybrid cable's record, carried.
    """

    model: Model
    controller: Controller
    form: tuple | None
    reference: Trajectory
    dt: float
    n_steps: int
    substeps: int
    every: int
    lim: float
    cable: str
    cable_code: int
    restitution: float
    y0: np.ndarray
    p: np.ndarray
    winch: Winch | None
    wset: np.ndarray
    disturbances: list[Disturbance]
    model_code: int
    hyb: tuple

    def __post_init__(self) -> None:
        self._scratch = loop_arrays(self.model.layout.size)
        self._streams = [x.stream(self.dt) for x in self.disturbances]
        self._next = 0  # the first instant not flown yet
        self._over = False
        #: The code of the event that ended the run (:mod:`slungload.events`; 0 for none).
        self.event_code = EVENT_NONE
        #: The instant the carried state belongs to (the event's, if one ended the run).
        self.k_reached = 0

    @classmethod
    def from_spec(cls, spec: FlightSpec) -> Flight:
        """The flight of a spec, ready to fly once; its controller reset for it.

        A compiled controller's memory and gains are copied for the flight, so that
        flights of one spec, or of specs that share a controller, never share them; a
        controller run from Python is called as it is (two flights of one such
        controller in the air at once share its memory).

        Parameters
        ----------
        spec : FlightSpec
            The flight (:func:`slungload.sim.spec.flight_spec`).

        Returns
        -------
        Flight
        """
        ctrl = spec.controller
        ctrl.set_control_period(spec.dt)
        ctrl.reset()
        form = compiled_form(ctrl)
        if form is not None:  # the flight's own memory and gains: flights never share them
            code, comp = form
            form = code, dataclasses.replace(comp, gains=comp.gains.copy(),
                                             state=comp.state.copy())
        winch = spec.winch
        return cls(model=spec.model, controller=ctrl, form=form,
                   reference=spec.reference, dt=spec.dt, n_steps=spec.n_steps,
                   substeps=spec.substeps, every=spec.every, lim=spec.lim, cable=spec.cable,
                   cable_code=spec.cable_code, restitution=spec.restitution,
                   y0=np.array(spec.x0), p=spec.model.p.copy(), winch=winch,
                   wset=NO_WINCH.copy() if winch is None else winch.settings(),
                   disturbances=list(spec.disturbances), model_code=spec.model_code,
                   hyb=hybrid_arrays())

    @property
    def duration(self) -> float:
        """The run's simulated time ``n_steps dt`` (s)."""
        return self.n_steps * self.dt

    @property
    def flown_once(self) -> bool:
        """Whether some of the run was flown already (a Flight is flown once)."""
        return bool(self._next or self._over)

    @property
    def params(self) -> Params:
        """The plant's parameters."""
        return self.model.params

    @property
    def rest_time(self) -> float:
        """When the reference comes to rest (s; inf if never)."""
        return float(self.reference.rest_time)

    @property
    def disturbed_until(self) -> float:
        """The end of the last transient disturbance (s; 0 if none)."""
        return max((float(x.transient_until) for x in self.disturbances), default=0.0)

    def run(self) -> SimResult:
        """Fly the whole run in one window.

        Returns
        -------
        SimResult
            Its samples up to the end or the first event.

        Raises
        ------
        ValueError
            If its arrays would not fit in the memory available (then fly it in
            :meth:`windows`).
        """
        self.check_memory()
        return next(self.windows(self.n_steps + 1))

    def check_memory(self) -> None:
        """Refuse to fly the whole run in one window if its arrays would not fit.

        Raises
        ------
        ValueError
            If its arrays would not fit in the memory available, saying what to do.
        """
        n_out = self.n_steps // self.every + 2
        rows_bytes = 16.0 * (self.n_steps + 1) * N_D if self.disturbances else 0.0
        check_memory(f"duration = {self.duration:g} s",
                     _bytes_needed(self.n_steps, n_out, self.model.layout.size) + rows_bytes,
                     "shorten the duration, lengthen dt, keep fewer samples (record_every) "
                     "or fly it window after window (slungload.windows)")

    def windows(self, size: int = WINDOW) -> Iterator[SimResult]:
        """Fly the run window after window.

        Parameters
        ----------
        size : int
            Control instants per window (>= 1); the last window takes what is left, and
            at least two instants.

        Yields
        ------
        SimResult
            Each window's samples (those of its instants that ``every`` keeps, and the
            run's last), with the cable's counts so far; the last one yielded ends the
            run, at its end or at its first event (its ``event``).

        Raises
        ------
        ValueError
            Before the first window, for a reference that leaves the flat world
            (:data:`~slungload.sim.limits.MAX_POSITION`) anywhere in the run; during
            the flight, for a disturbance whose rows of a window are not finite (what
            was flown before is yielded already).
        RuntimeError
            If the flight was already flown (a Flight is flown once).
        """
        size = check.integer("size", size, 1)
        if self.flown_once:
            raise RuntimeError("this flight was already flown: make another from its spec")
        if size <= self.n_steps:  # the whole reference checked before the first window
            for k in range(0, self.n_steps + 1, size):
                t = np.arange(k, min(k + size, self.n_steps + 1)) * self.dt
                _check_positions(t, self.reference.evaluate(t).pos)
        while not self._over:
            k_first = self._next
            k_last = min(k_first + size - 1, self.n_steps)
            if self.n_steps - k_last == 1:
                k_last = self.n_steps  # no window of one instant at the end
            yield self._fly(k_first, k_last)

    def window_inputs(self, k_first: int, k_last: int, packed: np.ndarray | None = None,
                      record: bool = True) -> tuple:
        """What the loop needs to fly the instants k_first .. k_last, and the record.

        Parameters
        ----------
        k_first, k_last : int
            The window's first and last instants.
        packed : ndarray, optional
            The packed reference at those instants, if the caller has it already (another
            run's window_inputs of the same reference and instants gave it, checked).
        record : bool
            Make the empty record (else None in its place: the batched loop, gathering a
            run's metrics as it flies, keeps no record of the instants it flies).

        Returns
        -------
        tuple
            The instants ``t`` (s), the packed reference at them, the external-input rows
            ``d``, the winch's reference rows ``wref`` and the empty record ``outs`` (see
            :mod:`slungload.sim.loop`).

        Raises
        ------
        ValueError
            For a reference that leaves the flat world, or disturbance rows that are not
            finite.
        """
        t = np.multiply(np.arange(k_first, k_last + 1), self.dt,
                        out=buffers.empty(k_last + 1 - k_first))
        if packed is None:
            ref = self.reference.evaluate(t)
            ref_packed = ref.packed_view()  # a trajectory that filled _blank: no copy
            if ref_packed is None or not ref_packed.flags.writeable:
                ref_packed = ref.packed(out=buffers.empty((t.size, REF_WIDTH)))
            _check_positions(t, ref.pos)
        else:
            ref_packed = packed
        d = self._rows(k_first, k_last)
        wref = (np.ascontiguousarray(self.winch.sample(t)) if self.winch is not None
                else np.zeros((1, 3)))
        n_out = (k_last - k_first) // self.every + 2
        return t, ref_packed, d, wref, (empty_record(n_out, self.model.layout.size)
                                        if record else None)

    def flown(self, inputs: tuple, k_first: int, k_last: int, n_rec: int, ev: int,
              k_end: int) -> SimResult:
        """The window k_first .. k_last as a result, once a loop has flown it.

        Parameters
        ----------
        inputs : tuple
            What :meth:`window_inputs` gave, the record filled.
        k_first, k_last : int
            The window's first and last instants.
        n_rec, ev, k_end : int
            What the loop returned: samples recorded, the event code and the instant the
            run ended (:func:`slungload.sim.loop.run_compiled`).

        Returns
        -------
        SimResult
        """
        t, ref_packed, _, _, outs = inputs
        self._next = k_last + 1
        self._over = ev != EVENT_NONE or k_last == self.n_steps
        self.event_code = int(ev)
        self.k_reached = int(k_end) if ev != EVENT_NONE else min(k_last + 1, self.n_steps)
        if (ev == EV_NONFINITE and n_rec == 0 and k_first == 0 and k_end == 0
                and outs[0].size and np.all(np.isfinite(self.y0))):
            n_rec = _initial_sample(outs, self.y0)
        return self._result(t, ref_packed, k_first, outs, n_rec, ev, k_end)

    def _fly(self, k_first: int, k_last: int) -> SimResult:
        """The instants k_first .. k_last, as a result of their own."""
        dt = self.dt
        inputs = self.window_inputs(k_first, k_last)
        _, ref_packed, d, wref, outs = inputs
        if self.form is not None:
            code, comp = self.form
            with noticed():
                n_rec, ev, k_end = compiled_loop(self.model_code, code)(
                    self.y0, self.p, dt, self.n_steps, k_first, k_last, self.substeps,
                    comp.gains, comp.state, comp.model_params, ref_packed, d, self.lim,
                    self.lim, self.cable_code, self.restitution, wref, self.wset, self.hyb,
                    self.every, outs, self._scratch)
        else:
            with noticed():
                n_rec, ev, k_end = run_python(
                    self._command(ref_packed, k_first), self.model_code, self.y0, self.p,
                    dt, self.n_steps, k_first, k_last, self.substeps, d, self.lim,
                    self.cable_code, self.restitution, wref, self.wset, self.hyb,
                    self.every, outs, self._scratch)
        return self.flown(inputs, k_first, k_last, n_rec, ev, k_end)

    def _rows(self, k_first: int, k_last: int) -> np.ndarray:
        """The external-input rows of the window: the disturbances' sum on its instants and
        the next window's first, or one row of zeros held for a calm run."""
        if not self._streams:
            return zero_rows(1)
        t = np.arange(k_first, min(k_last + 1, self.n_steps) + 1) * self.dt
        rows = zero_rows(t.size)
        for x, rows_at in zip(self.disturbances, self._streams, strict=True):
            add = np.asarray(rows_at(t), dtype=float)
            if add.shape != rows.shape or not np.all(np.isfinite(add)):
                raise ValueError(f"disturbance {x.name!r}: sample() must give finite rows "
                                 f"of shape {rows.shape}, got {add.shape}")
            rows += add
        return rows

    def _command(self, ref_packed: np.ndarray,
                 k_first: int) -> Callable[[int, float, np.ndarray], np.ndarray]:
        """The Python controller's command at instant k of the window."""
        ctrl = self.controller

        def command(k: int, tk: float, y: np.ndarray) -> np.ndarray:
            out = ctrl.update(tk, y, ReferenceSample(tk, ref_packed[k - k_first]))
            real = (out.dtype.kind in "iuf" if isinstance(out, np.ndarray)
                    else check.is_sequence(out) and all(check.is_number(u) for u in out))
            Uc = np.asarray(out, dtype=float) if real else None
            if Uc is None or Uc.shape != (4,):
                raise ValueError(
                    f"controller {ctrl.name!r}: update() at t = {tk:g} s returned "
                    f"{check.show(out)}; it must return 4 real numbers [U1..U4] (N, N m)"
                )
            return Uc

        return command

    def _result(self, t: np.ndarray, ref_packed: np.ndarray, k_first: int, outs: tuple,
                n_rec: int, ev: int, k_end: int) -> SimResult:
        out_k, out_y, out_Uc, out_Ua, out_T, out_L, out_mode = outs
        mdl = self.model
        fill_chart_loads(out_y[:n_rec], out_mode[:n_rec], mdl.params.cable_length,
                         self.winch is not None, out_L[:n_rec])
        event = None if ev == EVENT_NONE else event_from_code(int(ev), float(k_end * self.dt))
        idx = out_k[:n_rec] - k_first
        if not ref_packed.flags.writeable:  # samples shared by runs: this run's own copy
            ref_packed = ref_packed[:n_rec].copy() if self.every == 1 else ref_packed
        head, switch_t, switch_taut = self.hyb
        n_switch = min(int(head[H_SWITCHES]), SWITCH_LOG)
        ts = t[idx] if self.every > 1 else t[:n_rec]
        r_ref = None
        if self.winch is not None:  # the reference length at the samples (none for a force)
            r_ref = (self.winch.sample(ts)[:, 0] if self.winch.mode == "length"
                     else np.full(ts.size, np.nan))
        return SimResult(
            t=ts,
            state=out_y[:n_rec],
            U_cmd=out_Uc[:n_rec],
            U=out_Ua[:n_rec],
            tension=out_T[:n_rec],
            reference=ref_packed[idx] if self.every > 1 else ref_packed[:n_rec],
            params=mdl.params,
            model=mdl.name,
            controller=self.controller.name,
            dt=self.dt,
            rest_time=self.rest_time,
            disturbed_until=self.disturbed_until,
            event=event,
            layout=mdl.layout,
            load=out_L[:n_rec],
            taut=out_mode[:n_rec] != MODE_SLACK,
            cable=self.cable,
            switch_t=switch_t[:n_switch].copy(),
            switch_taut=switch_taut[:n_switch].astype(bool),
            slack_time=float(head[H_SLACK_TIME]),
            slack_phases=int(head[H_PHASES]),
            switches=int(head[H_SWITCHES]),
            cable_reference=r_ref,
            winch=None if self.winch is None else self.winch.to_dict(),
        )
