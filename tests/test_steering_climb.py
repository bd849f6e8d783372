"""The climb table: the greatest height gain reachable from each joint state, checked against
every chain of moves, and the frames it answers for climbs and dives."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from motion_fixtures import constructed_library

from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler_database import build_database, move_flip, move_segment
from aquarium.motion.steering_climb import ClimbTable
from aquarium.motion.synthetic_library import read_default_library


@lru_cache(maxsize=2)
def _database(name: str):
    library = read_default_library() if name == "default" else constructed_library()
    return build_database(build_graph(library))


def _every_chain_best(db, horizon: int) -> np.ndarray:
    """(S, horizon + 1) the greatest gain over every chain of moves from each state that ends
    within t frames, by enumerating the chains (no dynamic programming)."""
    moves = np.arange(2 * db.n_segments)
    begin, end = db.move_begin_state(moves), db.move_end_state(moves)
    gain = db.end_position[move_segment(moves), 1] * move_flip(moves)
    frames = db.length[move_segment(moves)] - 1
    best = np.zeros((db.n_states, horizon + 1))
    start = np.arange(db.n_states)
    state, elapsed, total = start.copy(), np.zeros(db.n_states, dtype=np.int64), np.zeros(
        db.n_states)
    while len(state):
        np.maximum.at(best, (start, elapsed), total)
        chain, move = np.nonzero(begin[None, :] == state[:, None])
        later = elapsed[chain] + frames[move]
        keep = later <= horizon
        chain, move = chain[keep], move[keep]
        start, state, elapsed = start[chain], end[move], later[keep]
        total = total[chain] + gain[move]
    return np.maximum.accumulate(best, axis=1)


def test_table_is_the_best_over_every_chain_of_the_constructed_library():
    db = _database("constructed")
    table = ClimbTable(db, horizon=100)  # chains of up to four of its 24-50 frame segments
    np.testing.assert_allclose(table.climb, _every_chain_best(db, 100), atol=1e-12)


def test_table_is_the_best_over_every_chain_of_the_default_library():
    # Its pitch classes make the chaining matter; 20 frames hold chains of up to six of its
    # shortest moves (over 10^5 chains: enumeration goes no further in reasonable time).
    db = _database("default")
    table = ClimbTable(db, horizon=20)
    np.testing.assert_allclose(table.climb, _every_chain_best(db, 20), atol=1e-12)


def test_frames_are_the_first_time_the_gain_is_reached():
    db = _database("default")
    table = ClimbTable(db)
    rng = np.random.default_rng(0)
    state = rng.integers(0, db.n_states, 200)
    top = table.climb[state, -1]
    rise = rng.uniform(0.0, 1.0, 200) * top
    frames = table.frames(state, rise)
    for s, h, t in zip(state, rise, frames, strict=True):
        assert table.climb[s, int(t)] >= h
        assert t == 0 or table.climb[s, int(t) - 1] < h
    assert np.all(table.frames(state, np.zeros(200)) == 0)


def test_a_dive_takes_as_long_as_the_mirrored_climb():
    # Mirroring negates heights and pitch classes, so diving h from s is climbing h from the
    # mirrored state.
    db = _database("default")
    table = ClimbTable(db)
    state = np.arange(db.n_states)
    rise = np.full(db.n_states, 0.1)
    np.testing.assert_array_equal(table.frames(state, -rise),
                                  table.frames(db.mirror_state[state], rise))


def test_heights_beyond_the_table_go_on_at_its_rate():
    db = _database("default")
    table = ClimbTable(db, horizon=200)
    state = np.arange(db.n_states)
    top = table.climb[:, -1]
    beyond = table.frames(state, top + 0.5)
    np.testing.assert_allclose(beyond, 200 + 0.5 / table.rate)
    # No chain climbs faster than its fastest segment.
    fastest = np.max(np.abs(db.end_position[:, 1]) / (db.length - 1))
    assert 0 < table.rate <= fastest
