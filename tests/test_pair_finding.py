"""The response's candidate pairs against every pair tested with numpy."""

from __future__ import annotations

import numpy as np

from aquarium.motion.pair_finding import boxes_meet, near_pairs


def test_near_pairs_are_the_pairs_closer_than_their_reaches_in_triu_order(rng):
    positions = rng.uniform(-0.4, 0.4, (120, 3))
    reach = rng.uniform(0.02, 0.12, 120)
    i, j = near_pairs(positions, reach)
    ti, tj = np.triu_indices(120, 1)
    distance = np.linalg.norm(positions[ti] - positions[tj], axis=1)
    near = distance < reach[ti] + reach[tj]
    assert 0 < near.sum() < len(near)
    np.testing.assert_array_equal(i, ti[near])
    np.testing.assert_array_equal(j, tj[near])
    # A strided view (the poses' G columns) gives the same pairs.
    poses = np.zeros((120, 9))
    poses[:, :3] = positions
    np.testing.assert_array_equal(near_pairs(poses[:, :3], reach)[1], tj[near])


def test_boxes_meet_where_they_overlap_on_every_axis_grown(rng):
    lo = rng.uniform(-0.5, 0.4, (60, 3))
    hi = lo + rng.uniform(0.0, 0.2, (60, 3))
    # Fish with no valid frame have empty boxes (capsule_box: +inf, -inf): they meet none.
    lo[:5], hi[:5] = np.inf, -np.inf
    a, b = rng.integers(0, 60, 2000), rng.integers(0, 60, 2000)
    grow = rng.uniform(0.0, 0.05, 2000)
    expected = np.all((lo[a] <= hi[b] + grow[:, None]) & (lo[b] <= hi[a] + grow[:, None]), axis=1)
    assert 0 < expected.sum() < len(expected)
    np.testing.assert_array_equal(boxes_meet(lo, hi, a, b, grow), expected)
