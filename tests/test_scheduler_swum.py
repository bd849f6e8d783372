"""Scheduler and steering on libraries cut from captured-like motion.

The library here is built at test time from the procedural swimmer's seeded track through the
same segmentation as a capture (``swum_library``): its turns begin slow and end fast, its glides
the reverse, and most segments change depth, so no single segment can be repeated as an orbit.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from motion_fixtures import CONTROL_SETS, SPEED_BINS, START, frames_to_visit, segment_poses

from aquarium.motion.graph import PITCH_JUMP_MAX_RAD, build_graph
from aquarium.motion.library import Segment, SegmentLibrary
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.scheduler_database import move_flip, move_segment
from aquarium.motion.scheduler_recovery import _fitting_paths, _path_slack, recovery_move
from aquarium.motion.scheduler_tank import end_state
from aquarium.motion.synthetic_library import swum_library
from aquarium.pose import POSITION, RY, RZ, rotate_y, wrap_angle
from aquarium.tank import DEFAULT_TANK, Tank


@lru_cache(maxsize=1)
def swum_graph():
    return build_graph(swum_library(n_frames=3000, seed=4))


def _record(s: Scheduler, frames: int):
    """Poses (T, K, 9) and per-frame segment, frame, flip, origin, heading (T, K, ...)."""
    keys = ("segment", "frame", "flip", "origin", "heading")
    out = {k: [getattr(s, k).copy()] for k in keys}
    poses = [s.poses.copy()]
    for _ in range(frames):
        poses.append(s.advance().copy())
        for k in keys:
            out[k].append(getattr(s, k).copy())
    return np.array(poses), {k: np.array(v) for k, v in out.items()}


def _check_run(s: Scheduler, poses: np.ndarray, state: dict) -> None:
    """Inside the wall margin at every frame, continuity, the bin rule, placement recomputed."""
    db = s.database
    g = poses[..., POSITION]
    assert np.all((g >= s.lower - 1e-9) & (g <= s.upper + 1e-9))
    assert s.tank.contains(g.reshape(-1, 3)).all()
    assert s.fallbacks == 0
    # The collision response moves a pose at most its largest push a frame more than the
    # library's own steps, and a new segment's placement by that much off the last pose shown.
    push = 0.0 if s.response is None else float(s.response.largest_push(s.scale).max())
    steps = np.linalg.norm(np.diff(g, axis=0), axis=-1)
    assert steps.max() <= (db.max_step * s.scale.max() + push) * (1 + 1e-9)
    turn_step = max(np.abs(np.diff(db.segment_poses(c)[:, RY])).max() for c in range(db.n_segments))
    assert np.abs(wrap_angle(np.diff(poses[..., RY], axis=0))).max() <= turn_step + 1e-9
    seg, frame = state["segment"], state["frame"]
    changed = (seg[1:] != seg[:-1]) | (frame[1:] < frame[:-1])
    assert changed.sum() > 0
    # A new segment starts at its second frame, placed on the last pose shown.
    assert np.all(frame[1:][changed] == 1)
    t, k = np.nonzero(changed)
    placed_off = np.linalg.norm(state["origin"][t + 1, k] - g[t, k], axis=-1)
    assert placed_off.max() <= push * (1 + 1e-9) + 1e-9
    assert np.all(np.abs(wrap_angle(state["heading"][t + 1, k] - poses[t, k, RY])) < 1e-9)
    assert np.all(db.end_bin[seg[t, k]] == db.begin_bin[seg[t + 1, k]])
    # The pitch rule at every joint: the next move (as placed, mirrored or not) begins within
    # PITCH_JUMP_MAX_RAD of the pitch the previous one ended with, recomputed from the poses.
    flip = state["flip"]
    end_rz = flip[t, k] * db.poses[db.offset[seg[t, k]] + db.length[seg[t, k]] - 1, RZ]
    begin_rz = flip[t + 1, k] * db.poses[db.offset[seg[t + 1, k]], RZ]
    np.testing.assert_allclose(end_rz, poses[t, k, RZ], atol=1e-12)
    assert np.all(np.abs(begin_rz - end_rz) < PITCH_JUMP_MAX_RAD)
    # So the pitch shown changes at a joint by at most that plus one in-segment step.
    rz_step = max(np.abs(np.diff(db.segment_poses(c)[:, RZ])).max() for c in range(db.n_segments))
    assert np.abs(poses[t + 1, k, RZ] - poses[t, k, RZ]).max() <= PITCH_JUMP_MAX_RAD + rz_step
    # Every pose is its segment's local pose, mirrored by the flip, placed and scaled.
    local = db.poses[db.offset[seg] + frame]
    heading = state["heading"]
    placed = rotate_y(local[..., POSITION] * np.stack([np.ones_like(flip), flip,
                                                       np.ones_like(flip)], -1),
                      np.cos(heading), np.sin(heading))
    np.testing.assert_allclose(g, state["origin"] + s.scale[:, None] * placed, atol=1e-9)
    np.testing.assert_allclose(poses[..., RZ], flip * local[..., RZ], atol=1e-12)


def test_many_fish_in_the_default_tank_stay_inside_without_fallbacks():
    s = Scheduler(swum_graph(), 40, seed=3)
    poses, state = _record(s, 1500)
    _check_run(s, poses, state)
    # Both kinds of move are used.
    assert (state["flip"] < 0).any() and (state["flip"] > 0).any()


def test_mixed_body_lengths_stay_inside():
    lengths = np.linspace(0.12, 0.24, 12)
    s = Scheduler(swum_graph(), 12, seed=9, body_length=lengths)
    poses, state = _record(s, 1200)
    _check_run(s, poses, state)


@settings(max_examples=8, deadline=None, derandomize=True, database=None)
@given(seed=st.integers(0, 10_000), size=st.sampled_from([(0.9, 0.45, 0.45), (0.7, 0.35, 0.4)]))
def test_property_inside_continuous_bin_rule(seed, size):
    s = Scheduler(swum_graph(), 4, seed=seed, tank=Tank(*size))
    poses, state = _record(s, 500)
    _check_run(s, poses, state)


def test_same_seed_same_output():
    a = _record(Scheduler(swum_graph(), 3, seed=11), 300)[0]
    b = _record(Scheduler(swum_graph(), 3, seed=11), 300)[0]
    c = _record(Scheduler(swum_graph(), 3, seed=12), 300)[0]
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_allowed_moves_are_safe_and_end_recoverable():
    # The table test against an exact placement: every allowed move's frames lie inside the
    # margin box, and a recovery path fits exactly from where it ends.
    s = Scheduler(swum_graph(), 1, seed=0)
    db = s.database
    rng = np.random.default_rng(5)
    n = 3000
    start = rng.uniform(s.lower[0], s.upper[0], (n, 3))
    heading = rng.uniform(-np.pi, np.pi, n)
    move = rng.integers(0, 2 * db.n_segments, n)
    fish = np.zeros(n, dtype=np.int64)
    ok = s.rule.allowed(s.lower[fish], s.upper[fish], s.scale[fish], start, heading, move)
    end, end_heading = end_state(db, start, heading, move, s.scale[fish])
    assert 0.05 < ok.mean() < 0.95
    seg, flip = move_segment(move[ok]), move_flip(move[ok])
    local = db.track[seg] * np.stack([np.ones_like(flip), flip, np.ones_like(flip)], -1)[:, None]
    h = heading[ok][:, None]
    g = start[ok][:, None] + rotate_y(local, np.cos(h), np.sin(h))
    assert np.all((g >= s.lower[0]) & (g <= s.upper[0]))
    found = recovery_move(s.paths, s.lower[fish[ok]], s.upper[fish[ok]], end[ok],
                          end_heading[ok], db.move_end_state(move[ok]), s.scale[fish[ok]])
    assert np.all(found >= 0)


def _follow_orbit(db, orbits, q, laps):
    """Frames (N, 3) of orbit phase q followed for ``laps`` laps from the origin, heading 0,
    laps alternating as listed and mirrored (independent of the recovery module's geometry)."""
    cycle = orbits.cycles[orbits.cycle[q]]
    n, phase = len(cycle), int(orbits.phase[q])
    start, heading = np.zeros((1, 3)), np.zeros(1)
    frames, previous = [], None
    for k in range(phase, phase + laps * n):
        move = np.array([cycle[k % n] ^ ((k // n) % 2)])
        if previous is not None:  # the joint follows the graph, the lap's wrap included
            assert db.move_begin_state(move)[0] == db.move_end_state(previous)[0]
        previous = move
        seg, flip = int(move_segment(move)[0]), move_flip(move)[0]
        local = db.track[seg, : db.length[seg]] * np.array([1.0, flip, 1.0])
        frames.append(start + rotate_y(local, np.cos(heading), np.sin(heading)))
        start, heading = end_state(db, start, heading, move, np.ones(1))
    return np.concatenate(frames)


def test_orbits_stay_in_their_disc_and_band_for_many_laps():
    s = Scheduler(swum_graph(), 1, seed=0)
    db, orbits = s.database, s.orbits
    assert len(orbits.first) > 0
    for q in range(len(orbits.first)):
        g = _follow_orbit(db, orbits, q, laps=41)
        centre = orbits.centre[q]
        r = np.hypot(g[:, 0] - centre[0], g[:, 2] - centre[2])
        assert r.max() <= orbits.radius[q] + 1e-9
        assert g[:, 1].min() >= orbits.low[q] - 1e-9 and g[:, 1].max() <= orbits.high[q] + 1e-9
        assert orbits.radius[q] * s.scale[0] * 2 <= (s.upper - s.lower)[0, [0, 2]].min()


def _no_repeatable_segment_library() -> SegmentLibrary:
    """Turns that begin slow and end fast and glides the reverse, every one climbing or diving:
    no segment may follow itself, and no chain of them returns to its height unmirrored."""
    slow, fast = 0.14, 0.22  # bins 1 and 2 of SPEED_BINS
    recipes = []
    for turn in (120.0, 170.0, -120.0, -170.0, 5.0):
        for climb in (4.0, -3.0):
            recipes.append(("left_turn" if turn > 10 else "right_turn" if turn < -10
                            else "acceleration", 20, slow, fast, turn, climb))
    for climb in (2.0, -5.0, 1.0):
        recipes.append(("deceleration", 14, fast, slow, 0.0, climb))
    segments = []
    for i, (label, frames, v0, v1, turn, climb) in enumerate(recipes):
        poses = segment_poses(frames, v0, v1, np.radians(turn), np.radians(climb))
        segments.append(Segment(i, label, "constructed", 100 * i, 100 * i + frames - 1, v0, v1,
                                poses))
    return SegmentLibrary(30.0, 0.1, SPEED_BINS.copy(), segments)


def test_library_without_repeatable_segment_circles_on_mirrored_cycles():
    lib = _no_repeatable_segment_library()
    s = Scheduler(lib, 20, seed=1, tank=DEFAULT_TANK)
    db = s.database
    assert not np.any(db.begin_bin == db.end_bin)
    assert np.all(np.abs(db.end_position[:, 1]) > 1e-4)  # every segment changes depth
    assert all(len(c) >= 2 for c in s.orbits.cycles)
    poses, state = _record(s, 2000)
    _check_run(s, poses, state)


def test_both_planners_reach_every_point_and_lookahead_is_faster():
    totals = {}
    for planner in ("greedy", "lookahead"):
        totals[planner] = 0
        for i, points in enumerate(CONTROL_SETS):
            s = Scheduler(swum_graph(), 1, seed=10 + i, start=START)
            totals[planner] += frames_to_visit(s, points, planner)
            assert s.target[0] == -1, f"{planner} did not reach every point of set {i}"
            assert s.fallbacks == 0
    assert totals["lookahead"] < totals["greedy"]


def test_recovery_path_extents_from_the_rim_equal_those_of_every_point():
    """_path_slack reads a path's extent from the discs on its rim and its height range; the
    extent of all its points, rotated one by one, is the independent answer (any heading)."""
    paths = Scheduler(swum_graph(), 1, seed=0).paths
    rng = np.random.default_rng(11)
    n = 400
    state = rng.integers(0, paths.first.shape[0], n)
    heading = rng.uniform(-np.pi, np.pi, n)
    scale = rng.uniform(0.5, 2.0, n)
    start = rng.uniform(-0.2, 0.2, (n, 3))
    lower, upper = np.full((n, 3), -0.45), np.full((n, 3), 0.45)
    placed = rotate_y(paths.points[state], np.cos(heading)[:, None, None],
                      np.sin(heading)[:, None, None])  # (n, P, M, 3)
    s = scale[:, None, None, None]
    pad = paths.pad[state]
    low = (s * (placed - pad)).min(axis=2) + start[:, None]
    high = (s * (placed + pad)).max(axis=2) + start[:, None]
    slack_low, slack_high = _path_slack(paths, lower, upper, start, heading, state, scale)
    assert paths.rim.shape[2] < paths.points.shape[2]
    np.testing.assert_allclose(slack_low, low - lower[:, None], rtol=0, atol=1e-12)
    np.testing.assert_allclose(slack_high, upper[:, None] - high, rtol=0, atol=1e-12)
    # A filled slot fits where its room is >= 0 on all six faces.
    fits = _fitting_paths(paths, lower, upper, start, heading, state, scale)[2]
    expected = (np.all(low >= lower[:, None], axis=-1) & np.all(high <= upper[:, None], axis=-1)
                & (paths.first[state] >= 0))
    assert 0 < expected.sum() < expected.size
    np.testing.assert_array_equal(fits, expected)
