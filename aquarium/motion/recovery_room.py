"""The room each recovery path leaves inside the box, compiled (numba).

A recovery path's extent at any heading is read from the discs on its rim and its height
range (:class:`aquarium.motion.scheduler_recovery.RecoveryPaths`). The scheduler asks for it
whenever the table refuses every option of a fish (the exact test) and for each fish first
pushed in a segment (how far the push may take it): a few dozen fish a frame, where numpy's
passes over (n, P, R) arrays cost more in calls than in arithmetic. The arithmetic is numpy's,
in numpy's order, so the answers are the same to the last bit.

Shapes: ``n`` start states; per joint state, ``P`` path slots of ``R`` rim discs: centres
``rim`` (B, P, R, 2) (x, z), radii (B, P, R), heights (B, P, 2) (lowest, highest), all in
library metres.
"""

from __future__ import annotations

import numpy as np
from numba import float64, int64, njit

from aquarium.motion.capsule_geometry import turned_y

_ANY2 = float64[:, :]


@njit((float64[:, :, :, :], float64[:, :, :], float64[:, :, :], int64[:, :], _ANY2, _ANY2,
       _ANY2, float64[:], float64[:], int64[:], float64[:]), cache=True)
def path_room(rim, radius, height, first, lower, upper, start, cos, sin, state, scale):
    """Room (n, P, 3), (n, P, 3) m between each path of joint ``state`` (n,) placed at G
    ``start`` (n, 3) m with heading cos / sin (n,) and ``scale`` (n,) and the box's lower and
    upper faces (n, 3) m (negative: outside), and (n, P) bool: the filled slots (``first``
    (B, P) >= 0) whose room is >= 0 on all six faces."""
    n, paths, discs = len(state), rim.shape[1], rim.shape[2]
    slack_low = np.empty((n, paths, 3))
    slack_high = np.empty((n, paths, 3))
    fits = np.empty((n, paths), dtype=np.bool_)
    low, high = np.empty(3), np.empty(3)
    for f in range(n):
        b, c, s = state[f], cos[f], sin[f]
        for p in range(paths):
            low[0] = low[2] = np.inf
            high[0] = high[2] = -np.inf
            for r in range(discs):
                # The disc's centre turned to the heading, then its reach.
                x, z = turned_y(c, s, rim[b, p, r, 0], rim[b, p, r, 1])
                d = radius[b, p, r]
                low[0], high[0] = min(low[0], x - d), max(high[0], x + d)
                low[2], high[2] = min(low[2], z - d), max(high[2], z + d)
            low[1], high[1] = height[b, p, 0], height[b, p, 1]
            inside = first[b, p] >= 0
            for axis in range(3):
                below = (scale[f] * low[axis] + start[f, axis]) - lower[f, axis]
                above = upper[f, axis] - (scale[f] * high[axis] + start[f, axis])
                slack_low[f, p, axis], slack_high[f, p, axis] = below, above
                inside = inside and below >= 0 and above >= 0
            fits[f, p] = inside
    return slack_low, slack_high, fits
