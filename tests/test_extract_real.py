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


def test_real_pair_end_to_end():
    calib = read_calibration(CALIB)
    found = extract_poses(DATA / "well_G2_downsample.mp4", DATA / "well_G1_downsample.mp4",
                          calib, frames=FRAMES)
    # The larva rests against the walls, where its blob merges with a wall's shadow, and its
    # tail is faint: a fit that folds the model to its bend limit is lost, not recorded
    # (22 of these 60 frames), and the rest fit.
    assert len(found.frames) >= 0.5 * FRAMES
    assert set(found.lost_reasons) <= {AT_LIMIT, "two blobs", "touches the edge"}
    # Larvae of this age are about 4 mm long; the faint tip of the tail may go uncounted.
    assert 2.5e-3 < found.shape.length < 5e-3
    # Glides between bursts read nearly straight: half the frames' largest bend under 20°
    # (the 60° limit is where a fit folds the model into a blob it does not match).
    assert np.median(np.degrees(np.abs(found.poses[:, A0:])).max(axis=1)) < 20.0
    # G inside the well, give or take the calibration's half a millimetre.
    assert np.mean(calib.tank.contains(found.poses[:, :3], margin=-0.5e-3)) >= 0.85
    # G on the fish: near the midline DeepLabCut's keypoints draw (when it is confident), within
    # the trunk's width (~0.4 mm, 16 px) for most frames.
    midlines, likelihood = _keypoint_midlines(DATA / "G2.csv")
    g = calib.top.project(found.poses[:, :3])
    confident = likelihood[found.frames] > 0.8
    gaps = np.array([_distance_to_polyline(p, midlines[f]) for p, f in zip(g, found.frames,
                                                                           strict=True)])
    assert np.median(gaps[confident]) < 12
    assert np.mean(gaps[confident] < 20) > 0.8
