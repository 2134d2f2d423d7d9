"""The one door: FlightSpec, flight_spec, fly, fly_each and windows."""

import dataclasses

import numpy as np
import pytest

import slungload as sl
from slungload.sim.engine import fly_each
from slungload.sim.lanes import MIN_LANES

FIELDS = ("t", "state", "U_cmd", "U", "tension", "load", "taut")


def _same(a, b):
    for f in FIELDS:
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f), err_msg=f)
    assert (a.event is None) == (b.event is None)


def test_simulate_is_fly_of_flight_spec_and_a_spec_flies_the_same_twice():
    spec = sl.flight_spec(controller="mba", reference=sl.trajectories.Circle(), duration=1.5)
    first, second = sl.fly(spec), sl.fly(spec)
    _same(first, second)  # the controller is reset at the start of each flight
    _same(first, sl.simulate(controller="mba", reference=sl.trajectories.Circle(),
                             duration=1.5))
    assert spec.n_steps == 1500 and spec.every == 1


def test_a_spec_is_frozen_and_its_initial_state_read_only():
    spec = sl.flight_spec(controller="mba", duration=0.5)
    with pytest.raises(dataclasses.FrozenInstanceError):
        spec.dt = 0.01
    with pytest.raises(ValueError, match="read-only"):
        spec.x0[0] = 1.0
    with pytest.raises(TypeError):
        spec.info["scenario"] = "x"


@pytest.mark.parametrize("field, value, words", [
    ("duration", -1.0, "duration"),
    ("dt", 0.0, "dt"),
    ("substeps", 0, "substeps"),
    ("cable", "rope", "cable"),
    ("restitution", 2.0, "restitution"),
])
def test_bad_input_is_refused_when_the_spec_is_built(field, value, words):
    with pytest.raises(ValueError, match=words):
        sl.flight_spec(controller="mba", **{field: value})


def test_fly_refuses_what_is_not_a_spec():
    with pytest.raises(ValueError, match="FlightSpec"):
        sl.fly("hover")


def test_many_specs_fly_as_each_alone_in_their_order_lanes_or_not():
    p = sl.Params.sadr2014()
    masses = np.linspace(0.2, 0.4, MIN_LANES)  # enough for one batch of lanes
    lanes = [sl.scenario_spec("circle", params=p.replace(m_load=float(m)), duration=1.0)
             for m in masses]
    others = [sl.flight_spec(sl.LagrangeModel(p), "mba", sl.trajectories.Circle(), 1.0),
              sl.flight_spec(None, lambda t, y, ref: [p.hover_thrust, 0.0, 0.0, 0.0],
                             None, 0.5)]
    specs = [others[0], *lanes[:5], others[1], *lanes[5:]]
    together = sl.fly(specs)
    assert len(together) == len(specs)
    for spec, res in zip(specs, together, strict=True):
        _same(res, sl.fly(spec))
    assert together[1].info["scenario"] == "circle"


def test_specs_sharing_one_controller_fly_as_if_alone():
    ctrl = sl.ModelBasedController(sl.Params.sadr2014())
    specs = [sl.flight_spec(controller=ctrl, reference=sl.trajectories.Circle(radius=r),
                            duration=1.0) for r in np.linspace(0.5, 1.5, MIN_LANES + 2)]
    together = sl.fly(specs)
    for spec, res in zip(specs, together, strict=True):
        _same(res, sl.fly(spec))


def test_fly_each_gives_every_failure_in_its_place_and_flies_the_rest():
    good = sl.flight_spec(controller="mba", duration=0.5)
    wrong = sl.flight_spec(None, lambda t, y, ref: [1.0], None, 0.1)  # fails in flight
    built_badly = ValueError("a spec that could not be built")
    out = dict(fly_each([good, built_badly, wrong, good], metrics=True))
    assert sorted(out) == [0, 1, 2, 3]
    assert out[1] is built_badly
    assert isinstance(out[2], ValueError) and "4 real numbers" in str(out[2])
    assert out[0] == out[3] and out[0]["completed"]
    with pytest.raises(ValueError, match="4 real numbers"):
        sl.fly([good, wrong])
