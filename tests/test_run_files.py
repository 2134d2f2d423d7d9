"""A run's files (slungload.run_files, ``slungload run --sample-rate --format --force``).

Checked on real files against the definitions and the physics: the three formats hold the
same numbers (CSV to its printed ``%.10g``), columns.json names the file's columns in
order with their units, the rows written at a sample rate are the flight's own samples
(every tenth at 100 Hz, and the last), metrics.json is the full-rate flight's, the rotor
speeds give the delivered command back through the mixer (eqs. 1, 6, 7), the reference's
velocity and acceleration are its position's derivatives (a circle: speed r omega,
acceleration r omega^2 towards the centre), the load's velocity its position's; the
default folder is named by what was flown; a folder that holds a run is refused unless
``--force``; bad options are refused in one line with nothing written; one reader for
the three formats.
"""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import assert_one_error_line, cli

import slungload as sl
from slungload.cli.main import build_parser
from slungload.cli.run import default_out
from slungload.models.state import WINCH_CABLE
from slungload.results import csv_columns, sample_rows, trajectory_columns
from slungload.rotors import inputs_from_rotor_speeds, rotor_speeds_from_inputs
from slungload.run_files import RunFiles, read_run, write_trajectory
from slungload.scenario import load_scenario, run_scenario

RATE = 1000.0  # Hz, the built-in scenarios' control rate
RADIUS, OMEGA = 2.0, 0.2  # m, rad/s: the circle scenario (docs/paper.md, choice 11)
#: The columns before this change, in their order: outside checks read them by position.
ORIGINAL = ("t", "x", "y", "z", "phi", "theta", "psi", "alpha", "beta", "x_dot", "y_dot",
            "z_dot", "phi_dot", "theta_dot", "psi_dot", "alpha_dot", "beta_dot", "x_ref",
            "y_ref", "z_ref", "yaw_ref", "swing_deg", "tension_N", "U1_N", "U2_Nm", "U3_Nm",
            "U4_Nm", "xL", "yL", "zL", "taut")
UNITS = {"s", "m", "rad", "m/s", "rad/s", "m/s^2", "deg", "N", "N m", "1"}


def _snapshot(root: Path) -> dict[str, tuple[bytes, int]]:
    return {str(p.relative_to(root)): (p.read_bytes(), p.stat().st_mtime_ns)
            for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def circle_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, RunFiles]:
    """The same 3 s circle written in the three formats."""
    root = tmp_path_factory.mktemp("circle")
    runs = {}
    for fmt in ("csv", "parquet", "npz"):
        out = root / fmt
        from slungload.cli.main import main

        assert main(["run", "circle", "--duration", "3", "--format", fmt, "--out",
                     str(out)]) == 0
        assert sorted(p.name for p in out.iterdir()) == ["columns.json", "metrics.json",
                                                         f"trajectory.{fmt}"]
        runs[fmt] = read_run(out)
    return runs


# ------------------------------------------------------------------ the columns
def test_the_original_columns_come_first_in_their_order() -> None:
    names = csv_columns()
    assert names[:len(ORIGINAL)] == ORIGINAL
    assert names[len(ORIGINAL):] == (
        "vx_ref", "vy_ref", "vz_ref", "ax_ref", "ay_ref", "az_ref", "U1_cmd_N", "U2_cmd_Nm",
        "U3_cmd_Nm", "U4_cmd_Nm", "w1_rad_s", "w2_rad_s", "w3_rad_s", "w4_rad_s", "vxL",
        "vyL", "vzL")
    cols = trajectory_columns()
    assert tuple(n for n, _, _ in cols) == names and len(set(names)) == len(names)
    assert {u for _, u, _ in cols} <= UNITS and all(d for _, _, d in cols)
    unit = {n: u for n, u, _ in cols}
    assert (unit["t"], unit["x"], unit["phi_dot"], unit["ax_ref"], unit["U2_Nm"],
            unit["w1_rad_s"], unit["swing_deg"], unit["taut"]) == (
        "s", "m", "rad/s", "m/s^2", "N m", "rad/s", "deg", "1")
    # a winch's state has r and r_dot; the columns follow the layout's names
    winch = csv_columns(WINCH_CABLE)
    assert winch[1:1 + WINCH_CABLE.size] == WINCH_CABLE.names
    assert winch[1 + WINCH_CABLE.size:] == (*names[17:], "r_ref")  # r_ref appended
    assert dict((n, u) for n, u, _ in trajectory_columns(WINCH_CABLE))["r_dot"] == "m/s"


def test_sample_rows_keep_the_last() -> None:
    assert sample_rows(41, 10).tolist() == [0, 10, 20, 30, 40]
    assert sample_rows(45, 10).tolist() == [0, 10, 20, 30, 40, 44]
    assert sample_rows(3, 1).tolist() == [0, 1, 2] and sample_rows(0, 10).size == 0
    with pytest.raises(ValueError, match="every = 0: must be an integer >= 1"):
        sample_rows(10, 0)


def test_the_three_formats_hold_the_same_numbers(circle_runs: dict[str, RunFiles]) -> None:
    csv, pq, npz = circle_runs["csv"], circle_runs["parquet"], circle_runs["npz"]
    assert (csv.fmt, pq.fmt, npz.fmt) == ("csv", "parquet", "npz")
    assert list(csv.columns) == list(pq.columns) == list(npz.columns) == list(csv_columns())
    for name, col in npz.columns.items():
        assert col.dtype == np.float64 and col.shape == (301,)
        np.testing.assert_array_equal(pq.columns[name], col, err_msg=name)  # both binary
        np.testing.assert_allclose(csv.columns[name], col, rtol=1e-9, atol=1e-300,
                                   err_msg=name)  # %.10g
    for run in circle_runs.values():
        listed = json.loads((run.folder / "columns.json").read_text(encoding="utf-8"))
        assert [c["name"] for c in listed] == list(run.columns)
        assert [(c["name"], c["unit"], c["description"]) for c in listed] == list(
            trajectory_columns())
        assert run.units == {c["name"]: c["unit"] for c in listed}
    header = (csv.folder / "trajectory.csv").read_text(encoding="utf-8").splitlines()[0]
    assert header.split(",") == list(csv.columns)
    import pyarrow.parquet as pqm

    schema = pqm.read_schema(pq.folder / "trajectory.parquet")
    assert {f.name: f.metadata[b"unit"].decode() for f in schema} == csv.units
    # the metrics are the flight's, whatever the format
    assert csv.metrics["rms_position_error_m"] == npz.metrics["rms_position_error_m"]
    assert npz.metrics["files"] == {"trajectory": "trajectory.npz", "format": "npz",
                                    "sample_rate_Hz": 100.0, "every": 10,
                                    "columns": "columns.json"}


# ------------------------------------------------------------------ the samples
def test_the_rows_are_the_flights_samples_and_metrics_the_full_flight(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # 1.234 s: the last sample (t = 1.234 s) is off the 10 ms grid and is kept
    out = tmp_path / "run"
    rc, _, err = cli(["run", "circle", "--duration", "1.234", "--format", "npz",
                      "--out", str(out)], capsys)
    assert rc == 0, err
    run = read_run(out)
    res = run_scenario("circle", duration=1.234)
    assert res.t.size == 1235
    rows = list(range(0, 1231, 10)) + [1234]
    np.testing.assert_array_equal(run.columns["t"], res.t[rows])
    table = res.table(np.array(rows))
    for i, name in enumerate(csv_columns()):
        np.testing.assert_array_equal(run.columns[name], table[:, i], err_msg=name)
    np.testing.assert_array_equal(run.columns["U1_cmd_N"], res.U_cmd[rows, 0])
    np.testing.assert_array_equal(run.columns["vx_ref"], res.reference[rows, 3])
    # metrics.json is the full-rate flight's (the file has an eighth of its samples)
    full = res.metrics()
    for key in ("rms_position_error_m", "max_swing_deg", "rms_swing_deg", "max_tilt_deg",
                "duration_s", "rms_thrust_change_N"):
        assert run.metrics[key] == full[key], key
    # a rate of 1 kHz writes every sample; 50 Hz every twentieth
    for hz, every in (("1000", 1), ("50", 20)):
        rc, _, err = cli(["run", "circle", "--duration", "1.234", "--format", "npz",
                          "--sample-rate", hz, "--out", str(tmp_path / hz)], capsys)
        assert rc == 0, err
        t = read_run(tmp_path / hz).columns["t"]
        np.testing.assert_array_equal(t, res.t[sample_rows(res.t.size, every)])


def test_to_csv_every_keeps_the_last_sample(tmp_path: Path) -> None:
    res = run_scenario("hover", duration=0.105)
    res.to_csv(tmp_path / "a.csv", every=10)
    data = np.loadtxt(tmp_path / "a.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(data[:, 0], [0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07,
                                            0.08, 0.09, 0.1, 0.105], atol=1e-12)
    res.to_csv(tmp_path / "b.csv", every=1)  # every sample
    assert np.loadtxt(tmp_path / "b.csv", delimiter=",", skiprows=1).shape == (106, 48)
    res.to_csv(tmp_path / "d.csv")  # the default: 100 Hz, as `slungload run`
    np.testing.assert_array_equal(np.loadtxt(tmp_path / "d.csv", delimiter=",", skiprows=1),
                                  data)
    write_trajectory(res, tmp_path / "c.npz", "npz", every=10)
    with np.load(tmp_path / "c.npz") as z:
        np.testing.assert_allclose(z["t"], data[:, 0], rtol=1e-9)
        assert z.files == list(csv_columns())


# ------------------------------------------------------------------ the physics
def test_rotor_speeds_give_the_delivered_command_back(circle_runs: dict[str, RunFiles],
                                                      params: sl.Params) -> None:
    c = circle_runs["npz"].columns
    w = np.column_stack([c[f"w{i}_rad_s"] for i in range(1, 5)])
    U = np.column_stack([c["U1_N"], c["U2_Nm"], c["U3_Nm"], c["U4_Nm"]])
    assert np.all(w >= 0.0) and np.all(w <= params.rotor_speed_max)
    back = np.array([inputs_from_rotor_speeds(wi, params) for wi in w])
    np.testing.assert_allclose(back[:, 0], U[:, 0], rtol=1e-12)
    np.testing.assert_allclose(back[:, 1:], U[:, 1:], rtol=0, atol=1e-12)  # N m
    # the same as the package's inverse mixer, row by row
    for k in (0, 150, 300):
        np.testing.assert_allclose(w[k], rotor_speeds_from_inputs(U[k], params), rtol=1e-12)
    # near hover each rotor carries a quarter of the weight: T = k_T w^2 (eq. 1)
    hover_w = math.sqrt(params.hover_thrust / (4.0 * params.k_T))
    np.testing.assert_allclose(w[-1], hover_w, rtol=0.05)


def test_a_saturated_command_differs_from_the_delivered_one(tmp_path: Path) -> None:
    # the paper's PID from 1.7 m off the linear path: its thrust command exceeds the rotors
    res = run_scenario("linear", controller="pid", gains="paper", duration=0.3)
    write_trajectory(res, tmp_path / "t.npz", "npz")
    with np.load(tmp_path / "t.npz") as z:
        cmd, got = z["U1_cmd_N"], z["U1_N"]
        np.testing.assert_array_equal(cmd, res.U_cmd[:, 0])
        np.testing.assert_array_equal(got, res.U[:, 0])
        assert np.any(np.abs(cmd - got) > 1e-6)  # the limits acted
        w = np.column_stack([z[f"w{i}_rad_s"] for i in range(1, 5)])
    p = res.params
    assert w.max() <= p.rotor_speed_max * (1 + 1e-12) and w.min() >= p.rotor_speed_min
    np.testing.assert_allclose([inputs_from_rotor_speeds(x, p)[0] for x in w], got,
                               rtol=1e-12)


def test_the_references_velocity_and_acceleration_are_its_derivatives(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    rc, _, err = cli(["run", "circle", "--duration", "5", "--sample-rate", "1000",
                      "--format", "npz", "--out", str(out)], capsys)
    assert rc == 0, err
    c = read_run(out).columns
    t, x, y, z = c["t"], c["x_ref"], c["y_ref"], c["z_ref"]
    v = np.column_stack([c["vx_ref"], c["vy_ref"], c["vz_ref"]])
    a = np.column_stack([c["ax_ref"], c["ay_ref"], c["az_ref"]])
    # closed form: speed r omega along the tangent, r omega^2 towards the centre
    np.testing.assert_allclose(np.linalg.norm(v, axis=1), RADIUS * OMEGA, rtol=1e-12)
    np.testing.assert_allclose(a[:, 0], -OMEGA**2 * x, atol=1e-12)
    np.testing.assert_allclose(a[:, 1], -OMEGA**2 * y, atol=1e-12)
    np.testing.assert_allclose(a[:, 2], 0.0, atol=1e-15)
    # and the position's central differences (error r omega^3 h^2 / 6, about 1e-13 m/s)
    h = t[2:] - t[:-2]
    for pos, vel in ((x, v[:, 0]), (y, v[:, 1]), (z, v[:, 2])):
        np.testing.assert_allclose((pos[2:] - pos[:-2]) / h, vel[1:-1], atol=1e-9)
    for vel, acc in ((v[:, 0], a[:, 0]), (v[:, 1], a[:, 1])):
        np.testing.assert_allclose((vel[2:] - vel[:-2]) / h, acc[1:-1], atol=1e-9)
    # the load's velocity is its position's derivative too (the flight, to O(h^2))
    for p_name, v_name in (("xL", "vxL"), ("yL", "vyL"), ("zL", "vzL")):
        fd = (c[p_name][2:] - c[p_name][:-2]) / h
        np.testing.assert_allclose(fd, c[v_name][1:-1], atol=2e-5)


# ------------------------------------------------------------------ the default folder
def _folder(argv: list[str]) -> str:
    args = build_parser().parse_args(["run", *argv])
    gains = None if args.gains is None else args.gains.lower()
    return default_out(load_scenario(args.scenario), args, gains).as_posix()


def test_default_folders_are_named_by_what_was_flown() -> None:
    assert _folder(["circle"]) == "out/circle_mba"
    assert _folder(["square", "--shaper", "zvd"]) == "out/square_mba_zvd"
    assert _folder(["square", "--shaper", "ZVD"]) == "out/square_mba_zvd"
    assert _folder(["square", "--shaper", "none"]) == "out/square_mba"
    assert _folder(["circle", "--controller", "pid", "--duration", "20", "--cable-length",
                    "1.2"]) == "out/circle_pid_cable-length1.2_duration20"
    assert _folder(["square", "--model", "lagrange"]) == "out/square_mba_model-lagrange"
    assert _folder(["square", "--shaper", "ei(v_tol=0.02)", "--gains", "paper",
                    "--shaper-tuning", "closed-loop", "--cable", "taut",
                    "--restitution", "0.5"]) == (
        "out/square_mba_ei-v_tol0.02_cable-taut_gains-paper_restitution0.5"
        "_shaper-tuning-closed-loop")
    # what does not change the flight does not change the folder
    assert _folder(["circle", "--format", "npz", "--sample-rate", "50", "--force"]) == (
        "out/circle_mba")
    names = {_folder(a) for a in (["square"], ["square", "--shaper", "zv"],
                                  ["square", "--shaper", "zvd"], ["square", "--shaper", "ei"],
                                  ["square", "--cable-length", "1.2"],
                                  ["square", "--cable-length", "1.5"],
                                  ["square", "--controller", "pid"])}
    assert len(names) == 7
    odd = _folder(["square", "--shaper", "ei(v_tol = 0.02)", "--duration", "1e-3"])
    assert odd == "out/square_mba_ei-v_tol0.02_duration0.001"
    for name in names | {odd}:
        assert re.fullmatch(r"out/[A-Za-z0-9._+-]+", name), name


def test_run_circle_by_default(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                               monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    rc, stdout, err = cli(["run", "circle"], capsys)
    assert rc == 0, err
    out = tmp_path / "out" / "circle_mba"
    assert stdout.rstrip().endswith("-> out/circle_mba")
    assert sorted(p.name for p in out.iterdir()) == ["columns.json", "metrics.json",
                                                     "trajectory.csv"]
    lines = (out / "trajectory.csv").read_text(encoding="utf-8").splitlines()
    assert len(lines) == 1 + 4001  # 40 s at 100 Hz, both ends
    run = read_run(out)
    np.testing.assert_allclose(run.columns["t"], np.arange(4001) / 100.0, atol=1e-12)
    assert run.metrics["files"]["sample_rate_Hz"] == 100.0


# ------------------------------------------------------------------ never overwritten
def test_a_folder_given_by_out_is_replaced_whole(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    base = ["run", "hover", "--duration", "0.5", "--out", str(out)]
    rc, _, err = cli(base, capsys)
    assert rc == 0, err
    # a second run into the folder it names is refused without --force, nothing touched
    before = _snapshot(tmp_path)
    rc, stdout, err = cli(["run", "hover", "--duration", "0.3", "--out", str(out)], capsys)
    assert_one_error_line(rc, stdout, err, "--out", "already holds a run", "--force")
    assert _snapshot(tmp_path) == before
    # with --force it replaces the first: the new flight's files only
    rc, _, err = cli(["run", "hover", "--duration", "0.3", "--out", str(out), "--force"],
                     capsys)
    assert rc == 0, err
    assert read_run(out).columns["t"][-1] == pytest.approx(0.3)
    assert sorted(p.name for p in out.iterdir()) == ["columns.json", "metrics.json",
                                                     "trajectory.csv"]
    # another format: the stale CSV is gone once the new files are in place
    rc, _, err = cli(["run", "hover", "--duration", "0.2", "--format", "npz",
                      "--out", str(out), "--force"], capsys)
    assert rc == 0, err
    assert sorted(p.name for p in out.iterdir()) == ["columns.json", "metrics.json",
                                                     "trajectory.npz"]
    run = read_run(out)
    assert run.fmt == "npz" and run.columns["t"][-1] == pytest.approx(0.2)
    # bad input leaves the run there byte for byte
    before = _snapshot(tmp_path)
    rc, stdout, err = cli(["run", "hover", "--duration", "0.3", "--sample-rate", "300",
                           "--out", str(out), "--force"], capsys)

    assert_one_error_line(rc, stdout, err, "--sample-rate")
    assert _snapshot(tmp_path) == before
    # a folder holding other files keeps them
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine\n")
    rc, _, err = cli(["run", "hover", "--duration", "0.1", "--out", str(other)], capsys)
    assert rc == 0, err
    assert (other / "notes.txt").read_text() == "mine\n"


def test_a_scenario_files_default_folder_is_named_by_the_file(
        tmp_path: Path, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    text = (Path(sl.__file__).parent / "scenarios" / "hover.toml").read_text()
    (tmp_path / "my_hover.toml").write_text(text)  # its [scenario] name is still "hover"
    assert cli(["run", "my_hover.toml", "--duration", "0.1"], capsys)[0] == 0
    assert cli(["run", "hover", "--duration", "0.1"], capsys)[0] == 0  # no clash
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [
        "hover_mba_duration0.1", "my_hover_mba_duration0.1"]


def test_the_default_folder_is_not_overwritten_either(
        tmp_path: Path, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    argv = ["run", "hover", "--duration", "0.1"]
    assert cli(argv, capsys)[0] == 0
    before = _snapshot(tmp_path)
    rc, stdout, err = cli(argv, capsys)
    assert_one_error_line(rc, stdout, err, "the default folder 'out/hover_mba_duration0.1' "
                                           "already holds a run", "--force")
    assert _snapshot(tmp_path) == before
    # another shaper, another folder: both runs kept
    assert cli(argv + ["--shaper", "zvd"], capsys)[0] == 0
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [
        "hover_mba_duration0.1", "hover_mba_zvd_duration0.1"]


# ------------------------------------------------------------------ bad options
@pytest.mark.parametrize(("extra", "needles"), [
    (["--sample-rate", "0"], ("--sample-rate = 0.0: must be > 0 (Hz)",)),
    (["--sample-rate", "-100"], ("--sample-rate = -100.0: must be > 0",)),
    (["--sample-rate", "nan"], ("--sample-rate = nan: must be a finite number",)),
    (["--sample-rate", "inf"], ("--sample-rate = inf",)),
    (["--sample-rate", "abc"], ("--sample-rate", "abc")),
    (["--sample-rate", "300"], ("--sample-rate = 300: must divide the control rate 1000 Hz "
                                "into whole steps (1000, 500, 250, 200, 125, 100, 50, ... "
                                "Hz)",)),
    (["--sample-rate", "2000"], ("--sample-rate = 2000: must divide the control rate",)),
    (["--format", "xyz"], ("--format", "xyz", "csv", "parquet", "npz")),
], ids=["zero", "negative", "nan", "inf", "text", "300", "above", "format"])
def test_bad_options_exit_2_with_nothing_written(
        extra: list[str], needles: tuple[str, ...], tmp_path: Path,
        capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    for argv in (["run", "hover", "--duration", "0.1", *extra],
                 ["run", "hover", "--duration", "0.1", "--out", "o", *extra]):
        rc, stdout, err = cli(argv, capsys)
        assert_one_error_line(rc, stdout, err, *needles)
        assert list(tmp_path.iterdir()) == []


def test_a_rate_below_one_sample_per_flight_keeps_the_first_and_last(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for rate in ("1e-300", "0.001"):  # a sample every 1e300 s, every 1000 s
        out = tmp_path / rate
        rc, _, err = cli(["run", "hover", "--duration", "0.5", "--sample-rate", rate,
                          "--out", str(out)], capsys)
        assert rc == 0, err
        np.testing.assert_array_equal(read_run(out).columns["t"], [0.0, 0.5])


def test_an_out_inside_a_file_is_refused_before_the_flight(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    afile = tmp_path / "afile"
    afile.write_text("not a folder\n")
    for out, needle in ((afile / "sub", "is a file, not a folder"),
                        (afile / "sub" / "deeper", "is a file, not a folder"),
                        (afile, "exists and is not a folder")):
        rc, stdout, err = cli(["run", "hover", "--duration", "0.1", "--out", str(out)],
                              capsys)
        assert_one_error_line(rc, stdout, err, needle)
        assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]
        assert afile.read_text() == "not a folder\n"


def test_parquet_without_pyarrow_is_one_line(tmp_path: Path) -> None:
    code = ("import sys; sys.modules['pyarrow'] = None; sys.modules['pyarrow.parquet'] = None\n"
            "from slungload.cli import main\n"
            f"sys.exit(main(['run', 'hover', '--duration', '0.1', '--format', 'parquet', "
            f"'--out', {str(tmp_path / 'o')!r}]))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=300)
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "--format parquet needs pyarrow" in lines[0]
    assert 'pip install "slungload[sweep]"' in lines[0]
    assert not (tmp_path / "o").exists()


# ------------------------------------------------------------------ the reader
def test_the_reader_refuses_what_is_not_a_run(circle_runs: dict[str, RunFiles],
                                              tmp_path: Path) -> None:
    def refused(folder: Path, *needles: str) -> None:
        with pytest.raises(ValueError) as info:
            read_run(folder)
        msg = str(info.value)
        assert "\n" not in msg and str(folder.name) in msg
        for needle in needles:
            assert needle in msg, (needle, msg)

    refused(tmp_path / "nothing", "no such folder")
    csv = circle_runs["csv"].folder
    refused(csv / "trajectory.csv", "is a file; give the folder that holds it")
    empty = tmp_path / "empty"
    empty.mkdir()
    refused(empty, "holds no trajectory file")
    two = tmp_path / "two"
    two.mkdir()
    for fmt in ("csv", "npz"):
        name = f"trajectory.{fmt}"
        (two / name).write_bytes((circle_runs[fmt].folder / name).read_bytes())
    refused(two, "holds two trajectories, trajectory.csv and trajectory.npz")
    for fmt, junk in (("csv", b"t,x\n1,2\n3,oops\n"), ("npz", b"not a zip"),
                      ("parquet", b"PAR1 not really"), ("csv", b"t,x\n1,2,3\n4,5,6\n")):
        bad = tmp_path / f"bad_{fmt}"
        bad.mkdir(exist_ok=True)
        (bad / f"trajectory.{fmt}").write_bytes(junk)
        with pytest.raises(ValueError, match=rf"trajectory.{fmt}'?: cannot be read as "
                                             rf"{fmt.upper()} \("):
            read_run(bad)
    one = tmp_path / "one"
    one.mkdir()
    lines = (csv / "trajectory.csv").read_text().splitlines()
    (one / "trajectory.csv").write_text("\n".join(lines[:2]) + "\n")
    refused(one, "trajectory.csv", "fewer than two samples")
    (one / "trajectory.csv").write_text(lines[0] + "\n")
    refused(one, "fewer than two samples")
    # no metrics.json: {} (the trajectory alone is a run); a broken one is named
    (one / "trajectory.csv").write_text("\n".join(lines[:3]) + "\n")
    run = read_run(one)
    assert run.metrics == {} and run.units == {} and len(run.columns["t"]) == 2
    (one / "metrics.json").write_text("{broken")
    refused(one, "metrics.json", "cannot be read as JSON")


def test_animate_reads_every_format(circle_runs: dict[str, RunFiles]) -> None:
    from slungload.report.animation import read_run as read_flight

    flights = {fmt: read_flight(run.folder) for fmt, run in circle_runs.items()}
    for fmt, fl in flights.items():
        np.testing.assert_allclose(fl.position, flights["npz"].position, rtol=1e-9)
        np.testing.assert_allclose(fl.load, flights["npz"].load, rtol=1e-9)
        assert fl.t.shape == (301,) and fl.name == "circle / mba", fmt
