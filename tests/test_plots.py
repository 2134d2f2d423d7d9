"""The plotting API (slungload.report.plots, sl.plots, SimResult.plot).

Each view draws the result's own arrays (checked against them), labels every axis with
its unit, stamps nothing of the paper on a user's figure, leaves nothing open in pyplot,
and saves atomically; bad kinds and options are one clear error.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure

import slungload as sl
from slungload.report import plots


@pytest.fixture(scope="module")
def runs() -> dict[str, sl.SimResult]:
    return {c: sl.run_scenario("line_curve_line", controller=c, duration=8.0)
            for c in ("mba", "pid")}


def _texts(fig: Figure) -> list[str]:
    out = [t.get_text() for t in fig.findobj(match=lambda a: hasattr(a, "get_text"))]
    return [t for t in out if t]


@pytest.mark.parametrize("kind", sorted(plots.KINDS))
def test_every_view_is_labelled_and_unstamped(kind: str, runs) -> None:
    for results in (runs["mba"], list(runs.values()), runs):
        fig = sl.plots.plot(results, kind)
        assert isinstance(fig, Figure) and fig.canvas.manager is None  # not in pyplot
        assert not any("Sadr" in t or "Figure" in t for t in _texts(fig))
        for ax in fig.axes:
            labels = [ax.get_xlabel(), ax.get_ylabel()]
            if hasattr(ax, "get_zlabel"):
                labels.append(ax.get_zlabel())
            drawn = [lb for lb in labels if lb]
            assert drawn and all("(" in lb and lb.endswith(")") for lb in drawn), labels
    titled = sl.plots.plot(runs, kind, title="my flights")
    assert titled.get_suptitle() == "my flights"


def test_the_views_draw_the_results_arrays(runs) -> None:
    res = runs["mba"]
    (ax,) = res.plot("swing").axes
    assert np.array_equal(ax.get_lines()[0].get_ydata(), res.swing_deg)
    err = res.plot("error", components="y").axes[0].get_lines()[0].get_ydata()
    assert np.array_equal(err, res.ref_pos[:, 1] - res.position[:, 1])
    cmd = res.plot("commands").axes
    lines = cmd[0].get_lines()  # commanded dashed, then delivered solid
    assert np.array_equal(lines[0].get_ydata(), res.U_cmd[:, 0])
    assert np.array_equal(lines[1].get_ydata(), res.U[:, 0])
    assert lines[0].get_linestyle() == "--" and lines[1].get_linestyle() == "-"
    (tax,) = res.plot("tension").axes
    assert np.array_equal(tax.get_lines()[0].get_ydata(), res.tension)
    labels = list(plots.labelled([runs["mba"], runs["mba"], runs["pid"]]))
    assert labels == ["mba", "mba 2", "pid"]
    shaped = sl.run_scenario("line_curve_line", shaper="zvd", duration=8.0)
    assert list(plots.labelled([runs["mba"], shaped])) == ["mba", "mba + zvd"]
    # their references differ (the shaper delays it): each run's is drawn
    refs = [ln for ln in sl.plots.plot([runs["mba"], shaped], "position").axes[0].get_lines()
            if ln.get_linestyle() == "--"]
    assert [ln.get_label() for ln in refs] == ["desired, mba", "desired, mba + zvd"]
    assert np.array_equal(refs[1].get_ydata(), shaped.ref_pos[:, 0])


def test_saved_atomically_and_bad_input(tmp_path: Path, runs) -> None:
    out = tmp_path / "swing.png"
    runs["mba"].plot("swing", path=out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["swing.png"]
    with pytest.raises(ValueError, match=r"plot kind.*'spectrum'.*path3d"):
        runs["mba"].plot("spectrum")
    with pytest.raises(ValueError, match="components"):
        runs["mba"].plot("error", components="xw")
    with pytest.raises(ValueError, match="no option 'colour'; it takes title, rest_time"):
        runs["mba"].plot("swing", colour="red")
    with pytest.raises(ValueError, match="rest_time"):
        runs["mba"].plot("swing", rest_time="a")
    with pytest.raises(ValueError, match="not a flight"):
        plots.plot({"a": 3}, "swing")
    with pytest.raises(ValueError, match="folder does not exist"):
        runs["mba"].plot("swing", path=tmp_path / "missing" / "s.png")
    with pytest.raises(ValueError, match="extension, one of"):
        runs["mba"].plot("swing", path=tmp_path / "s.foo")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["swing.png"]


def test_the_paper_figures_are_the_views_with_the_papers_title(tmp_path: Path,
                                                               runs) -> None:
    from slungload.report import figures

    path = figures.plot_swing(runs, tmp_path / "fig.png", number=20, text="swing")
    assert path.read_bytes()[:4] == b"\x89PNG"
    assert figures.paper_title(20, "swing") == "Figure 20 (Sadr et al. 2014): swing"


def test_a_3d_view_gives_every_axis_a_readable_span() -> None:
    """Figure 10's circle keeps its height to a few millimetres: its z axis spans at least
    0.5 m and a quarter of the 4 m circle, centred on the flight, so its ticks are
    readable; x and y hold the circle."""
    res = sl.run_scenario("circle")  # the whole circle, radius 2 m
    ax = plots.path3d({"MBA": res}).axes[0]
    z_lo, z_hi = ax.get_zlim()
    assert z_hi - z_lo >= max(0.5, 0.25 * 4.0) - 1e-9
    assert z_lo <= res.position[:, 2].min() and z_hi >= res.position[:, 2].max()
    z = np.concatenate([res.position[:, 2], res.ref_pos[:, 2], res.load_position[:, 2]])
    assert (z_lo + z_hi) / 2 == pytest.approx((z.min() + z.max()) / 2, abs=1e-9)
    ax = plots.path3d({"MBA": res}, show_load=False).axes[0]  # the quadrotor's alone
    z_lo, z_hi = ax.get_zlim()
    assert z_hi - z_lo == pytest.approx(1.0, abs=1e-4)  # a quarter of the circle's 4 m
    for get, j in ((ax.get_xlim, 0), (ax.get_ylim, 1)):
        lo, hi = get()
        assert lo <= res.ref_pos[:, j].min() + 1e-9 and hi >= res.ref_pos[:, j].max() - 1e-9
