"""The one door to the simulator: :func:`fly` flies one :class:`~slungload.sim.spec.FlightSpec`
or many, :func:`fly_each` gives many back as they are flown, :func:`windows` flies one
window after window in flat memory.

The engine alone decides how the specs fly:

- a spec whose flight can be a lane (:func:`slungload.sim.lanes.lane_ready`: the
  Newton-Euler model, a compiled controller, a calm run, no winch) waits for others like
  it (:func:`~slungload.sim.lanes.lane_key`, the same controller kind); when
  :data:`~slungload.sim.lanes.LANES` of them wait they fly together as the lanes of one
  loop, and a group of fewer than :data:`~slungload.sim.lanes.MIN_LANES` flies one after
  the other (as fast there);
- every other spec flies alone, whole, as soon as it comes;
- the runs of one reference on one control grid share its packed samples, read-only.

However it flies, each flight's result is the one it gives flown alone, float for float
(``tests/test_lanes.py``). A spec's controller is reset at the start of its flight, and a
compiled controller's memory is the flight's own
(:meth:`~slungload.sim.flight.Flight.from_spec`), so specs that share a controller
object fly together as well.
"""

from __future__ import annotations

import copy
from collections.abc import Iterable, Iterator

from slungload.results import SimResult
from slungload.sim.flight import WINDOW, Flight
from slungload.sim.lanes import LANES, MIN_LANES, fly_lanes, lane_key, lane_ready
from slungload.sim.spec import FlightSpec

__all__ = ["fly", "fly_each", "windows", "PENDING"]

#: Specs :func:`fly_each` keeps waiting for others like them, at most.
PENDING = 2 * LANES


def _checked(spec: object) -> FlightSpec:
    if not isinstance(spec, FlightSpec):
        raise ValueError(f"spec: expected a FlightSpec (slungload.flight_spec), got "
                         f"{type(spec).__name__}")
    return spec


def fly(specs: FlightSpec | Iterable[FlightSpec], *, metrics: bool = False,
        ) -> SimResult | dict | list:
    """Fly one flight, or many.

    Parameters
    ----------
    specs : FlightSpec or iterable of FlightSpec
        What to fly (:func:`slungload.flight_spec`, :func:`slungload.scenario_spec`).
    metrics : bool
        Give each flight's metrics (:meth:`~slungload.SimResult.metrics`, its default
        arguments) rather than its result; flights that fly as lanes then keep no record.

    Returns
    -------
    SimResult or dict, or list of them
        For one spec its result (or metrics); for many, theirs in the order given.

    Raises
    ------
    ValueError
        For something that is not a FlightSpec; when a flight's arrays would not fit in
        the memory available (then :func:`windows`); for a reference or disturbance that
        gives bad samples. With many specs, the first such error in their order, once
        all have flown (:func:`fly_each` gives each its own).

    Examples
    --------
    >>> import slungload as sl
    >>> res = sl.fly(sl.flight_spec(controller="mba", duration=1.0))
    >>> res.completed
    True
    """
    if isinstance(specs, FlightSpec):
        return _result(Flight.from_spec(specs), specs, metrics)
    items = list(specs)
    out: list = [None] * len(items)
    for i, res in fly_each(items, metrics=metrics):
        out[i] = res
    for res in out:
        if isinstance(res, Exception):
            raise res
    return out


def fly_each(specs: Iterable[FlightSpec | Exception], *, metrics: bool = False,
             ) -> Iterator[tuple[int, SimResult | dict | Exception]]:
    """Fly many flights, each given back as soon as it has flown (see the module).

    A flight that fails does not stop the others: what it raised is its result. At most
    :data:`PENDING` specs wait for others like them, so that a caller who keeps only
    what it needs of each holds few flights at a time.

    Parameters
    ----------
    specs : iterable of FlightSpec or Exception
        What to fly; an Exception in their place (a spec that could not be built) comes
        back as the result of its place.
    metrics : bool
        As for :func:`fly`.

    Yields
    ------
    tuple (int, SimResult or dict or Exception)
        The spec's place in ``specs`` and its result (or metrics), or what it raised;
        every spec once, in the order they are flown.
    """
    groups: dict[tuple, list] = {}
    packed: dict[int, tuple] = {}
    for i, spec in enumerate(specs):
        if isinstance(spec, Exception):
            yield i, spec
            continue
        try:
            flight = Flight.from_spec(_checked(spec))
            if not lane_ready(flight):
                yield i, _flown(flight, spec, metrics)
                continue
            # the runs of one reference on one grid share its samples, read-only (as a
            # remembered trajectory's are), packed once
            known = packed.get(id(flight.reference))
            if known is not None and (known[0] is not flight.reference
                                      or known[1] != (flight.dt, flight.n_steps)):
                known = None
            flight.check_memory()
            inputs = flight.window_inputs(0, flight.n_steps,
                                          None if known is None else known[2],
                                          record=not metrics)
            if known is None:
                if len(packed) >= 8:  # (those of the batches still to fly live on in them)
                    packed.clear()
                inputs[1].setflags(write=False)
                packed[id(flight.reference)] = (flight.reference, (flight.dt, flight.n_steps),
                                                inputs[1])
        except Exception as exc:  # the flight's own error, given back in its place
            yield i, exc
            continue
        key = (lane_key(flight), flight.form[0])
        groups.setdefault(key, []).append((i, flight, inputs, spec))
        if len(groups[key]) == LANES:
            yield from _fly_batch(groups.pop(key), metrics)
        elif sum(len(g) for g in groups.values()) > PENDING:  # too many kinds waiting
            for group in groups.values():
                yield from _fly_batch(group, metrics)
            groups.clear()
    for group in groups.values():
        yield from _fly_batch(group, metrics)


def windows(spec: FlightSpec, size: int = WINDOW) -> Iterator[SimResult]:
    """Fly one flight window after window, in flat memory however long it is.

    Parameters
    ----------
    spec : FlightSpec
        The flight.
    size : int
        Control instants per window (>= 1); the last window takes what is left.

    Yields
    ------
    SimResult
        Each window's samples, with the spec's ``info`` (see
        :meth:`slungload.sim.flight.Flight.windows`); put end to end they are the whole
        flight's, float for float.

    Raises
    ------
    ValueError
        For something that is not a FlightSpec, a bad ``size``, or a reference or
        disturbance that gives bad samples.
    """
    for piece in Flight.from_spec(_checked(spec)).windows(size):
        piece.info.update(_info(spec))
        yield piece


def _info(spec: FlightSpec) -> dict:
    """A result's own copy of the spec's info (its nested tables too)."""
    return copy.deepcopy(dict(spec.info))


def _result(flight: Flight, spec: FlightSpec, metrics: bool) -> SimResult | dict:
    """The flight flown alone, whole, with its spec's info (or its metrics)."""
    res = flight.run()
    res.info.update(_info(spec))
    return res.metrics() if metrics else res


def _flown(flight: Flight, spec: FlightSpec, metrics: bool) -> SimResult | dict | Exception:
    """:func:`_result`, or what it raised."""
    try:
        return _result(flight, spec, metrics)
    except Exception as exc:  # what the flight raised, given back in its place
        return exc


def _fly_batch(batch: list, metrics: bool,
               ) -> Iterator[tuple[int, SimResult | dict | Exception]]:
    """A group of :func:`fly_each`: as lanes if there are enough of them to pay
    (:data:`~slungload.sim.lanes.MIN_LANES`), else one after the other."""
    results: list = []
    failed: Exception | None = None
    if len(batch) >= MIN_LANES:
        try:
            results = fly_lanes([b[1] for b in batch], [b[2] for b in batch],
                                record=not metrics)
        except Exception as exc:  # (too big a batch for the memory...): one after the
            results, failed = [], exc  # other, each flight then says what it has
    for n, (i, flight, _, spec) in enumerate(batch):
        if n < len(results):
            if not metrics:
                results[n].info.update(_info(spec))
            yield i, results[n]
        elif failed is not None and flight.flown_once:  # (the batch failed after it flew)
            yield i, failed
        else:
            yield i, _flown(flight, spec, metrics)
