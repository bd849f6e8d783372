"""The window's simulation without a window: fish come and go, the clock drives the frames,
the pose log follows the fish by their session ids."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.app.simulation import Simulation
from aquarium.motion.synthetic_library import read_default_library
from aquarium.pose import read_poses, track_by_fish


@pytest.fixture(scope="module")
def library():
    return read_default_library()


def test_added_and_removed_fish_do_not_restart_the_others(library):
    # The others keep their placed segments: until each one's segment ends it moves exactly as
    # it would have without the change (then it may choose otherwise, to keep clear of the
    # newcomers: avoidance), and no fish jumps.
    alone = Simulation(library, 4, seed=3)
    changed = Simulation(library, 4, seed=3)
    for _ in range(20):
        alone.step()
        changed.step()
    remaining = changed.scheduler._end_row - changed.scheduler._row  # frames left in segment
    changed.set_fish_count(9)
    assert changed.n_fish == 9 and list(changed.fish_ids) == list(range(9))
    for frame in range(int(remaining.max()) - 1):
        alone.step()
        changed.step()
        same = remaining - 1 > frame
        np.testing.assert_array_equal(changed.poses[:4][same], alone.poses[same])
    before = changed.poses[:2].copy()
    changed.set_fish_count(2)
    np.testing.assert_array_equal(changed.poses, before)
    changed.set_fish_count(3)  # a new fish gets a new id, never a removed one's
    assert list(changed.fish_ids) == [0, 1, 9]
    changed.step()
    step = np.linalg.norm(changed.poses[:2, :3] - before[:, :3], axis=1)
    assert np.all(step < 0.05)  # one frame's swim, not a restart elsewhere in the tank


def test_the_clock_drives_frames_at_the_librarys_rate(library):
    sim = Simulation(library, 2, seed=1)
    frames = sim.update(1.0)  # a long stall takes at most the clock's cap
    assert frames == sim.clock.max_steps
    total = sum(sim.update(1 / 60) for _ in range(60))  # one second at 60 draws a second
    assert total == pytest.approx(library.fps, abs=1)
    sim.clock.paused = True
    assert sim.update(1.0) == 0
    np.testing.assert_array_equal(sim.draw_poses(), sim.poses)


def test_drawn_poses_interpolate_between_the_last_two_frames(library):
    sim = Simulation(library, 3, seed=2)
    sim.step()
    before = sim.poses.copy()
    sim.step()
    after = sim.poses.copy()
    sim.clock.advance(0.5 / sim.clock.fps)  # half a frame into the next
    mid = sim.draw_poses()
    np.testing.assert_allclose(mid[:, :3], (before[:, :3] + after[:, :3]) / 2, atol=1e-12)


def test_the_pose_log_holds_every_fish_at_every_frame(library, tmp_path):
    sim = Simulation(library, 3, seed=5, record=True)
    for _ in range(10):
        sim.step()
    sim.set_fish_count(4)
    for _ in range(5):
        sim.step()
    path = tmp_path / "log.csv"
    assert sim.write_log(path) == 11 * 3 + 5 * 4
    frames = track_by_fish(read_poses(path), path)
    assert frames.shape == (16, 4, 9)
    assert np.isnan(frames[:11, 3]).all() and not np.isnan(frames[11:]).any()
    np.testing.assert_allclose(frames[-1], sim.poses, atol=1e-5)
