"""The real synchronised pair (a larval zebrafish in a well, ../shared/data/zebrapheno3d, MIT)
end to end: the fit stays in the well, finds a larva's length, and follows the fish that
DeepLabCut's keypoints (a network's predictions: a weak reference) mark.

tests/data/zebrapheno3d-calib.json holds the README's measurements: top-view walls at columns
87 and 423 and rows 126 and 473, about 40 px/mm (a ~4 mm larva is ~166 px head to body5); the
side view shares the x axis as side column = 1.03 x top column - 22, its floor at row 400 and
the water surface (meniscus) about row 130.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from aquarium.body.skeleton import joint_positions
from aquarium.extract import extract_poses, read_calibration
from aquarium.extract.tracker import AT_LIMIT
from aquarium.pose import A0

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data" / "zebrapheno3d"
CALIB = Path(__file__).parent / "data" / "zebrapheno3d-calib.json"
FRAMES = 60

pytestmark = pytest.mark.skipif(
    not (DATA / "well_G2_downsample.mp4").is_file(),
    reason=f"the real pair is not in {DATA} (CI has ../shared/data)",
)


def _keypoint_midlines(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """DeepLabCut's head, body1..body5 (F, 6, 2) pixels and the head's likelihood (F,)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))[3:]
    values = np.array([[float(v) for v in row[1:]] for row in rows]).reshape(len(rows), 8, 3)
    return values[:, [0, 3, 4, 5, 6, 7], :2], values[:, 0, 2]


def _distance_to_polyline(point: np.ndarray, polyline: np.ndarray) -> float:
    a, b = polyline[:-1], polyline[1:]
    t = np.clip(np.sum((point - a) * (b - a), 1) / np.sum((b - a) ** 2, 1), 0, 1)
    return float(np.min(np.linalg.norm(a + t[:, None] * (b - a) - point, axis=1)))


def _gaps_to_midlines(points: np.ndarray, frames: np.ndarray, midlines: np.ndarray):
    return np.array([_distance_to_polyline(p, midlines[f]) for p, f in zip(points, frames,
                                                                            strict=True)])


# DeepLabCut's noise: the README finds its keypoints in the two views agree to 8-12 px rms per
# body part once the views' shared x axis is mapped, so one view's keypoint is good to about
# 12 / sqrt(2) ~ 8.5 px.
KEYPOINT_NOISE_PX = 12 / np.sqrt(2)


def test_real_pair_end_to_end():
    calib = read_calibration(CALIB)
    found = extract_poses(DATA / "well_G2_downsample.mp4", DATA / "well_G1_downsample.mp4",
                          calib, frames=FRAMES)
    assert set(found.lost_reasons) <= {AT_LIMIT, "two blobs", "touches the edge"}
    # Frames fitted out of those where the blob detector finds one larva in both views: the
    # rest fold to the bend limit, where the larva lies against a wall and the wall's
    # reflection of it joins its blob (a fifth of the clip, seen on the overlay): at least
    # three quarters fit.
    seen = FRAMES - sum(n for why, n in found.lost_reasons.items() if why != AT_LIMIT)
    assert len(found.frames) >= 0.75 * seen
    # Larvae of this age are about 4 mm long (the README: head to body5 ~166 px at ~40 px/mm,
    # 4.15 mm); the faint tip of the tail may go uncounted.
    assert 3e-3 < found.shape.length < 5e-3
    # Glides between bursts read nearly straight: half the frames' largest bend under 20°
    # (the 60° limit is where a fit folds the model into a blob it does not match).
    assert np.median(np.degrees(np.abs(found.poses[:, A0:])).max(axis=1)) < 20.0
    # G inside the well, give or take the calibration's half a millimetre.
    assert np.mean(calib.tank.contains(found.poses[:, :3], margin=-0.5e-3)) >= 0.85
    # G on the fish in both views: near the midline DeepLabCut's keypoints draw where it is
    # confident, within its noise for half the frames and twice that for nine in ten.
    for name, view in (("G2.csv", calib.top), ("G1.csv", calib.side)):
        midlines, likelihood = _keypoint_midlines(DATA / name)
        confident = likelihood[found.frames] > 0.8
        gaps = _gaps_to_midlines(view.project(found.poses[:, :3]), found.frames, midlines)
        assert np.median(gaps[confident]) < KEYPOINT_NOISE_PX, name
        assert np.percentile(gaps[confident], 90) < 2 * KEYPOINT_NOISE_PX, name
    # Head first: the model's snout nearer DeepLabCut's head than its tail is, on (nearly)
    # every confident frame (the width vote names the head end on 240 of 243 whole-clip
    # frames; one in twenty is the allowance).
    midlines, likelihood = _keypoint_midlines(DATA / "G2.csv")
    confident = likelihood[found.frames] > 0.8
    ends = calib.top.project(joint_positions(found.poses, found.shape.length)[:, [0, -1]])
    head = midlines[found.frames, 0]
    snout_nearer = (np.linalg.norm(ends[:, 0] - head, axis=1)
                    < np.linalg.norm(ends[:, 1] - head, axis=1))
    assert np.mean(snout_nearer[confident]) >= 0.95
