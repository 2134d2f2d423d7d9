"""Input that used to be accepted and do nothing, or something else than meant.

Each case is refused in one line naming the field (exit status 2, nothing written), or
flown with a one-line warning (``slungload: warning: ...``) naming the field and what was
likely meant: a wind on a load with no drag, an angle in radians beyond a full turn, a
deprecated name. The expected numbers come from the physics: a sphere of diameter d and
drag coefficient C_d in a wind w hangs, at rest, at ``atan(1/2 rho C_d pi (d/2)^2 w^2 /
(m_L g))`` from the vertical.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from conftest import assert_one_error_line, cli

import slungload as sl
from slungload.environment import ConstantWind, Dryden, Gust
from slungload.scenario import ScenarioError, load_scenario
from slungload.validation import InputWarning

HOVER = """\
[scenario]
duration = {duration}
[trajectory]
kind = "hover"
position = [0.0, 0.0, 2.0]
[controller]
kind = "mba"
"""


def _write(tmp_path: Path, extra: str, duration: float = 0.2, name: str = "s.toml") -> Path:
    path = tmp_path / name
    path.write_text(HOVER.format(duration=duration) + extra, encoding="utf-8")
    return path


def _files(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file())


# ------------------------------------------------------------------ a wind on a still load
def test_a_wind_on_a_load_with_no_drag_is_warned_of() -> None:
    """The README's wind on the built-in hover (C_d = 0, the paper's assumption viii): the
    load does not feel it, and the run says so."""
    with pytest.warns(InputWarning, match=r"drag_coefficient.*0\.47"):
        res = sl.run_scenario("hover", disturbances=[ConstantWind([5.0, 0.0, 0.0])],
                              duration=0.2)
    assert np.all(res.swing_deg == 0.0)


def test_no_warning_without_wind_or_with_drag() -> None:
    p = sl.Params.sadr2014(load_drag_coefficient=0.47, load_diameter=0.2)
    with warnings.catch_warnings():
        warnings.simplefilter("error", InputWarning)
        sl.run_scenario("hover", duration=0.1)  # calm
        sl.run_scenario("hover", duration=0.1, disturbances=[ConstantWind([0.0, 0.0, 0.0])])
        sl.run_scenario("hover", params=p, duration=0.1,
                        disturbances=[ConstantWind([5.0, 0.0, 0.0])])
        sl.run_scenario("gust", duration=0.1)  # its [load] has drag


def test_a_wind_swings_a_load_with_drag_by_the_drag_angle() -> None:
    """docs/scenarios.md's example: a 5 m/s wind on a 0.2 m sphere, C_d = 0.47, hangs the
    load at atan(F_d / (m_L g)) once the hover has settled."""
    p = sl.Params.sadr2014(load_drag_coefficient=0.47, load_diameter=0.2)
    res = sl.run_scenario("hover", params=p, duration=30.0,
                          disturbances=[ConstantWind([5.0, 0.0, 0.0])])
    drag = 0.5 * p.rho * 0.47 * math.pi * 0.1 ** 2 * 5.0 ** 2  # N
    expected = math.degrees(math.atan(drag / (p.m_load * p.g)))  # 4.39 deg
    late = res.t >= 25.0
    assert res.swing_deg[late].mean() == pytest.approx(expected, abs=0.1)


def test_the_cli_prints_the_wind_warning_on_one_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, "[environment]\nwind = { kind = \"constant\", velocity = [5.0, "
                            "0.0, 0.0] }\n")
    rc, _, err = cli(["run", str(path), "--out", str(tmp_path / "o")], capsys)
    assert rc == 0, err
    lines = [x for x in err.splitlines() if x.startswith("slungload: warning:")]
    assert len(lines) == 1 and "[load] drag_coefficient" in lines[0], err


# ------------------------------------------------------------------ a winch's cable
@pytest.mark.parametrize("cable", ['model = "hybrid"', "restitution = 0.5", 'model = "taut"'])
def test_a_cable_model_beside_a_winch_is_refused(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], cable: str) -> None:
    path = _write(tmp_path, f"[winch]\nreference = [[0.0, 1.0], [1.0, 1.2]]\n[cable]\n{cable}\n")
    before = _files(tmp_path)
    rc, out, err = cli(["run", str(path), "--out", str(tmp_path / "o")], capsys)
    assert_one_error_line(rc, out, err, "s.toml", "[cable]", "[winch]", "never goes slack")
    assert _files(tmp_path) == before
    with pytest.raises(ScenarioError, match="never goes slack"):
        load_scenario(path)


def test_a_cable_option_with_a_winch_is_refused(tmp_path: Path) -> None:
    path = _write(tmp_path, "[winch]\nreference = [[0.0, 1.0], [1.0, 1.2]]\n")
    for kw in ({"cable": "hybrid"}, {"restitution": 0.3}):
        with pytest.raises(ScenarioError, match="with a winch"):
            sl.run_scenario(path, **kw)
    with pytest.raises(ScenarioError, match="with a winch"):
        sl.run_scenario("hover", winch=sl.Winch(reference=[[0.0, 1.0]]), cable="taut")


# ------------------------------------------------------------------ angles
def test_an_implausible_yaw_in_radians_is_warned_of(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, "[initial]\nyaw = 90\n")
    with pytest.warns(InputWarning, match=r"\[initial\] yaw = 90 rad.*1\.5708 rad"):
        load_scenario(path)
    rc, _, err = cli(["run", str(path), "--out", str(tmp_path / "o")], capsys)
    assert rc == 0 and "slungload: warning:" in err and "[initial] yaw" in err, err
    with warnings.catch_warnings():  # within a full turn: no warning
        warnings.simplefilter("error", InputWarning)
        load_scenario(_write(tmp_path, "[initial]\nyaw = -6.0\n", name="ok.toml"))


def test_a_winds_heading_is_heading_deg_and_the_old_name_still_works(tmp_path: Path) -> None:
    t = np.arange(2000) * 0.01
    kw = {"sigma": [1.0, 0.0, 0.0], "scale_length": [100.0, 100.0, 100.0], "airspeed": 5.0}
    new = Dryden(**kw, heading_deg=90.0).sample(t)
    with pytest.warns(DeprecationWarning, match="heading_deg"):
        old = Dryden(**kw, heading=90.0)
    assert old.heading_deg == 90.0
    np.testing.assert_array_equal(old.sample(t), new)
    with pytest.raises(ValueError, match="heading_deg only"):
        Dryden(**kw, heading=1.0, heading_deg=1.0)
    # in a scenario file: heading_deg, and heading with a deprecation message naming it
    wind = '[environment]\nwind = {{ kind = "dryden", {key} = 90.0 }}\n'
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sc = load_scenario(_write(tmp_path, wind.format(key="heading_deg")))
    assert sc.disturbances[0].heading_deg == 90.0
    with pytest.warns(DeprecationWarning, match=r"s2\.toml: \[environment\] wind heading"):
        sc = load_scenario(_write(tmp_path, wind.format(key="heading"), name="s2.toml"))
    assert sc.disturbances[0].heading_deg == 90.0


# ------------------------------------------------------------------ messages
def test_a_gusts_amplitude_is_three_numbers(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(ValueError, match=r"amplitude = 4\.0: must be three numbers.*\(m/s\)"):
        Gust(4.0)
    path = _write(tmp_path, '[environment]\nwind = { kind = "gust", amplitude = 4.0 }\n')
    rc, out, err = cli(["run", str(path), "--out", str(tmp_path / "o")], capsys)
    assert_one_error_line(rc, out, err, "amplitude", "three numbers", "(m/s)")


def test_a_control_rate_that_is_not_a_number_is_told_so_without_the_ranges_reason(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, "")
    path.write_text(path.read_text().replace("[scenario]\n", '[scenario]\ncontrol_rate = '
                                                             '"1 kHz"\n'))
    rc, out, err = cli(["run", str(path), "--out", str(tmp_path / "o")], capsys)
    line = assert_one_error_line(rc, out, err, "control_rate", "must be a number (Hz)")
    assert "faster" not in line and line.endswith("(Hz)"), line
    path.write_text(path.read_text().replace('"1 kHz"', "1e6"))  # the range keeps its reason
    rc, out, err = cli(["run", str(path), "--out", str(tmp_path / "o")], capsys)
    assert_one_error_line(rc, out, err, "control_rate", "faster is beyond")


@pytest.mark.parametrize("model", ['" "', '""'])
def test_a_blank_model_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                  model: str) -> None:
    path = _write(tmp_path, "")
    path.write_text(path.read_text().replace("[scenario]\n", f"[scenario]\nmodel = {model}\n"))
    rc, out, err = cli(["run", str(path), "--out", str(tmp_path / "o")], capsys)
    assert_one_error_line(rc, out, err, "[scenario] model", "allowed are newton_euler")
    assert not (tmp_path / "o").exists()


def test_an_empty_plot_name_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                       monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    rc, out, err = cli(["shaper", "zvd", "--frequency", "3", "--plot", ""], capsys)
    assert_one_error_line(rc, out, err, "--plot ''", "must name a file")
    assert _files(tmp_path) == []
    assert cli(["shaper", "zvd", "--frequency", "3", "--plot", "s.png"], capsys)[0] == 0
    rc, out, err = cli(["shaper", "zvd", "--frequency", "3", "--plot", "s.png"], capsys)
    assert_one_error_line(rc, out, err, "--plot s.png", "--force")
    assert cli(["shaper", "zvd", "--frequency", "3", "--plot", "s.png", "--force"],
               capsys)[0] == 0


def test_a_shaper_table_without_a_kind_says_so() -> None:
    with pytest.raises(ScenarioError, match=r"missing 'kind'.*zvd"):
        sl.run_scenario("hover", shaper={"damping": 0.1})
    with pytest.raises(ScenarioError, match=r"unknown key 'dampin'"):
        sl.run_scenario("hover", shaper={"kind": "zvd", "dampin": 0.1})


@pytest.mark.parametrize(("argv", "needle"), [
    (["verify", "--case", "kik"], "--case = 'kik': allowed are hover, takeoff"),
    (["run", "hover", "--controller", "mbx"], "--controller = 'mbx': allowed are mba"),
])
def test_an_unknown_choice_is_refused_in_the_projects_words(
        capsys: pytest.CaptureFixture[str], argv: list[str], needle: str) -> None:
    rc, out, err = cli(argv, capsys)
    line = assert_one_error_line(rc, out, err, needle)
    assert "invalid choice" not in line and "choose from" not in line, line


def test_a_refusal_after_a_warning_is_still_one_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, "[initial]\nyaw = 90\n")
    rc, out, err = cli(["run", str(path), "--sample-rate", "300"], capsys)
    assert_one_error_line(rc, out, err, "--sample-rate")
