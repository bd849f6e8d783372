"""Planned frames placed as capsules, with their boxes, compiled (numba).

Avoidance (each chooser's candidate moves and its neighbours' plans) and the collision
response (the plans of the fish it may push) place the capsule ends of a few frames of many
plans, then bound each plan by a box to find the pairs that may meet. In numpy that was a
gather, a rotation, a dozen passes for the boxes and arrays of (n, W, H, 3, 3) for each; here
it is one pass. The arithmetic is numpy's
(:func:`aquarium.motion.pose_placement.placed_point`), so the capsules are the same to the
last bit.

Shapes: ``N`` plans of ``H`` frames; the library's capsule ends ``points`` (F, 3, 3) and pads
(F, 2) per packed row, in library metres.
"""

from __future__ import annotations

import numpy as np
from numba import boolean, float64, int64, njit

from aquarium.motion.capsule_geometry import F2, F3
from aquarium.motion.pose_placement import placed_point


@njit((F3, F2, int64[:, :], boolean[:, :], float64[:, :], float64[:], float64[:], float64[:],
       float64[:], float64[:]), cache=True)
def placed_plans(points, pad, rows, valid, origin, cos, sin, scale, flip, grow):
    """Capsule ends (N, H, 3, 3) and pads (N, H, 2) m of packed ``rows`` (N, H) placed at
    ``origin`` (N, 3) m with heading cos / sin (N,), ``scale`` (N,) and ``flip`` (N,) +1 / -1
    (y mirrored), and each plan's box over its ``valid`` (N, H) frames, lower and upper
    corners (N, 3) m, grown by the larger pad and ``grow`` (N,) m (empty, +inf / -inf, where
    no frame is valid)."""
    n, h = rows.shape
    caps = np.empty((n, h, 3, 3))
    pads = np.empty((n, h, 2))
    lo = np.full((n, 3), np.inf)
    hi = np.full((n, 3), -np.inf)
    for f in range(n):
        c, s, k, m = cos[f], sin[f], scale[f], flip[f]
        for t in range(h):
            row = rows[f, t]
            pads[f, t, 0] = pad[row, 0] * k
            pads[f, t, 1] = pad[row, 1] * k
            for e in range(3):
                caps[f, t, e, 0], caps[f, t, e, 1], caps[f, t, e, 2] = placed_point(
                    points, row, e, origin, f, c, s, k, m)
            if valid[f, t]:
                reach = max(pads[f, t, 0] + grow[f], pads[f, t, 1] + grow[f])
                for axis in range(3):
                    least = min(min(caps[f, t, 0, axis], caps[f, t, 1, axis]),
                                caps[f, t, 2, axis])
                    most = max(max(caps[f, t, 0, axis], caps[f, t, 1, axis]),
                               caps[f, t, 2, axis])
                    lo[f, axis] = min(lo[f, axis], least - reach)
                    hi[f, axis] = max(hi[f, axis], most + reach)
    return caps, pads, lo, hi
