"""Glass pushes: bodies through the tank's walls are pushed back inside, at most a step a frame."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from aquarium.body.skeleton import joint_positions
from aquarium.motion.body_clearance import HALF_WIDTH_BL
from aquarium.motion.glass_push import glass_pushes
from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.synthetic_library import read_default_library
from aquarium.pose import POSITION, RY, wrap_angle
from aquarium.tank import DEFAULT_TANK

LENGTH = 0.2


@lru_cache(maxsize=1)
def default_graph():
    return build_graph(read_default_library())


def _through(frames: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """(F, K) m how far each fish's centreline (snout to the tail fin's base) reaches past the
    glass, the surface or the floor in frames (F, K, 9); 0 where it is inside."""
    f, k = frames.shape[:2]
    joints = joint_positions(frames.reshape(-1, 9), np.tile(lengths, f)).reshape(f, k, -1, 3)
    out = np.maximum(DEFAULT_TANK.lower - joints, joints - DEFAULT_TANK.upper)
    return np.maximum(out, 0.0).max(axis=(2, 3))


def test_the_deepest_excess_is_cleared_by_its_frame_at_most_a_step_a_frame():
    # Three fish, six planned frames each, every capsule end at the tank's centre but for:
    # fish 0 whose tail is 4 mm past the skin inside the +x glass now, fish 1 whose snout
    # dips 8 mm past the floor's skin three frames ahead, fish 2 whose plan leaves the tank
    # only past its end (frames the plan does not know), and fish 3 through the -z glass by
    # 5 cm now, more than a step.
    lengths = np.full(4, LENGTH)
    skin = HALF_WIDTH_BL * LENGTH
    lower, upper = DEFAULT_TANK.lower, DEFAULT_TANK.upper
    caps = np.broadcast_to(DEFAULT_TANK.centre, (4, 6, 3, 3)).copy()
    valid = np.ones((4, 6), dtype=bool)
    caps[0, 0, 2, 0] = upper[0] - skin + 0.004
    caps[1, 3, 0, 1] = lower[1] + skin - 0.008
    caps[2, 4:, 2, 0] = upper[0] + 0.1
    valid[2, 4:] = False
    caps[3, 0, 2, 2] = lower[2] + skin - 0.05
    step = np.full(4, 0.01)
    shift, through = glass_pushes(caps, valid, lengths, step, DEFAULT_TANK)
    np.testing.assert_allclose(shift[0], [-0.004, 0.0, 0.0], atol=1e-15)
    # Cleared by frame 3 at the same rate from now: a quarter of the excess this frame.
    np.testing.assert_allclose(shift[1], [0.0, 0.008 / 4, 0.0], atol=1e-15)
    np.testing.assert_array_equal(shift[2], 0.0)
    np.testing.assert_allclose(shift[3], [0.0, 0.0, 0.01], atol=1e-15)
    assert through.tolist() == [True, False, False, True]


def test_a_fish_turned_from_the_glass_takes_its_tail_off_it():
    # One fish with G 5 % of a body length inside the +x face of its box (the wall margin; on
    # the face the rule's conservative table allows no move), heading -x, away from the
    # glass, in a segment that turns little: its tail fin's base, 5/7 of a body length
    # behind G, is far through the glass. Pushed in by at most one of the library's largest
    # steps a frame (beside its own swimming away), it is inside once those steps cover the
    # excess and the skin; every frame G moves by at most a step and the push.
    s = Scheduler(default_graph(), 1, seed=1, body_length=LENGTH, avoidance=False)
    db = s.database
    s.heading[:] = np.pi
    s.cos[:], s.sin[:] = -1.0, 0.0
    s.origin[0] = [s.upper[0, 0] - 0.05 * LENGTH, DEFAULT_TANK.centre[1], 0.0]
    # Of the moves the tank rule allows there (so that pushes have room to use), the one that
    # turns least.
    first, last = db.offset, db.offset + db.length - 1
    turn = np.abs(wrap_angle(db.poses[last, RY] - db.poses[first, RY]))
    moves = np.repeat(2 * np.argsort(turn, kind="stable"), 2) + np.tile([0, 1], len(turn))
    allowed = moves[s._candidates_allowed(np.array([0]), moves[None])[0]]
    s._enter(np.array([0]), allowed[:1], first_frame=0)
    s._update_pose()
    start = _through(s.poses[None], s.body_length)[0, 0]
    assert start > 0.3 * LENGTH
    step = db.max_step * s.scale[0]
    frames = int(np.ceil((start + HALF_WIDTH_BL * LENGTH) / step))
    shown = s.poses.copy()
    poses = np.array([s.advance().copy() for _ in range(frames)])
    assert _through(poses[-1:], s.body_length)[0, 0] == 0.0
    g = np.concatenate([shown[None], poses])[..., POSITION]
    moves = np.linalg.norm(np.diff(g, axis=0), axis=-1)
    assert moves.max() <= (step + s.response.largest_push(s.scale)[0]) * (1 + 1e-9)


def test_bodies_leave_the_glass_far_less_than_without_the_pushes():
    # Ten fish of 0.2 m for 30 s: without pushes a fish turning from a wall swings its tail
    # through the glass (the tank rule keeps G, 5/7 of a body ahead of the tail's base, only
    # 0.3 body lengths off it); the pushes keep all but a few of those frames inside.
    def run(response):
        s = Scheduler(default_graph(), 10, seed=5, body_length=LENGTH, response=response)
        return s, np.array([s.advance().copy() for _ in range(900)])

    s, alone = run(False)
    _, pushed = run(True)
    outside_alone = np.mean(_through(alone, s.body_length) > 0)
    outside_pushed = np.mean(_through(pushed, s.body_length) > 0)
    assert outside_alone > 0.01
    assert outside_pushed < outside_alone / 10
