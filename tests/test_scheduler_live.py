"""The scheduler as the live app drives it: fish added and removed while the others go on,
per-fish control-point queues, and the planner's typed view."""

from __future__ import annotations

import numpy as np
import pytest
from motion_fixtures import constructed_library

from aquarium.errors import AquariumError
from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.steering import PlanRequest

GRAPH = build_graph(constructed_library())


def _poses(s: Scheduler, frames: int) -> np.ndarray:
    """(frames, K, 9) poses of the next ``frames`` advances."""
    return np.array([s.advance().copy() for _ in range(frames)])


def test_adding_fish_leaves_the_others_as_they_would_have_been():
    # Without avoidance a fish never looks at the others, so it goes on exactly as it would
    # have; with avoidance see the next test.
    grown = Scheduler(GRAPH, 4, seed=3, avoidance=False)
    before = _poses(grown, 100)
    new = grown.add_fish(2)
    np.testing.assert_array_equal(new, [4, 5])
    after = _poses(grown, 200)
    alone = _poses(Scheduler(GRAPH, 4, seed=3, avoidance=False), 300)
    np.testing.assert_array_equal(before, alone[:100])
    np.testing.assert_array_equal(after[:, :4], alone[100:])
    # The added fish start as fish 4 and 5 of a six-fish scheduler started at the same seed:
    # each fish's randomness is its own.
    six = Scheduler(GRAPH, 6, seed=3, avoidance=False)
    np.testing.assert_array_equal(grown.poses.shape, (6, 9))
    np.testing.assert_array_equal(after[:, 4:], _poses(six, 200)[:, 4:])


def test_with_avoidance_added_fish_leave_the_planned_frames_alone():
    # The others' placed segments are kept: until each one's segment ends it moves exactly as
    # without the newcomers (after that it may choose differently, to keep clear of them).
    grown = Scheduler(GRAPH, 5, seed=4)
    alone = Scheduler(GRAPH, 5, seed=4)
    for _ in range(90):
        grown.advance()
        alone.advance()
    remaining = grown._end_row - grown._row
    grown.add_fish(3)
    a, b = _poses(grown, int(remaining.max())), _poses(alone, int(remaining.max()))
    for fish, frames in enumerate(remaining):
        np.testing.assert_array_equal(a[: frames - 1, fish], b[: frames - 1, fish])


def test_removing_fish_compacts_and_the_rest_go_on_unchanged():
    s = Scheduler(GRAPH, 6, seed=8, avoidance=False)
    _poses(s, 120)
    s.remove_fish(np.array([1, 4]))
    assert s.n_fish == 4
    after = _poses(s, 200)
    full = _poses(Scheduler(GRAPH, 6, seed=8, avoidance=False), 320)
    np.testing.assert_array_equal(after, full[120:][:, [0, 2, 3, 5]])
    assert s.segment_ids.shape == s.labels.shape == (4,)


def test_added_fish_can_be_smaller_not_larger():
    s = Scheduler(GRAPH, 2, seed=1, body_length=0.1)
    new = s.add_fish(1, body_length=0.05)
    np.testing.assert_allclose(s.body_length, [0.1, 0.1, 0.05])
    poses = _poses(s, 300)
    g = poses[:, new[0], :3]
    assert np.all((g >= s.lower[new[0]] - 1e-9) & (g <= s.upper[new[0]] + 1e-9))
    with pytest.raises(AquariumError, match="up to 0.1 m"):
        s.add_fish(1, body_length=0.2)


def test_point_outside_the_swimmable_space_is_refused_not_moved():
    s = Scheduler(GRAPH, 2, seed=1)
    s.queue_point(0, [0.0, 0.2, 0.0])
    # Inside the tank but closer to the floor than the wall margin (0.3 body lengths).
    low = [0.0, 0.5 * s.lower[0, 1], 0.0]
    with pytest.raises(AquariumError) as err:
        s.queue_point(0, low)
    message = str(err.value)
    assert "\n" not in message and "swimmable space of fish 0" in message
    np.testing.assert_array_equal(s.queued_points(0), [[0.0, 0.2, 0.0]])
    with pytest.raises(AquariumError, match="no such fish"):
        s.queue_point(5, [0.0, 0.2, 0.0])


def test_queue_edits():
    s = Scheduler(GRAPH, 3, seed=2)
    assert np.isnan(s.targets).all()
    s.queue_point(1, [0.1, 0.2, 0.0])
    s.queue_point(1, [-0.1, 0.25, 0.05])
    np.testing.assert_array_equal(s.queued_points(1), [[0.1, 0.2, 0.0], [-0.1, 0.25, 0.05]])
    np.testing.assert_array_equal(s.targets[1], [0.1, 0.2, 0.0])
    assert np.isnan(s.targets[[0, 2]]).all()
    s.remove_last_point(1)
    np.testing.assert_array_equal(s.queued_points(1), [[0.1, 0.2, 0.0]])
    s.remove_last_point(1)
    assert s.queued_points(1).shape == (0, 3) and np.isnan(s.targets[1]).all()
    s.remove_last_point(1)  # an empty queue stays empty
    s.queue_point(2, [0.2, 0.2, 0.1])
    s.clear_points(2)
    assert np.isnan(s.targets).all()


def test_each_fish_visits_its_own_queue_in_order_then_swims_freely():
    s = Scheduler(GRAPH, 4, seed=5, start=[0.0, 0.2, 0.0])
    queues = {
        0: np.array([[0.3, 0.2, 0.1], [-0.3, 0.15, -0.1]]),
        2: np.array([[-0.2, 0.25, 0.1]]),
    }
    for fish, points in queues.items():
        for point in points:
            s.queue_point(fish, point)
    reached = {fish: [] for fish in queues}
    previous = s.targets
    for _ in range(6000):
        poses = s.advance()
        now = s.targets
        for fish in queues:
            if not np.array_equal(now[fish], previous[fish], equal_nan=True):
                # The target moved on only because G came within the radius of the old one.
                assert np.linalg.norm(poses[fish, :3] - previous[fish]) <= 0.05
                reached[fish].append(previous[fish])
        assert np.isnan(now[[1, 3]]).all()
        previous = now
        if np.isnan(now).all():
            break
    for fish, points in queues.items():
        np.testing.assert_array_equal(np.array(reached[fish]), points)
        assert s.queued_points(fish).shape == (0, 3)
    np.testing.assert_array_equal(s.target, [-1, -1, -1, -1])


def test_planner_reads_only_its_request_and_proposes_allowed_moves():
    s = Scheduler(GRAPH, 3, seed=4)
    fish = np.arange(3)
    state = s.database.move_end_state(s.moves)
    target = np.array([[0.3, 0.2, 0.1]] * 3)
    request = PlanRequest(
        start=s.next_origin.copy(), heading=s.next_heading.copy(), state=state, target=target,
        scale=s.scale.copy(), lower=s.lower.copy(), upper=s.upper.copy(),
        stalled=np.zeros(3, dtype=bool),
    )
    for planner in ("greedy", "lookahead"):
        s.steering = type(s.steering)(s.rule, 0.05, planner)
        plan = s.steering.plan(request)
        ok = s.rule.allowed(s.lower[fish, None].repeat(plan.moves.shape[1], 1).reshape(-1, 3),
                            s.upper[fish, None].repeat(plan.moves.shape[1], 1).reshape(-1, 3),
                            np.repeat(s.scale, plan.moves.shape[1]),
                            np.repeat(request.start, plan.moves.shape[1], axis=0),
                            np.repeat(request.heading, plan.moves.shape[1]),
                            plan.moves.reshape(-1)).reshape(plan.moves.shape)
        np.testing.assert_array_equal(np.isfinite(plan.score), ok)
        assert ok.any(axis=1).all()
