"""Depth: scheduled fish climb and dive as the library's source did, and do not stick to the
floor or the surface (issue 9).

The reason for the margins: a move changes G's height by at most ``max_dy`` (4.2 cm in the
default library) and the recovery paths after it span at most ``band`` (8.5 cm), so in the
default tank's 33 cm of swimmable height a given climb or dive is admissible from at least a
fraction ``1 - (max_dy + band) / room`` (about 0.6) of the heights where a level move is.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from aquarium.motion.graph import build_graph
from aquarium.motion.motion_stats import library_statistics, track_statistics
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.synthetic_library import read_default_library
from aquarium.pose import GY


@lru_cache(maxsize=1)
def default_graph():
    return build_graph(read_default_library())


def _height_margin(s: Scheduler) -> float:
    """``1 - (max_dy + band) / room`` for the fish of ``s`` (see the module docstring)."""
    db, paths = s.database, s.paths
    max_dy = float((db.y_high - db.y_low).max()) * s.scale.max()
    low = (paths.points[..., 1] - paths.pad[..., 1]).min(axis=2)
    high = (paths.points[..., 1] + paths.pad[..., 1]).max(axis=2)
    band = float(np.where(paths.first >= 0, high - low, 0.0).max()) * s.scale.max()
    room = float((s.upper - s.lower)[:, 1].min())
    return 1.0 - (max_dy + band) / room


def test_moves_into_pitched_states_are_allowed_about_as_often_as_level_ones():
    # Before pitched joint states had recovery paths of their own (steps into the states of the
    # tightest orbits), a move ending pitched was allowed from 0.18 of random starts against
    # 0.50 for one ending level: walks returned to level at once.
    s = Scheduler(default_graph(), 1, seed=0, avoidance=False)
    db = s.database
    rng = np.random.default_rng(3)
    n = 3000
    start = rng.uniform(s.lower[0], s.upper[0], (n, 3))
    heading = rng.uniform(-np.pi, np.pi, n)
    moves = np.arange(2 * db.n_segments)
    ok = s.rule.allowed(np.repeat(s.lower, n, 0), np.repeat(s.upper, n, 0), np.ones(n), start,
                        heading, np.broadcast_to(moves, (n, len(moves))).copy())
    n_classes = s.graph.n_classes
    pitched = db.move_end_state(moves) % n_classes != n_classes // 2
    level_rate, pitched_rate = ok[:, ~pitched].mean(), ok[:, pitched].mean()
    assert pitched_rate >= _height_margin(s) * level_rate


def test_walk_climbs_and_dives_as_much_as_the_source():
    # The walk plays whole source segments, so its spread of pitch and vertical speed can
    # differ from the source's only by how often it takes the pitched ones: at least the
    # height margin as often, and (the same reason for level ones) at most its inverse.
    s = Scheduler(default_graph(), 8, seed=4)
    frames = np.array([s.advance().copy() for _ in range(1800)])
    walk = track_statistics(frames, s.database.fps)
    source = library_statistics(default_graph().library)
    margin = _height_margin(s)
    for name in ("pitch", "vertical_speed"):
        spread = np.diff(np.percentile(walk[name], [10, 90]))[0]
        expected = np.diff(np.percentile(source[name], [10, 90]))[0]
        assert margin * expected <= spread <= expected / margin, name


def test_fish_do_not_stick_to_the_floor_or_the_surface():
    # The band along the floor (or surface) margin that one move can climb out of (max_dy) is
    # about 13 % of the swimmable height. Fish that stuck there (as when wider pitch classes
    # let dives chain without a way back up) spent most of their time in it; a walk using the
    # whole depth spends about the band's share. Fish may glide along the bottom or under the
    # surface for a while, and the margin is where the tank rule turns dives into level moves:
    # allow twice the share.
    s = Scheduler(default_graph(), 8, seed=6)
    y = np.array([s.advance()[:, GY].copy() for _ in range(1800)])
    db = s.database
    band = float((db.y_high - db.y_low).max()) * s.scale.max()
    low, high = s.lower[0, 1], s.upper[0, 1]
    share = band / (high - low)
    assert np.mean(y < low + band) <= 2 * share
    assert np.mean(y > high - band) <= 2 * share
