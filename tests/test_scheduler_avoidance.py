"""Avoidance: fish keep out of each other's planned frames, free and steered."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from motion_fixtures import queue_random_points

from aquarium.body.skeleton import joint_positions
from aquarium.motion.avoidance import Placements
from aquarium.motion.body_clearance import (
    HALF_WIDTH_BL,
    centreline_distance,
    overlap_fraction,
    overlapping_pairs,
)
from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.synthetic_library import read_default_library


@lru_cache(maxsize=1)
def default_graph():
    return build_graph(read_default_library())


def _overlap(avoidance: bool, frames: int, queue=None) -> float:
    # Choosing alone: the collision response has tests of its own.
    s = Scheduler(default_graph(), 10, seed=5, body_length=0.2, avoidance=avoidance,
                  response=False)
    if queue is not None:
        queue(s)
    poses = np.array([s.advance().copy() for _ in range(frames)])
    return overlap_fraction(poses, s.body_length)


def test_clearance_is_a_lower_bound_of_the_centreline_gap():
    # Without avoidance and the collision response (the plans not shaped by the test and swum
    # as placed), a fish that has just entered
    # a segment: its clearance against the others' plans, then the bodies as swum over the
    # frames where those plans are known. Capsules hold the centreline tubes, so the gap
    # between centrelines, less the two half-widths, is never below the clearance.
    s = Scheduler(default_graph(), 10, seed=2, body_length=0.2, avoidance=False,
                  response=False)
    from aquarium.motion.avoidance import Avoidance

    avoid = Avoidance(s.database, s.tank.lower, s.tank.size)
    checked = 0
    for _ in range(400):
        s.advance()
        fish = np.flatnonzero(s.frame == 1)
        if not len(fish):
            continue
        f = fish[:1]
        where = s.placements()
        known = (s._end_row - s._row).copy()
        others = np.array([[j for j in range(10) if j != f[0]]])
        gap = avoid.clearance(s.origin[f], s.cos[f], s.sin[f], s.scale[f], s.moves[f][:, None],
                              others, where, margin=np.array([1.0]))[0, 0]
        if not np.isfinite(gap) or gap < 0:
            continue
        length = int(s.database.length[s.segment[f[0]]])
        probe = Scheduler(default_graph(), 10, seed=2, body_length=0.2, avoidance=False,
                          response=False)
        for name in ("segment", "flip", "_y_scale", "frame", "origin", "heading", "cos", "sin",
                     "next_origin", "next_heading", "_row", "_end_row", "_keys", "_draws"):
            setattr(probe, name, getattr(s, name).copy())
        poses = [s.poses.copy()]
        for _ in range(length - 2):
            poses.append(probe.advance().copy())
        for m, p in enumerate(poses):
            j = others[0][m < known[others[0]]]
            joints = joint_positions(p, s.body_length)
            d = centreline_distance(np.repeat(joints[f], len(j), 0), joints[j])
            assert np.all(d - 2 * HALF_WIDTH_BL * 0.2 >= gap - 1e-9)
        checked += 1
        if checked >= 5:
            break
    assert checked >= 3


def test_free_fish_overlap_less_with_avoidance():
    # Avoidance only chooses among the moves the tank rule allows, and a fish already beside
    # another when it chooses may have none that keeps clear (test below), so it lowers
    # overlap without ending it: the direction is what holds whatever the crowd.
    alone, avoiding = _overlap(False, 900), _overlap(True, 900)
    assert alone > 0.01
    assert avoiding < alone


def test_avoidance_holds_while_fish_seek_their_own_points():
    alone = _overlap(False, 900, queue_random_points)
    avoiding = _overlap(True, 900, queue_random_points)
    assert avoiding < alone


def test_overlaps_begin_only_where_the_later_chooser_had_no_clear_move():
    # Plans are committed when chosen, so two bodies can come to overlap only during a move
    # that was not clear of the other's plan when it was chosen (capsules hold the bodies, see
    # the lower-bound test above). Fish that chose in the same frame did not see each other's
    # new plans, and the first segments are placed with a bounded number of start tries, so
    # those onsets are left out. 10 fish: every other fish is a neighbour. Without the
    # collision response, which moves committed plans.
    s = Scheduler(default_graph(), 10, seed=5, body_length=0.2, response=False)
    avoid = s.avoidance
    clear_at_choice = np.zeros(10, dtype=bool)
    previous: set[tuple[int, int]] = set()
    checked = 0
    for _ in range(900):
        s.advance()
        chose = np.flatnonzero(s.frame == 1)
        if len(chose):
            where = s.placements()
            # As at the choice (the others' rows are those it compared its frame 1 + m with, m
            # frames on), where the plans of the fish choosing this frame were not known yet.
            hidden = Placements(where.origin, where.cos, where.sin, where.scale, where.flip,
                                np.where(s.frame == 1, where.end_row, where.row),
                                where.end_row)
            others = np.array([[j if j != f else -1 for j in range(10)] for f in chose])
            gap = avoid.clearance(s.origin[chose], s.cos[chose], s.sin[chose], s.scale[chose],
                                  s.moves[chose][:, None], others, hidden)[:, 0]
            clear_at_choice[chose] = gap >= 0
        start = s.frame_index - s.frame
        pairs = {tuple(p) for p in overlapping_pairs(s.poses, s.body_length)}
        for i, j in pairs - previous:
            if start[i] == start[j] or min(start[i], start[j]) <= 0:
                continue
            later = i if start[i] > start[j] else j
            assert not clear_at_choice[later]
            checked += 1
        previous = pairs
    assert checked >= 3


def test_fish_start_clear_of_each_other():
    # 30 fish of 0.2 m fill a few per cent of the default tank: there is room for every start
    # pose to be clear (before the first pose was tested, 3 of these 8 seeds began with a pair
    # inside each other).
    for seed in range(8):
        s = Scheduler(default_graph(), 30, seed=seed, body_length=0.2)
        assert len(overlapping_pairs(s.poses, s.body_length)) == 0, seed


def _blocked_and_clear(s, f):
    """A move of fish ``f`` that its neighbours' plans block and one they leave clear with
    room (its clearance against them, found as the scheduler finds it), or None."""
    from aquarium.motion.scheduler import COMFORT_BL

    fish, moves = np.array([f]), np.arange(2 * s.database.n_segments)
    where = s.placements()
    near = s.avoidance.neighbours(fish, where, s.poses[:, :3], s.frame_index,
                                  s.database.max_step)
    comfort = COMFORT_BL * s.body_length[fish]
    gap = s.avoidance.clearance(s.origin[fish], s.cos[fish], s.sin[fish], s.scale[fish],
                                moves[None], near, where, comfort)[0]
    if not (np.any(gap < comfort) and np.any(gap >= comfort)):
        return None
    return moves[gap < comfort][0], moves[gap >= comfort][0]


def test_a_blocked_chooser_in_a_crowd_takes_its_clear_candidate():
    # Beyond ALL_PAIRS_MAX fish, choosers are tested on a budget and a blocked one searches no
    # further moves, but of the candidates it has it takes the first that keeps clear with room
    # (before, a crowd's test was computed and its answer dropped).
    from aquarium.motion.avoidance import ALL_PAIRS_MAX
    from aquarium.motion.scheduler import CROWD_EVERY

    k = ALL_PAIRS_MAX + 20
    s = Scheduler(default_graph(), k, seed=4, body_length=0.2, response=False)
    checked = 0
    for _ in range(120):
        s.advance()
        if s.frame_index % CROWD_EVERY:
            continue
        for f in np.flatnonzero(s.frame == 1)[:3]:
            found = _blocked_and_clear(s, f)
            if found is None:
                continue
            blocked, clear = found
            s._crowd_tested = -1
            chosen = s._clearest(np.array([f]), np.array([[blocked, clear]]))
            assert chosen[0] == clear
            checked += 1
    assert checked >= 3


def test_a_crowd_tests_a_budget_of_its_choosers_when_more_choose_at_once():
    # With more choosers in one frame than CHOOSER_BUDGET (crowds of hundreds or thousands),
    # a hashed share of CHOOSER_BUDGET is tested and up to BLOCKED_BUDGET of those, blocked,
    # take a clear candidate (before, the budgeted share was handed to the crowd's once-a-frame
    # gate again, which had just closed, so no chooser in such a frame was ever tested).
    from aquarium.motion.avoidance import ALL_PAIRS_MAX
    from aquarium.motion.scheduler import BLOCKED_BUDGET, CHOOSER_BUDGET, CROWD_EVERY

    s = Scheduler(default_graph(), ALL_PAIRS_MAX + 60, seed=4, body_length=0.2, response=False)
    for _ in range(300):
        s.advance()
        if s.frame_index % CROWD_EVERY:
            continue
        pairs = [(f, *found) for f in range(s.n_fish)
                 if (found := _blocked_and_clear(s, f)) is not None]
        if len(pairs) > CHOOSER_BUDGET:
            break
    else:
        raise AssertionError("no frame had enough choosers with a blocked and a clear move")
    fish = np.array([p[0] for p in pairs])
    candidates = np.array([[p[1], p[2]] for p in pairs])
    s._crowd_tested = -1
    chosen = s._clearest(fish, candidates)
    # Every tested chooser is blocked on its first candidate, so exactly BLOCKED_BUDGET switch.
    assert np.sum(chosen == candidates[:, 1]) == BLOCKED_BUDGET
    assert np.all((chosen == candidates[:, 0]) | (chosen == candidates[:, 1]))
