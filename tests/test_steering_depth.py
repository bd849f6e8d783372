"""Fish seeking points above and below them climb and dive about as fast as the library can
(issue 9: points 0.2 m up took far longer than points at the fish's own depth).

The margin: no chain of moves climbs faster than the library's fastest climbing segment
(``c`` m a frame), so coming within the arrival radius ``r`` of the height of a point ``rise``
m up takes at least ``(rise - r) / c`` frames. A planner that chains the strong climbs loses
on that only the move that pitches the fish up into the steep pitch classes, where the strong
climbs are: one median move. (The horizontal offset, 0.2 m, is swum while climbing.) A planner
that ranks chains by one best climb rate for every state prefers the chains that end soonest,
near-level ones (see docs/DESIGN.md): measured on the seeds below, 117.6 frames against a
margin of 112.9; with the per-state climb table and six moves of look-ahead, 111.7.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from aquarium.motion.control_points import ARRIVE_RADIUS_M
from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.steering import STALL_FRAMES
from aquarium.motion.synthetic_library import read_default_library

RISE, OFFSET, FISH, LIMIT = 0.2, 0.2, 24, 1000
# Starts this far (m) inside the box horizontally: from the very corner no segment may fit.
CORNER_KEEP = 0.05


@lru_cache(maxsize=1)
def default_graph():
    return build_graph(read_default_library())


def _frames_to_height(seed: int) -> tuple[np.ndarray, Scheduler]:
    """Frames (FISH,) from each fish's first segment end (when steering starts) until it comes
    within the arrival radius of the height of its point, RISE m above or below it
    (alternately) and OFFSET m away horizontally."""
    graph = default_graph()
    probe = Scheduler(graph, 1, avoidance=False, response=False)
    lower, upper = probe.lower[0], probe.upper[0]
    keep = np.array([CORNER_KEEP, 0.0, CORNER_KEEP])
    rng = np.random.default_rng(seed)
    start, target = np.zeros((FISH, 3)), np.zeros((FISH, 3))
    fish = 0
    while fish < FISH:
        # Alternately up and down; a point outside the box is drawn again.
        sign = 1.0 if fish % 2 == 0 else -1.0
        g = rng.uniform(lower + keep, upper - keep)
        g[1] = rng.uniform(lower[1], upper[1] - RISE) + (RISE if sign < 0 else 0.0)
        angle = rng.uniform(-np.pi, np.pi)
        point = g + OFFSET * np.array([np.cos(angle), 0.0, np.sin(angle)])
        point[1] = g[1] + sign * RISE
        if np.all((point >= lower) & (point <= upper)):
            start[fish], target[fish] = g, point
            fish += 1
    s = Scheduler(graph, FISH, seed=seed, start=start, avoidance=False, response=False)
    for fish in range(FISH):
        s.queue_point(fish, target[fish])
    steering_from = np.full(FISH, -1)
    frame_in_segment = s.frame.copy()
    band = np.full(FISH, -1)
    for frame in range(1, LIMIT + 1):
        s.advance()
        # A fish's frame in its segment starts again when it enters its next move, the first
        # one the planner chose.
        started = (steering_from < 0) & (s.frame < frame_in_segment)
        steering_from[started] = frame - 1
        frame_in_segment = s.frame.copy()
        in_band = np.abs(s.poses[:, 1] - target[:, 1]) <= ARRIVE_RADIUS_M
        band[(band < 0) & in_band] = frame
        if np.all(band >= 0):
            break
    assert np.all(band >= 0), f"fish {np.flatnonzero(band < 0)} never reached the height"
    return band - steering_from, s


def test_fish_seeking_points_above_and_below_climb_about_as_fast_as_the_library_can():
    runs = [_frames_to_height(seed) for seed in (1, 2, 3, 4)]
    db, scale = runs[0][1].database, float(runs[0][1].scale[0])
    fastest_climb = float(np.max(np.abs(db.end_position[:, 1]) / (db.length - 1))) * scale
    margin = (RISE - ARRIVE_RADIUS_M) / fastest_climb + np.median(db.length)
    frames = np.concatenate([f for f, _ in runs])
    assert frames.mean() <= margin


def test_a_fish_seeking_a_point_above_leaves_the_floor():
    # A fish started 2 mm off the floor: the tank rule's table (its boxes carry pads of a few
    # mm) refused every move there, and the recovery orbits it took instead hold their height,
    # so with seed 0 it circled on the floor for good. It must get there before the planner
    # counts it stalled.
    graph = default_graph()
    for seed in range(4):
        probe = Scheduler(graph, 1, avoidance=False, response=False)
        start = np.array([0.0, probe.lower[0, 1] + 0.002, 0.0])
        s = Scheduler(graph, 1, seed=seed, start=start, avoidance=False, response=False)
        s.queue_point(0, start + np.array([0.1, RISE, 0.0]))
        for _ in range(STALL_FRAMES):
            s.advance()
            if s.queues.visited[0]:
                break
        assert s.queues.visited[0] == 1, f"seed {seed}: the point above was not reached"
        assert s.fallbacks == 0
