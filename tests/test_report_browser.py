"""The interactive report in a real browser: headless Chromium (Debian's package, driven
by Playwright through ``executable_path``; no browser is downloaded).

The page is opened with every request outside the file refused (offline); it must load with
no console error, pressing play must advance the animation's frame, the time slider must
move the cursor of the time plots and the 3D view's load to the flight's own position at
that time, the scene's screenshot must not be blank (its pixels are counted), and a
user's hostile text must show as text.

Chromium is found as ``$SLUNGLOAD_CHROMIUM``, ``chromium`` or ``chromium-browser`` on the
path. Without one these tests are skipped with the reason, unless
``SLUNGLOAD_REQUIRE_BROWSER=1`` (``.ci/run`` sets it), which makes a missing browser a
failure.
"""

from __future__ import annotations

import io
import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import slungload as sl
from slungload.frames import rotation
from slungload.report.interactive import DISPLAY_RATE, report_run, write_report

CHROMIUM = (os.environ.get("SLUNGLOAD_CHROMIUM") or shutil.which("chromium")
            or shutil.which("chromium-browser"))
REQUIRED = os.environ.get("SLUNGLOAD_REQUIRE_BROWSER") == "1"

if CHROMIUM is None and not REQUIRED:
    pytest.skip("no Chromium on this machine (apt-get install chromium); "
                "SLUNGLOAD_REQUIRE_BROWSER=1 makes this a failure", allow_module_level=True)

HOSTILE = "<img src=x onerror=alert(1)>"


@pytest.fixture(scope="module")
def flights() -> tuple[sl.SimResult, sl.SimResult]:
    return sl.run_scenario("square"), sl.run_scenario("square", shaper="zvd")


@pytest.fixture(scope="module")
def page_file(flights, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("report") / "square.html"
    return write_report([report_run(flights[0], "unshaped", group="constructor"),
                         report_run(flights[1], HOSTILE, group=HOSTILE)],
                        out, title=f"square {HOSTILE}")


@pytest.fixture(scope="module")
def browser():
    assert CHROMIUM is not None, "SLUNGLOAD_REQUIRE_BROWSER=1 but no Chromium was found"
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        yield b
        b.close()


@pytest.fixture(scope="module")
def opened(browser, page_file):
    """The report opened offline, once; what it logs and asks for is kept on ``.seen``."""
    ctx = browser.new_context(viewport={"width": 1280, "height": 900})
    seen = {"errors": [], "requests": [], "dialogs": []}

    def route(r):
        seen["requests"].append(r.request.url)
        if r.request.url.startswith(("file:", "data:", "blob:")):
            r.continue_()
        else:
            r.abort()  # offline: nothing outside the file

    ctx.route("**/*", route)
    pg = ctx.new_page()
    pg.on("console", lambda m: seen["errors"].append(m.text) if m.type == "error" else None)
    pg.on("pageerror", lambda e: seen["errors"].append(str(e)))
    pg.on("dialog", lambda d: (seen["dialogs"].append(d.message), d.dismiss()))
    pg.goto(page_file.as_uri())
    pg.wait_for_function("window.slungloadReport && window.slungloadReport.ready",
                         timeout=60_000)
    pg.seen = seen
    yield pg
    ctx.close()


@pytest.fixture()
def page(opened):
    """The opened report, paused at the start."""
    opened.evaluate("slungloadReport.pause(); slungloadReport.seek(slungloadReport.span[0])")
    return opened


def test_it_loads_offline_with_no_console_error(page, page_file) -> None:
    assert page.seen["errors"] == []
    assert page.seen["requests"] == [page_file.as_uri()]  # the file, and nothing else
    assert page.evaluate("slungloadReport.runs") == 2
    assert page.locator("#scene-0").count() == 1


def test_play_advances_the_frame_and_pause_holds_it(page) -> None:
    assert page.evaluate("slungloadReport.frame()") == 0
    page.click("#play")
    page.wait_for_function("slungloadReport.frame() > 5", timeout=20_000)
    page.click("#play")  # pause
    assert page.evaluate("slungloadReport.playing()") is False
    held = page.evaluate("slungloadReport.frame()")
    page.wait_for_timeout(500)
    assert page.evaluate("slungloadReport.frame()") == held > 5
    assert page.seen["errors"] == []


def test_the_slider_moves_the_cursor_and_the_scene(page, flights) -> None:
    t = 12.5
    page.evaluate(f"""() => {{ const s = document.getElementById('time');
        s.value = '{t}'; s.dispatchEvent(new Event('input')); }}""")
    cursor = page.evaluate("slungloadReport.cursor()")
    step = float(page.get_attribute("#time", "step"))
    assert abs(cursor - t) <= step
    assert page.inner_text("#clock") == f"t = {cursor:.2f} s"
    k = page.evaluate("slungloadReport.frame()")
    assert k == int(np.floor(cursor * DISPLAY_RATE + 1e-9))
    # the load drawn (trace 5 of the first run) is the flight's load at that sample
    drawn = page.evaluate("""() => { const d = document.getElementById('scene-0').data[5];
        return [d.x[0], d.y[0], d.z[0]]; }""")
    res = flights[0]
    j = int(round(k / DISPLAY_RATE / res.dt))
    assert np.allclose(drawn, res.load_position[j], atol=1e-4)
    # and it hangs a cable's length below the quadrotor drawn
    cable = page.evaluate("""() => { const d = document.getElementById('scene-0').data[4];
        return Math.hypot(d.x[1] - d.x[0], d.y[1] - d.y[0], d.z[1] - d.z[0]); }""")
    assert cable == pytest.approx(res.params.cable_length, abs=3e-4)


def _canvas(page) -> np.ndarray:
    """The 3D scene's pixels, the legend hidden (only what WebGL drew), RGB."""
    page.evaluate("Plotly.relayout('scene-0', {showlegend: false})")
    png = page.locator("#scene-0").screenshot()
    page.evaluate("Plotly.relayout('scene-0', {showlegend: true})")
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)


def test_the_scene_is_not_blank(page) -> None:
    page.evaluate("slungloadReport.seek(12.5)")
    img = _canvas(page)
    background = np.all(img >= 250, axis=2)  # white
    assert img.shape[0] > 300 and img.shape[1] > 300
    assert 0.005 < 1.0 - background.mean() < 0.9  # something is drawn, not a solid block
    # each run in its colour (body, paths, load): the first's blue, the second's orange
    blue = np.all(np.abs(img - [31, 119, 180]) <= 40, axis=2)
    orange = np.all(np.abs(img - [255, 127, 14]) <= 40, axis=2)
    assert blue.sum() > 200 and orange.sum() > 200
    page.evaluate("slungloadReport.seek(25)")
    later = _canvas(page)
    assert later.shape == img.shape
    assert np.mean(np.any(later != img, axis=2)) > 0.002  # the vehicles have moved


def test_the_body_is_drawn_turned_by_the_attitude(page, flights) -> None:
    res = flights[0]
    tilt = np.degrees(np.hypot(res.q[:, 3], res.q[:, 4]))
    k = int(np.argmax(tilt))  # the most tilted instant: a corner of the square
    t = float(res.t[k])
    page.evaluate(f"slungloadReport.seek({t})")
    j = page.evaluate("slungloadReport.frame()")
    i = int(round(j / DISPLAY_RATE / res.dt))  # the sample drawn
    assert tilt[i] > 3.0
    pts = page.evaluate("""() => { const d = document.getElementById('scene-0').data[3];
        return [d.x, d.y, d.z]; }""")
    tips = np.array(pts, dtype=float).T  # its first points: nose (past rotor 1), rotor 3
    R = rotation(*res.q[i, 3:6])
    arm, disc = res.params.arm_length, 0.4 * res.params.arm_length
    expected = res.position[i] + np.array([[arm + 1.6 * disc, 0, 0], [-arm, 0, 0]]) @ R.T
    assert np.allclose(tips[:2], expected, atol=2e-4)  # to the page's rounding
    assert np.allclose(tips[3], res.position[i] + np.array([0, arm, 0]) @ R.T, atol=2e-4)


def test_views_and_run_boxes(page) -> None:
    page.select_option("#view", "side")
    assert page.locator(".scene").count() == 2
    widths = page.evaluate("""() => [...document.querySelectorAll('.scene')].map(
        d => [d.getBoundingClientRect().width, d._fullLayout.width])""")
    for box, drawn in widths:  # each scene drawn at its own div's size, side by side
        assert abs(box - drawn) <= 2 and box < 700
    page.locator("#runs input").nth(1).uncheck()
    assert page.locator(".scene").count() == 1
    page.select_option("#view", "overlay")
    page.locator("#runs input").nth(1).check()
    assert page.locator(".scene").count() == 1
    assert page.inner_text("#shown") == "2 of 2 runs shown; tick the boxes to choose"
    assert page.evaluate("document.getElementById('scene-0').data.length") == 12
    assert page.seen["errors"] == []


def test_hostile_text_shows_as_text(page) -> None:
    assert page.title() == f"square {HOSTILE}"
    assert HOSTILE in page.inner_text("#runs")
    assert page.locator("#runs legend").all_inner_texts() == ["constructor", HOSTILE]
    assert page.locator("img[src=x]").count() == 0
    assert page.seen["dialogs"] == []


def test_a_run_that_stopped_says_so(browser, tmp_path) -> None:
    """A taut cable that goes slack stops the run (an event); past that time the clock
    names it, while the other run goes on."""
    stopped = sl.run_scenario("linear", controller="pid", gains="paper", cable="taut")
    assert stopped.event is not None and stopped.event.name == "slack_cable"
    calm = sl.run_scenario("hover", duration=3.0)
    slack = sl.run_scenario("linear", controller="pid", gains="paper")  # the hybrid cable
    phases = slack.metrics()["slack_phases"]
    path = write_report({"taut": stopped, "calm": calm, "slack": slack},
                        tmp_path / "stopped.html")
    pg = browser.new_page()
    pg.goto(path.as_uri())
    pg.wait_for_function("window.slungloadReport && window.slungloadReport.ready")
    pg.evaluate("slungloadReport.seek(0.1)")
    assert pg.inner_text("#clock") == "t = 0.10 s"
    shapes = pg.evaluate("document.getElementById('timeplot').layout.shapes")
    rects = [sh for sh in shapes if sh["type"] == "rect"]
    assert shapes[0]["type"] == "line" and len(rects) == phases >= 1  # the slack phases
    assert all(sh["fillcolor"] == rects[0]["fillcolor"] for sh in rects)  # the slack run's
    pg.evaluate("slungloadReport.seek(2.0)")
    assert pg.inner_text("#clock") == (f"t = 2.00 s; taut stopped at {stopped.event.time:.3f} s "
                                      "(slack_cable)")
    pg.close()
