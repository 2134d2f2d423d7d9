"""The interactive report's page (slungload.report.interactive, slungload report), read as
text: its data are the flights' own (resampled, rounded to what a view shows), it embeds
everything it needs, every user text in it is escaped, and bad input is refused with
nothing written. tests/test_report_browser.py opens it in a real browser.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import assert_one_error_line, cli
from PIL import Image

import slungload as sl
from slungload.cli.main import main
from slungload.paper.reproduce import write_page
from slungload.paper.study import Report
from slungload.report.interactive import (
    DISPLAY_RATE,
    report_html,
    report_run,
    write_report,
)

HOSTILE = "<img src=x onerror=alert(1)></script><script>alert(2)</script>&amp;"


@pytest.fixture(scope="module")
def squares() -> tuple[sl.SimResult, sl.SimResult]:
    return sl.run_scenario("square"), sl.run_scenario("square", shaper="zvd")


def _data(page: str) -> dict:
    m = re.search(r'<script type="application/json" id="slungload-data">(.*?)</script>', page,
                  re.S)
    assert m, "no data block"
    return json.loads(m.group(1))


def test_the_page_holds_the_flights_resampled_and_rounded(squares) -> None:
    a, _ = squares
    run = report_run(a, "unshaped")
    step = 1.0 / DISPLAY_RATE
    t = run.columns["t"]
    assert np.allclose(np.diff(t)[:-1], step) and t[-1] == a.t[-1]  # 50 Hz, and the end
    k = np.searchsorted(a.t, 12.0)
    j = int(round(12.0 / step))
    assert t[j] == pytest.approx(12.0)
    assert run.columns["xL"][j] == a.load_position[k, 0]
    data = _data(report_html([run]))
    s = data["runs"][0]["series"]
    # rounded to 0.1 mm, 1e-5 rad, 1e-3 deg: within half of that of the flight
    assert abs(s["x"][j] - a.position[k, 0]) <= 0.5e-4 + 1e-12
    assert abs(s["phi"][j] - a.q[k, 3]) <= 0.5e-5 + 1e-12
    assert abs(s["swing_deg"][j] - a.swing_deg[k]) <= 0.5e-3 + 1e-12
    err = np.linalg.norm(a.ref_pos[k] - a.position[k])
    assert abs(s["error_m"][j] - err) <= 0.5e-4 + 1e-12
    assert set(s["taut"]) == {1}  # the square never slackens its cable
    # the scene holds every point
    lo, hi = np.array(data["runs"][0]["box"]["min"]), np.array(data["runs"][0]["box"]["max"])
    pts = np.vstack([a.position, a.load_position, a.ref_pos])
    assert (pts >= lo).all() and (pts <= hi).all()


def test_the_page_is_self_contained_and_small(squares, tmp_path: Path) -> None:
    out = write_report([report_run(r) for r in squares], tmp_path / "square.html")
    page = out.read_text(encoding="utf-8")
    assert out.stat().st_size < 10e6  # the bound for the square without and with ZVD
    assert "Plotly" in page and "window.slungloadReport" in page
    # nothing is fetched: no script, link or image with a source outside the file
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=['\"]?(https?:)?//", page)
    data = _data(page)
    assert [r["name"] for r in data["runs"]] == ["square / mba", "square / mba / zvd"]
    assert data["shown"] == [True, True] and data["view"] == "overlay"
    # the metrics table is the results' own
    assert f"{squares[0].metrics()['max_swing_deg']:.4g}" in page
    assert f"{squares[1].metrics()['max_swing_deg']:.4g}" in page


def test_slack_phases_are_the_flights_own() -> None:
    res = sl.run_scenario("linear", controller="pid", gains="paper")  # a hybrid cable
    m = res.metrics()
    assert m["slack_phases"] >= 1
    run = report_run(res, rate=1000.0)  # every control instant
    spans = _data(report_html([run]))["runs"][0]["slack"]
    assert len(spans) == m["slack_phases"]
    # on the control grid each phase is seen to within a period at either end
    total = sum(b - a for a, b in spans)
    assert total == pytest.approx(m["slack_time_s"], abs=2 * m["slack_phases"] * res.dt)
    for a, b in spans:
        k = (res.t >= a) & (res.t < b)
        assert not res.taut[k].any() and res.taut[np.searchsorted(res.t, b)]


def test_runs_that_share_a_name_are_numbered(squares) -> None:
    runs = [report_run(squares[0]), report_run(squares[0]), report_run(squares[1])]
    names = [r["name"] for r in _data(report_html(runs))["runs"]]
    assert names == ["square / mba", "square / mba (2)", "square / mba / zvd"]


def test_every_user_text_is_escaped(squares, tmp_path: Path) -> None:
    run = report_run(squares[0], HOSTILE, group=HOSTILE)
    run.params["note"] = HOSTILE
    page = report_html([run], title=HOSTILE, description=HOSTILE)
    assert "<img src=x" not in page and "<script>alert" not in page
    assert page.count("&lt;img src=x onerror=alert(1)&gt;") >= 4  # title, h1, text, table
    assert _data(page)["runs"][0]["name"] == HOSTILE  # the data hold it intact, as JSON
    blocks = re.findall(r"<script[^>]*>", page)
    assert len(blocks) == 3  # plotly.js, the data, the page's script: none added


def test_reproductions_page_embeds_its_figures(squares, tmp_path: Path) -> None:
    rep = Report(out=tmp_path, log=lambda m: None)
    rep.save_run("square_mba_none", squares[0])
    rep.save_run("square_mba_zvd", squares[1])
    rep.save_run("square_again", squares[0])
    png = rep.figure("fig18_square_with_zvd.png")
    Image.fromarray(np.full((20, 30, 3), 200, dtype=np.uint8)).save(png)
    path = write_page(rep)
    page = path.read_text(encoding="utf-8")
    assert "data:image/png;base64," in page and "fig18 square with zvd" in page
    data = _data(page)
    assert data["shown"] == [True, True, False]  # the square without and with ZVD first
    assert {r["group"] for r in data["runs"]} == {"square"}
    step = np.diff(data["runs"][0]["series"]["t"])[:-1]
    assert np.allclose(step, 1 / 25)  # a reproduction's page at 25 Hz


def test_the_page_needs_no_plotly_package_and_embeds_the_shipped_bundle(
        squares, tmp_path: Path, monkeypatch) -> None:
    """plotly.js's gl3d bundle ships with the package, checked against its record (the npm
    registry's tarball, sha256); the page embeds it whole, with plotly's Python package
    not importable."""
    tools = Path(__file__).resolve().parents[1] / "tools"
    monkeypatch.syspath_prepend(str(tools))
    import vendor_plotly

    assert vendor_plotly.check() == 0
    record = json.loads(vendor_plotly.RECORD.read_text(encoding="utf-8"))
    bundle = vendor_plotly.BUNDLE.read_text(encoding="utf-8")
    assert f"plotly.js (gl3d - minified) v{record['version']}" in bundle[:200]
    monkeypatch.setitem(sys.modules, "plotly", None)  # an import of it now fails
    monkeypatch.setitem(sys.modules, "plotly.offline", None)
    page = write_report([report_run(squares[0])], tmp_path / "r.html").read_text("utf-8")
    assert bundle.replace("</script", "<\\/script") in page
    assert not (tmp_path / "report.html").exists()


def test_bad_arguments(squares, tmp_path: Path) -> None:
    run = report_run(squares[0])
    with pytest.raises(ValueError, match="at least one flight"):
        report_html([])
    with pytest.raises(ValueError, match="view"):
        report_html([run], view="stacked")
    with pytest.raises(ValueError, match="shown: no run named"):
        report_html([run], shown=["nope"])
    with pytest.raises(ValueError, match="rate"):
        report_run(squares[0], rate=0.0)
    for bad, needle in ((tmp_path, "is a folder"), (tmp_path / "r.txt", "NAME.html"),
                        (tmp_path / "no" / "r.html", "folder does not exist")):
        with pytest.raises(ValueError, match=needle):
            write_report([run], bad)
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------ the command line
@pytest.fixture(scope="module")
def run_dirs(tmp_path_factory) -> list[Path]:
    base = tmp_path_factory.mktemp("runs")
    dirs = []
    for name, extra in (("plain", []), ("zvd", ["--shaper", "zvd"])):
        d = base / name
        assert main(["run", "square", "--duration", "8", "--out", str(d), *extra]) == 0
        dirs.append(d)
    return dirs


def test_report_command_writes_the_runs(run_dirs, tmp_path: Path, capsys) -> None:
    out = tmp_path / "r.html"
    rc, so, err = cli(["report", *map(str, run_dirs), "--out", str(out), "--title", "two"],
                      capsys)
    assert rc == 0, err
    assert "wrote" in so and "2 runs" in so
    data = _data(out.read_text(encoding="utf-8"))
    assert [r["name"] for r in data["runs"]] == ["plain", "zvd"]  # the folders' names
    t = data["runs"][0]["series"]["t"]
    assert t[-1] == pytest.approx(8.0) and len(t) == 801  # the files' 100 Hz, every sample
    before = out.read_bytes()
    rc, so, err = cli(["report", str(run_dirs[0]), "--out", str(out)], capsys)
    assert_one_error_line(rc, so, err, "exists", "--force")
    assert out.read_bytes() == before
    rc, so, err = cli(["report", str(run_dirs[0]), "--out", str(out), "--force",
                       "--view", "side"], capsys)
    assert rc == 0 and _data(out.read_text(encoding="utf-8"))["view"] == "side"


def test_report_command_thins_a_long_flight_with_rate(run_dirs, tmp_path: Path,
                                                      capsys) -> None:
    out = tmp_path / "r.html"
    rc, so, err = cli(["report", str(run_dirs[0]), "--out", str(out), "--rate", "10"], capsys)
    assert rc == 0, err
    t = np.asarray(_data(out.read_text(encoding="utf-8"))["runs"][0]["series"]["t"])
    np.testing.assert_allclose(t, np.arange(81) * 0.1, atol=1e-9)  # every tenth, the last
    for bad, needle in (("0", "must be > 0 (Hz)"), ("-5", "must be > 0 (Hz)"),
                        ("nan", "must be a finite number (Hz)")):
        rc, so, err = cli(["report", str(run_dirs[0]), "--out", str(tmp_path / "b.html"),
                           "--rate", bad], capsys)
        assert_one_error_line(rc, so, err, "--rate", needle)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.html"]


@pytest.mark.parametrize("case", ["missing_run", "file_as_run", "folder_out", "txt_out",
                                  "no_parent"])
def test_report_command_refuses_bad_input(case, run_dirs, tmp_path: Path, capsys) -> None:
    out = tmp_path / "r.html"
    runs = [str(run_dirs[0])]
    if case == "missing_run":
        runs, needle = [str(tmp_path / "nope")], "no such folder"
    elif case == "file_as_run":
        runs, needle = [str(run_dirs[0] / "metrics.json")], "is a file"
    elif case == "folder_out":
        out, needle = tmp_path, "is a folder"
    elif case == "txt_out":
        out, needle = tmp_path / "r.txt", "NAME.html"
    else:
        out, needle = tmp_path / "no" / "r.html", "does not exist"
    before = sorted(tmp_path.rglob("*"))
    rc, so, err = cli(["report", *runs, "--out", str(out)], capsys)
    assert_one_error_line(rc, so, err, needle)
    assert sorted(tmp_path.rglob("*")) == before
