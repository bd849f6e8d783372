"""Steering: both planners reach every control point; lookahead needs fewer frames."""

from __future__ import annotations

import numpy as np
from motion_fixtures import CONTROL_SETS, START, constructed_library, frames_to_visit

from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler import Scheduler

GRAPH = build_graph(constructed_library())


def _visit(planner):
    total, positions = 0, []
    for i, points in enumerate(CONTROL_SETS):
        s = Scheduler(GRAPH, 1, seed=10 + i, start=START)
        n = frames_to_visit(s, points, planner)
        assert s.target[0] == -1, f"{planner} did not reach every point of set {i}"
        total += n
        positions.append(s.poses[0, :3])
    return total


def test_both_planners_reach_every_point_and_lookahead_is_faster():
    greedy = _visit("greedy")
    lookahead = _visit("lookahead")
    assert lookahead <= 0.8 * greedy


def test_target_advances_only_within_the_radius():
    s = Scheduler(GRAPH, 1, seed=2, start=START)
    points = CONTROL_SETS[2]
    s.set_control_points(points, 0.05, "lookahead")
    last = s.target[0]
    for _ in range(3000):
        s.advance()
        if s.target[0] != last:
            reached = points[last]
            assert np.linalg.norm(s.poses[0, :3] - reached) <= 0.05
            last = s.target[0]
        if last < 0:
            break
    assert last == -1


def test_greedy_scores_the_end_point_as_the_paper_does():
    from aquarium.motion.scheduler_tank import end_state
    from aquarium.motion.steering import PlanRequest, Steering

    s = Scheduler(GRAPH, 1, seed=6, start=START)
    target = np.array([[0.3, 0.2, 0.1]])
    state = s.database.move_end_state(s.moves)
    request = PlanRequest(start=s.next_origin.copy(), heading=s.next_heading.copy(), state=state,
                          target=target, scale=s.scale.copy(), lower=s.lower.copy(),
                          upper=s.upper.copy(), stalled=np.zeros(1, dtype=bool))
    plan = Steering(s.rule, 0.05, "greedy").plan(request)
    moves = plan.moves[0]
    real = np.isfinite(plan.score[0])
    assert real.sum() >= 2
    end, _ = end_state(s.database, np.repeat(request.start, real.sum(), 0),
                       np.repeat(request.heading, real.sum()), moves[real],
                       np.repeat(s.scale, real.sum()))
    np.testing.assert_allclose(plan.score[0, real], np.linalg.norm(end - target, axis=1),
                               atol=1e-12)
