"""The collision response's candidate pairs, compiled (numba).

In tanks of up to a few hundred fish the response looks at every pair: which are near enough
to meet over the planned frames (:func:`near_pairs`), then which of those have planned boxes
that meet (:func:`boxes_meet`). In numpy each was a handful of passes over arrays of K (K - 1)
/ 2 rows (5 000 at 100 fish), a tenth of the scheduler's frame; here each is one loop.
"""

from __future__ import annotations

import numpy as np
from numba import float64, njit

from aquarium.motion.capsule_geometry import F1, F2, I1


@njit((float64[:, :], F1), cache=True)
def near_pairs(positions, reach):
    """The pairs i < j (P,), (P,) int64, in ``np.triu_indices`` order, of fish whose G
    ``positions`` (K, 3) m are closer than the sum of their ``reach`` (K,) m."""
    k = len(positions)
    i = np.empty(k * (k - 1) // 2, dtype=np.int64)
    j = np.empty_like(i)
    n = 0
    for p in range(k):
        for q in range(p + 1, k):
            dx = positions[p, 0] - positions[q, 0]
            dy = positions[p, 1] - positions[q, 1]
            dz = positions[p, 2] - positions[q, 2]
            r = reach[p] + reach[q]
            if dx * dx + dy * dy + dz * dz < r * r:
                i[n], j[n] = p, q
                n += 1
    return i[:n], j[:n]


@njit((F2, F2, I1, I1, F1), cache=True)
def boxes_meet(lo, hi, a, b, grow):
    """(P,) bool: the boxes [lo, hi] (n, 3) m of fish ``a`` and ``b`` (P,), one grown by
    ``grow`` (P,) m, overlap on all three axes."""
    meet = np.empty(len(a), dtype=np.bool_)
    for p in range(len(a)):
        f, g = a[p], b[p]
        meet[p] = True
        for axis in range(3):
            if lo[f, axis] > hi[g, axis] + grow[p] or lo[g, axis] > hi[f, axis] + grow[p]:
                meet[p] = False
                break
    return meet
