"""The controller comparison (slungload.sweep.compare, slungload compare).

What it must show comes from the closed loops' physics: the paper's MBA leaves the swing
undamped (a kick or a gust sets it swinging for good), the damping controllers settle it
within a few pendulum periods, and shaping and feedback combine on line-curve-line.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest

pd = pytest.importorskip("pandas")

import slungload as sl  # noqa: E402
from slungload.control.registry import CONTROLLERS  # noqa: E402
from slungload.report.compare_report import FILES, comparison_text  # noqa: E402
from slungload.sweep.compare import (  # noqa: E402
    CASES,
    HOVER_CASES,
    compare,
    comparison_specs,
    comparison_table,
)

P = sl.Params.sadr2014()
PERIOD = 2 * math.pi * math.sqrt(P.cable_length / P.g)
DAMPING = ("swing_damping", "lqr", "geometric")


def test_the_runs_of_the_comparison() -> None:
    specs = comparison_specs(seeds=3)
    moving = len(CASES) - len(HOVER_CASES)
    n = len(CONTROLLERS) * (2 * moving + (len(HOVER_CASES) - 1) + 3)
    assert len(specs) == n and [s.run_id for s in specs] == list(range(n))
    turb = [dict(s.values) for s in specs if s.scenario == "turbulence"]
    assert sorted({v["environment.seed"] for v in turb}) == [0, 1, 2]
    assert all(dict(s.values)["shaper.kind"] == "none" for s in specs
               if dict(s.values)["case"] in HOVER_CASES)
    light = [dict(s.values) for s in specs if dict(s.values)["case"] == "circle_light_load"]
    assert light and all(v["params.m_load"] == 0.24 and v["scenario"] == "circle"
                         for v in light)
    with pytest.raises(ValueError, match="controller"):
        comparison_specs(controllers=["nope"])
    with pytest.raises(ValueError, match="case"):
        comparison_specs(cases=["nope"])


@pytest.fixture(scope="module")
def runs() -> pd.DataFrame:
    specs = comparison_specs(("kick", "gust", "line_curve_line"), ("mba", *DAMPING))
    return compare(specs, workers=2, progress=False)


def _line(table: pd.DataFrame, case: str, ctrl: str, shaper: str = "none") -> pd.Series:
    sel = table[(table["case"] == case) & (table["controller"] == ctrl)
                & (table["shaper"] == shaper)]
    assert len(sel) == 1
    return sel.iloc[0]


def test_the_damping_controllers_settle_what_the_mba_leaves_swinging(runs) -> None:
    table = comparison_table(runs)
    n = 1 + len(DAMPING)
    assert len(table) == n + n + 2 * n and (table["events"] == 0).all()
    for case in ("kick", "gust"):
        mba = _line(table, case, "mba")
        assert mba["settled"] == 0  # undamped: still above 1 deg at the end
        for ctrl in DAMPING:
            line = _line(table, case, ctrl)
            # within three pendulum periods, five times sooner than the MBA's 15 s at least
            assert line["swing_settle_time_s"] < min(3 * PERIOD, 15.0 / 5)
    # shaping and feedback combine: the swing left after ZVD is no larger than the MBA's
    shaped = runs[(runs["case"] == "line_curve_line") & (runs["shaper"] == "zvd")]
    left = shaped.set_index("controller_kind")["residual_swing_settled_deg"]
    assert left["swing_damping"] <= left["mba"] and left["lqr"] <= left["mba"]


def test_the_pool_and_one_process_give_the_same_table(runs) -> None:
    specs = comparison_specs(("kick",), ("mba", *DAMPING))
    here = compare(specs, workers=1, progress=False)
    pooled = runs[runs["case"] == "kick"].reset_index(drop=True)
    pd.testing.assert_frame_equal(here, pooled, check_exact=True)
    text = comparison_text(runs)
    assert "| kick | mba | none |" in text and "never" in text


def test_the_command_writes_its_files_and_refuses_bad_input(tmp_path: Path) -> None:
    out = tmp_path / "cmp"
    cmd = [sys.executable, "-m", "slungload", "compare", "--case", "kick", "--controller",
           "mba", "--controller", "lqr", "--workers", "1", "--quiet", "--out", str(out)]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in out.iterdir()) == sorted(FILES)
    table = pd.read_csv(out / "runs.csv")
    assert list(table["controller_kind"]) == ["mba", "lqr"]
    again = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert again.returncode == 2 and "--force" in again.stderr
    assert len(again.stderr.strip().splitlines()) == 1
    blocker = tmp_path / "file"
    blocker.write_text("x", encoding="utf-8")
    for extra, needle in [(["--seeds", "0"], "--seeds"),
                          (["--out", str(blocker / "sub")], "is a file, not a folder"),
                          (["--out", str(blocker)], "is a file"),
                          (["--controller", "nope"], "nope")]:
        bad = subprocess.run([*cmd[:-2], *extra] if extra[0] == "--out" else [*cmd, *extra],
                             capture_output=True, text=True, timeout=600)
        assert bad.returncode == 2 and needle in bad.stderr, bad.stderr
        assert len(bad.stderr.strip().splitlines()) == 1
    assert blocker.read_text(encoding="utf-8") == "x"


def test_the_settle_column_says_why_a_time_is_missing_and_the_legend_covers_no_bar(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """The circle's reference never rests ("no rest": nothing to count from); the text
    says what "never" and "no rest" mean; the figure's legend sits outside the panels."""
    from slungload.report import compare_report

    runs = compare(comparison_specs(("kick", "circle"), ("mba",)), workers=1, progress=False)
    text = comparison_text(runs)
    circle = [row for row in text.splitlines() if row.startswith("| circle |")]
    assert circle and all("| no rest |" in row for row in circle), circle
    assert '"never": no run' in text and '"no rest": the reference never comes to rest' in text
    figures = []
    monkeypatch.setattr(compare_report, "save_figure", lambda fig, path: figures.append(fig))
    compare_report._figure(comparison_table(runs), tmp_path / "c.png")
    (fig,) = figures
    assert len(fig.legends) == 1 and not any(ax.get_legend() for ax in fig.axes)
