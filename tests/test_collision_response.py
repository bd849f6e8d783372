"""Collision response: pushes part bodies, shared by mass, limited, and poses stay continuous."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from motion_fixtures import queue_random_points

from aquarium.body.skeleton import joint_positions
from aquarium.motion.body_clearance import HALF_WIDTH_BL, centreline_distance, overlap_fraction
from aquarium.motion.collision_response import CLEARANCE_BL, PUSH_BL_PER_S
from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.synthetic_library import read_default_library, swum_library
from aquarium.pose import RY, wrap_angle

LENGTH = 0.2


@lru_cache(maxsize=1)
def default_graph():
    return build_graph(read_default_library())


def _least_gap(frames: np.ndarray, lengths: np.ndarray) -> float:
    """The least centreline distance over all pairs and frames (F, K, 9), in half-widths."""
    f, k = frames.shape[:2]
    joints = joint_positions(frames.reshape(-1, 9), np.tile(lengths, f)).reshape(f, k, -1, 3)
    i, j = np.triu_indices(k, 1)
    return float(centreline_distance(joints[:, i], joints[:, j]).min() / (HALF_WIDTH_BL * LENGTH))


def _run(response: bool, frames: int = 900, queue=None):
    s = Scheduler(default_graph(), 10, seed=5, body_length=LENGTH, response=response)
    if queue is not None:
        queue(s)
    return s, np.array([s.advance().copy() for _ in range(frames)])


def test_bodies_never_overlap_with_the_response():
    # Overlap is centrelines closer than two half-widths (body_clearance). Choosing alone lets
    # bodies pass through each other (centrelines within one half-width); pushing apart what
    # is, or is about to be, in contact keeps every pair apart at every frame.
    s, alone = _run(False)
    assert _least_gap(alone, s.body_length) < 1.0
    s, pushed = _run(True)
    assert _least_gap(pushed, s.body_length) >= 2.0


def test_bodies_stay_apart_while_fish_seek_their_points():
    s, frames = _run(True, queue=queue_random_points)
    # Points near the floor bring fish there, where the box stops a push downwards and the
    # fish above gives way only its share: they may brush, never pass through (centrelines
    # never within one half-width, where choosing alone lets them come).
    _, alone = _run(False, queue=queue_random_points)
    assert _least_gap(alone, s.body_length) < 1.0
    assert _least_gap(frames, s.body_length) >= 1.0
    assert overlap_fraction(frames, s.body_length) < overlap_fraction(alone, s.body_length) / 10
    # Pushed fish still reach their points (the pushes are small against the arrival radius).
    assert np.all(s.queues.visited >= 1)


def test_pushed_poses_are_continuous_and_headings_untouched():
    s, frames = _run(True)
    db = s.database
    steps = np.linalg.norm(np.diff(frames[..., :3], axis=0), axis=-1)
    largest = s.response.largest_push(s.scale)
    assert np.all(steps <= (db.max_step * s.scale + largest) * (1 + 1e-9))
    # Pushes move G alone: a heading turns no faster than the library's own frames do.
    turn = max(np.abs(np.diff(db.segment_poses(c)[:, RY])).max() for c in range(db.n_segments))
    assert np.abs(wrap_angle(np.diff(frames[..., RY], axis=0))).max() <= turn + 1e-9


def _side_by_side(lengths) -> Scheduler:
    """Two fish in one pose at one place, heading +x, the segment that turns least, one known
    frame (the one shown); the caller moves fish 1 aside."""
    s = Scheduler(default_graph(), 2, seed=1, body_length=lengths, avoidance=False)
    s.heading[:] = 0.0
    s.cos[:], s.sin[:] = 1.0, 0.0
    c = int(np.argmin(np.abs(s.database.poses[s.database.offset, RY])))
    s._enter(np.arange(2), np.array([2 * c, 2 * c]), first_frame=0)
    s._end_row[:] = s._row + 1
    s.origin[1] = s.origin[0]
    return s


def test_a_pair_is_parted_along_its_gap_and_the_bigger_fish_gives_way_less():
    # Two fish side by side, heading +x, closer than the clearance allows (one known frame,
    # the one shown); the smaller one is half as long.
    lengths = np.array([0.2, 0.1])
    s = _side_by_side(lengths)
    response = s.response
    where = s.placements()
    caps, pads = (a[:, 0] for a in response.plans(where, np.arange(2))[:2])
    # Fish 1 beside fish 0 along +z, its capsules' lowest z 5 mm above fish 0's highest:
    # inside the clearance (CLEARANCE_BL of the mean length, 9 mm), not yet overlapping.
    clear = CLEARANCE_BL * lengths.mean()
    apart = (caps[1, :, 2] - pads[1].max()).min() - (caps[0, :, 2] + pads[0].max()).max()
    s.origin[1] += [caps[0, 1, 0] - caps[1, 1, 0], 0.0, clear - 5e-3 - apart]
    fish, shift = response.pushes(s.placements(), s.origin, s.body_length, 0)
    assert sorted(fish.tolist()) == [0, 1]
    shift = shift[np.argsort(fish)]
    # Apart: fish 1 moves to +z off fish 0, fish 0 to -z.
    assert shift[1, 2] > 0 > shift[0, 2]
    # Shared inversely to mass (length cubed): the 0.1 m fish moves 8 times as far.
    np.testing.assert_allclose(np.linalg.norm(shift[1]) / np.linalg.norm(shift[0]), 8.0,
                               rtol=1e-6)
    # In contact, at most the largest push a frame; away from contact, the nudge limit.
    assert np.all(np.linalg.norm(shift, axis=1) <= response.largest_push(s.scale) + 1e-12)
    assert PUSH_BL_PER_S * lengths.min() / s.database.fps < response.largest_push(s.scale).min()


def test_a_fish_held_at_the_glass_leaves_its_neighbour_to_give_way_alone():
    # Two fish of one length side by side, bodies overlapping by 2.5 of the library's largest
    # steps (beyond the contact and exact passes' two steps for one fish alone); the bounds
    # hold fish 1 where it is (as the glass does). Fish 0 alone parts them, by at most the
    # largest push.
    s = _side_by_side(LENGTH)
    response = s.response
    s._update_pose()
    step = float(s.database.max_step * s.scale[0])
    touch = 2 * HALF_WIDTH_BL * LENGTH
    # The same pose side by side: the centrelines' distance is the offset along z.
    s.origin[1, 2] += touch - 2.5 * step
    s._update_pose()
    joints = joint_positions(s.poses, s.body_length)
    assert centreline_distance(joints[:1], joints[1:])[0] < touch - 2 * step

    def hold_fish_1(fish, contact):
        least, most = np.full((len(fish), 3), -1.0), np.full((len(fish), 3), 1.0)
        least[fish == 1] = most[fish == 1] = 0.0
        return least, most

    fish, shift = response.pushes(s.placements(), s.poses[:, :3], s.body_length, 0,
                                  hold_fish_1, s._centrelines)
    assert fish.tolist() == [0]
    assert np.linalg.norm(shift[0]) <= response.largest_push(s.scale[:1])[0] + 1e-12
    moved = joints.copy()
    moved[0] += shift[0]
    assert centreline_distance(moved[:1], moved[1:])[0] >= touch


def test_a_fish_squeezed_between_two_others_works_its_way_out():
    # 30 fish of 0.2 m, seed 6: at frame 986 one fish is pushed by a third onto one held on
    # the floor margin. Parting such a chain takes more passes than one pair does; the last
    # passes go on while each leaves the bodies less deep in each other, so no bodies
    # overlap in any frame.
    s = Scheduler(default_graph(), 30, seed=6, body_length=LENGTH)
    frames = np.array([s.advance().copy() for _ in range(1000)])
    assert overlap_fraction(frames, s.body_length) == 0.0


def test_a_third_fish_first_met_in_a_sweep_gives_way_too():
    # The benchmarks' other library (a swimmer track of seed 7), 30 fish of 0.2 m, seed 6: at
    # frame 704 a fish pushed off one neighbour is swept into a third that no first push had
    # moved. That fish's bounds used to be found for the first pushes alone, so it was held
    # where it was, and the squeeze left two pairs 2.5 mm into each other.
    s = Scheduler(build_graph(swum_library(seed=7)), 30, seed=6, body_length=LENGTH)
    frames = np.array([s.advance().copy() for _ in range(720)])
    assert overlap_fraction(frames, s.body_length) == 0.0
