"""Body clearance: segment distances against dense sampling, overlaps of placed bodies."""

from __future__ import annotations

import numpy as np

from aquarium.motion.body_clearance import (
    HALF_WIDTH_BL,
    overlap_fraction,
    overlapping_pairs,
    segment_distance,
)


def test_segment_distance_matches_dense_sampling(rng):
    n = 100
    p1, q1, p2, q2 = (rng.uniform(-1, 1, (n, 3)) for _ in range(4))
    # Some parallel and some degenerate (point) segments too.
    q2[:10] = p2[:10] + (q1[:10] - p1[:10])
    q1[10:15] = p1[10:15]
    d = segment_distance(p1, q1, p2, q2)
    u = np.linspace(0, 1, 201)
    a = p1[:, None, :] + (q1 - p1)[:, None, :] * u[None, :, None]
    b = p2[:, None, :] + (q2 - p2)[:, None, :] * u[None, :, None]
    sampled = np.linalg.norm(a[:, :, None] - b[:, None, :], axis=-1).min(axis=(1, 2))
    # The exact distance is never above the sampled one; the samples nearest the closest points
    # are half a step (1/400) of a segment (at most 2 sqrt 3 long) away from them, each.
    assert np.all(d <= sampled + 1e-12)
    assert np.all(sampled - d <= 2 * (2 * np.sqrt(3) / 400))


def test_crossing_and_parallel_fish():
    lengths = np.full(3, 0.2)
    poses = np.zeros((3, 9))
    poses[:, 1] = 0.2
    # Fish 1 crosses fish 0 at right angles, 1 cm above it; fish 2 swims parallel 10 cm
    # away, ahead of fish 1's snout.
    poses[1, [0, 1, 2, 3]] = [0.0, 0.21, 0.0, np.pi / 2]
    poses[1, 0] = -0.2 * (2 / 7 - 0.5)  # its body's middle over fish 0's G-ish
    poses[2, 2] = -0.1
    pairs = overlapping_pairs(poses, lengths)
    np.testing.assert_array_equal(pairs, [[0, 1]])
    # Lifted by just more than two half-widths they no longer overlap.
    poses[1, 1] = 0.2 + 2 * HALF_WIDTH_BL * 0.2 + 1e-3
    assert len(overlapping_pairs(poses, lengths)) == 0
    assert overlap_fraction(poses[None], lengths) == 0.0
