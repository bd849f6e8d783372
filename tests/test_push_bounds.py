"""Push bounds against the segment's remaining box turned corner by corner."""

from __future__ import annotations

import itertools

import numpy as np

from aquarium.motion.push_bounds import push_bounds
from aquarium.pose import rotation_y


def test_bounds_keep_the_rest_of_the_segment_and_its_end_inside(rng):
    n, rows = 300, 40
    low = rng.uniform(-0.2, 0.0, (rows, 3))
    high = low + rng.uniform(0.0, 0.2, (rows, 3))
    row = rng.integers(0, rows, n)
    heading = rng.uniform(-np.pi, np.pi, n)
    flip = rng.choice([-1.0, 1.0], n)
    scale = rng.uniform(0.5, 2.0, n)
    lower, upper = np.full((n, 3), -0.4), np.full((n, 3), 0.4)
    origin = rng.uniform(-0.3, 0.3, (n, 3))
    end = origin + rng.uniform(-0.1, 0.1, (n, 3))
    keep = rng.uniform(0.0, 0.05, n)
    slack_low, slack_high = rng.uniform(0, 0.05, (n, 3)), rng.uniform(0, 0.05, (n, 3))
    slack_low[:30] = slack_high[:30] = np.nan  # room not known yet: no push
    least, most = push_bounds(low, high, row, np.cos(heading), np.sin(heading), flip, scale,
                              origin, end, lower, upper, keep, slack_low, slack_high)

    # The remaining box's eight corners, mirrored and turned: the placed box's extent.
    corners = np.array([np.stack([(high if c else low)[row, axis] for axis, c in enumerate(pick)],
                                 axis=-1)
                        for pick in itertools.product((0, 1), repeat=3)])  # (8, n, 3)
    corners[..., 1] *= flip
    turned = np.einsum("nij,cnj->cni", rotation_y(heading), corners)
    placed_low = origin + scale[:, None] * turned.min(axis=0)
    placed_high = origin + scale[:, None] * turned.max(axis=0)
    expect_least = np.maximum(lower - placed_low, lower + keep[:, None] - end)
    expect_most = np.minimum(upper - placed_high, upper - keep[:, None] - end)
    room_low = np.nan_to_num(slack_low, nan=0.0)
    room_high = np.nan_to_num(slack_high, nan=0.0)
    expect_least = np.minimum(np.maximum(expect_least, -room_low), 0.0)
    expect_most = np.maximum(np.minimum(expect_most, room_high), 0.0)
    # The kernel holds the end a nanometre inside its room; rounding of metre-sized values
    # through a few operations is ~1e-16.
    np.testing.assert_allclose(least, expect_least, rtol=0, atol=2e-9)
    np.testing.assert_allclose(most, expect_most, rtol=0, atol=2e-9)
    assert np.all(least[:30] == 0) and np.all(most[:30] == 0)
    assert np.any(least < -1e-3) and np.any(most > 1e-3)
