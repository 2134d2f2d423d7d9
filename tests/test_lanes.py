"""Runs flown together as the lanes of one loop (slungload.sim.lanes): each run's result
is the run flown alone, float for float, whatever happens to it and to the others."""

from __future__ import annotations

import math

import numpy as np
import pytest

import slungload as sl
from slungload.control.registry import make_controller
from slungload.environment.registry import make_disturbance
from slungload.models.state import ALPHA, PSI, THETA
from slungload.scenario import run_scenario, run_scenarios, scenario_spec
from slungload.sim import Flight, flight_spec
from slungload.sim.kernels import SURE
from slungload.sim.lanes import LANES, MIN_LANES, fly_lanes, lane_key, lane_ready
from slungload.sweep.runs import run_chunk, run_one, run_specs
from slungload.sweep.spec import load_study

FIELDS = ("t", "state", "U_cmd", "U", "tension", "reference", "load", "taut", "switch_t",
          "switch_taut")


def _flight(*args, **kwargs) -> Flight:
    """A flight of flight_spec's arguments, ready to fly (fly_lanes takes flights)."""
    return Flight.from_spec(flight_spec(*args, **kwargs))


def _same(a: sl.SimResult, b: sl.SimResult) -> None:
    for f in FIELDS:
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f), err_msg=f)
    assert (a.event is None) == (b.event is None)
    if a.event is not None:
        assert a.event.to_dict() == b.event.to_dict()
    assert (a.slack_time, a.slack_phases, a.switches) == (b.slack_time, b.slack_phases,
                                                          b.switches)
    assert a.metrics() == b.metrics()


def _square_flights(masses, **kw):
    sc = sl.load_scenario("square")
    return [Flight.from_spec(scenario_spec(sc, params=sc.params.replace(m_load=float(m)), **kw))
            for m in masses]


def test_the_squares_of_a_mass_study_fly_as_alone_the_light_ones_going_slack():
    # loads 30 % lighter than the controller believes swing the cable slack late in the
    # square (the finding): those lanes leave the batch there, the others go on
    masses = np.linspace(0.21, 0.39, LANES)
    batch, singles = _square_flights(masses), _square_flights(masses)
    lanes = fly_lanes(batch)
    alone = [f.run() for f in singles]
    for a, b in zip(lanes, alone, strict=True):
        _same(a, b)
    for f, g in zip(batch, singles, strict=True):  # the controller's memory left behind
        np.testing.assert_array_equal(f.form[1].state, g.form[1].state)
    # with no record, each lane's metrics gathered as it flies: the run's, bit for bit
    assert fly_lanes(_square_flights(masses), record=False) == [b.metrics() for b in alone]
    slack = [r.slack_phases > 0 for r in alone]
    assert any(slack) and not all(slack)  # both kinds of lane were in the batch


def _hover_flight(controller="mba", x0=None, cable="hybrid", substeps=1, every=1,
                  duration=1.5, m_load=None, reference=None):
    p = sl.Params.sadr2014() if m_load is None else sl.Params.sadr2014(m_load=m_load)
    ref = sl.trajectories.Hover((0.0, 0.0, 2.0)) if reference is None else reference
    return _flight(sl.NewtonEulerModel(p), controller, ref, duration, x0=x0,
                          cable=cable, substeps=substeps, record_every=every)


def _x0(alpha=0.0, theta=0.0, z=2.0, alpha_dot=0.0, vz=0.0, psi=0.0):
    x = np.zeros(16)
    x[2], x[ALPHA], x[THETA], x[8 + ALPHA], x[10] = z, alpha, theta, alpha_dot, vz
    x[PSI] = psi
    return x


@pytest.mark.parametrize("controller", ["mba", "pid"])
@pytest.mark.parametrize("substeps, every", [(1, 1), (3, 7)])
def test_every_way_a_lane_can_leave_the_batch(controller, substeps, every):
    cases = [
        {},  # plain
        {"x0": _x0(alpha=0.4)},  # a swing
        {"x0": _x0(alpha=math.radians(89.0))},  # singular at the start: an event at 0
        {"x0": _x0(alpha=math.radians(80.0))},  # near the chart's edge: off it at once
        # swung high and fast, the load flies over: a taut cable stops the run ...
        {"x0": _x0(alpha=1.2, alpha_dot=3.0), "cable": "taut"},
        {"x0": _x0(alpha=1.2, alpha_dot=3.0)},  # ... a hybrid one goes slack, flies on
        # climbing fast: the PID cuts the thrust and the drag brakes the quadrotor harder
        # than the load, which flies on up
        {"x0": _x0(vz=3.0), "cable": "taut"},
        {"x0": _x0(vz=3.0)},
        {"x0": _x0(theta=1.5)},  # pitched past the margin: an event at 0
        {"x0": _x0(alpha=0.3), "m_load": 0.05},
        {"reference": sl.trajectories.Hover((1.0, -0.5, 2.5))},
        # yawed beyond pi from the reference: the MBA's lane form does not wrap angles,
        # such a lane leaves at once and the loop of one run wraps them; a yaw beyond
        # the lanes' sine range
        {"x0": _x0(psi=4.0)},
        {"x0": _x0(psi=-3.5, alpha=0.2)},
        {"x0": _x0(psi=1e7)},
    ]
    cases = (cases * 2)[:max(MIN_LANES, len(cases))]
    for c in cases:
        c.setdefault("cable", "hybrid")

    def flights():
        return [_hover_flight(controller, substeps=substeps, every=every, **c) for c in cases]

    batch, unrecorded = flights(), flights()
    # a taut cable and a hybrid one differ in what they do when slack: two batches
    results, metrics = {}, {}
    for cable in ("hybrid", "taut"):
        idx = [i for i, c in enumerate(cases) if c["cable"] == cable]
        for i, r in zip(idx, fly_lanes([batch[i] for i in idx]), strict=True):
            results[i] = r
        for i, m in zip(idx, fly_lanes([unrecorded[i] for i in idx], record=False),
                        strict=True):
            metrics[i] = m
    alone = [f.run() for f in flights()]
    for i, b in enumerate(alone):
        _same(results[i], b)
        assert metrics[i] == b.metrics()
    events = {r.event.name for r in alone if r.event is not None}
    assert {"cable_angle_singularity", "pitch_singularity", "slack_cable"} <= events, events
    assert any(r.slack_phases for r in alone)


@pytest.mark.parametrize("controller", ["mba", "pid"])
def test_lanes_that_leave_within_a_period_are_recorded_once(controller):
    # ten RK4 steps a period: the swing reaches the chart's edge, or the hybrid cable
    # goes slack, at a step inside the period nine times in ten, the lane leaving there
    # after its instant was recorded (every instant, and every third)
    cases = [{"x0": _x0(alpha=1.1 + 0.02 * j, alpha_dot=2.0 + 0.3 * j)} for j in range(8)]
    cases += [{"x0": _x0(vz=2.0 + 0.5 * j)} for j in range(8)]
    cases = (cases * 2)[:MIN_LANES]
    for every in (1, 3):
        lanes = fly_lanes([_hover_flight(controller, substeps=10, every=every, **c)
                           for c in cases])
        alone = [_hover_flight(controller, substeps=10, every=every, **c).run()
                 for c in cases]
        for a, b in zip(lanes, alone, strict=True):
            _same(a, b)
        assert fly_lanes([_hover_flight(controller, substeps=10, every=every, **c)
                          for c in cases], record=False) == [b.metrics() for b in alone]
        assert any(r.slack_phases or r.event for r in alone)


def test_which_runs_can_be_lanes_and_which_batches_are_refused():
    f = _hover_flight()
    assert lane_ready(f)
    p = sl.Params.sadr2014()
    ref = sl.trajectories.Hover((0, 0, 2))
    assert not lane_ready(_flight(sl.LagrangeModel(p), "mba", ref, 1.0))
    assert not lane_ready(_flight(sl.NewtonEulerModel(p.replace(k_l2=0.1)), "mba",
                                         ref, 1.0))
    wind = make_disturbance("constant", velocity=[1.0, 0.0, 0.0])
    assert not lane_ready(_flight(sl.NewtonEulerModel(p), "mba", ref, 1.0,
                                         disturbances=[wind]))
    with pytest.raises(ValueError, match="1 to 32 runs"):
        fly_lanes([])
    with pytest.raises(ValueError, match="lane_ready"):
        fly_lanes([f, _hover_flight(duration=2.0)])
    assert lane_key(f) != lane_key(_hover_flight(duration=2.0))
    with pytest.raises(ValueError, match="lane_ready"):
        fly_lanes([f, _hover_flight(controller="pid")])
    with pytest.raises(ValueError, match="lane_ready"):  # what a slack cable does differs
        fly_lanes([f, _hover_flight(cable="taut")])
    flown = _hover_flight()
    flown.run()
    with pytest.raises(RuntimeError, match="flown once"):
        fly_lanes([flown])


def test_run_scenarios_is_run_scenario_for_each_call_bad_ones_included():
    sc = sl.load_scenario("circle")
    shared = make_controller("pid", sc.controller_params)
    calls = [dict(scenario=sc, params=sc.params.replace(m_load=m), duration=3.0)
             for m in np.linspace(0.2, 0.4, MIN_LANES + 2)]
    calls.insert(3, dict(scenario=sc, model="lagrange", duration=3.0))  # flown alone
    calls.insert(5, dict(scenario=sc, duration=-1.0))  # bad: its error
    calls.insert(7, dict(scenario="no-such-scenario"))
    calls.insert(9, dict(scenario=sc, no_such_argument=1.0))
    calls.insert(2, dict(scenario=sc, cable="taut", duration=3.0))  # another batch
    # one controller object in two calls: each run starts from its reset state
    calls += [dict(scenario=sc, controller=shared, duration=2.0)] * 2
    got = dict(run_scenarios(calls))
    metrics = dict(run_scenarios(calls, metrics=True))
    assert sorted(got) == sorted(metrics) == list(range(len(calls)))
    for i, call in enumerate(calls):
        try:
            want = run_scenario(**call)
        except Exception as exc:
            for res in (got[i], metrics[i]):
                assert type(res) is type(exc) and str(res) == str(exc)
            continue
        _same(got[i], want)
        assert got[i].info == want.info
        assert metrics[i] == want.metrics()


def test_a_study_chunk_flown_as_lanes_gives_the_rows_of_runs_flown_alone():
    study = load_study({"sweep": {"scenario": "square", "runs": MIN_LANES + 4, "seed": 3},
                        "factors": {"params.m_load": {"uniform": [0.21, 0.39]},
                                    "gains.kp_pos": {"uniform": [1.5, 3.0]}}})
    specs = run_specs(study)
    rows = run_chunk(specs)
    for spec, row in zip(specs, rows, strict=True):
        assert row == run_one(spec)


def test_a_batch_that_fails_gives_each_run_an_answer(monkeypatch):
    """A batch that raises after its lanes flew gives those runs its error, not 'already
    flown'; a run whose metrics raise is that error, and the others go on."""
    import slungload.sim.engine as engine_module

    sc = sl.load_scenario("hover")
    calls = [dict(scenario=sc, params=sc.params.replace(m_load=m), duration=0.5)
             for m in np.linspace(0.2, 0.4, MIN_LANES)]
    real = engine_module.fly_lanes

    def flies_then_fails(*args, **kwargs):
        real(*args, **kwargs)
        raise MemoryError("out of memory after the batch")

    monkeypatch.setattr(engine_module, "fly_lanes", flies_then_fails)
    got = dict(run_scenarios(calls, metrics=True))
    assert all(isinstance(r, MemoryError) for r in got.values()), got
    monkeypatch.undo()

    def no_metrics(self, *args, **kwargs):
        raise ArithmeticError("no metrics")

    monkeypatch.setattr(sl.SimResult, "metrics", no_metrics)
    got = dict(run_scenarios(calls[:2], metrics=True))  # too few for lanes: flown alone
    assert sorted(got) == [0, 1] and all(isinstance(r, ArithmeticError) for r in got.values())


def test_the_vector_screening_passes_only_states_the_exact_checks_pass():
    """The lanes screen their states with the branch-free sine (slungload.trig) and a
    margin; a state it passes must pass the C library's checks too, and only states
    near a limit, non-finite or with a large angle are left to the exact check."""
    from slungload.sim import lanes
    from slungload.trig import MEDIUM

    L, lim = LANES, math.sin(math.radians(85.0))
    edge = math.asin(lim)
    rng = np.random.default_rng(8)
    B = np.zeros(lanes._ROWS * L)
    passed = near = 0
    for trial in range(400):
        y = rng.normal(0.0, 0.1, (L, 16))
        ulps = rng.integers(-3000, 3000, L)
        ang = edge + ulps * np.spacing(edge)
        which = rng.integers(0, 3, L)  # the pitch near its limit, alpha, or neither
        y[which == 0, THETA] = ang[which == 0] * rng.choice([-1, 1], (which == 0).sum())
        y[which == 1, ALPHA] = ang[which == 1] * rng.choice([-1, 1], (which == 1).sum())
        y[0, trial % 16] = [math.inf, -math.inf, math.nan][trial % 3]
        y[1, PSI] = MEDIUM * 1.01 if trial % 2 else 3.0
        y[2, ALPHA] = MEDIUM * 1.5 + math.pi if trial % 2 else 0.1  # sin small, angle not
        big = np.where(rng.random(L) < 0.05, MEDIUM * 1.01, 0.5)
        for j in range(16):
            B[j * L:(j + 1) * L] = y[:, j]
        B[lanes._BIG * L:(lanes._BIG + 1) * L] = big
        lanes._screen(B, lim * (1.0 - SURE), lim * (1.0 - SURE))
        flag = B[lanes._FL * L:(lanes._FL + 1) * L]
        for i in range(L):
            exact = (np.isfinite(y[i]).all() and big[i] <= MEDIUM
                     and abs(math.sin(y[i, THETA])) < lim and abs(math.sin(y[i, ALPHA])) < lim)
            if flag[i]:
                assert exact, (trial, i, y[i])
                passed += 1
            elif exact:  # left to the exact check: only near a limit, or a large angle
                near += 1
                assert (abs(abs(y[i, THETA]) - edge) < 1e-9 or abs(abs(y[i, ALPHA]) - edge)
                        < 1e-9 or np.abs(y[i, 3:8]).max() > MEDIUM), (trial, i, y[i])
    assert passed > 3000 and near > 100
    assert B[lanes._FL * L] == 0.0  # (lane 0 holds a non-finite entry in every trial)
