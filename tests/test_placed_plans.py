"""Placed plans' capsules and boxes against the placement written out with rotation matrices."""

from __future__ import annotations

import numpy as np

from aquarium.motion.placed_plans import placed_plans
from aquarium.pose import rotation_y


def test_capsules_are_placed_mirrored_and_boxed_over_the_valid_frames(rng):
    points = rng.uniform(-0.1, 0.1, (50, 3, 3))
    pad = rng.uniform(0.0, 0.02, (50, 2))
    n, h = 40, 7
    rows = rng.integers(0, 50, (n, h))
    valid = rng.random((n, h)) < 0.7
    valid[0] = False  # a plan with no valid frame: an empty box
    origin = rng.uniform(-0.5, 0.5, (n, 3))
    heading = rng.uniform(-np.pi, np.pi, n)
    scale = rng.uniform(0.5, 2.0, n)
    flip = rng.choice([-1.0, 1.0], n)
    grow = rng.uniform(0.0, 0.01, n)
    caps, pads, lo, hi = placed_plans(points, pad, rows, valid, origin, np.cos(heading),
                                      np.sin(heading), scale, flip, grow)

    mirror = np.stack([np.ones(n), flip, np.ones(n)], axis=1)  # (n, 3)
    local = points[rows] * mirror[:, None, None, :]  # (n, H, 3, 3)
    turned = np.einsum("nij,ntej->ntei", rotation_y(heading), local)
    expected = origin[:, None, None] + scale[:, None, None, None] * turned
    # Values of order 1 through a handful of float64 operations: rounding is ~1e-15.
    np.testing.assert_allclose(caps, expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(pads, pad[rows] * scale[:, None, None], rtol=0, atol=1e-15)
    reach = pads.max(axis=-1) + grow[:, None]  # (n, H)
    for f in range(n):
        frames = np.flatnonzero(valid[f])
        if not len(frames):
            assert np.all(lo[f] == np.inf) and np.all(hi[f] == -np.inf)
            continue
        ends = expected[f, frames]  # (V, 3, 3)
        r = reach[f, frames, None]
        np.testing.assert_allclose(lo[f], (ends.min(axis=1) - r).min(axis=0), atol=1e-12)
        np.testing.assert_allclose(hi[f], (ends.max(axis=1) + r).max(axis=0), atol=1e-12)
