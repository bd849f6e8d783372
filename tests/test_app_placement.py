"""Placement plane, refusals, the fixed-step clock, pose history and the pose log."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.app.clock import FixedClock
from aquarium.app.history import PoseHistory
from aquarium.app.placement import PlacementPlane, refusal
from aquarium.app.pose_log import PoseLog
from aquarium.pose import read_poses
from aquarium.tank import DEFAULT_TANK


def test_a_ray_meets_the_horizontal_plane_at_its_height():
    plane = PlacementPlane.for_view("perspective", plane_y=0.2, plane_z=0.0)
    origin = np.array([0.1, 1.0, 0.5])
    direction = np.array([0.2, -0.8, -0.4])
    direction /= np.linalg.norm(direction)
    point = plane.intersect(origin, direction)
    assert point[1] == pytest.approx(0.2)
    # The point lies on the ray: the same direction from the origin.
    np.testing.assert_allclose((point - origin) / np.linalg.norm(point - origin), direction)


def test_the_front_view_places_on_a_vertical_plane():
    plane = PlacementPlane.for_view("front", plane_y=0.2, plane_z=-0.05)
    point = plane.intersect(np.array([0.1, 0.3, 1.2]), np.array([0.0, 0.0, -1.0]))
    np.testing.assert_allclose(point, [0.1, 0.3, -0.05])


def test_parallel_rays_and_planes_behind_the_eye_give_no_point():
    plane = PlacementPlane(1, 0.2)
    assert plane.intersect(np.zeros(3), np.array([1.0, 0.0, 0.0])) is None
    assert plane.intersect(np.array([0.0, 0.1, 0.0]), np.array([0.0, -1.0, 0.0])) is None


def test_the_grid_lies_on_the_plane_inside_the_tank():
    lines = PlacementPlane(1, 0.17).grid(DEFAULT_TANK, spacing=0.1)
    assert lines.shape[1:] == (2, 3)
    np.testing.assert_allclose(lines[..., 1], 0.17)
    assert DEFAULT_TANK.contains(lines.reshape(-1, 3), margin=-1e-9).all()
    # x lines every 0.1 m over the width (-0.4..0.4) and z lines over the depth (-0.2..0.2).
    assert len(lines) == 9 + 5


def test_points_outside_the_swimmable_box_are_refused_by_axis():
    lower, upper = np.array([-0.4, 0.05, -0.17]), np.array([0.4, 0.4, 0.17])
    assert refusal(np.array([0.0, 0.2, 0.0]), lower, upper) is None
    message = refusal(np.array([0.0, 0.2, 0.19]), lower, upper)
    assert "z = +0.190" in message and "above" in message
    assert "y = +0.010" in refusal(np.array([0.0, 0.01, 0.0]), lower, upper)


def test_the_clock_takes_whole_frames_and_keeps_the_remainder():
    clock = FixedClock(fps=30.0)
    assert clock.advance(1 / 60) == 0
    assert clock.fraction == pytest.approx(0.5)
    assert clock.advance(1 / 60) == 1
    assert clock.advance(0.11) == 3  # 3.3 frames
    assert clock.fraction == pytest.approx(0.3)
    assert clock.frames == 4


def test_time_scale_pause_single_step_and_the_stall_cap():
    clock = FixedClock(fps=30.0, time_scale=0.5)
    assert clock.advance(0.2) == 3
    clock.paused = True
    assert clock.advance(10.0) == 0
    clock.request_step()
    assert clock.advance(0.0) == 1
    clock.paused, clock.time_scale = False, 1.0
    assert clock.advance(2.0) == clock.max_steps  # a 2 s stall does not become 60 frames
    assert clock.dropped_s == pytest.approx(2.0 - clock.max_steps / 30.0)
    with pytest.raises(ValueError):
        clock.advance(-1.0)


def test_history_keeps_the_last_frames_of_each_fish(rng):
    history = PoseHistory(capacity=5, n_fish=2)
    frames = rng.normal(size=(8, 2, 9))
    for poses in frames:
        history.append(poses)
    np.testing.assert_array_equal(history.fish(1), frames[3:, 1])
    history.add_fish(1)
    assert np.isnan(history.fish(2)).all()
    history.remove_fish(np.array([0]))
    np.testing.assert_array_equal(history.fish(0), frames[3:, 1])


def test_the_pose_log_reads_back_with_fish_segments_and_targets(tmp_path, rng):
    log = PoseLog(fps=25.0)
    frames = [rng.normal(size=(2, 9)) * [1, 1, 1, 0.5, 0.2, 0.1, 0.1, 0.1, 0.1],
              rng.normal(size=(3, 9)) * [1, 1, 1, 0.5, 0.2, 0.1, 0.1, 0.1, 0.1]]
    targets = [np.array([[np.nan] * 3, [0.1, 0.2, 0.3]]),
               np.array([[np.nan] * 3, [0.1, 0.2, 0.3], [np.nan] * 3])]
    log.append(0, np.array([0, 1]), frames[0], np.array([4, 5]), np.array(["a", "b"]),
               targets[0])
    log.append(1, np.array([0, 1, 2]), frames[1], np.array([4, 6, 7]),
               np.array(["a", "c", "d"]), targets[1])
    path = tmp_path / "log.csv"
    assert log.write(path) == 5
    track = read_poses(path)
    np.testing.assert_array_equal(track.frame, [0, 0, 1, 1, 1])
    np.testing.assert_allclose(track.poses, np.concatenate(frames), atol=1e-5)
    assert list(track.extra["fish"]) == ["0", "1", "0", "1", "2"]
    assert list(track.extra["label"]) == ["a", "b", "a", "c", "d"]
    assert list(track.extra["target_x"]) == ["", "0.100000", "", "0.100000", ""]
    np.testing.assert_allclose(track.time_s, [0, 0, 0.04, 0.04, 0.04])
