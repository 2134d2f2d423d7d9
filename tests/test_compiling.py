"""A flight that waits for the compiler says so (slungload.sim.compiling): once a
process, on the ``slungload`` logger, and nothing is left registered with numba."""

from __future__ import annotations

import contextlib
import logging

import numba
import numpy as np
from numba.core import event

import slungload as sl
from slungload.sim import compiling


class _Kept(logging.Handler):
    """The records the package's logger gives, whatever else configured logging."""

    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.messages: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.messages.append(record.getMessage())


@contextlib.contextmanager
def _said(monkeypatch):
    monkeypatch.setattr(compiling, "_SAID", type(compiling._SAID)())  # as a new process
    monkeypatch.setattr(compiling.LOGGER, "disabled", False)  # (another library's config)
    kept = _Kept()
    compiling.LOGGER.addHandler(kept)
    try:
        yield kept.messages
    finally:
        compiling.LOGGER.removeHandler(kept)


def _fresh():
    @numba.njit
    def f(x):
        s = 0.0
        for i in range(x.size):
            s += np.sin(x[i]) * i
        return s

    return f


def test_a_compile_is_announced_once_a_process(monkeypatch):
    before = list(event._registered["numba:compile"])
    with _said(monkeypatch) as said:
        with compiling.noticed("a test function", after=0.0):
            _fresh()(np.ones(3))
        with compiling.noticed("a second function", after=0.0):
            _fresh()(np.ones(3))
    assert len(said) == 1
    assert said[0].startswith("slungload: compiling a test function for this version of the "
                              "code (once: later runs load it from the cache;")
    assert event._registered["numba:compile"] == before  # nothing left with numba


def test_no_notice_without_a_compile_or_before_the_delay(monkeypatch):
    f = _fresh()
    f(np.ones(3))  # compiled before the block
    with _said(monkeypatch) as said:
        with compiling.noticed("nothing", after=0.0):
            f(np.ones(3))
        with compiling.noticed("a quick compile", after=600.0):
            _fresh()(np.ones(3))
    assert said == []


def test_every_flight_calls_the_compiled_loop_under_the_notice(monkeypatch):
    entered = []

    @contextlib.contextmanager
    def recorder(what="the simulator", after=None):
        entered.append(what)
        yield

    monkeypatch.setattr("slungload.sim.flight.noticed", recorder)
    p = sl.Params.sadr2014()
    sl.simulate(p, "mba", sl.trajectories.Circle(), 0.05)  # compiled controller
    sl.simulate(p, [p.hover_thrust, 0.0, 0.0, 0.0], sl.trajectories.Circle(), 0.05)
    assert entered == ["the simulator", "the simulator"]


def test_each_kind_of_compile_announces_its_own_last_length(monkeypatch, tmp_path):
    monkeypatch.setattr(compiling._jit, "cache_folder", lambda: tmp_path / "numba-x")
    (tmp_path / "compile-seconds-the-simulator-s-lanes.txt").write_text("114.0\n")
    (tmp_path / "compile-seconds.txt").write_text("21.0\n")
    assert "took 114 s" in compiling._message("the simulator's lanes")
    assert "took 21 s" in compiling._message("the simulator")
    assert "about half a minute" in compiling._message("a kind never timed")
