"""`aquarium render` end to end (in a subprocess: it makes its own GL context), and capture."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from aquarium.media import video_writer, write_png


def render(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-P", "-m", "aquarium.cli", "render", *args],
        capture_output=True, text=True, timeout=300,
    )


def test_same_seed_gives_the_same_png_bytes_and_another_seed_does_not(tmp_path):
    a, b, c = tmp_path / "a.png", tmp_path / "b.png", tmp_path / "c.png"
    for out, seed in ((a, "4"), (b, "4"), (c, "5")):
        result = render("--fish", "3", "--size", "240x136", "--seed", seed, "--out", str(out))
        assert result.returncode == 0, result.stderr
    assert a.read_bytes() == b.read_bytes()
    assert a.read_bytes() != c.read_bytes()
    image = cv2.imread(str(a))
    assert image.shape == (136, 240, 3)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.png", "b.png", "c.png"]


@pytest.mark.parametrize("camera", ["top", "front"])
def test_mp4_reads_back_with_its_frame_count_and_size(tmp_path, camera):
    out = tmp_path / "swim.mp4"
    result = render("--fish", "2", "--frames", "7", "--size", "160x96", "--camera", camera,
                    "--out", str(out))
    assert result.returncode == 0, result.stderr
    video = cv2.VideoCapture(str(out))
    frames = []
    while True:
        ok, frame = video.read()
        if not ok:
            break
        frames.append(frame)
    video.release()
    assert len(frames) == 7
    assert frames[0].shape == (96, 160, 3)
    # The fish swim: consecutive frames differ.
    assert np.abs(frames[0].astype(int) - frames[-1].astype(int)).max() > 20
    assert [p.name for p in tmp_path.iterdir()] == ["swim.mp4"]  # no temporary left behind


BAD = [
    (["--fish", "-1"], "--fish"),
    (["--fish", "ten"], "--fish"),
    (["--size", "0x5"], "--size"),
    (["--size", "wide"], "--size"),
    (["--frames", "3"], "--frames 3"),  # a .png holds one frame
    (["--camera", "side"], "--camera"),
    (["--fish-length", "-0.1"], "--fish-length"),
    (["--fish-length", "2"], "--fish-length"),
    (["--seed", "x"], "--seed"),
    (["--scene", "lush"], "--scene"),
]


@pytest.mark.parametrize(("args", "named"), BAD)
def test_bad_arguments_give_one_line_exit_2_and_no_file(tmp_path, args, named):
    out = tmp_path / "x.png"
    result = render(*args, "--out", str(out))
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("aquarium render: error:") and named in lines[0]
    assert "Traceback" not in result.stderr
    assert not out.exists() and not list(tmp_path.iterdir())


def test_unwritable_or_unknown_output_is_one_line(tmp_path):
    for out, named in ((tmp_path / "missing" / "x.png", "does not exist"),
                       (tmp_path / "x.jpg", "unknown file type"),
                       (tmp_path, "is a folder")):
        result = render("--fish", "1", "--size", "64x64", "--out", str(out))
        assert result.returncode == 2
        assert len(result.stderr.strip().splitlines()) == 1 and named in result.stderr
    assert not list(tmp_path.iterdir())


def test_empty_tank_renders(tmp_path):
    out = tmp_path / "empty.png"
    result = render("--fish", "0", "--size", "200x120", "--camera", "top", "--out", str(out))
    assert result.returncode == 0, result.stderr
    image = cv2.imread(str(out))
    assert image.shape == (120, 200, 3) and image.std() > 5


def test_png_round_trips_exactly(tmp_path, rng):
    image = rng.integers(0, 256, (31, 47, 3), dtype=np.uint8)
    write_png(tmp_path / "p.png", image)
    back = cv2.cvtColor(cv2.imread(str(tmp_path / "p.png")), cv2.COLOR_BGR2RGB)
    assert np.array_equal(back, image)


@pytest.mark.parametrize("prefer_h264", [True, False])
def test_video_writer_backends_read_back(tmp_path, prefer_h264):
    out = tmp_path / "v.mp4"
    frames = [np.full((48, 64, 3), (40 * i, 100, 200 - 40 * i), dtype=np.uint8) for i in range(5)]
    with video_writer(out, (64, 48), 10.0, prefer_h264=prefer_h264) as writer:
        for frame in frames:
            writer.write(frame)
        codec = writer.codec
    assert codec == ("h264" if prefer_h264 else "mp4v")
    video = cv2.VideoCapture(str(out))
    read = []
    while True:
        ok, frame = video.read()
        if not ok:
            break
        read.append(cv2.cvtColor(frame, cv2.COLOR_BGR2RGB))
    assert len(read) == 5
    # Lossy, but flat colours come back close.
    for a, b in zip(frames, read, strict=True):
        assert np.abs(a.astype(int) - b.astype(int)).mean() < 6


def test_a_failed_video_leaves_no_file(tmp_path):
    out = tmp_path / "broken.mp4"
    with pytest.raises(RuntimeError, match="stop"), video_writer(out, (64, 48), 10.0) as writer:
        writer.write(np.zeros((48, 64, 3), np.uint8))
        raise RuntimeError("stop")
    assert not list(tmp_path.iterdir())


def test_module_paths_do_not_depend_on_the_working_directory(tmp_path, monkeypatch):
    # The shaders are package data: found through the package, wherever we run from.
    from aquarium.render import shaders

    monkeypatch.chdir(tmp_path)
    shaders.read_shader_file.cache_clear()
    text = shaders.read_shader_file("fish_body.vert")
    assert text == (Path(__file__).resolve().parents[1] / "shaders" / "fish_body.vert").read_text()


def test_render_schedules_fish_from_the_packaged_library_by_default(tmp_path):
    from aquarium.body.model import FishModel
    from aquarium.motion.scheduler import Scheduler
    from aquarium.motion.synthetic_library import read_default_library
    from aquarium.render.scenery.layout import scenery_keep_out
    from aquarium.tank import DEFAULT_TANK
    from aquarium.views import OrthoView

    size = (320, 180)
    scheduled, swum, empty = tmp_path / "s.png", tmp_path / "w.png", tmp_path / "e.png"
    common = ("--camera", "top", "--size", "320x180", "--seed", "3")
    for args in (("--fish", "2", "--out", str(scheduled)),
                 ("--fish", "2", "--swimmer", "--out", str(swum)),
                 ("--fish", "0", "--out", str(empty))):
        result = render(*args, *common)
        assert result.returncode == 0, result.stderr
    # Independently: the first frame of two fish scheduled from the packaged library, out of
    # the full scene's scenery.
    keep_out = scenery_keep_out(DEFAULT_TANK, 3)
    poses = Scheduler(read_default_library(), 2, body_length=0.2, seed=3,
                      keep_out=keep_out).advance()
    view = OrthoView.fit_tank("top", size, DEFAULT_TANK)
    model = FishModel()
    mask = np.zeros(size[::-1], dtype=bool)
    for pose in poses:
        mask |= model.silhouette(pose, view) > 0
    base = cv2.imread(str(empty)).astype(int)
    changed = np.abs(cv2.imread(str(scheduled)).astype(int) - base).sum(axis=2) > 10
    near = cv2.dilate(mask.astype(np.uint8), np.ones((5, 5), np.uint8)) > 0
    assert mask.sum() > 100
    assert changed[near].sum() / changed.sum() > 0.95  # the fish are where the scheduler put them
    assert scheduled.read_bytes() != swum.read_bytes()  # --swimmer moves them otherwise


def test_each_scene_is_the_same_for_a_seed_and_minimal_is_the_bare_tank(tmp_path):
    common = ("--fish", "3", "--size", "240x136", "--seed", "2")
    files = {}
    for name, scene in (("full", "full"), ("full2", "full"), ("default", None),
                        ("minimal", "minimal"), ("minimal2", "minimal")):
        files[name] = tmp_path / f"{name}.png"
        extra = ("--scene", scene) if scene else ()
        result = render(*common, *extra, "--out", str(files[name]))
        assert result.returncode == 0, result.stderr
    data = {name: path.read_bytes() for name, path in files.items()}
    assert data["full"] == data["full2"] == data["default"]
    assert data["minimal"] == data["minimal2"]
    assert data["full"] != data["minimal"]
    # The minimal scene is the bare tank: its corner shows the background colour (rgb, 8-bit
    # rounding), the full scene's the room.
    from aquarium.render.scene import Lighting

    background = np.asarray(Lighting().background)[::-1] * 255  # OpenCV reads BGR
    minimal = cv2.imread(str(files["minimal"])).astype(int)
    full = cv2.imread(str(files["full"])).astype(int)
    np.testing.assert_allclose(minimal[0, 0], background, atol=1.0)
    assert np.abs(full[0, 0] - background).max() > 10


def test_motion_options_conflict_in_one_line(tmp_path):
    out = tmp_path / "x.png"
    for args, named in ((["--swimmer", "--library", "lib.json"], "choose one source"),
                        (["--fps", "25"], "--fps")):
        result = render(*args, "--out", str(out))
        assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1
        assert named in result.stderr
    assert not out.exists()
