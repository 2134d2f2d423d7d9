"""Flights stepped from outside: the command of each control period given from Python.

A learning environment, a controller under test in another process, a human at a
joystick: each decides the next command from what the flight has done so far.
:class:`Stepper` holds B flights (:class:`~slungload.sim.spec.FlightSpec`) and advances
them ``k`` control periods at a time, the command ``U = [U1 (N), U2, U3, U4 (N m)]`` of
each flight held over those periods (the zero-order hold of the simulator), through the
same compiled loop a flight flown whole goes through
(:func:`slungload.sim.loop.run_compiled`, window after window). So a flight stepped with
the commands a recorded flight gave is that flight, float for float
(``tests/test_stepper.py``).

What it exposes are arrays it owns and updates in place, not copies: :attr:`Stepper.state`
(B, n), the model's state of every flight at the instant reached; :attr:`Stepper.tension`
(B,), the cable's tension at the last instant flown (N); :attr:`Stepper.event` (B,), the
code of the event that ended a flight (0 while it flies; :mod:`slungload.events`); and
:attr:`Stepper.k` (B,), the instant each flight has reached. A flight that ended is left
as it ended; the others go on.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from slungload import validation as check
from slungload.control.open_loop import ConstantCommand
from slungload.sim.flight import Flight
from slungload.sim.spec import FlightSpec

__all__ = ["Stepper"]


class Stepper:
    """B flights advanced ``k`` control periods at a time, their commands from Python.

    Parameters
    ----------
    flights : sequence of FlightSpec (or of Flight)
        The flights (:func:`slungload.flight_spec`), each with a
        :class:`~slungload.control.open_loop.ConstantCommand` as its controller (the
        command it holds until the first :meth:`step`; each flight holds its own), all
        with the same control period.

    Raises
    ------
    ValueError
        For no flight, a flight whose controller is not a constant command, a flight
        flown already, or flights of different control periods.
    """

    def __init__(self, flights: Sequence[FlightSpec | Flight]) -> None:
        flights = [Flight.from_spec(f) if isinstance(f, FlightSpec) else f for f in flights]
        if not flights:
            raise ValueError("flights: at least one flight is needed")
        for i, f in enumerate(flights):
            if not isinstance(f.controller, ConstantCommand) or f.form is None:
                raise ValueError(f"flights[{i}]: its controller must be a ConstantCommand "
                                 "(the command the stepper sets each step), got "
                                 f"{f.controller.name!r}")
            if f.flown_once:
                raise ValueError(f"flights[{i}]: flown already; give its spec instead")
            if f.dt != flights[0].dt:
                raise ValueError(f"flights[{i}]: dt = {f.dt:g} s, the others "
                                 f"{flights[0].dt:g} s; one control period for all")
        self._flights = flights
        n = max(f.model.layout.size for f in flights)
        m = flights[0]._scratch[0].shape[0] - flights[0].model.layout.size  # the slack room
        self._carried = np.zeros((len(flights), n + m))
        for i, f in enumerate(flights):  # each loop carries its state in a row of ours
            size = f._scratch[0].shape[0]
            f._scratch = (self._carried[i, :size], *f._scratch[1:])
        #: The model's state of each flight at the instant reached (B, n); SI, rad.
        self.state = self._carried[:, :n]
        #: The cable's tension at the last instant flown (B,), N.
        self.tension = np.zeros(len(flights))
        #: The event code that ended each flight (B,); 0 while it flies.
        self.event = np.zeros(len(flights), dtype=np.int64)
        #: The instant each flight has reached (B,): ``k dt`` is its time (s).
        self.k = np.zeros(len(flights), dtype=np.int64)
        for i, f in enumerate(flights):
            self.state[i, :f.model.layout.size] = f.y0

    @property
    def dt(self) -> float:
        """The control period (s)."""
        return self._flights[0].dt

    @property
    def done(self) -> np.ndarray:
        """Whether each flight has ended (an event, or its last instant reached), (B,)."""
        return np.array([f._over for f in self._flights])

    def step(self, commands: np.ndarray, k: int = 1) -> np.ndarray:
        """Hold each flight's command for ``k`` control periods and fly them.

        Parameters
        ----------
        commands : array_like, shape (B, 4) or (4,)
            Each flight's command ``[U1 (N), U2, U3, U4 (N m)]``, held over the periods
            (one row for all); the rotor limits apply, as to any command.
        k : int
            Control periods to fly (>= 1); a flight's last period ends it.

        Returns
        -------
        ndarray, shape (B,)
            Whether each flight has ended (:attr:`done`).

        Raises
        ------
        ValueError
            For commands of another shape or not finite.
        """
        k = check.integer("k", k, 1)
        u = np.asarray(commands, dtype=float)
        b = len(self._flights)
        if u.shape == (4,):
            u = np.broadcast_to(u, (b, 4))
        if u.shape != (b, 4) or not np.all(np.isfinite(u)):
            raise ValueError(f"commands: expected {b} rows of 4 finite numbers (N, N m), got "
                             f"shape {np.shape(commands)}")
        for i, f in enumerate(self._flights):
            if f._over:
                continue
            f.form[1].gains[:4] = u[i]
            k_first = f._next
            k_last = min(k_first + k - 1, f.n_steps)
            res = f._fly(k_first, k_last)
            self.k[i] = f.k_reached
            if res.tension.size:
                self.tension[i] = res.tension[-1]
            self.event[i] = f.event_code
        return self.done
