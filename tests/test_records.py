"""What a run's record says: the winch's reference and settings, the environment as the file
gives it, a run stopped by a non-finite command, one writer of a run's folder.

The expected values come from the definitions: the winch's reference is the quintic
smoothstep between its points (at rest at each, half-way at mid-time), the load's reference
position is one reference cable length below the quadrotor's reference, and a run that
stops at its first command has flown nothing but its initial state.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from conftest import cli

import slungload as sl
from slungload.run_files import read_run

WINCH = """\
[scenario]
duration = 6.0
[trajectory]
kind = "hover"
position = [0.0, 0.0, 2.0]
[controller]
kind = "mba"
[winch]
reference = [[1.0, 1.0], [4.0, 1.6]]  # s, m: pay out 0.6 m
max_rate = 0.5
[load]
drag_coefficient = 0.47
diameter = 0.2
[environment]
wind = { kind = "constant", velocity = [1.0, 0.0, 0.0] }
"""


@pytest.fixture(scope="module")
def winch_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("winch") / "winch.toml"
    path.write_text(WINCH, encoding="utf-8")
    return path


def test_a_winch_run_records_its_reference_length(winch_file: Path, tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    rc, _, err = cli(["run", str(winch_file), "--out", str(out)], capsys)
    assert rc == 0, err
    run = read_run(out)
    t, r_ref = run.columns["t"], run.columns["r_ref"]
    assert list(run.columns)[-1] == "r_ref" and run.units["r_ref"] == "m"
    np.testing.assert_allclose(r_ref[t <= 1.0], 1.0, atol=1e-12)   # before the first point
    np.testing.assert_allclose(r_ref[t >= 4.0], 1.6, atol=1e-12)   # after the last
    assert r_ref[np.argmin(abs(t - 2.5))] == pytest.approx(1.3, abs=1e-9)  # half-way
    assert np.all(np.diff(r_ref) >= -1e-12)                         # paid out, never back
    # the winch's settings in metrics.json, and the environment as the file gives it
    m = run.metrics
    assert m["winch"] == {"reference": [[1.0, 1.0], [4.0, 1.6]], "max_rate": 0.5,
                          "max_force": 20.0, "position_gain": 4.0, "rate_gain": 20.0}
    assert m["environment"] == {"wind": {"kind": "constant", "velocity": [1.0, 0.0, 0.0]}}
    assert m["disturbance"] is None
    # a run without a winch: no r_ref column, winch null
    rc, _, err = cli(["run", "kick", "--duration", "1.2", "--out", str(tmp_path / "k")],
                     capsys)
    assert rc == 0, err
    kick = read_run(tmp_path / "k")
    assert "r_ref" not in kick.columns and kick.metrics["winch"] is None
    assert kick.metrics["disturbance"] == sl.load_scenario("kick").environment_spec[
        "disturbance"]  # the [[disturbance]] tables as the file gives them
    assert kick.metrics["environment"] is None  # no [environment] table


def test_the_load_error_of_a_winch_run_is_measured_from_the_reference_length(
        winch_file: Path) -> None:
    res = sl.run_scenario(winch_file)
    assert res.cable_reference is not None and res.cable_reference.shape == res.t.shape
    target = res.ref_pos - res.cable_reference[:, None] * np.array([0.0, 0.0, 1.0])
    expected = math.sqrt(np.mean(np.sum((res.load_position - target) ** 2, axis=1)))
    got = res.metrics()["rms_load_position_error_m"]
    assert got == pytest.approx(expected, rel=1e-9)
    assert got < 0.05  # the load follows its reference: the 0.6 m payout is not an error


def test_a_non_finite_first_command_keeps_the_initial_state() -> None:
    res = sl.run_scenario("hover", controller=lambda t, y, ref: [math.nan, 0.0, 0.0, 0.0],
                          duration=0.5)
    assert res.event is not None and res.event.name == "non_finite_state"
    assert res.t.tolist() == [0.0]
    np.testing.assert_array_equal(res.position[-1], [0.0, 0.0, 2.0])
    m = res.metrics()
    assert m["reach_time_s"] is None and m["duration_s"] == 0.0
    json.dumps(m, allow_nan=False)  # metrics.json stays JSON


def test_a_run_stopped_by_an_event_has_no_reach_time() -> None:
    hover = (sl.Params.sadr2014().m + sl.Params.sadr2014().m_load) * 9.80665

    def late_nan(t: float, y: np.ndarray, ref: object) -> list[float]:
        return [math.nan if t > 0.1 else hover, 0.0, 0.0, 0.0]

    res = sl.run_scenario("hover", controller=late_nan, duration=0.5)
    assert res.event is not None and res.t[-1] == pytest.approx(0.1)
    assert res.metrics()["reach_time_s"] is None  # what came after is unknown
    assert sl.run_scenario("hover", duration=0.5).metrics()["reach_time_s"] == 0.0


def test_to_csv_and_save_write_what_run_writes(tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    res = sl.run_scenario("hover", duration=2.0)
    res.to_csv(tmp_path / "a.csv")  # the default: 100 Hz, as `slungload run`
    assert len((tmp_path / "a.csv").read_text().splitlines()) == 1 + 201
    res.to_csv(tmp_path / "b.csv", every=1)  # every control instant
    assert len((tmp_path / "b.csv").read_text().splitlines()) == 1 + 2001
    res.save(tmp_path / "saved")
    assert sorted(p.name for p in (tmp_path / "saved").iterdir()) == [
        "columns.json", "metrics.json", "trajectory.csv"]
    cli(["run", "hover", "--duration", "2", "--out", str(tmp_path / "ran")], capsys)
    saved, ran = read_run(tmp_path / "saved"), read_run(tmp_path / "ran")
    assert list(saved.columns) == list(ran.columns)
    for name in ran.columns:
        np.testing.assert_array_equal(saved.columns[name], ran.columns[name])
    assert saved.metrics == ran.metrics
    rc, _, err = cli(["report", str(tmp_path / "saved"), "--out", str(tmp_path / "r.html")],
                     capsys)
    assert rc == 0, err


# ------------------------------------------------------------------ the sweep
def _spec(tmp_path: Path, factors: str) -> Path:
    path = tmp_path / "study.toml"
    path.write_text('[sweep]\nscenario = "hover"\nruns = 4\n' + factors, encoding="utf-8")
    return path


def test_a_truncated_normal_factor_stays_within_its_bounds(tmp_path: Path) -> None:
    """Half a standard normal, [0, 10]: every draw >= 0, mean sqrt(2 / pi)."""
    pytest.importorskip("scipy")
    from slungload.sweep.spec import SweepError, load_study

    study = load_study(_spec(tmp_path, '[factors."params.cable_length"]\n'
                                       "truncnormal = [1.0, 0.6, 0.5, 1.5]\n"))
    (f,) = study.factors
    rng = np.random.default_rng(3)
    x = np.array([f.draw(rng) for _ in range(20_000)])
    assert x.min() >= 0.5 and x.max() <= 1.5
    assert x.mean() == pytest.approx(1.0, abs=0.01)  # symmetric about the mean
    assert f.quantile(0.5) == pytest.approx(1.0, abs=1e-12)
    half = load_study(_spec(tmp_path, '[factors."params.m_load"]\n'
                                      "truncnormal = [0.0, 1.0, 0.0, 10.0]\n")).factors[0]
    y = np.array([half.draw(rng) for _ in range(20_000)])
    assert y.min() >= 0.0 and y.mean() == pytest.approx(math.sqrt(2.0 / math.pi), abs=0.02)
    for bad in ("[1.0, 0.6, 1.5, 0.5]", "[1.0, 0.0, 0.5, 1.5]", "[1.0, 0.6]",
                "[0.0, 1.0, 50.0, 60.0]"):
        with pytest.raises(SweepError, match=r"^study\.toml: .*truncnormal"):
            load_study(_spec(tmp_path, f'[factors."params.m"]\ntruncnormal = {bad}\n'))


def test_a_normal_factor_beyond_its_range_warns_and_every_error_names_the_file(
        tmp_path: Path) -> None:
    from slungload.sweep.spec import SweepError, load_study
    from slungload.validation import InputWarning

    spec = _spec(tmp_path, '[factors."params.cable_length"]\nnormal = [1.0, 0.6]\n')
    # P(r < 1e-4 m) = Phi(-(1 - 1e-4) / 0.6) = 4.78 %
    with pytest.warns(InputWarning, match=r"^study\.toml: .*cable_length.* 4\.78 %.*truncnormal"):
        load_study(spec)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", InputWarning)
        load_study(_spec(tmp_path, '[factors."params.cable_length"]\nnormal = [1.0, 0.1]\n'))
    for factors in ('[factors."params.m"]\nuniform = [1.0]\n',
                    '[factors."params.nope"]\nvalues = [1.0]\n',
                    '[factors."controller.kind"]\nvalues = ["mbx"]\n'):
        with pytest.raises(SweepError, match=r"^study\.toml: "):
            load_study(_spec(tmp_path, factors))


def test_the_progress_ends_on_one_line() -> None:
    import io

    from slungload.sweep.progress import Progress

    out = io.StringIO()
    bar = Progress(3, stream=out, interval=0.0)  # a line per chunk
    bar.update([{}, {}])
    bar.update([{"error": "x"}])
    bar.close()
    lines = out.getvalue().splitlines()
    assert len(lines) == 2 and lines[-1].startswith("sweep: 3/3 runs"), lines
