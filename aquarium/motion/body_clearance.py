"""How close fish bodies come: centreline distances, and when two bodies overlap.

A body's centreline is its skeleton polyline (joints 0, 2, 3, 4, 5, 7 of
:mod:`aquarium.body.skeleton`, snout to the base of the tail fin). Two bodies *overlap* when
their centrelines come closer than the sum of their half-widths at the widest station
(``HALF_WIDTH_BL`` body lengths each, the carp profile of :mod:`aquarium.body.shape`): the
bodies' cross-sections then intersect. Fins are left out (thin and soft).
"""

from __future__ import annotations

import numpy as np

from aquarium.body.shape import CARP_WIDTH
from aquarium.body.skeleton import G_STATION, JOINT_STATIONS, joint_positions

HALF_WIDTH_BL = CARP_WIDTH / 2
# The farthest a centreline point can be from G, in body lengths (the tail end, at any bend).
REACH_FROM_G_BL = float(max(G_STATION - JOINT_STATIONS[0], JOINT_STATIONS[-1] - G_STATION))


def segment_distance(
    p1: np.ndarray, q1: np.ndarray, p2: np.ndarray, q2: np.ndarray
) -> np.ndarray:
    """Shortest distances (...,) between segments p1-q1 and p2-q2 (points (..., 3))."""
    gap = closest_offset(p1, q1, p2, q2)
    return np.sqrt(np.einsum("...i,...i->...", gap, gap))


def closest_offset(
    p1: np.ndarray, q1: np.ndarray, p2: np.ndarray, q2: np.ndarray
) -> np.ndarray:
    """(..., 3) the vector from the closest point of segment p2-q2 to the closest point of
    segment p1-q1 (points (..., 3)): its length is their distance, its direction the one that
    parts them fastest.

    The clamped closest-point parameters of the two lines (Ericson, Real-Time Collision
    Detection, 5.1.9), vectorised; segments of zero length are handled as points.
    """
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a = np.einsum("...i,...i->...", d1, d1)
    e = np.einsum("...i,...i->...", d2, d2)
    f = np.einsum("...i,...i->...", d2, r)
    c = np.einsum("...i,...i->...", d1, r)
    b = np.einsum("...i,...i->...", d1, d2)
    tiny = 1e-18
    ae = a * e
    denom = ae - b * b
    s = np.where(denom > tiny * np.maximum(ae, tiny),
                 np.clip((b * f - c * e) / np.maximum(denom, tiny), 0.0, 1.0), 0.0)
    t = (b * s + f) / np.maximum(e, tiny)
    # t outside [0, 1]: clamp it and recompute s for the clamped t.
    a_safe = np.maximum(a, tiny)
    s = np.where(t < 0, np.clip(-c / a_safe, 0.0, 1.0),
                 np.where(t > 1, np.clip((b - c) / a_safe, 0.0, 1.0), s))
    t = np.clip(t, 0.0, 1.0)
    return p1 + d1 * s[..., None] - (p2 + d2 * t[..., None])


def centreline_distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Shortest distances (...,) between polylines ``a`` (..., J, 3) and ``b`` (..., J, 3)."""
    d = segment_distance(a[..., :-1, None, :], a[..., 1:, None, :],
                         b[..., None, :-1, :], b[..., None, 1:, :])
    return d.min(axis=(-2, -1))


def overlapping_pairs(poses: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """(m, 2) int64 fish pairs i < j whose bodies overlap in poses (K, 9) (lengths (K,) m)."""
    k = len(poses)
    i, j = np.triu_indices(k, 1)
    reach = (REACH_FROM_G_BL + HALF_WIDTH_BL) * lengths
    near = np.linalg.norm(poses[i, :3] - poses[j, :3], axis=1) < reach[i] + reach[j]
    i, j = i[near], j[near]
    joints = joint_positions(poses, lengths)
    gap = centreline_distance(joints[i], joints[j])
    touching = gap < HALF_WIDTH_BL * (lengths[i] + lengths[j])
    return np.stack([i[touching], j[touching]], axis=1)


def overlap_fraction(frames: np.ndarray, lengths: np.ndarray) -> float:
    """Fraction of fish-pair frames with overlapping bodies over frames (F, K, 9)."""
    k = frames.shape[1]
    pairs = k * (k - 1) // 2
    if not pairs:
        return 0.0
    count = sum(len(overlapping_pairs(poses, lengths)) for poses in frames)
    return count / (pairs * len(frames))
