"""The first-frame midline: the head end for fish facing every way, and the pose read off it."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.body import FishModel
from aquarium.body.shape import FishShape
from aquarium.body.skeleton import joint_positions
from aquarium.extract import midline
from aquarium.views import OrthoView

VIEW = OrthoView("top", (320, 320), (0.0, 0.0), 1200.0)  # a 0.1 m fish is 120 pixels long
FISH = FishModel(FishShape(length=0.1))


def _blob(pose: np.ndarray) -> np.ndarray:
    return (FISH.silhouette(pose, VIEW) > 0).astype(np.uint8)


@pytest.mark.parametrize("heading_deg", range(0, 360, 30))
@pytest.mark.parametrize("bend_deg", [0.0, 12.0])
def test_the_head_end_is_found_for_every_heading_from_width_alone(heading_deg, bend_deg):
    pose = np.zeros(9)
    pose[3] = np.radians(heading_deg)
    pose[5:] = np.radians(bend_deg) * np.array([0.5, 1.0, 1.0, 0.5])
    mask = _blob(pose)
    path = midline.skeleton_path(mask)
    widths = midline.widths_along(mask, path)
    head = path[0] if midline.head_vote(path, widths) > 0 else path[-1]
    snout = VIEW.project(joint_positions(pose[None], 0.1)[0, 0])
    tail_tip = VIEW.project(joint_positions(pose[None], 0.1)[0, -1])
    # The chosen end lies at the snout (within a few pixels of 120), not at the tail.
    assert np.linalg.norm(head - snout) < 6
    assert np.linalg.norm(head - tail_tip) > 60


def test_motion_outvotes_a_blob_of_even_width():
    # A capsule has no wider end: only the motion (towards path[-1]) decides.
    mask = np.zeros((60, 200), np.uint8)
    mask[25:35, 20:180] = 1
    path = midline.skeleton_path(mask)
    widths = midline.widths_along(mask, path)
    towards_end = (path[-1] - path[0]) / np.linalg.norm(path[-1] - path[0]) * 20
    assert midline.head_vote(path, widths, towards_end) < 0
    assert midline.head_vote(path, widths, -towards_end) > 0


def test_the_skeleton_path_spans_the_blob_tip_to_tip():
    mask = np.zeros((60, 200), np.uint8)
    mask[25:35, 20:180] = 1  # 160 pixels long
    path = midline.skeleton_path(mask)
    assert abs(midline.arc_length(path)[-1] - 160) < 3


def test_the_pose_read_off_a_model_midline_is_the_pose():
    pose = np.array([0.01, 0.1, -0.02, 0.7, 0.0, *np.radians([10.0, -8.0, 15.0, 20.0])])
    joints = joint_positions(pose[None], 0.1)[0]
    read = midline.pose_from_midline(joints[:, [0, 2]], 0.1, gy=0.1)
    np.testing.assert_allclose(read, pose, atol=1e-9)
