"""Avoidance's per-frame gaps between candidate moves and the other fish's plans, compiled
(numba).

:meth:`aquarium.motion.avoidance.Avoidance.clearance` places each chooser's candidates and
its neighbours' plans as capsules and pairs them by their boxes; what is left, a few hundred
(candidate, plan) pairs of up to 64 frames and four capsule pairs each, is measured here in
one call, where numpy needed a dozen arrays of (pairs, frames, 2, 2) and as many calls.

Shapes: ``n`` choosers, ``W`` candidates and ``M`` neighbours each, ``H`` frames; candidate
capsule ends ``c`` (n, W, H, 3, 3) and pads ``cpad`` (n, W, H, 2), plan capsule ends ``o``
(n, M, H, 3, 3) and pads ``opad`` (n, M, H, 2), all in metres.
"""

from __future__ import annotations

import numpy as np
from numba import boolean, int64, njit

from aquarium.motion.capsule_geometry import F1, F3, F4, F5, I1, closest_offset, dot, sub


@njit(cache=True, inline="always")
def _end(ends, f, g, t, k):
    """Capsule end k of row (f, g) on frame t of ``ends`` (n, W or M, H, 3, 3)."""
    return ends[f, g, t, k, 0], ends[f, g, t, k, 1], ends[f, g, t, k, 2]


@njit(cache=True, inline="always")
def _sphere(ends, pads, f, g, t, p):
    """Centre and radius (the half-length plus the pad) of the sphere around capsule p."""
    lo, hi = _end(ends, f, g, t, p), _end(ends, f, g, t, p + 1)
    axis = sub(hi, lo)
    centre = (hi[0] + lo[0]) / 2, (hi[1] + lo[1]) / 2, (hi[2] + lo[2]) / 2
    return centre, np.sqrt(dot(axis, axis)) / 2 + pads[f, g, t, p]


@njit((I1, I1, I1, F5, F4, F5, F4, boolean[:, :, ::1], boolean[:, :, ::1], F1, F3, int64),
      cache=True)
def candidate_gaps(a, wc, b, c, cpad, o, opad, cvalid, ovalid, margin, per_frame, frames):
    """Lower ``per_frame`` (n, W, S) m in place, on its first ``frames`` frames, to the least
    gap between candidate ``wc[k]`` of chooser ``a[k]`` and the plan of its neighbour ``b[k]``
    (P,) each, on the frames both are valid (``cvalid`` (n, W, H), ``ovalid`` (n, M, H)): per
    capsule pair exact where their bounding spheres come within ``margin`` (n,) m of each
    other, else the spheres' gap (a lower bound)."""
    for k in range(len(a)):
        f, w, g = a[k], wc[k], b[k]
        clear = margin[f]
        for t in range(frames):
            if not (cvalid[f, w, t] and ovalid[f, g, t]):
                continue
            least = np.inf
            for p in range(2):
                ci, ri = _sphere(c, cpad, f, w, t, p)
                for q in range(2):
                    cj, rj = _sphere(o, opad, f, g, t, q)
                    gap = np.sqrt(dot(sub(ci, cj), sub(ci, cj))) - (ri + rj)
                    if gap < clear:
                        off = closest_offset(_end(c, f, w, t, p), _end(c, f, w, t, p + 1),
                                             _end(o, f, g, t, q), _end(o, f, g, t, q + 1))
                        gap = np.sqrt(dot(off, off)) - cpad[f, w, t, p] - opad[f, g, t, q]
                    least = min(least, gap)
            per_frame[f, w, t] = min(per_frame[f, w, t], least)
