"""Library frames placed in the tank, compiled (numba): every fish's shown pose, and points
of its body (capsule ends, the centreline's joints) given in its segment's local frame.

The scheduler places every fish's pose every frame: one pass over the fish, reading each one's
library row and writing its placed pose, where numpy needed a gather and a dozen whole-column
passes (10 000 fish: 0.24 ms a frame, now a quarter of that). The arithmetic is numpy's,
in numpy's order (``pose.rotate_y``, then the mirror, the scale and the origin), so the poses
are the same to the last bit.
"""

from __future__ import annotations

import numpy as np
from numba import float64, njit

from aquarium.motion.capsule_geometry import F1, F2, F3, I1, turned_y
from aquarium.pose import A0, GX, GY, GZ, RY, RZ

_TURN = 2 * np.pi
_PER_TURN = 1 / (2 * np.pi)


@njit(cache=True, inline="always")
def placed_point(points, row, e, origin, f, c, s, k, m):
    """Point e of packed ``row`` of ``points`` (F, E, 3) m at library scale, placed for fish
    (or plan) f: ``origin[f] + k R_y F p`` with cos / sin ``c``, ``s``, scale ``k`` and flip
    ``m`` (the y mirror); an (x, y, z) tuple, m."""
    x, z = turned_y(c, s, points[row, e, 0], points[row, e, 2])
    return origin[f, 0] + k * x, origin[f, 1] + k * (points[row, e, 1] * m), origin[f, 2] + k * z


@njit((F3, I1, float64[:, :], F1, F1, F1, F1), cache=True)
def place_points(points, rows, origin, cos, sin, scale, flip):
    """(n, E, 3) m: the E points of packed ``rows`` (n,) of ``points`` (F, E, 3) placed for n
    fish at ``origin`` (n, 3) m with heading cos / sin (n,), ``scale`` (n,) and ``flip``
    (n,) +1 / -1."""
    n, count = len(rows), points.shape[1]
    out = np.empty((n, count, 3))
    for f in range(n):
        for e in range(count):
            out[f, e, 0], out[f, e, 1], out[f, e, 2] = placed_point(
                points, rows[f], e, origin, f, cos[f], sin[f], scale[f], flip[f])
    return out


@njit((F2, I1, F1, F1, F1, F1, F1, F1, float64[:, :], F2), cache=True)
def place_poses(library, row, cos, sin, scale, y_scale, flip, heading, origin, out):
    """Write into ``out`` (K, 9) the pose of each of K fish in the tank: its local pose, row
    ``row`` (K,) of ``library`` (R, 9), placed as ``G = origin + scale R_y(heading) F p`` with
    F = diag(1, flip, 1) (``y_scale`` = scale flip), ``ry = heading + ry_local`` wrapped into
    [-pi, pi), ``rz = flip rz_local``; the bends as they are. ``cos``, ``sin`` (K,) of the
    heading (radians), ``scale`` (K,) body length over the library's, ``origin`` (K, 3) m."""
    for f in range(len(row)):
        p = library[row[f]]
        x, z = turned_y(cos[f], sin[f], p[GX], p[GZ])
        out[f, GX] = x * scale[f] + origin[f, 0]
        out[f, GY] = p[GY] * y_scale[f] + origin[f, 1]
        out[f, GZ] = z * scale[f] + origin[f, 2]
        # ry - 2 pi floor((ry + pi) / 2 pi) wraps like wrap_angle.
        turned = p[RY] + heading[f]
        out[f, RY] = turned - np.floor((turned + np.pi) * _PER_TURN) * _TURN
        out[f, RZ] = p[RZ] * flip[f]
        for k in range(A0, 9):
            out[f, k] = p[k]
