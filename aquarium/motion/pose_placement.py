"""Every fish's shown pose placed in the tank, compiled (numba).

The scheduler runs this for every fish every frame: one pass over the fish, reading each one's
library row and writing its placed pose, where numpy needed a gather and a dozen whole-column
passes (10 000 fish: about 0.3 ms a frame, now a tenth of that). The arithmetic is numpy's,
in numpy's order, so the poses are the same to the last bit.
"""

from __future__ import annotations

import numpy as np
from numba import float64, njit

from aquarium.motion.capsule_geometry import F1, F2, I1
from aquarium.pose import A0, GX, GY, GZ, RY, RZ

_TURN = 2 * np.pi
_PER_TURN = 1 / (2 * np.pi)


@njit((F2, I1, F1, F1, F1, F1, F1, F1, float64[:, :], F2), cache=True)
def place_poses(library, row, cos, sin, scale, y_scale, flip, heading, origin, out):
    """Write into ``out`` (K, 9) the pose of each of K fish in the tank: its local pose, row
    ``row`` (K,) of ``library`` (R, 9), placed as ``G = origin + scale R_y(heading) F p`` with
    F = diag(1, flip, 1) (``y_scale`` = scale flip), ``ry = heading + ry_local`` wrapped into
    [-pi, pi), ``rz = flip rz_local``; the bends as they are. ``cos``, ``sin`` (K,) of the
    heading (radians), ``scale`` (K,) body length over the library's, ``origin`` (K, 3) m."""
    for f in range(len(row)):
        p = library[row[f]]
        x, y, z = p[GX], p[GY], p[GZ]
        out[f, GX] = (cos[f] * x + sin[f] * z) * scale[f] + origin[f, 0]
        out[f, GY] = y * y_scale[f] + origin[f, 1]
        out[f, GZ] = (cos[f] * z - sin[f] * x) * scale[f] + origin[f, 2]
        # ry - 2 pi floor((ry + pi) / 2 pi) wraps like wrap_angle.
        turned = p[RY] + heading[f]
        out[f, RY] = turned - np.floor((turned + np.pi) * _PER_TURN) * _TURN
        out[f, RZ] = p[RZ] * flip[f]
        for k in range(A0, 9):
            out[f, k] = p[k]
