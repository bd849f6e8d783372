"""Segment graph: the speed-bin and pitch edge rule, pruning to a strongly connected core,
no-cycle error."""

from __future__ import annotations

import numpy as np
import pytest
from motion_fixtures import SPEED_BINS, constructed_library, segment_poses

from aquarium.errors import AquariumError
from aquarium.motion.graph import (
    DEAD_END,
    NO_RETURN,
    PITCH_JUMP_MAX_RAD,
    UNREACHABLE,
    build_graph,
    graph_adjacency,
)
from aquarium.motion.library import Segment, SegmentLibrary
from aquarium.pose import RZ


def _segment(i: int, v0: float, v1: float) -> Segment:
    poses = segment_poses(10, v0, v1)
    return Segment(i, "acceleration", "t", 0, 9, v0, v1, poses)


def _library(speeds) -> SegmentLibrary:
    segs = [_segment(i, v0, v1) for i, (v0, v1) in enumerate(speeds)]
    return SegmentLibrary(30.0, 0.1, SPEED_BINS.copy(), segs)


def test_edges_follow_the_bin_rule():
    lib = constructed_library()
    b = lib.speed_bin(lib.v_begin)
    e = lib.speed_bin(lib.v_end)
    adj = graph_adjacency(b, e).toarray()
    for i in range(len(b)):
        for j in range(len(b)):
            assert adj[i, j] == (e[i] == b[j])
    graph = build_graph(lib)
    assert len(graph.core) == len(lib.segments) and not graph.removed
    # The constructed segments all begin and end level, so every segment of the right speed
    # bin may follow, both as captured and mirrored.
    for move in range(2 * len(graph.core)):
        succ = graph.successors(move)
        expected = np.flatnonzero(graph.begin_bin == graph.end_bin[move >> 1])
        assert sorted(succ) == sorted(np.r_[2 * expected, 2 * expected + 1])


def _pitched(i: int, v0: float, v1: float, rz0_deg: float, rz1_deg: float) -> Segment:
    """A glide whose pitch ramps from rz0 to rz1 (degrees) over its 10 frames."""
    poses = segment_poses(10, v0, v1)
    poses[:, RZ] += np.radians(np.linspace(rz0_deg, rz1_deg, len(poses)))
    return Segment(i, "glide", "t", 0, 9, v0, v1, poses)


PITCHED = [  # all in speed bin 0; (begin, end) pitch in degrees
    (0.0, 0.0),
    (0.0, 12.0),
    (12.0, 1.0),
    (-2.0, 14.0),
    (14.0, -11.0),
    (2.5, -2.5),
]


def test_edges_follow_the_pitch_rule_with_the_mirror_choice():
    lib = SegmentLibrary(
        30.0, 0.1, SPEED_BINS.copy(), [_pitched(i, 0.05, 0.06, *p) for i, p in enumerate(PITCHED)]
    )
    graph = build_graph(lib)
    assert len(graph.core) == len(PITCHED) and not graph.removed
    begin = np.array([p[0] for p in PITCHED])
    end = np.array([p[1] for p in PITCHED])
    n_edges = 0
    for a in range(2 * len(PITCHED)):
        flip_a = -1.0 if a & 1 else 1.0
        succ = set(graph.successors(a).tolist())
        for b in range(2 * len(PITCHED)):
            flip_b = -1.0 if b & 1 else 1.0
            # Independently: same 6-degree pitch class of the placed (mirrored: negated) pitches.
            same_class = round(flip_a * end[a >> 1] / 6.0) == round(flip_b * begin[b >> 1] / 6.0)
            assert (b in succ) == same_class, (a, b)
            if b in succ:
                n_edges += 1
                jump = abs(flip_a * end[a >> 1] - flip_b * begin[b >> 1])
                assert jump < np.degrees(PITCH_JUMP_MAX_RAD)
    assert n_edges > 10
    # The climb to +12 continues into the captured 12 -> 1, not into its mirror image -12 -> -1.
    assert 2 * 2 in graph.successors(2 * 1) and 2 * 2 + 1 not in graph.successors(2 * 1)
    # Mirrored, the same holds with the signs swapped.
    assert 2 * 2 + 1 in graph.successors(2 * 1 + 1) and 2 * 2 not in graph.successors(2 * 1 + 1)


def test_pitch_dead_end_is_removed_and_pitch_only_mismatch_has_no_cycle():
    # Same speed bin everywhere: only the pitch decides. Segment 1 ends at 30 degrees, where
    # nothing begins (as captured or mirrored): a dead end.
    lib = SegmentLibrary(30.0, 0.1, SPEED_BINS.copy(), [
        _pitched(0, 0.05, 0.06, 0.0, 1.0), _pitched(1, 0.05, 0.06, 0.0, 30.0)])
    graph = build_graph(lib)
    assert graph.ids.tolist() == [0]
    assert {r.id: r.reason for r in graph.removed} == {1: DEAD_END}
    with pytest.raises(AquariumError) as err:
        build_graph(SegmentLibrary(30.0, 0.1, SPEED_BINS.copy(),
                                   [_pitched(0, 0.05, 0.06, 0.0, 20.0)]))
    assert "\n" not in str(err.value) and "cycle" in str(err.value)


def test_dead_ends_and_non_core_nodes_are_removed_and_reported():
    # bins: 0 [0, .1), 1 [.1, .18), 2 [.18, .3)
    speeds = [
        (0.05, 0.05),  # 0: core (self loop in bin 0)
        (0.05, 0.06),  # 1: core
        (0.05, 0.14),  # 2: bin 0 -> 1, and nothing leaves bin 1 except 3
        (0.14, 0.25),  # 3: bin 1 -> 2: dead end (nothing starts in bin 2)
        (0.25, 0.05),  # 4: bin 2 -> 0: reaches the core but no core walk reaches bin 2? (3 does)
    ]
    lib = _library(speeds[:4])
    graph = build_graph(lib)
    assert sorted(graph.ids) == [0, 1]
    reasons = {r.id: r.reason for r in graph.removed}
    assert reasons[3] == DEAD_END
    assert reasons[2] == NO_RETURN
    lib2 = _library([(0.05, 0.05), (0.05, 0.06), (0.14, 0.05)])
    graph2 = build_graph(lib2)
    assert {r.id: r.reason for r in graph2.removed} == {2: UNREACHABLE}
    assert "2" in graph2.removal_summary()


def test_library_without_cycle_is_one_line_error():
    lib = _library([(0.05, 0.14), (0.14, 0.25)])
    with pytest.raises(AquariumError) as err:
        build_graph(lib)
    assert "\n" not in str(err.value) and "cycle" in str(err.value)
