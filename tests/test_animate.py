"""Animations (slungload.report.animation, slungload animate).

Checked on the files themselves: the frame count the frame rate and speed give, frames
that change, the drawing's geometry (the rotors at the arms' tips turned by the
attitude), the camera following a vehicle that crosses ten metres (its load stays put in
the image), MP4 through ffmpeg, progress, and bad input refused with nothing written.
"""

from __future__ import annotations

import io
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from scipy import ndimage

from slungload.report.animation import (
    Flight,
    _rotor_centres,
    animate,
    frame_times,
    inside_view,
)


def _frames(path: Path) -> list[np.ndarray]:
    im = Image.open(path)
    out = []
    for k in range(im.n_frames):
        im.seek(k)
        out.append(np.asarray(im.convert("RGB"), dtype=float))
    return out


def _moving_flight(distance: float = 10.0, duration: float = 2.0) -> Flight:
    t = np.linspace(0.0, duration, 201)
    pos = np.column_stack([distance * t / duration, np.zeros_like(t), np.full_like(t, 2.0)])
    load = pos - [0.0, 0.0, 1.0]
    return Flight(t, pos, np.zeros((t.size, 3)), load, pos.copy(), 0.232, "moving")


def test_frame_times() -> None:
    times, speed = frame_times(0.0, 15.0, fps=25.0)
    assert speed == 1.0 and len(times) == 15 * 25 + 1 and times[1] == pytest.approx(0.04)
    times, speed = frame_times(0.0, 60.0, fps=25.0, max_length=20.0)  # sped up to fit
    assert speed == 3.0 and len(times) == 20 * 25 + 1
    times, speed = frame_times(0.0, 2.0, fps=10.0, speed=0.5)  # slow motion
    assert len(times) == 41 and times[-1] == pytest.approx(2.0)
    with pytest.raises(ValueError, match="fps"):
        frame_times(0.0, 1.0, fps=0.0)
    with pytest.raises(ValueError, match="fps"):
        frame_times(0.0, 1.0, fps=1000.0)
    with pytest.raises(ValueError, match="at most 20000; raise --speed"):
        frame_times(0.0, 1000.0, fps=100.0, speed=1.0)


def test_the_reference_is_drawn_only_inside_the_view() -> None:
    path = np.column_stack([np.linspace(-5.0, 5.0, 11), np.zeros(11), np.full(11, 2.0)])
    shown = inside_view(path, np.array([1.0, 0.0, 2.0]), 1.5)  # the cube x in [-0.5, 2.5]
    kept = np.isfinite(shown).all(axis=1)
    assert kept.tolist() == [False] * 5 + [True] * 3 + [False] * 3
    assert np.array_equal(shown[kept], path[kept]) and np.isnan(shown[~kept]).all()
    assert np.isfinite(path).all()  # the flight's own array is untouched


def test_the_rotors_sit_at_the_arms_tips_turned_by_the_attitude() -> None:
    p = np.array([1.0, 2.0, 3.0])
    level = _rotor_centres(p, np.zeros(3), 0.25)
    assert np.allclose(level, p + 0.25 * np.array([[1, 0, 0], [0, 1, 0], [-1, 0, 0],
                                                   [0, -1, 0]]))
    turned = _rotor_centres(p, np.array([0.0, 0.0, math.pi / 2]), 0.25)  # yaw 90 deg
    assert np.allclose(turned[0], p + [0.0, 0.25, 0.0], atol=1e-12)
    pitched = _rotor_centres(p, np.array([0.0, math.radians(30.0), 0.0]), 0.25)
    assert pitched[0][2] == pytest.approx(3.0 - 0.25 * math.sin(math.radians(30.0)))


def test_a_gif_follows_the_vehicle(tmp_path: Path) -> None:
    out = tmp_path / "moving.gif"
    log = io.StringIO()
    animate(_moving_flight(), out, fps=5.0, dpi=40, stream=log)
    frames = _frames(out)
    assert len(frames) == 11  # 2 s at 5 frames per second, both ends
    assert sorted(p.name for p in tmp_path.iterdir()) == ["moving.gif"]  # nothing else
    assert "11/11 frames" in log.getvalue()
    assert np.abs(frames[0] - frames[-1]).mean() > 0.1  # the frames change (time, trails)

    def red(img: np.ndarray) -> np.ndarray:  # the load's marker, tab:red
        near = np.linalg.norm(img - [214.0, 39.0, 40.0], axis=2) < 40.0
        blobs, n = ndimage.label(near)
        centres = np.array(ndimage.center_of_mass(near, blobs, range(1, n + 1)))[:, ::-1]
        return centres[np.argmax(np.hypot(*centres.T))]  # not the legend's, upper left

    # the load crossed 10 m, but the camera followed it: it stays within a few pixels
    assert np.linalg.norm(red(frames[0]) - red(frames[-1])) < 6.0


def test_an_mp4_and_the_command(tmp_path: Path) -> None:
    pytest.importorskip("imageio_ffmpeg")
    import imageio_ffmpeg

    run = tmp_path / "run"
    done = subprocess.run([sys.executable, "-m", "slungload", "run", "kick", "--duration",
                           "1.2", "--out", str(run)], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    mp4 = tmp_path / "kick.mp4"
    cmd = [sys.executable, "-m", "slungload", "animate", str(run), "--out", str(mp4),
           "--fps", "10", "--dpi", "40"]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert "13/13 frames" in done.stderr  # progress
    frames, secs = imageio_ffmpeg.count_frames_and_secs(str(mp4))
    assert frames == 13 and secs == pytest.approx(1.3, abs=0.05)
    for extra, needle in [([], "exists; --force"),
                          (["--fps", "0"], "--fps"),
                          (["--out", str(tmp_path / "a.avi")], ".gif, .mp4"),
                          (["--out", str(tmp_path)], "is a folder"),
                          (["--out", str(tmp_path / "no" / "a.gif")], "folder does not"),
                          ]:
        argv = [*cmd[:5], *extra] if extra and extra[0] == "--out" else [*cmd, *extra]
        bad = subprocess.run(argv, capture_output=True, text=True, timeout=300)
        assert bad.returncode == 2 and needle in bad.stderr, bad.stderr
        assert len(bad.stderr.strip().splitlines()) == 1
    missing = subprocess.run([sys.executable, "-m", "slungload", "animate",
                              str(tmp_path / "nothing"), "--out", str(tmp_path / "b.gif")],
                             capture_output=True, text=True, timeout=300)
    assert missing.returncode == 2 and "no such folder" in missing.stderr
    a_file = subprocess.run([sys.executable, "-m", "slungload", "animate",
                             str(run / "trajectory.csv"), "--out", str(tmp_path / "b.gif")],
                            capture_output=True, text=True, timeout=300)
    assert a_file.returncode == 2 and "is a file; give the folder" in a_file.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kick.mp4", "run"]
