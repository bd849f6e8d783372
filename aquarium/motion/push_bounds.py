"""How far each pushed fish may be moved this frame, compiled (numba).

The collision response and the glass pushes hold every push within bounds that keep the tank
rule's guarantee (:meth:`aquarium.motion.scheduler.Scheduler._push_bounds` says which); a
crowd asks for them a few times a frame for up to a few hundred fish, and in numpy they were
some 25 passes over (n, 3) arrays each time. The arithmetic is numpy's, in numpy's order, so
the bounds are the same to the last bit.
"""

from __future__ import annotations

import numpy as np
from numba import float64, njit

from aquarium.motion.capsule_geometry import F1, I1, turned_y

_ANY2 = float64[:, :]


@njit((_ANY2, _ANY2, I1, F1, F1, F1, F1, _ANY2, _ANY2, _ANY2, _ANY2, F1, _ANY2, _ANY2),
      cache=True)
def push_bounds(remaining_low, remaining_high, rows, cos, sin, flip, scale, origin, end, lower,
                upper, keep, slack_low, slack_high):
    """The least and greatest shift (n, 3), (n, 3) m of n fish (each side of 0).

    The rest of each fish's segment (the box of local G from packed row ``rows`` (n,) to the
    segment's end, ``remaining_low`` / ``remaining_high`` (F, 3) m at library scale), placed
    with heading cos / sin (n,), ``flip`` (n,) and ``scale`` (n,) at ``origin`` (n, 3) m,
    stays inside [lower, upper] (n, 3) m; the segment's ``end`` (n, 3) m stays ``keep`` (n,)
    m inside it; and the end moves by no more than its room, ``slack_low`` / ``slack_high``
    (n, 3) m (NaN where not known: no room)."""
    n = len(rows)
    least = np.empty((n, 3))
    most = np.empty((n, 3))
    centre, half = np.empty(3), np.empty(3)
    for f in range(n):
        r, c, s = rows[f], cos[f], sin[f]
        mx = (remaining_low[r, 0] + remaining_high[r, 0]) / 2
        my = (remaining_low[r, 1] + remaining_high[r, 1]) / 2
        mz = (remaining_low[r, 2] + remaining_high[r, 2]) / 2
        # pose.rotate_y of the box's centre, mirrored; its half-size seen at the heading.
        centre[0], centre[2] = turned_y(c, s, mx, mz)
        centre[1] = my * flip[f]
        hx = (remaining_high[r, 0] - remaining_low[r, 0]) / 2
        hy = (remaining_high[r, 1] - remaining_low[r, 1]) / 2
        hz = (remaining_high[r, 2] - remaining_low[r, 2]) / 2
        half[0], half[1], half[2] = abs(c) * hx + abs(s) * hz, hy, abs(s) * hx + abs(c) * hz
        known = not np.isnan(slack_low[f, 0])
        for axis in range(3):
            low = lower[f, axis] - (origin[f, axis] + scale[f] * (centre[axis] - half[axis]))
            high = upper[f, axis] - (origin[f, axis] + scale[f] * (centre[axis] + half[axis]))
            low = max(low, lower[f, axis] + keep[f] - end[f, axis])
            high = min(high, upper[f, axis] - keep[f] - end[f, axis])
            # (less a nanometre, so that rounding never takes the end just outside)
            room_low = slack_low[f, axis] - 1e-9 if known else 0.0
            room_high = slack_high[f, axis] - 1e-9 if known else 0.0
            least[f, axis] = min(max(low, -room_low), 0.0)
            most[f, axis] = max(min(high, room_high), 0.0)
    return least, most
