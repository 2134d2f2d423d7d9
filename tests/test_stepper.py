"""Flights stepped from outside (slungload.sim.stepper): a flight stepped with the commands
a recorded flight gave is that flight, float for float, whatever the steps' length."""

from __future__ import annotations

import numpy as np
import pytest

import slungload as sl
from slungload.control.open_loop import ConstantCommand, OpenLoopSchedule
from slungload.events import EVENT_NONE
from slungload.sim import flight_spec
from slungload.sim.stepper import Stepper

P = sl.Params.sadr2014()
HOLD = [P.hover_thrust, 0.0, 0.0, 0.0]


def _recorded(controller: str) -> sl.SimResult:
    return sl.simulate(sl.NewtonEulerModel(P), controller, sl.trajectories.Circle(), 1.5)


def test_stepping_recorded_commands_one_period_at_a_time_flies_the_recorded_flights():
    recs = [_recorded("mba"), _recorded("pid")]  # two flights at once, each its own
    steppers = Stepper([flight_spec(sl.NewtonEulerModel(P), ConstantCommand(HOLD),
                                       sl.trajectories.Circle(), 1.5) for _ in recs])
    state = steppers.state  # the stepper's own array, updated in place
    n = recs[0].t.size - 1
    assert all(r.completed and r.t.size == n + 1 for r in recs)
    for k in range(n):
        done = steppers.step(np.stack([r.U_cmd[k] for r in recs]))
        assert not done.any()
        for i, r in enumerate(recs):
            np.testing.assert_array_equal(state[i], r.state[k + 1])
            assert steppers.tension[i] == r.tension[k]
        assert (steppers.k == k + 1).all()
    done = steppers.step(np.stack([r.U_cmd[n] for r in recs]))  # the last instant
    assert done.all() and (steppers.event == EVENT_NONE).all()
    assert [steppers.tension[i] for i in range(2)] == [r.tension[n] for r in recs]
    assert steppers.state is state


def test_a_command_held_for_k_periods_is_a_schedule_of_repeated_rows():
    rng = np.random.default_rng(3)
    rows = HOLD + rng.normal(0.0, [0.3, 0.002, 0.002, 0.001], (40, 4))
    k = 5
    sched = sl.simulate(sl.NewtonEulerModel(P), OpenLoopSchedule(np.repeat(rows, k, axis=0)),
                        sl.trajectories.Hover((0.0, 0.0, 1.0)), 40 * k * 1e-3)
    st = Stepper([flight_spec(sl.NewtonEulerModel(P), ConstantCommand(HOLD),
                                 sl.trajectories.Hover((0.0, 0.0, 1.0)), 40 * k * 1e-3)])
    for j in range(40):
        assert not st.step(rows[j], k=k).any()
        np.testing.assert_array_equal(st.state[0], sched.state[(j + 1) * k])
    assert st.k[0] == 40 * k
    assert st.step(rows[-1]).all()  # the last instant, recorded: the flight is over


def test_bad_input_is_refused_in_one_line():
    with pytest.raises(ValueError, match=r"^flights: at least one"):
        Stepper([])
    with pytest.raises(ValueError, match=r"^flights\[0\]: its controller must be a "
                                         r"ConstantCommand"):
        Stepper([flight_spec(sl.NewtonEulerModel(P), "mba", sl.trajectories.Circle(), 0.1)])
    st = Stepper([flight_spec(sl.NewtonEulerModel(P), ConstantCommand(HOLD),
                                 sl.trajectories.Circle(), 0.1)])
    with pytest.raises(ValueError, match=r"^commands: expected 1 rows of 4 finite numbers"):
        st.step([1.0, 2.0])
    with pytest.raises(ValueError, match=r"^commands: expected"):
        st.step([np.nan, 0.0, 0.0, 0.0])
