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


def _request_from(s, stalled):
    from aquarium.motion.steering import PlanRequest

    n = s.n_fish
    return PlanRequest(start=s.next_origin.copy(), heading=s.next_heading.copy(),
                       state=s.database.move_end_state(s.moves),
                       target=np.array([[0.3, 0.2, 0.1]] * n), scale=s.scale.copy(),
                       lower=s.lower.copy(), upper=s.upper.copy(), stalled=stalled)


def test_a_search_run_a_step_at_a_time_finds_the_plan_planning_at_once_finds():
    from aquarium.motion.steering import LOOKAHEAD_DEPTH, Steering

    s = Scheduler(GRAPH, 3, seed=4)
    for planner, stalled in (("lookahead", [False] * 3), ("lookahead", [False, True, False]),
                             ("greedy", [False] * 3)):
        steering = Steering(s.rule, 0.05, planner)
        request = _request_from(s, np.array(stalled))
        search = steering.search(request)
        steps = 0
        while search._plan is None:
            search.step()
            steps += 1
        plan = steering.plan(request)
        np.testing.assert_array_equal(search.result().moves, plan.moves)
        np.testing.assert_array_equal(search.result().score, plan.score)
        # The look-ahead's levels are the steps; other planners answer in one.
        if planner == "lookahead" and not any(stalled):
            assert steps == LOOKAHEAD_DEPTH + 1
        else:
            assert steps == 1


def test_seeking_fish_plan_ahead_and_choose_what_planning_at_the_end_chooses(monkeypatch):
    # Without pushes a segment's end is where it was placed, so a search run ahead answers the
    # request made at the end exactly: the walk is the one planning there makes, and the look-
    # ahead's levels have run over the frames before the end (no hitch where it ends).
    from aquarium.motion import steering

    def walk(plan_ahead: bool):
        s = Scheduler(GRAPH, 3, seed=8, avoidance=False, response=False)
        if not plan_ahead:
            monkeypatch.setattr(s, "_plan_ahead", lambda: None)
        for fish in range(3):
            for point in CONTROL_SETS[fish]:
                s.queue_point(fish, point)
        return np.array([s.advance().copy() for _ in range(600)]), s

    finished_before, left_at_end = [], []
    real_result = steering.Search.result

    def result(search):
        (finished_before if search._plan is not None else left_at_end).append(search)
        return real_result(search)

    monkeypatch.setattr(steering.Search, "result", result)
    ahead, s = walk(True)
    # Every segment of this library is longer than a search takes, so every search is done
    # before the segment it plans for ends.
    assert s.database.length.min() > steering.LOOKAHEAD_DEPTH + 1
    assert len(finished_before) >= 20 and not left_at_end
    monkeypatch.setattr(steering.Search, "result", real_result)
    at_end, _ = walk(False)
    np.testing.assert_array_equal(ahead, at_end)
