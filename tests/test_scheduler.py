"""Scheduler: continuity at joints, inside the tank, bin rule, determinism, retargeting."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from motion_fixtures import constructed_library

from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler import Scheduler
from aquarium.pose import wrap_angle
from aquarium.tank import Tank

GRAPH = build_graph(constructed_library())


def _run(seed, n_fish=4, frames=400, **kw):
    s = Scheduler(GRAPH, n_fish, seed=seed, **kw)
    poses, ids, seg, frame = [s.poses.copy()], [s.segment_ids.copy()], [s.segment.copy()], [
        s.frame.copy()]
    for _ in range(frames):
        poses.append(s.advance().copy())
        ids.append(s.segment_ids.copy())
        seg.append(s.segment.copy())
        frame.append(s.frame.copy())
    return s, np.array(poses), np.array(ids), np.array(seg), np.array(frame)


@settings(max_examples=20, deadline=None, derandomize=True, database=None)
@given(seed=st.integers(0, 10_000), size=st.sampled_from([(0.9, 0.45, 0.45), (0.6, 0.3, 0.4)]))
def test_continuous_inside_tank_and_bin_rule(seed, size):
    tank = Tank(*size)
    s, poses, ids, seg, frame = _run(seed, tank=tank)
    db = s.database
    assert tank.contains(poses[..., :3]).all()
    steps = np.linalg.norm(np.diff(poses[..., :3], axis=0), axis=-1)
    # Pushes (off the glass, apart) move a pose at most their largest push more than a step.
    assert steps.max() <= (db.max_step + s.response.largest_push(s.scale).max()) * 1.000001
    assert np.abs(wrap_angle(np.diff(poses[..., 3], axis=0))).max() < 0.2
    changed = seg[1:] != seg[:-1]
    # A new segment starts at its second frame: the shared pose is not repeated.
    assert np.all(frame[1:][changed] == 1)
    assert np.all(steps[changed] > 0)
    prev, nxt = seg[:-1][changed], seg[1:][changed]
    assert np.all(db.end_bin[prev] == db.begin_bin[nxt])


def test_same_seed_same_output():
    a = _run(7)[1]
    b = _run(7)[1]
    c = _run(8)[1]
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_joint_pose_is_last_pose_of_previous_segment_placed():
    s = Scheduler(GRAPH, 1, seed=3)
    switches = 0
    for _ in range(300):
        before = s.poses.copy()
        s.advance()
        if s.frame[0] == 1:
            switches += 1
            # The new segment's first pose is placed exactly on the last shown pose.
            np.testing.assert_allclose(s.origin[0], before[0, :3], atol=1e-12)
            assert abs(wrap_angle(s.heading[0] - before[0, 3])) < 1e-9
    assert switches >= 5


def test_doubling_body_length_doubles_displacement():
    lengths = np.array([0.1, 0.2])
    # Both start at one point: without the collision response, which would part them.
    s = Scheduler(GRAPH, 2, seed=5, start=[0.0, 0.2, 0.0], body_length=lengths, response=False)
    # Force the same plan: same segment and heading for both, then compare per-frame steps.
    s.segment[:] = s.segment[0]
    s.frame[:] = 0
    s.heading[:] = s.heading[0]
    s.cos[:], s.sin[:] = np.cos(s.heading), np.sin(s.heading)
    s._enter(np.arange(2), s.segment.copy(), first_frame=0)
    s._update_pose()
    p0 = s.poses.copy()
    n = int(s.database.length[s.segment[0]]) - 1
    for _ in range(n):
        s.advance()
    d = s.poses[:, :3] - p0[:, :3]
    np.testing.assert_allclose(d[1], 2 * d[0], rtol=1e-9, atol=1e-12)
    assert np.linalg.norm(d[0]) > 0.01
