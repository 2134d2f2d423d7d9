"""A long run flown window after window: the same flight, metrics and files as flown whole,
in flat memory, with progress."""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import slungload as sl
from slungload.cli import run as cli_run
from slungload.cli.main import main
from slungload.cli.progress import FlightProgress
from slungload.environment.impacts import Impulse
from slungload.environment.turbulence import Dryden
from slungload.metrics import MetricsAccumulator
from slungload.run_files import ROW_GROUP, RunWriter, read_run, write_run
from slungload.scenario import scenario_spec
from slungload.sim import Flight, flight_spec

FIELDS = ("t", "state", "U_cmd", "U", "tension", "reference", "load", "taut")


def _joined(pieces):
    return {f: np.concatenate([getattr(p, f) for p in pieces]) for f in FIELDS}


def _same_flight(whole, pieces):
    joined = _joined(pieces)
    for f in FIELDS:
        np.testing.assert_array_equal(joined[f], getattr(whole, f), err_msg=f)
    last = pieces[-1]
    assert (last.event is None) == (whole.event is None)
    if whole.event is not None:
        assert last.event.name == whole.event.name and last.event.time == whole.event.time
    assert (last.slack_time, last.slack_phases, last.switches) == (
        whole.slack_time, whole.slack_phases, whole.switches)
    np.testing.assert_array_equal(last.switch_t, whole.switch_t)
    np.testing.assert_array_equal(last.switch_taut, whole.switch_taut)


def _flight(*args, **kwargs) -> Flight:
    """A flight of flight_spec's arguments, ready to fly window after window."""
    return Flight.from_spec(flight_spec(*args, **kwargs))


def _scenario_flight(*args, **kwargs) -> tuple:
    """A scenario's flight, ready to fly window after window, and its info."""
    spec = scenario_spec(*args, **kwargs)
    return Flight.from_spec(spec), dict(spec.info)


def test_the_deprecated_doors_still_fly_the_same_flight_and_say_so():
    whole = sl.run_scenario("hover", duration=1.0)
    with pytest.warns(DeprecationWarning, match="scenario_spec"):
        flight, info = sl.scenario.scenario_flight("hover", duration=1.0)
    _same_flight(whole, list(flight.windows(300)))
    assert info == dict(sl.scenario_spec("hover", duration=1.0).info)
    with pytest.warns(DeprecationWarning, match="flight_spec"):
        flight = sl.sim.prepare_flight(controller="mba", duration=1.0)
    _same_flight(sl.simulate(controller="mba", duration=1.0), list(flight.windows(250)))


def test_windows_of_a_spec_are_the_whole_flight():
    spec = sl.scenario_spec("circle", duration=2.0)
    pieces = list(sl.windows(spec, 700))
    _same_flight(sl.fly(spec), pieces)
    assert all(p.info["scenario"] == "circle" for p in pieces)


def _toss(**kw):
    """Open loop, hover thrust 10 % high, the load tossed up at 0.5 s: the cable goes slack
    and jerks taut again, bouncing (restitution 0.3)."""
    p = sl.Params.sadr2014(k_l=0.0, k_r=0.0)
    args = (p, [1.1 * p.hover_thrust, 0.0, 0.0, 0.0], None, 2.0)
    opts = dict(dt=1e-3, restitution=0.3,
                disturbances=[Impulse([0.0, 0.0, 0.5], at=0.5005)], **kw)
    return args, opts


@pytest.mark.parametrize("name, kw", [
    ("circle", {"duration": 8.0}),
    ("square", {"duration": 8.0, "model": "lagrange"}),
    ("kick", {"duration": 4.0}),                    # an impulse, in one window's middle
    ("gust", {"duration": 6.0}),
    ("turbulence", {"duration": 4.0}),              # Dryden: one realisation, streamed
    ("takeoff", {"duration": 4.0}),
    ("linear", {"duration": 3.0, "gains": "paper", "controller": "pid"}),  # goes slack
    ("line_curve_line", {"duration": 4.0, "winch": sl.Winch(
        reference=[[0.0, 1.0], [1.5, 1.6], [3.0, 0.8]])}),  # a winch: 18 states
])
@pytest.mark.parametrize("size", [2, 997, 3000])
def test_windows_are_the_whole_flight_float_for_float(name, kw, size):
    whole = sl.run_scenario(name, **kw)
    flight, info = _scenario_flight(name, **kw)
    pieces = list(flight.windows(size))
    assert [p.t.size for p in pieces[:-1]] == [size] * (len(pieces) - 1)
    _same_flight(whole, pieces)
    assert info["scenario"] == whole.info["scenario"] == name
    if kw.get("gains") == "paper":
        assert whole.slack_phases >= 1  # the case is what it says


def test_a_bouncing_slack_load_and_a_python_controller_in_windows():
    args, opts = _toss()
    whole = sl.simulate(*args, **opts)
    assert whole.completed and whole.slack_phases >= 2
    _same_flight(whole, list(_flight(*args, **opts).windows(333)))

    def hold(t, y, ref):  # a Python controller: hover thrust, no torque
        return [sl.Params.sadr2014().hover_thrust, 0.0, 0.0, 0.0]

    whole = sl.simulate(None, hold, None, 1.0, record_every=7)
    _same_flight(whole, list(_flight(None, hold, None, 1.0,
                                            record_every=7).windows(100)))


def test_a_run_ends_on_its_event_in_the_window_it_falls_in():
    whole = sl.run_scenario("linear", controller="pid", gains="paper", cable="taut")
    assert whole.event is not None and whole.event.name == "slack_cable"
    k_event = round(whole.event.time / 1e-3)
    flight, _ = _scenario_flight("linear", controller="pid", gains="paper", cable="taut")
    pieces = list(flight.windows(500))
    assert len(pieces) == k_event // 500 + 1  # none flown after it
    _same_flight(whole, pieces)
    with pytest.raises(RuntimeError, match="already flown"):
        next(flight.windows())


def test_the_last_window_is_never_a_single_instant():
    flight = _flight(controller="mba", duration=0.01)  # 11 instants
    sizes = [p.t.size for p in flight.windows(5)]
    assert sizes == [5, 6]


def test_dryden_windows_continue_one_realisation():
    dt = 1e-3
    t = np.arange(3001) * dt
    d = Dryden("moderate", seed=7)
    whole = d.sample(t)
    stream = d.stream(dt)
    # consecutive windows, given either from the next instant or from the last one again
    parts = [stream(t[0:101]), stream(t[100:1500])[1:], stream(t[1500:2999]), stream(t[2998:])[1:]]
    np.testing.assert_array_equal(np.concatenate(parts), whole)
    with pytest.raises(ValueError, match="does not follow on"):
        stream(t[10:20])


def test_dryden_components_draw_from_their_own_generators():
    """Turning one component off leaves the others' realisation as it was."""
    t = np.arange(2001) * 1e-3
    full = Dryden(sigma=[1.0, 0.7, 0.5], scale_length=[200.0, 100.0, 50.0], airspeed=10.0,
                  seed=3).components(t)
    no_u = Dryden(sigma=[0.0, 0.7, 0.5], scale_length=[200.0, 100.0, 50.0], airspeed=10.0,
                  seed=3).components(t)
    assert np.all(no_u[:, 0] == 0.0)
    np.testing.assert_array_equal(no_u[:, 1:], full[:, 1:])


def test_an_impulse_lands_in_its_period_whatever_the_window():
    dt = 1e-3
    t = np.arange(2001) * dt
    kick = Impulse([0.0, 0.3, 0.0], at=1.0)
    whole = kick.sample(t)
    rows = kick.stream(dt)
    parts = [rows(t[k:min(k + 334, 2000) + 1])[:-1] for k in range(0, 2000, 334)]
    joined = np.concatenate([*parts, whole[-1:]])
    np.testing.assert_array_equal(joined, whole)
    assert np.count_nonzero(whole) == 1 and whole[1000, 7] == pytest.approx(0.3 / dt)


def _metrics_in_windows(name, size, **kw):
    flight, _ = _scenario_flight(name, **kw)
    acc = MetricsAccumulator()
    for piece in flight.windows(size):
        acc.add(piece)
    return acc.result()


@pytest.mark.parametrize("name", ["square", "kick", "circle"])
def test_metrics_in_windows_are_the_whole_runs(name):
    whole = sl.run_scenario(name).metrics()
    for size in (1234, 10_000):
        m = _metrics_in_windows(name, size)
        assert m == whole  # bit for bit: one sum carried across the windows


def test_a_last_crossing_at_a_windows_end_takes_the_next_windows_first_instant():
    """reach_time_s is the instant after the last sample off the path: when that sample
    ends a window, the next window's first instant; likewise the swing's settling."""
    whole = sl.run_scenario("square")
    m = whole.metrics()
    k_reach = round(m["reach_time_s"] / 1e-3)  # the first instant on the path for good
    assert 0 < k_reach < whole.t.size - 1
    assert _metrics_in_windows("square", k_reach)["reach_time_s"] == m["reach_time_s"]
    start = whole.rest_time
    k_settle = round((start + m["swing_settle_time_s"]) / 1e-3)
    assert m["swing_settle_time_s"] > 0.0
    assert _metrics_in_windows("square", k_settle)["swing_settle_time_s"] == \
        m["swing_settle_time_s"]


def test_the_accumulator_refuses_to_answer_before_any_sample():
    with pytest.raises(ValueError, match="no samples"):
        MetricsAccumulator().result()


@pytest.mark.parametrize("fmt", ["csv", "parquet", "npz"])
@pytest.mark.parametrize("every", [1, 10, 7, 100_000])
def test_a_streamed_trajectory_is_the_whole_runs_file(tmp_path, fmt, every):
    if fmt == "parquet":
        pytest.importorskip("pyarrow")
    whole = sl.run_scenario("kick", duration=3.0)
    write_run(whole, tmp_path / "whole", "{}\n", fmt=fmt, every=every)
    flight, _ = _scenario_flight("kick", duration=3.0)
    with RunWriter(tmp_path / "streamed", flight.model.layout, fmt, every) as w:
        for piece in flight.windows(777):
            w.add(piece)
        w.finish("{}\n")
    a, b = read_run(tmp_path / "whole"), read_run(tmp_path / "streamed")
    assert list(a.columns) == list(b.columns) and a.units == b.units
    for name, col in a.columns.items():
        np.testing.assert_array_equal(b.columns[name], col, err_msg=name)
    t = a.columns["t"]
    expected = np.unique(np.r_[whole.t[::min(every, whole.t.size)], whole.t[-1]])
    # every every-th and the last (CSV: as %.10g prints them)
    np.testing.assert_allclose(t, expected, rtol=1e-10 if fmt == "csv" else 0.0, atol=0.0)
    if fmt == "csv":
        assert (tmp_path / "whole" / "trajectory.csv").read_bytes() == \
            (tmp_path / "streamed" / "trajectory.csv").read_bytes()
    assert sorted(os.listdir(tmp_path / "streamed")) == [
        "columns.json", "metrics.json", f"trajectory.{fmt}"]


def test_a_long_parquet_file_has_row_groups_and_reads_back(tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    flight = _flight(controller="mba", duration=2.0 * ROW_GROUP / 1000 + 1.0)
    with RunWriter(tmp_path / "run", flight.model.layout, "parquet", 1) as w:
        for piece in flight.windows(5000):
            w.add(piece)
        w.finish("{}\n")
    path = tmp_path / "run" / "trajectory.parquet"
    meta = pq.ParquetFile(path).metadata
    assert meta.num_row_groups == 3 and meta.num_rows == flight.n_steps + 1
    t = read_run(tmp_path / "run").columns["t"]
    np.testing.assert_array_equal(t, np.arange(flight.n_steps + 1) * 1e-3)


@pytest.mark.parametrize("fmt", ["csv", "npz"])
def test_a_run_that_fails_midway_leaves_nothing(tmp_path, fmt):
    flight = _flight(controller="mba", duration=3.0)
    out = tmp_path / "new" / "run"
    with pytest.raises(KeyboardInterrupt), RunWriter(out, flight.model.layout, fmt) as w:
        for i, piece in enumerate(flight.windows(1000)):
            w.add(piece)
            if i == 1:
                raise KeyboardInterrupt
    assert not (tmp_path / "new").exists()  # made by the writer, removed with it
    # a folder that holds a run keeps it untouched
    old = tmp_path / "old"
    write_run(sl.simulate(None, "mba", None, 0.5), old, "{}\n", fmt=fmt)
    before = {p.name: p.read_bytes() for p in old.iterdir()}
    flight = _flight(controller="mba", duration=3.0)
    with pytest.raises(RuntimeError), RunWriter(old, flight.model.layout, fmt) as w:
        w.add(next(flight.windows(1000)))
        raise RuntimeError("stop")
    assert {p.name: p.read_bytes() for p in old.iterdir()} == before


def test_cli_run_of_a_long_flight_is_written_as_flown(tmp_path, capsys, monkeypatch):
    """Longer than WHOLE periods: flown in windows; the files hold what the flight flown
    whole would write, the metrics the same, bit for bit."""
    monkeypatch.setattr(cli_run, "WHOLE", 5_000)
    monkeypatch.setattr(cli_run, "WINDOW", 1_500)
    out = tmp_path / "long"
    assert main(["run", "square", "--duration", "12", "--out", str(out), "--quiet"]) == 0
    assert "square / mba: 12.000 s simulated" in capsys.readouterr().out
    res = sl.run_scenario("square", duration=12.0)
    write_run(res, tmp_path / "whole", "{}\n", every=10)
    assert (out / "trajectory.csv").read_bytes() == \
        (tmp_path / "whole" / "trajectory.csv").read_bytes()
    got, whole = json.loads((out / "metrics.json").read_text()), res.metrics()
    assert {key: got[key] for key in whole} == whole


def test_cli_run_of_a_short_flight_has_the_whole_runs_metrics_bit_for_bit(tmp_path):
    out = tmp_path / "circle"
    assert main(["run", "circle", "--out", str(out), "--quiet"]) == 0
    got = json.loads((out / "metrics.json").read_text())
    whole = sl.run_scenario("circle").metrics()
    assert {k: got[k] for k in whole} == json.loads(json.dumps(whole))


def test_progress_lines_count_simulated_seconds():
    out = io.StringIO()
    bar = FlightProgress(100.0, stream=out, delay=0.0, interval=0.0)
    for flown in (25.0, 50.0, 100.0):
        bar.update(flown)
    bar.close()
    lines = out.getvalue().splitlines()
    assert len(lines) == 3  # the end is not said twice
    assert lines[0].startswith("run: 25/100 s simulated (25 %), ")
    assert lines[-1].startswith("run: 100/100 s simulated (100 %), ") and "0 s left" in lines[-1]
    quiet = io.StringIO()
    bar = FlightProgress(100.0, stream=quiet, delay=0.0, interval=0.0, enabled=False)
    bar.update(50.0)
    bar.close()
    assert quiet.getvalue() == ""
    late = io.StringIO()
    bar = FlightProgress(100.0, stream=late, delay=3600.0)  # over before it is shown
    bar.update(100.0)
    bar.close()
    assert late.getvalue() == ""


def test_cli_run_shows_progress_on_stderr_unless_quiet(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr("slungload.cli.progress.DELAY", 0.0)
    monkeypatch.setattr("slungload.cli.progress.INTERVAL", 0.0)
    monkeypatch.setattr(cli_run, "WHOLE", 1_000)
    monkeypatch.setattr(cli_run, "WINDOW", 1_000)
    assert main(["run", "hover", "--duration", "3", "--out", str(tmp_path / "a")]) == 0
    err = capsys.readouterr().err
    assert "run: 1/3 s simulated" in err and "run: 3/3 s simulated (100 %)" in err
    assert main(["run", "hover", "--duration", "3", "--out", str(tmp_path / "b"),
                 "--quiet"]) == 0
    assert "simulated" not in capsys.readouterr().err


_PEAK = """
import resource, sys
from slungload.cli.main import main
assert main(["run", "hover", "--duration", sys.argv[1], "--out", sys.argv[2], "--quiet"]) == 0
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def test_a_long_run_keeps_memory_flat(tmp_path):
    """Peak resident memory of ``slungload run`` for 100 s and for 1000 s of flight: the
    same to 40 MB (flown whole, 1000 s would take about 350 MB more: 16 states, commands,
    tension, load and reference at 1 kHz)."""
    peaks = {}
    for seconds in ("100", "1000"):
        out = subprocess.run([sys.executable, "-c", _PEAK, seconds, str(tmp_path / seconds)],
                             capture_output=True, text=True, check=True)
        peaks[seconds] = int(out.stdout.split()[-1]) / 1024  # MB
    assert peaks["1000"] - peaks["100"] < 40.0, peaks
    rows = read_run(tmp_path / "1000").columns["t"].size
    assert rows == 100_001  # 100 Hz, and the last sample


def test_metrics_of_windows_whose_last_holds_no_sample():
    """The taut cable goes slack at a window's first instant, before it is recorded: the
    last window holds no sample, and the metrics are still the whole run's."""
    kw = dict(controller="pid", gains="paper", cable="taut", duration=3.0)
    whole = sl.run_scenario("linear", **kw)
    assert whole.event is not None and whole.event.name == "slack_cable"
    k_event = round(whole.event.time / 1e-3)
    flight, _ = _scenario_flight("linear", **kw)
    pieces = list(flight.windows(k_event))
    assert pieces[-1].t.size == 0 and pieces[-1].event is not None
    m, expected = MetricsAccumulator(), whole.metrics()
    for piece in pieces:
        m.add(piece)
    got = m.result()
    assert got == expected


def test_cli_run_ending_on_an_event_at_a_windows_start_exits_1(tmp_path, capsys,
                                                                monkeypatch):
    whole = sl.run_scenario("linear", controller="pid", gains="paper", cable="taut")
    k_event = round(whole.event.time / 1e-3)
    monkeypatch.setattr(cli_run, "WHOLE", 100)
    monkeypatch.setattr(cli_run, "WINDOW", k_event)
    out = tmp_path / "run"
    assert main(["run", "linear", "--controller", "pid", "--gains", "paper", "--cable",
                 "taut", "--out", str(out), "--quiet"]) == 1
    said = capsys.readouterr()
    assert "(slack_cable), last sample at 0.731 s" in said.out
    assert "event: stopped at t = 0.732 s" in said.err
    got = json.loads((out / "metrics.json").read_text())
    assert got["event"]["name"] == "slack_cable"
    assert got["duration_s"] == whole.metrics()["duration_s"]


class _Escape(sl.trajectories.Hover):
    """Hovers at the origin, then leaves the flat world at 2.5 s."""

    def _evaluate(self, t):
        ref = super()._evaluate(t)
        ref.pos[t > 2.5, 0] = 2e6  # m
        return ref


def test_a_reference_leaving_the_world_late_is_refused_before_the_first_window():
    flight = _flight(controller="mba", reference=_Escape(position=(0.0, 0.0, 2.0)),
                            duration=4.0)
    windows = flight.windows(1000)
    with pytest.raises(ValueError, match=r"reference: the position .* at t = 2.501 s"):
        next(windows)


_TERM = """
import sys
from slungload.cli.main import main
sys.exit(main(["run", "hover", "--duration", "20000", "--out", sys.argv[1], "--quiet",
               "--format", sys.argv[2]]))
"""


@pytest.mark.parametrize("fmt", ["csv", "npz"])
def test_a_terminated_run_leaves_nothing_half_written(tmp_path, fmt):
    """SIGTERM (kill) in the middle of a long flight: exit 143, and the folder the run
    made is gone with its temporary files."""
    import signal
    import time

    out = tmp_path / "new" / "run"
    proc = subprocess.Popen([sys.executable, "-c", _TERM, str(out), fmt],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120.0
    while not (out.is_dir() and any(out.iterdir())) and time.monotonic() < deadline:
        time.sleep(0.05)  # the run is writing its temporary file
    assert out.is_dir() and proc.poll() is None
    time.sleep(0.5)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert not (tmp_path / "new").exists()


def test_the_summary_line_names_the_shaper(tmp_path, capsys):
    assert main(["run", "square", "--duration", "2", "--shaper", "zvd", "--out",
                 str(tmp_path / "z"), "--quiet"]) == 0
    assert capsys.readouterr().out.startswith("square / mba / zvd: 2.000 s simulated")
    assert main(["run", "square", "--duration", "2", "--out", str(tmp_path / "n"),
                 "--quiet"]) == 0
    assert capsys.readouterr().out.startswith("square / mba: 2.000 s simulated")
