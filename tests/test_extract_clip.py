"""The extractor end to end on clips made from its OWN body model's silhouettes (see
tests/extract_clips.py): accuracy against the poses drawn, the files written, and every bad
input refused in one line with nothing written. (Accuracy against an independent fish model is
benchmarks/extract.py's, on the ground-truth generator's video.)"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import cv2
import extract_clips as clips
import numpy as np
import pytest

from aquarium.body.shape_file import read_shape
from aquarium.cli import main
from aquarium.extract import extract_poses, read_calibration
from aquarium.motion.library import read_library
from aquarium.pose import read_poses, wrap_angle

N_FRAMES = 30
GLIDE = 6


@pytest.fixture(scope="module")
def clip(tmp_path_factory) -> dict:
    folder = tmp_path_factory.mktemp("clip")
    poses = clips.swim_poses(N_FRAMES, glide=GLIDE)
    paths = clips.write_clip(folder, poses, clips.model())
    paths["truth"] = poses
    return paths


@pytest.fixture(scope="module")
def gliding_clip(tmp_path_factory) -> dict:
    """The same crossing with 10 straight frames at each end: `--library` needs glides of 4
    frames whose fitted bends all stay within the 4 degrees of a basic posture."""
    folder = tmp_path_factory.mktemp("gliding")
    return clips.write_clip(folder, clips.swim_poses(N_FRAMES, glide=10), clips.model())


@pytest.fixture(scope="module")
def fitted(clip):
    return extract_poses(clip["top"], clip["side"], read_calibration(clip["calib"]))


def test_fit_follows_the_drawn_poses(fitted, clip):
    truth = clip["truth"]
    assert fitted.lost.size == 0 and fitted.flips_corrected == 0
    np.testing.assert_array_equal(fitted.frames, np.arange(N_FRAMES))
    length = 0.1
    # The body length from the first frame's midline: within 5 % (the caudal fin is told
    # from the body by its width, to about a pixel of 90).
    assert abs(fitted.shape.length - length) < 0.05 * length
    error = fitted.poses - truth
    error[:, 3:] = wrap_angle(error[:, 3:])
    rmse = np.sqrt(np.mean(error**2, axis=0))
    # The drawn fish has fins the fitted outline lacks (pectorals reach ~1 px beyond the
    # body, dorsal and anal fins several in the side view): G within 2 % of L (1.8 px).
    assert np.linalg.norm(rmse[:3]) < 0.02 * length
    # Heading and pitch: the whole 90 px body turns, 2° moves its ends by 1.6 px.
    assert np.degrees(rmse[3]) < 2.0 and np.degrees(rmse[4]) < 2.0
    # Bends: a mid link is L/7 = 13 px long, so 10° moves its end 2.2 px, the fins' reach.
    assert np.all(np.degrees(rmse[5:]) < 10.0)
    assert np.all(fitted.scores < 0.45)


def test_the_same_input_gives_the_same_poses(clip, fitted):
    # Bit for bit: a fit's last bits, once they differed, grew through the tracker into
    # differences of degrees within 30 frames.
    again = extract_poses(clip["top"], clip["side"], read_calibration(clip["calib"]))
    np.testing.assert_array_equal(again.frames, fitted.frames)
    np.testing.assert_array_equal(again.poses, fitted.poses)
    assert again.shape == fitted.shape


def test_grid_method_runs_the_paper_search(clip):
    grid = extract_poses(clip["top"], clip["side"], read_calibration(clip["calib"]),
                         method="grid", frames=6)
    error = wrap_angle(grid.poses[:, 3] - clip["truth"][:6, 3])
    # The coarse-to-fine lattice is 1° fine; fins and noise leave a few degrees.
    assert grid.lost.size == 0 and np.degrees(np.abs(error)).max() < 6.0


def test_top_view_alone_fits_the_horizontal_parameters(clip):
    calib = read_calibration(clip["calib"])
    top_only = extract_poses(clip["top"], None, calib, frames=10, start=3)
    np.testing.assert_array_equal(top_only.frames, np.arange(3, 13))
    assert top_only.top_only
    np.testing.assert_allclose(top_only.poses[:, 1], calib.tank.height / 2)
    np.testing.assert_allclose(top_only.poses[:, 4], 0.0)
    g_error = top_only.poses[:, [0, 2]] - clip["truth"][3:13, [0, 2]]
    assert np.sqrt(np.mean(g_error**2)) < 0.02 * 0.1


def test_the_command_writes_poses_shape_overlay_and_library(gliding_clip, tmp_path, capsys):
    clip = gliding_clip
    out = tmp_path / "poses.csv"
    args = ["extract", "--top", str(clip["top"]), "--side", str(clip["side"]), "--calib",
            str(clip["calib"]), "--out", str(out), "--overlay", str(tmp_path / "check.mp4"),
            "--library", str(tmp_path / "library.json")]
    assert main(args) == 0
    summary = capsys.readouterr().out.strip().splitlines()
    assert len(summary) == 1 and summary[0].startswith(f"fitted {N_FRAMES} frames, lost 0")
    track = read_poses(out)
    assert len(track.frame) == N_FRAMES and "score" in track.extra
    shape = read_shape(tmp_path / "poses.shape.json")
    assert abs(shape.length - 0.1) < 0.005
    video = cv2.VideoCapture(str(tmp_path / "check.mp4"))
    ok, frame = video.read()
    assert ok and frame.shape == (clips.SIZE[1], 2 * clips.SIZE[0], 3)
    assert int(video.get(cv2.CAP_PROP_FRAME_COUNT)) == N_FRAMES
    library = read_library(tmp_path / "library.json")
    assert library.shape == shape and library.body_length_m == pytest.approx(shape.length)
    assert library.provenance["top"] == "top.mp4" and library.provenance["side"] == "side.mp4"
    # `aquarium segment` carries the shape file beside the poses into its library.
    assert main(["segment", str(out), "--out", str(tmp_path / "segmented.json")]) == 0
    assert read_library(tmp_path / "segmented.json").shape == shape


def _refused(args: list[str], capsys, folder: Path, message: str) -> None:
    before = set(folder.iterdir())
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1, err
    assert set(folder.iterdir()) == before  # nothing written


def _extract(clip, out: Path, **override) -> list[str]:
    options = {"--top": clip["top"], "--side": clip["side"], "--calib": clip["calib"],
               "--out": out, **override}
    return ["extract", *(str(x) for kv in options.items() for x in kv)]


def test_missing_and_unreadable_videos_are_refused(clip, tmp_path, capsys):
    out = tmp_path / "poses.csv"
    _refused(_extract(clip, out, **{"--top": tmp_path / "absent.mp4"}), capsys, tmp_path,
             "absent.mp4: no such file")
    fake = tmp_path / "fake.mp4"
    fake.write_text("not a video")
    _refused(_extract(clip, out, **{"--side": fake}), capsys, tmp_path,
             "fake.mp4: not a video OpenCV can read")


def test_a_bad_calibration_is_refused(clip, tmp_path, capsys):
    calib = tmp_path / "calib.json"
    doc = json.loads(Path(clip["calib"]).read_text())
    doc["top"]["size"] = [640, 480]
    calib.write_text(json.dumps(doc))
    _refused(_extract(clip, tmp_path / "p.csv", **{"--calib": calib}), capsys, tmp_path,
             "the calibration's top view is 640x480")
    calib.write_text("{")
    _refused(_extract(clip, tmp_path / "p.csv", **{"--calib": calib}), capsys, tmp_path,
             "calib.json: not JSON")


def test_frame_rates_that_differ_are_refused(clip, tmp_path, capsys):
    side = tmp_path / "side25.mp4"
    clips.write_video(side, clips.calibration().side, clip["truth"][:5], clips.model(), fps=25)
    _refused(_extract(clip, tmp_path / "p.csv", **{"--side": side}), capsys, tmp_path,
             "runs at 25 fps")


def test_frame_counts_that_differ_warn_and_use_the_common_length(clip, tmp_path, capsys):
    side = tmp_path / "short.mp4"
    clips.write_video(side, clips.calibration().side, clip["truth"][:12], clips.model())
    out = tmp_path / "p.csv"
    assert main(_extract(clip, out, **{"--side": side})) == 0
    err = capsys.readouterr().err
    assert "warning" in err and "using the first 12" in err
    frames = read_poses(out).frame
    assert len(frames) > 0 and frames.max() < 12


def test_no_fish_in_the_first_frames_is_refused(tmp_path, capsys):
    empty = clips.swim_poses(12)
    calib = clips.calibration()
    clips.write_video(tmp_path / "top.mp4", calib.top, empty, None)
    from aquarium.extract.calibration import write_calibration

    write_calibration(tmp_path / "calib.json", calib)
    args = ["extract", "--top", str(tmp_path / "top.mp4"), "--calib",
            str(tmp_path / "calib.json"), "--out", str(tmp_path / "p.csv")]
    _refused(args, capsys, tmp_path, "no fish found in the first 10 frames")


def test_calibrate_round_trip_maps_the_rectangles_onto_the_tank(clip, tmp_path, capsys):
    out = tmp_path / "calib.json"
    args = ["calibrate", "--top", str(clip["top"]), "--side", str(clip["side"]),
            "--top-rect", "20,15,380,285", "--side-rect", "20,60,380,240",
            "--tank", "0.4,0.2,0.3", "--out", str(out)]
    assert main(args) == 0
    calib = read_calibration(out)
    np.testing.assert_allclose(calib.top.project(np.array([[-0.2, 0, -0.15], [0.2, 0, 0.15]])),
                               [[20, 15], [380, 285]])
    np.testing.assert_allclose(calib.side.project(np.array([[-0.2, 0.2, 0], [0.2, 0, 0]])),
                               [[20, 60], [380, 240]])
    capsys.readouterr()
    args[args.index("--side-rect") + 1] = "20,60,380,250"  # 900 vs 950 px/m
    shutil.move(out, tmp_path.parent / "calib-moved.json")
    _refused(args, capsys, tmp_path, "--side-rect: its width gives 900.0 px/m")


def test_a_given_background_is_used_and_a_wrong_one_refused(clip, tmp_path, capsys):
    empty = clips.frame_image(np.zeros(clips.SIZE[::-1]), np.random.default_rng(5))
    background = tmp_path / "empty.png"
    cv2.imwrite(str(background), empty)
    out = tmp_path / "p.csv"
    args = _extract(clip, out, **{"--background-top": background, "--frames": 5})
    assert main(args) == 0
    assert len(read_poses(out).frame) == 5
    out.unlink()
    (tmp_path / "p.shape.json").unlink()
    small = tmp_path / "small.png"
    cv2.imwrite(str(small), empty[:100, :100])
    _refused(_extract(clip, out, **{"--background-top": small}), capsys, tmp_path,
             "small.png: is 100x100, the video is 400x300")


def test_a_start_past_the_end_is_refused(clip, tmp_path, capsys):
    _refused(_extract(clip, tmp_path / "p.csv", **{"--start": 500}), capsys, tmp_path,
             "--start 500: the video has 30 frames")
