"""Segment graph: the speed-bin edge rule, pruning to a strongly connected core, no-cycle error."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.errors import AquariumError
from aquarium.motion.graph import DEAD_END, NO_RETURN, UNREACHABLE, build_graph, graph_adjacency
from aquarium.motion.library import Segment, SegmentLibrary
from aquarium.motion.synthetic_library import SPEED_BINS, constructed_library, segment_poses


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
    for node in range(len(graph.core)):
        succ = graph.successors(node)
        assert set(succ) == set(np.flatnonzero(graph.begin_bin == graph.end_bin[node]))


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
