"""The collision response's capsule gaps and sweeps, compiled (numba).

The response's first pass measures a few hundred pairs of fish over their planned frames,
each by its four pairs of capsules (:func:`planned_gaps`); then its sweeps part those still
too close, by capsules (:func:`contact_sweep`) and by centrelines, 25 pairs of segments
(:func:`body_sweep`). Written with numpy, a sweep was some 150 calls on arrays of a few
hundred rows, and a crowd runs up to 14 a frame: the calls' overhead, not the arithmetic,
was most of the scheduler's frame. Here each pass is one call. The arithmetic is the numpy
code's (:mod:`aquarium.motion.capsule_geometry`), so both give the same pushes up to
rounding. The bounds each push is clamped to stay with the caller, which finds a fish's when
it is first pushed.

Shapes: ``n`` fish, ``P`` pairs ``a``, ``b`` (indices into the fish), the planned frames'
capsules (the sweeps read the first): ends ``caps`` (n, H, 3, 3), pads (n, H, 2), bounding
spheres ``centre`` (n, H, 2, 3) and ``radius`` (n, H, 2), all in metres; ``shift`` (n, 3) m
the fish's pushes so far this frame.
"""

from __future__ import annotations

import numpy as np
from numba import boolean, njit

from aquarium.motion.capsule_geometry import (
    F1,
    F2,
    F3,
    F4,
    I1,
    TINY_OFFSET,
    closest_offset,
    dot,
    frame_point,
    point,
    scaled,
    sub,
    unit,
    vec,
)

_CAPSULES = (F4, F3, F4, F3)  # centre, radius, caps, pads


@njit(cache=True)
def _capsule_gap(i, j, t, shift, clear, centre, radius, caps, pads):
    """Least gap (m) between the capsules of fish i and j on frame t, each moved by its
    shift: exact for capsule pairs whose bounding spheres come within ``clear`` m, else the
    spheres' gap (a lower bound); and the unit vector that parts the closest pair fastest
    (from j towards i) when that pair's gap is exact, else zero."""
    least = np.inf
    direction = (0.0, 0.0, 0.0)
    for p in range(2):
        ci = frame_point(centre, i, t, p, shift)
        for q in range(2):
            cj = frame_point(centre, j, t, q, shift)
            gap = np.sqrt(dot(sub(ci, cj), sub(ci, cj))) - (radius[i, t, p] + radius[j, t, q])
            if gap < clear:
                off = closest_offset(
                    frame_point(caps, i, t, p, shift), frame_point(caps, i, t, p + 1, shift),
                    frame_point(caps, j, t, q, shift), frame_point(caps, j, t, q + 1, shift))
                dist = np.sqrt(dot(off, off))
                gap = dist - pads[i, t, p] - pads[j, t, q]
                if gap < least:
                    least = gap
                    direction = unit(off if dist > TINY_OFFSET else sub(ci, cj))
            elif gap < least:
                least = gap
                direction = (0.0, 0.0, 0.0)
    return least, direction


@njit((I1, I1, F1, boolean[:, ::1], *_CAPSULES), cache=True)
def planned_gaps(a, b, clear, valid, centre, radius, caps, pads):
    """Least gap (P, H) m between the capsules of fish ``a`` (P,) and of fish ``b`` (P,) on
    each planned frame, and the unit direction (P, H, 3) that parts them fastest (from b
    towards a): exact where the gap is below ``clear`` (P,) m on frames ``valid`` (P, H), with
    its direction; elsewhere a lower bound (the bounding spheres' gap) with none, and +inf on
    frames not valid. The capsules are all H planned frames' here: ``centre`` (n, H, 2, 3),
    ``radius`` (n, H, 2), ``caps`` (n, H, 3, 3), ``pads`` (n, H, 2)."""
    n_pairs, horizon = valid.shape
    least = np.full((n_pairs, horizon), np.inf)
    direction = np.zeros((n_pairs, horizon, 3))
    still = np.zeros((len(centre), 3))
    for k in range(n_pairs):
        for t in range(horizon):
            if valid[k, t]:
                least[k, t], direction[k, t] = _capsule_gap(a[k], b[k], t, still, clear[k],
                                                            centre, radius, caps, pads)
    return least, direction


@njit(cache=True)
def _apply(shift, a, b, parts, share, rows, limit):
    """``shift`` with each part (m, 3) of the pairs ``rows`` (m,) added (``share`` of it to
    a, the rest against b: all a's first, in order, then all b's, as ``np.add.at`` twice),
    then each fish's shift scaled down to at most ``limit`` (n,) m."""
    out = shift.copy()
    for k in range(len(rows)):
        w = share[rows[k]]
        for x in range(3):
            out[a[rows[k]], x] += parts[k, x] * w
    for k in range(len(rows)):
        w = share[rows[k]] - 1.0
        for x in range(3):
            out[b[rows[k]], x] += parts[k, x] * w
    for f in range(len(out)):
        v = vec(out[f])
        keep = min(1.0, limit[f] / max(np.sqrt(dot(v, v)), 1e-300))
        for x in range(3):
            out[f, x] *= keep
    return out


@njit((F2, I1, I1, F1, F1, I1, *_CAPSULES, F1), cache=True)
def contact_sweep(shift, a, b, clear, share, active, centre, radius, caps, pads, limit):
    """One sweep over the pairs ``active`` (indices into a, b) of capsules in contact: each
    pair closer than its ``clear`` (P,) m is parted by its deficit along the direction that
    parts it fastest, ``share`` (P,) of it moving a; each fish's shift is then held to
    ``limit`` (n,) m. Returns the new shifts (n, 3) m (not yet clamped to the fish's bounds)
    and the pairs (indices into a, b) that were short of their clearance: none, and the
    shifts unchanged, when every pair was clear."""
    parts = np.empty((len(active), 3))
    rows = np.empty(len(active), dtype=np.int64)
    m = 0
    for k in active:
        gap, direction = _capsule_gap(a[k], b[k], 0, shift, clear[k], centre, radius, caps, pads)
        deficit = clear[k] - gap
        if deficit > 0:
            parts[m] = scaled(direction, deficit)
            rows[m] = k
            m += 1
    if m == 0:
        return shift, rows[:0]
    return _apply(shift, a, b, parts[:m], share, rows[:m], limit), rows[:m]


# What a body sweep found (the first of body_sweep's results).
NO_CONTACT, NEEDS_JOINTS, ALL_CLEAR, PARTED = 0, 1, 2, 3


@njit(cache=True)
def _centreline_offset(joints, i, j, shift):
    """From the closest point of fish j's centreline (``joints`` (n, J, 3) m) to that of
    fish i's, each moved by its shift: the least over their segment pairs (the first least,
    i's segments outer); its length is
    :func:`aquarium.motion.body_clearance.centreline_distance`."""
    best = (0.0, 0.0, 0.0)
    least = np.inf
    n_joints = joints.shape[1]
    for s in range(n_joints - 1):
        p1, q1 = point(joints, i, s, shift), point(joints, i, s + 1, shift)
        for t in range(n_joints - 1):
            off = closest_offset(p1, q1, point(joints, j, t, shift),
                                  point(joints, j, t + 1, shift))
            size = dot(off, off)
            if size < least:
                least = size
                best = off
    return best


@njit((F2, I1, I1, F1, F1, F1, F1, F1, I1, *_CAPSULES, F3, F1), cache=True)
def body_sweep(shift, a, b, gap, room, need, touch, share, active, centre, radius, caps, pads,
               joints, limit):
    """One sweep of the exact pass over the pairs ``active`` (indices into a, b): pairs
    whose capsules' ``gap`` (P,) m before this frame's shifts (a lower bound) is within
    reach of the shifts, whose moved capsules come within ``room`` (P,) m, and whose
    centrelines (``joints`` (n, J, 3) m as shown, moved by the shifts) are closer than
    ``need`` (P,) m are parted by the deficit along their closest points' offset (the
    snouts' where the axes touch), ``share`` (P,) of it moving a; each fish's shift is then
    held to ``limit`` (n,) m.

    Returns (what, shifts (n, 3) m not yet clamped, pairs short of ``need`` (indices into a,
    b), how many pairs' centrelines are closer than ``touch`` (P,) m, the sum of those
    depths m). ``what`` is NO_CONTACT when no moved capsules meet (nothing else computed),
    NEEDS_JOINTS when some do but ``joints`` is empty (call again with them), ALL_CLEAR
    when no centrelines are short of ``need``, else PARTED."""
    n_fish = len(shift)
    size = np.empty(n_fish)
    for f in range(n_fish):
        v = vec(shift[f])
        size[f] = np.sqrt(dot(v, v))
    meet = np.empty(len(active), dtype=np.int64)
    n_meet = 0
    for k in active:
        if not gap[k] < room[k] + size[a[k]] + size[b[k]]:
            continue
        now, _ = _capsule_gap(a[k], b[k], 0, shift, room[k], centre, radius, caps, pads)
        if now < room[k]:
            meet[n_meet] = k
            n_meet += 1
    nothing = meet[:0]
    if n_meet == 0:
        return NO_CONTACT, shift, nothing, 0, 0.0
    if len(joints) == 0:
        return NEEDS_JOINTS, shift, nothing, 0, 0.0
    parts = np.empty((n_meet, 3))
    rows = np.empty(n_meet, dtype=np.int64)
    m, overlapping, depth = 0, 0, 0.0
    for k in meet[:n_meet]:
        i, j = a[k], b[k]
        off = _centreline_offset(joints, i, j, shift)
        dist = np.sqrt(dot(off, off))
        if dist < touch[k]:
            overlapping += 1
        depth += max(touch[k] - dist, 0.0)
        deficit = need[k] - dist
        if deficit > 0:
            if not dist > TINY_OFFSET:
                off = sub(point(joints, i, 0, shift), point(joints, j, 0, shift))
            parts[m] = scaled(unit(off), deficit)
            rows[m] = k
            m += 1
    if m == 0:
        return ALL_CLEAR, shift, nothing, overlapping, depth
    return (PARTED, _apply(shift, a, b, parts[:m], share, rows[:m], limit), rows[:m],
            overlapping, depth)


# The sweeps' bookkeeping between kernel calls (a few dozen a frame in a crowd, each a handful
# of numpy calls on small arrays before).


@njit((F2, boolean[::1]), cache=True)
def first_pushed(shift, known):
    """(m,) int64 the fish whose ``shift`` (n, 3) m is not zero and whose bounds are not
    ``known`` (n,) yet, in order."""
    found = np.empty(len(shift), dtype=np.int64)
    m = 0
    for f in range(len(shift)):
        if not known[f] and (shift[f, 0] != 0 or shift[f, 1] != 0 or shift[f, 2] != 0):
            found[m] = f
            m += 1
    return found[:m]


@njit((F2, F2, F2), cache=True)
def clamped(shift, least, most):
    """``shift`` (n, 3) m held within [least, most] (n, 3) m: np.clip's values."""
    out = np.empty_like(shift)
    for f in range(len(shift)):
        for axis in range(3):
            out[f, axis] = min(max(shift[f, axis], least[f, axis]), most[f, axis])
    return out


@njit((F2, F2, I1, I1, I1), cache=True)
def retested(before, shift, a, b, short):
    """The pairs (sorted indices into ``a``, ``b`` (P,)) a sweep must test again, after one
    that took the fish's shifts from ``before`` to ``shift`` (n, 3) m: those with a fish whose
    shift changed, and the pairs ``short`` of their distance. Any other pair would be found
    as it was, parting nothing."""
    moved = np.empty(len(shift), dtype=np.bool_)
    for f in range(len(shift)):
        moved[f] = (shift[f, 0] != before[f, 0] or shift[f, 1] != before[f, 1]
                    or shift[f, 2] != before[f, 2])
    again = np.empty(len(a), dtype=np.bool_)
    for k in range(len(a)):
        again[k] = moved[a[k]] or moved[b[k]]
    for k in short:
        again[k] = True
    return np.flatnonzero(again)
