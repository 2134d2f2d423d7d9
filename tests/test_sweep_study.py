"""Whole studies (slungload.sweep.run, slungload sweep): tables, folders, resume, Dask.

The physics check: ZV designed for the nominal 1 m cable and flown with another, on the
paper's line-curve-line path, leaves the residual swing its theory says,
|cos(pi r / 2)| of the unshaped one at the frequency ratio r = sqrt(1 m / length)
(paper eq. 30 for two equal impulses half a design period apart).
"""

from __future__ import annotations

import io
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import slungload as sl
from slungload.cli import main
from slungload.results import csv_columns
from slungload.scenario import scenario_text
from slungload.sweep import StudyStopped, SweepError, load, load_study, run, to_xarray
from slungload.sweep.progress import Progress
from slungload.sweep.store import StudyFolder
from slungload.validation import MissingExtra, require

HOVER_SHORT = """\
[scenario]
name = "hover_short"
duration = 3.0
[initial]
position = [0.0, 0.0, 1.0]
[trajectory]
kind = "hover"
position = [0.0, 0.0, 1.0]
[controller]
kind = "mba"
"""


@pytest.fixture(scope="module")
def short_hover(tmp_path_factory: pytest.TempPathFactory) -> str:
    path = tmp_path_factory.mktemp("scenario") / "hover_short.toml"
    path.write_text(HOVER_SHORT, encoding="utf-8")
    return str(path)


def _mc(scenario: str, runs: int = 5, **sweep) -> dict:
    return {"sweep": {"scenario": scenario, "runs": runs, "seed": 11, **sweep},
            "factors": {"params.m_load": {"uniform": [0.25, 0.35]},
                        "controller.kind": {"values": ["mba", "pid"]},
                        "initial.alpha": {"normal": [0.0, 0.05]}}}


def test_zv_residual_swing_follows_its_theory_off_design() -> None:
    spec = {"sweep": {"scenario": "line_curve_line"},
            "factors": {"shaper.kind": {"values": ["none", "zv"]},
                        "params.cable_length": {"values": [0.64, 1.0, 1.5625]}}}
    df = run(spec, workers=1)
    res = df.set_index(["shaper.kind", "params.cable_length"])["residual_swing_settled_deg"]
    for length in (0.64, 1.5625):
        r = math.sqrt(1.0 / length)  # 1.25 and 0.8
        measured = res[("zv", length)] / res[("none", length)]
        assert measured == pytest.approx(abs(math.cos(math.pi * r / 2)), abs=0.05)
    assert res[("zv", 1.0)] < 0.1 * res[("none", 1.0)]  # on design: (nearly) none left


def test_in_memory_folder_and_pool_tables_are_identical(short_hover: str,
                                                        tmp_path: Path) -> None:
    spec = _mc(short_hover)
    here = run(spec, workers=1)
    assert list(here["run_id"]) == list(range(10))
    assert here.attrs["grid"] == ["controller.kind"] and here.attrs["runs_per_cell"] == 5
    assert here["completed"].all() and here["error"].isna().all()
    study = load_study(spec)
    for i, row in here.iterrows():
        values = study.values(i)
        assert row["params.m_load"] == values["params.m_load"]
        assert row["seed"] == sl.sweep.run_seed(11, i)
    pooled = run(spec, out=tmp_path / "a", workers=2, chunk_size=3)
    pd.testing.assert_frame_equal(pooled, here, check_exact=True)  # bit for bit, types too
    pd.testing.assert_frame_equal(load(tmp_path / "a"), here, check_exact=True)
    parts = sorted((tmp_path / "a" / "runs.parquet").iterdir())
    assert [p.name for p in parts][0] == "part-000000000-000000002.parquet"
    assert all(not p.name.startswith(".") for p in parts)
    manifest = json.loads((tmp_path / "a" / "study.json").read_text())
    assert manifest["n_runs"] == 10 and manifest["spec"]["sweep"]["runs"] == 5


def test_to_xarray_has_a_dimension_per_grid_factor(short_hover: str) -> None:
    spec = {"sweep": {"scenario": short_hover},
            "factors": {"params.m_load": {"values": [0.25, 0.3, 0.35]},
                        "shaper.kind": {"values": ["none", "zvd"]}}}
    ds = to_xarray(run(spec, workers=1))
    assert dict(ds.sizes) == {"params.m_load": 3, "shaper.kind": 2}
    assert list(ds["shaper.kind"].values) == ["none", "zvd"]
    run_ids = ds["run_id"].sel({"params.m_load": 0.35, "shaper.kind": "none"}).item()
    assert run_ids == 4  # the last grid factor varies fastest


def test_failed_and_event_runs_are_rows(tmp_path: Path) -> None:
    """A negative gain raises; an upward knock of 3 N s on the 0.3 kg load throws it up
    at 10 m/s, and the taut cable model stops the run on the slack cable."""
    scenario = tmp_path / "taut_kick.toml"
    scenario.write_text(scenario_text("kick") + '\n[cable]\nmodel = "taut"\n',
                        encoding="utf-8")
    spec = {"sweep": {"scenario": str(scenario)},
            "factors": {"gains.kp_pos": {"values": [-1.0, 4.0]},
                        "disturbance.0.impulse.2": {"values": [0.0, 3.0]}}}
    df = run(spec, out=tmp_path / "out", workers=1)
    bad = df[df["gains.kp_pos"] == -1.0]
    assert bad["error"].str.contains("kp_pos").all() and bad["completed"].isna().all()
    good = df[df["gains.kp_pos"] == 4.0].set_index("disturbance.0.impulse.2")
    assert pd.isna(good.loc[0.0, "event"]) and good.loc[0.0, "completed"]
    at = sl.load_scenario(str(scenario)).environment_spec["disturbance"][0]["at"]
    assert good.loc[3.0, "event"] == "slack_cable" and not good.loc[3.0, "completed"]
    assert good.loc[3.0, "event_time_s"] == pytest.approx(at, abs=2e-3)
    from slungload.report.study_report import write_study_report
    write_study_report(tmp_path / "out")
    text = (tmp_path / "out" / "summary.md").read_text()
    assert "| event `slack_cable` | 1 | 25.0% |" in text
    assert "| raised (first: ScenarioError: kp_pos" in text and "| 2 | 50.0% |" in text


def test_kept_trajectories(short_hover: str, tmp_path: Path) -> None:
    spec = _mc(short_hover, runs=3, keep="every 4")
    run(spec, out=tmp_path / "k", workers=1)
    kept = sorted(p.name for p in (tmp_path / "k" / "trajectories").iterdir())
    assert kept == ["run-000000000.npz", "run-000000004.npz"]
    with np.load(tmp_path / "k" / "trajectories" / kept[1]) as z:
        assert tuple(z["columns"]) == csv_columns()
        assert z["table"].shape == (3001, len(csv_columns()))
    memory = run(_mc(short_hover, runs=3, keep=[5]), workers=1)
    assert list(memory.attrs["trajectories"]) == [5]


def test_progress_lines_when_not_a_terminal() -> None:
    out = io.StringIO()
    bar = Progress(4, done=1, stream=out, interval=0.0)
    bar.update([{"error": None, "event": None}, {"error": "ValueError: x", "event": None}])
    bar.update([{"error": None, "event": "slack_cable"}])
    bar.close()
    lines = out.getvalue().splitlines()
    assert lines[0].startswith("sweep: 3/4 runs (75 %)") and "1 errors, 0 events" in lines[0]
    assert lines[-1].startswith("sweep: 4/4 runs (100 %)") and "1 errors, 1 events" in lines[-1]


def test_a_missing_extra_says_what_to_install() -> None:
    with pytest.raises(MissingExtra, match=r'pip install "slungload\[sweep\]"'):
        require("no_such_module_of_slungload", "sweep", "a study's results table")


def _cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "slungload", "sweep", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=600)


def test_resume_after_kill_9_loses_no_run_and_repeats_none(tmp_path: Path) -> None:
    scenario = tmp_path / "hover.toml"
    scenario.write_text(HOVER_SHORT.replace("duration = 3.0", "duration = 20.0"),
                        encoding="utf-8")
    spec_path = tmp_path / "study.toml"
    spec_path.write_text('[sweep]\nscenario = "hover.toml"\nruns = 60\nseed = 5\n\n'
                         '[factors."params.m_load"]\nuniform = [0.25, 0.35]\n',
                         encoding="utf-8")
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "slungload", "sweep", str(spec_path),
                             "--out", str(out), "--workers", "2", "--chunk-size", "2",
                             "--quiet"], start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    parts = out / "runs.parquet"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and proc.poll() is None:
        if parts.is_dir() and len([p for p in parts.iterdir() if p.suffix == ".parquet"]) >= 3:
            break
        time.sleep(0.005)
    os.killpg(proc.pid, signal.SIGKILL)  # the parent and its workers, mid-chunk
    proc.wait()
    partial = load(out, partial=True)
    assert 6 <= len(partial) < 60, "the study was not interrupted"
    with pytest.raises(SweepError, match="unfinished.*--resume"):
        load(out)
    again = _cli(str(spec_path), "--out", str(out), "--quiet")
    assert again.returncode == 2 and "--resume" in again.stderr
    done = _cli(str(spec_path), "--out", str(out), "--resume", "--quiet")
    assert done.returncode == 0, done.stderr
    table = load(out)
    assert list(table["run_id"]) == list(range(60))  # none lost, none repeated
    whole = run(str(spec_path), workers=1)
    pd.testing.assert_frame_equal(table, whole, check_exact=True)
    assert not [p for p in parts.iterdir() if p.name.startswith(".")]
    assert (out / "summary.md").is_file()


def test_cli_refuses_bad_input_and_writes_nothing(short_hover: str, tmp_path: Path) -> None:
    spec = tmp_path / "s.toml"
    spec.write_text(f'[sweep]\nscenario = "{short_hover}"\n\n[factors."params.m_load"]\n'
                    'values = [0.3]\n', encoding="utf-8")
    for args, needle in [
        (["--workers", "0"], "--workers = 0"),
        (["--chunk-size", "0"], "--chunk-size = 0"),
        (["--resume", "--force"], "give one"),
        (["--resume"], "no study to resume"),
    ]:
        res = _cli(str(spec), "--out", str(tmp_path / "o"), *args)
        assert res.returncode == 2 and needle in res.stderr, (args, res.stderr)
        assert len(res.stderr.strip().splitlines()) == 1
        assert not (tmp_path / "o").exists()
    res = _cli("no-such-study", "--out", str(tmp_path / "o"))
    assert res.returncode == 2 and "built-in studies are mass-robustness" in res.stderr
    busy = tmp_path / "busy"
    busy.mkdir()
    (busy / "mine.txt").write_text("keep me")
    for args in ([], ["--force"]):
        res = _cli(str(spec), "--out", str(busy), *args)
        assert res.returncode == 2 and "holds no study" in res.stderr
    assert sorted(p.name for p in busy.iterdir()) == ["mine.txt"]


def test_a_folder_refuses_another_study(short_hover: str, tmp_path: Path) -> None:
    one = {"sweep": {"scenario": short_hover},
           "factors": {"params.m_load": {"values": [0.3]}}}
    run(one, out=tmp_path / "o", workers=1)
    other = {"sweep": {"scenario": short_hover},
             "factors": {"params.m_load": {"values": [0.31]}}}
    with pytest.raises(SweepError, match="holds another study"):
        run(other, out=tmp_path / "o", workers=1, resume=True)
    with pytest.raises(SweepError, match="holds a study already"):
        run(other, out=tmp_path / "o", workers=1)
    replaced = run(other, out=tmp_path / "o", workers=1, force=True)
    assert list(replaced["params.m_load"]) == [0.31]


def test_a_dying_worker_stops_the_study_saying_how_to_finish(short_hover: str,
                                                             tmp_path: Path) -> None:
    from concurrent.futures import ProcessPoolExecutor

    spec = _mc(short_hover, runs=4)

    class Dies(ProcessPoolExecutor):
        calls = 0

        def submit(self, fn, *args, **kwargs):  # the third chunk kills its worker
            Dies.calls += 1
            return super().submit(os._exit if Dies.calls == 3 else fn,
                                  *((1,) if Dies.calls == 3 else args), **kwargs)

    with Dies(max_workers=1) as pool, pytest.raises(StudyStopped, match="--resume") as info:
        run(spec, out=tmp_path / "d", executor=pool, workers=1, chunk_size=2)
    assert "of 8 runs are kept" in str(info.value)
    table = run(spec, out=tmp_path / "d", workers=1, resume=True)
    pd.testing.assert_frame_equal(table, run(spec, workers=1), check_exact=True)


def test_environment_and_scenario_factors() -> None:
    spec = {"sweep": {"scenario": "turbulence"},
            "factors": {"environment.seed": {"values": [0, 1, 0]},
                        "environment.wind.0.velocity.0": {"values": [7.7]}}}
    df = run(spec, workers=1)
    err = df["rms_position_error_m"]
    assert err[0] == err[2] != err[1]  # one seed, one realisation
    plain = sl.run_scenario("turbulence").metrics()["rms_position_error_m"]
    assert err[0] == plain  # the scenario's own seed 0 and wind: the same flight
    for name, needle in [("environment.wind.5.altitude", "has 2 [[environment.wind]]"),
                         ("environment.wind.1.speed", "no field 'speed'"),
                         ("environment.wind.0.velocity", "name a component"),
                         ("disturbance.0.impulse.0", "has 0 [[disturbance]]")]:
        with pytest.raises(SweepError, match=needle.replace("[", r"\[")):
            load_study({"sweep": {"scenario": "turbulence"},
                        "factors": {name: {"values": [1.0]}}})
    with pytest.raises(SweepError, match="no Dryden turbulence"):
        load_study({"sweep": {"scenario": "hover"},
                    "factors": {"environment.seed": {"values": [1]}}})
    both = run({"sweep": {"scenario": "hover"},
                "factors": {"scenario": {"values": ["hover", "kick"]}}}, workers=1)
    assert list(both["scenario"]) == ["hover", "kick"]
    assert both["max_swing_deg"][1] > both["max_swing_deg"][0]


def test_builtin_studies_load() -> None:
    assert sl.sweep.builtin_studies() == ["mass-robustness", "shaper-robustness"]
    mass = load_study("mass-robustness")
    assert mass.n_runs == 1000 and mass.scenario == "circle"
    shapers = load_study("shaper-robustness")
    assert shapers.n_runs == 2 * 5 * 16


def test_study_folder_never_writes_into_a_file(tmp_path: Path) -> None:
    target = tmp_path / "file"
    target.write_text("x")
    with pytest.raises(ValueError, match="exists and is not a folder"):
        StudyFolder(target, load_study({"sweep": {"scenario": "hover"}}))
    spec = tmp_path / "s.toml"
    spec.write_text('[sweep]\nscenario = "hover"\n', encoding="utf-8")
    assert main(["sweep", str(spec), "--out", str(target), "--quiet"]) == 2
    assert target.read_text() == "x"


def test_memory_stays_flat_with_the_number_of_runs(tmp_path: Path) -> None:
    """Rows go to the folder chunk by chunk: ten times the runs, not more memory."""
    import tracemalloc

    from slungload.sweep.execute import fly

    scenario = tmp_path / "blip.toml"
    scenario.write_text(HOVER_SHORT.replace("duration = 3.0", "duration = 0.005"),
                        encoding="utf-8")
    peaks = []
    for n in (100, 1000):
        study = load_study({"sweep": {"scenario": str(scenario), "runs": n},
                            "factors": {"params.m_load": {"uniform": [0.25, 0.35]}}})
        folder = StudyFolder(tmp_path / f"n{n}", study)
        tracemalloc.start()
        fly(study, folder.write, folder.done(), workers=1, chunk_size=10)
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
        assert folder.done().all()
    assert peaks[1] < 1.5 * peaks[0] + 200_000, peaks


def test_metric_kinds_name_every_metric() -> None:
    """The table's columns come from METRIC_KINDS: a metric missing there would vanish."""
    from slungload.results import METRIC_KINDS

    assert set(sl.run_scenario("hover", duration=0.1).metrics()) == set(METRIC_KINDS)


def test_force_replaces_only_our_files_and_resume_cleans_temporaries(
        short_hover: str, tmp_path: Path) -> None:
    spec = {"sweep": {"scenario": short_hover},
            "factors": {"params.m_load": {"values": [0.28, 0.3]}}}
    out = tmp_path / "o"
    first = run(spec, out=out, workers=1)
    (out / "my-notes.png").write_bytes(b"mine")
    (out / "scratch.tmp").write_text("mine")
    left = out / "runs.parquet" / ".part-000000000-000000000.parquet.abc123.tmp"
    left.write_bytes(b"half a part")
    resumed = run(spec, out=out, workers=1, resume=True)  # nothing left to fly
    assert not left.exists()
    pd.testing.assert_frame_equal(resumed, first, check_exact=True)
    run(spec, out=out, workers=1, force=True)
    assert (out / "my-notes.png").read_bytes() == b"mine"
    assert (out / "scratch.tmp").read_text() == "mine"


def test_a_changed_scenario_file_is_not_resumed(tmp_path: Path) -> None:
    scenario = tmp_path / "h.toml"
    scenario.write_text(HOVER_SHORT, encoding="utf-8")
    spec = {"sweep": {"scenario": str(scenario)},
            "factors": {"params.m_load": {"values": [0.3]}}}
    run(spec, out=tmp_path / "o", workers=1)
    scenario.write_text(HOVER_SHORT.replace("duration = 3.0", "duration = 2.0"),
                        encoding="utf-8")
    with pytest.raises(SweepError, match="a scenario file has changed"):
        run(spec, out=tmp_path / "o", workers=1, resume=True)


def test_one_writer_at_a_time(short_hover: str, tmp_path: Path) -> None:
    study = load_study({"sweep": {"scenario": short_hover}})
    with StudyFolder(tmp_path / "o", study):
        with pytest.raises(SweepError, match="another process is writing"):
            StudyFolder(tmp_path / "o", study, resume=True)
    with StudyFolder(tmp_path / "o", study, resume=True) as again:
        assert not again.done().any()


def test_relative_scenarios_are_recorded_absolute(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "specs").mkdir()
    (tmp_path / "specs" / "short.toml").write_text(HOVER_SHORT, encoding="utf-8")
    spec = tmp_path / "specs" / "s.toml"
    spec.write_text('[sweep]\nscenario = "short.toml"\n\n[factors.scenario]\n'
                    'values = ["short.toml", "hover"]\n', encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    run(str(spec), out="o", workers=1)
    from slungload.report.study_report import write_study_report
    write_study_report("o")  # reads the study back from its record
    record = json.loads((tmp_path / "o" / "study.json").read_text())
    assert record["spec"]["sweep"]["scenario"] == str(tmp_path / "specs" / "short.toml")
    assert record["spec"]["factors"]["scenario"]["values"][1] == "hover"
    assert len(record["scenario_sha256"]) == 2
    monkeypatch.chdir(tmp_path / "specs")
    assert len(run(str(spec), out=tmp_path / "o", workers=1, resume=True)) == 2


def test_numpy_values_in_a_dict_spec(short_hover: str, tmp_path: Path) -> None:
    spec = {"sweep": {"scenario": short_hover, "runs": np.int64(2), "seed": np.int64(3)},
            "factors": {"params.m_load": {"values": [np.float64(0.3)]}}}
    df = run(spec, out=tmp_path / "o", workers=1)
    assert len(df) == 2


def test_design_length_leaves_the_unshaped_run_alone_and_figures_are_drawn(
        tmp_path: Path) -> None:
    """The unshaped reference of each cell flies; ZV designed for the true 1 m cable
    leaves (nearly) no swing, designed for 1.5625 m the fraction |cos(pi r / 2)| at
    r = sqrt(1.5625 / 1) = 1.25."""
    spec = {"sweep": {"scenario": "line_curve_line"},
            "factors": {"shaper.kind": {"values": ["none", "zv"]},
                        "shaper.design_cable_length": {"values": [1.0, 1.5625]}}}
    df = run(spec, out=tmp_path / "o", workers=1)
    assert df["error"].isna().all()
    res = df.set_index(["shaper.kind", "shaper.design_cable_length"])[
        "residual_swing_settled_deg"]
    assert res[("none", 1.0)] == res[("none", 1.5625)]  # the same unshaped flight
    assert res[("zv", 1.5625)] / res[("none", 1.0)] == pytest.approx(
        abs(math.cos(math.pi * 1.25 / 2)), abs=0.05)
    from slungload.report.study_report import write_study_report
    files = [p.name for p in write_study_report(tmp_path / "o")]
    assert files == ["shaper-residual.png", "summary.md"]
    _not_blank(tmp_path / "o" / "shaper-residual.png")
    mc = run(_mc("hover", runs=3), out=tmp_path / "mc", workers=1)
    assert len(mc) == 6
    files = [p.name for p in write_study_report(tmp_path / "mc")]
    assert files == ["monte-carlo.png", "summary.md"]
    _not_blank(tmp_path / "mc" / "monte-carlo.png")
    assert "![monte-carlo.png](monte-carlo.png)" in (tmp_path / "mc" / "summary.md").read_text()


def _not_blank(path: Path) -> None:
    import matplotlib.image

    img = matplotlib.image.imread(path)
    assert img.shape[0] > 300 and img.shape[1] > 500
    assert (img[..., :3].std(axis=(0, 1)) > 0.05).all()  # drawn on, not a blank canvas


def test_seed_turbulence_gives_each_run_its_realisation() -> None:
    spec = {"sweep": {"scenario": "turbulence", "runs": 2, "seed": 9,
                      "seed_turbulence": True}}
    df = run(spec, workers=1)
    assert df["rms_position_error_m"][0] != df["rms_position_error_m"][1]
    by_hand = run({"sweep": {"scenario": "turbulence"},
                   "factors": {"environment.seed": {"values": [int(df["seed"][1])]}}},
                  workers=1)
    assert by_hand["rms_position_error_m"][0] == df["rms_position_error_m"][1]
    with pytest.raises(SweepError, match="no Dryden turbulence"):
        load_study({"sweep": {"scenario": "hover", "seed_turbulence": True}})


def test_to_xarray_keeps_samples_apart(short_hover: str) -> None:
    ds = to_xarray(run(_mc(short_hover, runs=3), workers=1))
    assert dict(ds.sizes) == {"controller.kind": 2, "sample": 3}
    assert ds["run_id"].sel({"controller.kind": "pid", "sample": 2}).item() == 5


def test_a_missing_extra_on_the_command_line_is_one_line(tmp_path: Path) -> None:
    code = ("import sys; sys.modules['pyarrow'] = None; sys.modules['pyarrow.parquet'] = None\n"
            "from slungload.cli import main\n"
            f"sys.exit(main(['sweep', 'mass-robustness', '--out', {str(tmp_path / 'o')!r}]))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=300)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and 'pip install "slungload[sweep]"' in lines[0]
    assert not (tmp_path / "o").exists()


def test_a_terminal_gets_a_tqdm_bar() -> None:
    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    out = Terminal()
    bar = Progress(10, stream=out)
    bar.update([{"error": None, "event": "slack_cable"}] * 4)
    bar.close()
    text = out.getvalue()
    assert "sweep" in text and "4/10" in text
    assert "events=4" in text and "errors=0" in text


def test_a_duration_factor_sets_how_long_each_run_flies() -> None:
    study = load_study({"sweep": {"scenario": "hover"},
                        "factors": {"duration": {"values": [0.5, 1.25]}}})
    assert study.factors[0].label == "duration (s)"
    df = sl.sweep.run(study)
    assert list(df["duration_s"]) == [0.5, 1.25] and df["error"].isna().all()
