"""Avoidance: fish keep out of each other's planned frames, free and steered."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from aquarium.body.skeleton import joint_positions
from aquarium.motion.body_clearance import HALF_WIDTH_BL, centreline_distance, overlap_fraction
from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.synthetic_library import read_default_library


@lru_cache(maxsize=1)
def default_graph():
    return build_graph(read_default_library())


def _overlap(avoidance: bool, frames: int, queue=None) -> float:
    s = Scheduler(default_graph(), 10, seed=5, body_length=0.2, avoidance=avoidance)
    if queue is not None:
        queue(s)
    poses = np.array([s.advance().copy() for _ in range(frames)])
    return overlap_fraction(poses, s.body_length)


def test_clearance_is_a_lower_bound_of_the_centreline_gap():
    # Without avoidance (so the plans are not shaped by the test), a fish that has just entered
    # a segment: its clearance against the others' plans, then the bodies as swum over the
    # frames where those plans are known. Capsules hold the centreline tubes, so the gap
    # between centrelines, less the two half-widths, is never below the clearance.
    s = Scheduler(default_graph(), 10, seed=2, body_length=0.2, avoidance=False)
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
        probe = Scheduler(default_graph(), 10, seed=2, body_length=0.2, avoidance=False)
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


def test_free_fish_overlap_far_less_with_avoidance():
    # Without avoidance about 3 % of the pair-frames of 10 fish of 0.2 m overlap in this tank;
    # avoidance removes most contacts, so it must at least halve that.
    alone, avoiding = _overlap(False, 900), _overlap(True, 900)
    assert alone > 0.01
    assert avoiding < 0.5 * alone


def test_avoidance_holds_while_fish_seek_their_own_points():
    rng = np.random.default_rng(12)

    def queue(s):
        for fish in range(s.n_fish):
            for point in rng.uniform(s.lower[fish], s.upper[fish], (3, 3)):
                s.queue_point(fish, point)

    alone, avoiding = _overlap(False, 900, queue), _overlap(True, 900, queue)
    assert avoiding < 0.5 * alone
