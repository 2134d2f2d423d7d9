"""The interactive report of the paper's square without and with ZVD (two 39 s flights):
its size, and how long headless Chromium takes to open it, from the navigation's start to
the page's ``slungloadReport.ready`` (plotly.js parsed, the 3D scene and the time plots
drawn), each time in a fresh browser (no cache); then how many 3D frames per second it
draws while playing.

Targets (the results issue): under 10 MB, open in under 3 s.

Chromium draws WebGL in software on a machine without a GPU (SwiftShader), which is most
of the scene's cost here; a desktop browser with a GPU draws it far faster.

Run: ``python benchmarks/bench_report.py [--repeats N] [--chromium PATH]
[--screenshot FILE.png]`` (about a minute).
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, os.path.dirname(__file__))

from _common import machine  # noqa: E402

import slungload as sl  # noqa: E402
from slungload.report.interactive import report_run, write_report  # noqa: E402

SIZE_TARGET_MB = 10.0
OPEN_TARGET_S = 3.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--chromium", default=shutil.which("chromium")
                    or shutil.which("chromium-browser"))
    ap.add_argument("--screenshot", default=None, metavar="FILE.png",
                    help="also save a screenshot of the page at t = 12 s")
    args = ap.parse_args()
    if not args.chromium:
        sys.exit("no Chromium found: apt-get install chromium, or give --chromium PATH")
    from playwright.sync_api import sync_playwright

    print(machine())
    runs = [report_run(sl.run_scenario("square"), "square, unshaped"),
            report_run(sl.run_scenario("square", shaper="zvd"), "square, ZVD")]
    with tempfile.TemporaryDirectory() as tmp:
        page_file = write_report(runs, Path(tmp) / "square.html",
                                 title="The paper's square, without and with ZVD")
        size = page_file.stat().st_size / 1e6
        print(f"size: {size:.2f} MB (target < {SIZE_TARGET_MB:g} MB)")
        opens, parts = [], []
        with sync_playwright() as pw:
            for _ in range(args.repeats):
                browser = pw.chromium.launch(executable_path=args.chromium,
                                             args=["--no-sandbox"])
                page = browser.new_page(viewport={"width": 1280, "height": 900})
                page.goto(page_file.as_uri())
                page.wait_for_function("window.slungloadReport && slungloadReport.ready",
                                       timeout=120_000)
                timing = page.evaluate("slungloadReport.timing")
                opens.append((timing["script_start_ms"] + timing["built_ms"]) / 1e3)
                parts.append(timing)
                last = (browser, page)
                if len(opens) < args.repeats:
                    browser.close()
            browser, page = last
            page.click("#play")
            t0, n0 = time.perf_counter(), page.evaluate("slungloadReport.drawn()")
            page.wait_for_timeout(5000)
            fps = (page.evaluate("slungloadReport.drawn()") - n0) / (time.perf_counter() - t0)
            page.click("#play")
            if args.screenshot:
                page.evaluate("slungloadReport.seek(12)")
                page.wait_for_timeout(300)
                page.screenshot(path=args.screenshot)
                print(f"screenshot: {args.screenshot}")
            browser.close()
    med = statistics.median(opens)
    print(f"open: median {med:.2f} s, min {min(opens):.2f} s, max {max(opens):.2f} s over "
          f"{len(opens)} fresh browsers (target < {OPEN_TARGET_S:g} s)")
    for key, label in (("script_start_ms", "plotly.js parsed"), ("scenes_ms", "3D scene"),
                       ("plots_ms", "time plots")):
        print(f"  {label}: median {statistics.median(p[key] for p in parts) / 1e3:.2f} s")
    print(f"playing: {fps:.1f} frames drawn per second")


if __name__ == "__main__":
    main()
