"""`aquarium render --poses`: drawing the motion in a poses.csv instead of the swimmer."""

from __future__ import annotations

import subprocess
import sys

import cv2
import numpy as np
import pytest

from aquarium.body import FishModel
from aquarium.errors import AquariumError
from aquarium.pose import PoseTrack, read_poses, track_by_fish, write_poses
from aquarium.tank import DEFAULT_TANK
from aquarium.views import OrthoView

SIZE = (320, 180)


def render(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-P", "-m", "aquarium.cli", "render", *args],
        capture_output=True, text=True, timeout=300,
    )


def two_fish_track(n_frames: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rows ordered by frame then fish, as aquarium synth writes them."""
    poses = np.zeros((n_frames, 2, 9))
    poses[:, :, 1] = 0.2
    poses[:, 0, 0] = np.linspace(-0.2, 0.0, n_frames)
    poses[:, 1, 0] = 0.2
    poses[:, 1, 3] = np.pi / 2
    frame = np.repeat(np.arange(n_frames), 2)
    fish = np.tile([0, 1], n_frames)
    return poses, frame, fish


def test_track_by_fish_groups_rows_by_frame_and_fish(tmp_path):
    poses, frame, fish = two_fish_track(4)
    path = tmp_path / "p.csv"
    write_poses(path, poses.reshape(-1, 9), frame=frame, time_s=frame / 30.0,
                extra={"fish": fish})
    grouped = track_by_fish(read_poses(path), path)
    assert grouped.shape == (4, 2, 9)
    np.testing.assert_allclose(grouped[:, :, :3], poses[:, :, :3], atol=1e-6)


def test_track_by_fish_leaves_an_absent_fish_nan_and_rejects_a_doubled_one():
    poses, frame, fish = two_fish_track(3)
    track = PoseTrack(poses=poses.reshape(-1, 9)[:-1], time_s=frame[:-1] / 30.0,
                      frame=frame[:-1], extra={"fish": fish[:-1].astype(str)})
    grouped = track_by_fish(track, "p.csv")  # fish 1 left before the last frame
    assert np.isnan(grouped[2, 1]).all()
    np.testing.assert_allclose(grouped[:2], poses[:2])
    doubled = PoseTrack(poses=poses.reshape(-1, 9), time_s=frame / 30.0, frame=frame,
                        extra={"fish": np.zeros(len(frame), dtype=int).astype(str)})
    with pytest.raises(AquariumError, match="frame 0 holds fish 0 2 times"):
        track_by_fish(doubled, "p.csv")


def test_mp4_from_poses_has_every_frame(tmp_path):
    poses, frame, fish = two_fish_track(9)
    path = tmp_path / "p.csv"
    write_poses(path, poses.reshape(-1, 9), frame=frame, time_s=frame / 30.0,
                extra={"fish": fish})
    out = tmp_path / "p.mp4"
    result = render("--poses", str(path), "--size", "160x96", "--out", str(out))
    assert result.returncode == 0, result.stderr
    video = cv2.VideoCapture(str(out))
    assert int(video.get(cv2.CAP_PROP_FRAME_COUNT)) == 9


def test_png_from_poses_draws_the_fish_where_its_silhouette_is(tmp_path):
    pose = np.zeros(9)
    pose[:3] = [0.1, 0.2, -0.05]
    pose[3] = np.radians(30)
    path = tmp_path / "one.csv"
    write_poses(path, pose[None], fps=30)
    fish_png, empty_png = tmp_path / "fish.png", tmp_path / "empty.png"
    size = "x".join(map(str, SIZE))
    for args in (("--poses", str(path), "--out", str(fish_png)),
                 ("--fish", "0", "--out", str(empty_png))):
        result = render(*args, "--camera", "top", "--size", size)
        assert result.returncode == 0, result.stderr
    changed = np.abs(cv2.imread(str(fish_png)).astype(int)
                     - cv2.imread(str(empty_png)).astype(int)).sum(axis=2) > 10
    view = OrthoView.fit_tank("top", SIZE, DEFAULT_TANK)
    body = FishModel().silhouette(pose, view, fins=False) > 0
    mask = FishModel().silhouette(pose, view) > 0
    near = cv2.dilate(mask.astype(np.uint8), np.ones((5, 5), np.uint8)) > 0
    assert mask.sum() > 100
    assert changed[near].sum() / changed.sum() > 0.95  # nothing drawn away from the fish
    assert changed[body].mean() > 0.9  # and the fish's body is drawn
