"""MotionSource: the scheduler, the swimmer and a recorded poses.csv behind one interface."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from motion_fixtures import constructed_library

from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.source import MotionSource, RecordedMotion, ScheduledMotion, SwimmerMotion
from aquarium.pose import write_poses
from aquarium.swimmer.swimmer import Swimmer


def test_scheduled_motion_steps_its_scheduler():
    graph = build_graph(constructed_library())
    source = ScheduledMotion(Scheduler(graph, 3, seed=2))
    reference = Scheduler(graph, 3, seed=2)
    assert isinstance(source, MotionSource)
    assert source.n_fish == 3 and source.fps == graph.library.fps
    np.testing.assert_allclose(source.lengths, graph.library.body_length_m)
    for _ in range(50):
        np.testing.assert_array_equal(source.step(), reference.advance())
    np.testing.assert_array_equal(source.segment_ids, reference.segment_ids)
    np.testing.assert_array_equal(source.labels, reference.labels)


def test_swimmer_motion_has_no_segments():
    source = SwimmerMotion(Swimmer(2, seed=1, fps=25.0))
    reference = Swimmer(2, seed=1, fps=25.0)
    assert isinstance(source, MotionSource) and source.fps == 25.0
    np.testing.assert_array_equal(source.step(), reference.step())
    assert source.segment_ids is None and source.labels is None


def test_recorded_motion_plays_a_poses_file_then_holds_the_last_frame(tmp_path: Path):
    rng = np.random.default_rng(3)
    frames = rng.uniform(-0.2, 0.2, (4, 2, 9))
    path = tmp_path / "poses.csv"
    write_poses(path, frames.reshape(-1, 9), fps=20.0, frame=np.repeat(np.arange(4), 2),
                extra={"fish": np.tile(np.arange(2), 4)})
    source = RecordedMotion.read(path, 0.2)
    assert isinstance(source, MotionSource)
    assert (source.n_fish, source.n_frames) == (2, 4)
    np.testing.assert_allclose(source.fps, 20.0)
    played = np.array([source.step().copy() for _ in range(6)])
    # The file keeps 6 decimals of metres and 4 of degrees.
    np.testing.assert_allclose(played[:4], frames, atol=1e-4)
    np.testing.assert_array_equal(played[4], played[3])
    np.testing.assert_array_equal(played[5], played[3])
