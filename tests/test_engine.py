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


def test_a_spec_made_otherwise_checks_its_invariants():
    spec = sl.flight_spec(controller="mba", duration=0.5)
    with pytest.raises(ValueError, match=r"FlightSpec.x0: shape \(3,\); .* 16 states"):
        dataclasses.replace(spec, x0=np.array([0.0, 0.0, 2.0]))
    for field, value in (("dt", -1.0), ("substeps", 0), ("cable", "rope"),
                         ("restitution", 1.5), ("duration", 1e-5)):
        with pytest.raises(ValueError, match=f"FlightSpec.{field}"):
            dataclasses.replace(spec, **{field: value})
    other = dataclasses.replace(spec, x0=spec.x0 + 0.0)  # a writable array: kept read-only
    assert not other.x0.flags.writeable and other != spec  # specs compare by identity


def test_flights_of_one_spec_in_the_air_at_once_do_not_share_the_controller():
    spec = sl.scenario_spec("circle", duration=2.0)
    whole = sl.fly(spec)
    pieces = sl.windows(spec, 600)
    first = next(pieces)
    sl.fly(spec)  # the same spec, its controller, flown between two windows
    rest = list(pieces)
    for f in FIELDS:
        np.testing.assert_array_equal(
            np.concatenate([getattr(p, f) for p in [first, *rest]]), getattr(whole, f),
            err_msg=f)


def test_specs_sharing_a_controller_still_fly_as_lanes(monkeypatch):
    import slungload.sim.engine as engine

    batches = []
    real = engine.fly_lanes

    def counted(flights, *args, **kwargs):
        batches.append(len(flights))
        return real(flights, *args, **kwargs)

    monkeypatch.setattr(engine, "fly_lanes", counted)
    ctrl = sl.ModelBasedController(sl.Params.sadr2014())
    specs = [sl.flight_spec(controller=ctrl, reference=sl.trajectories.Circle(radius=r),
                            duration=0.5) for r in np.linspace(0.5, 1.5, 2 * MIN_LANES)]
    rows = sl.fly(specs, metrics=True)
    assert batches == [2 * MIN_LANES] and all(r["completed"] for r in rows)


def test_a_warning_of_the_builders_names_the_callers_line():
    wind = sl.environment.ConstantWind([2.0, 0.0, 0.0])
    with pytest.warns(sl.validation.InputWarning) as got:
        sl.flight_spec(controller="mba", duration=0.1, disturbances=[wind])
    with pytest.warns(sl.validation.InputWarning) as again:
        sl.simulate(controller="mba", duration=0.1, disturbances=[wind])
    assert [w.filename for w in [*got, *again]] == [__file__, __file__]


def test_a_results_info_is_its_own():
    spec = sl.scenario_spec("hover", duration=0.2)
    first = sl.fly(spec)
    first.info["params"]["m"] = -1.0
    assert spec.info["params"]["m"] > 0.0 and sl.fly(spec).info["params"]["m"] > 0.0
