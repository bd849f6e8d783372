"""The compiled table test against the table's definition, on a real library's table."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.scheduler_tank import box_room, heading_sector
from aquarium.motion.synthetic_library import swum_library
from aquarium.motion.table_test import QUANTUM_M, ROUNDING_QUANTA, allowed_moves, first_allowed


@lru_cache(maxsize=1)
def _scheduler():
    return Scheduler(build_graph(swum_library(n_frames=3000, seed=4)), 1, seed=0)


def _states(rng, n):
    """Room (6, n), scale (n,), sector (n,) of random start states in the scheduler's box."""
    s = _scheduler()
    start = rng.uniform(s.lower[0], s.upper[0], (n, 3))
    scale = rng.uniform(0.5, 1.5, n)
    sector = heading_sector(rng.uniform(-np.pi, np.pi, n))
    return box_room(s.lower[[0] * n], s.upper[[0] * n], start), scale, sector


def _reference(room, scale, sector, moves):
    """The table's definition: some path's box, in quanta, covers the room over the scale in
    all six rows (y's faces swapped for a mirrored move), by the rounding slack."""
    bounds = _scheduler().bounds
    boxes = bounds.table[(moves >> 1) * bounds.n_sectors + sector[:, None]]  # (n, W, 6, P)
    need = (room / scale * (1 / QUANTUM_M)).T[:, None, :]  # (n, 1, 6)
    mirrored = np.where((moves & 1)[..., None] == 1, need[..., [0, 4, 2, 3, 1, 5]], need)
    return np.all(boxes - ROUNDING_QUANTA >= mirrored[..., None], axis=-2).any(axis=-1)


def test_allowed_moves_follow_the_tables_definition(rng):
    room, scale, sector = _states(rng, 400)
    moves = rng.integers(0, 2 * _scheduler().database.n_segments, (400, 8))
    bounds = _scheduler().bounds
    ok = allowed_moves(bounds.table, bounds.n_sectors, room, scale, sector, moves)
    expected = _reference(room, scale, sector, moves)
    # Both answers occur, so the comparison is not trivially all-true or all-false.
    assert 0.1 < expected.mean() < 0.9
    np.testing.assert_array_equal(ok, expected)


def test_first_allowed_is_the_allowed_move_of_greatest_key(rng):
    room, scale, sector = _states(rng, 400)
    moves = rng.integers(0, 2 * _scheduler().database.n_segments, (400, 6))
    moves[rng.random((400, 6)) < 0.2] = -1  # padding never passes
    # Few distinct keys: ties, which go to the first of them.
    keys = rng.integers(0, 3, (400, 6)).astype(np.float64)
    bounds = _scheduler().bounds
    chosen = first_allowed(bounds.table, bounds.n_sectors, room, scale, sector, moves, keys)
    ok = _reference(room, scale, sector, np.maximum(moves, 0)) & (moves >= 0)
    pick = np.where(ok, keys, -1.0).argmax(axis=1)
    expected = np.where(ok.any(axis=1), moves[np.arange(400), pick], -1)
    assert np.any(expected < 0) and np.any(expected >= 0)
    np.testing.assert_array_equal(chosen, expected)
