"""Capsule and segment geometry for the compiled kernels (numba) of avoidance and the
collision response: points and vectors as tuples (x, y, z), so that the inner loops allocate
nothing (small arrays would be allocated on the heap, which costs more than their
arithmetic), and the argument types the kernels are compiled for.

The arithmetic is :mod:`aquarium.motion.body_clearance`'s, term for term, so the kernels and
numpy give the same answers up to the order of three-term sums.
"""

from __future__ import annotations

import numpy as np
from numba import float64, int64, njit

# The kernels' argument types, given so that they are compiled (or read from numba's cache)
# when their module is first imported, not in the first frame that needs them (the window
# would stop for seconds): C-contiguous float64 arrays of 1-5 dimensions, int64 indices.
F1, F2, F3 = float64[::1], float64[:, ::1], float64[:, :, ::1]
F4, F5 = float64[:, :, :, ::1], float64[:, :, :, :, ::1]
I1 = int64[:]  # any layout: np.nonzero gives strided views

# Offsets this short give no direction (m): callers part the parts' middles instead.
TINY_OFFSET = 1e-9
_TINY = 1e-18


@njit(cache=True, inline="always")
def unit_clamp(x):
    return min(max(x, 0.0), 1.0)


@njit(cache=True, inline="always")
def turned_y(c, s, x, z):
    """x and z of ``pose.rotate_y`` of a point (x, ., z) by a heading of cos ``c``, sin ``s``:
    the one y-rotation of the kernels, in numpy's order."""
    return c * x + s * z, c * z - s * x


@njit(cache=True, inline="always")
def vec(v):
    return v[0], v[1], v[2]


@njit(cache=True, inline="always")
def add(u, v):
    return u[0] + v[0], u[1] + v[1], u[2] + v[2]


@njit(cache=True, inline="always")
def sub(u, v):
    return u[0] - v[0], u[1] - v[1], u[2] - v[2]


@njit(cache=True, inline="always")
def scaled(u, k):
    return u[0] * k, u[1] * k, u[2] * k


@njit(cache=True, inline="always")
def dot(u, v):
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


@njit(cache=True, inline="always")
def point(points, f, k, shift):
    """Point ``points[f, k]`` moved by fish f's shift."""
    return (points[f, k, 0] + shift[f, 0], points[f, k, 1] + shift[f, 1],
            points[f, k, 2] + shift[f, 2])


@njit(cache=True, inline="always")
def frame_point(points, f, t, k, shift):
    """Point ``points[f, t, k]`` (frame t) moved by fish f's shift."""
    return (points[f, t, k, 0] + shift[f, 0], points[f, t, k, 1] + shift[f, 1],
            points[f, t, k, 2] + shift[f, 2])


@njit(cache=True, inline="always")
def closest_offset(p1, q1, p2, q2):
    """From the closest point of segment p2-q2 to that of p1-q1: the clamped closest-point
    parameters (Ericson, Real-Time Collision Detection, 5.1.9), as
    :func:`aquarium.motion.body_clearance.closest_offset` computes them."""
    d1, d2, r = sub(q1, p1), sub(q2, p2), sub(p1, p2)
    a, e, f = dot(d1, d1), dot(d2, d2), dot(d2, r)
    c, b = dot(d1, r), dot(d1, d2)
    ae = a * e
    denom = ae - b * b
    s = 0.0
    if denom > _TINY * max(ae, _TINY):
        s = unit_clamp((b * f - c * e) / max(denom, _TINY))
    t = (b * s + f) / max(e, _TINY)
    a_safe = max(a, _TINY)
    if t < 0:
        s = unit_clamp(-c / a_safe)
    elif t > 1:
        s = unit_clamp((b - c) / a_safe)
    t = unit_clamp(t)
    return sub(add(p1, scaled(d1, s)), add(p2, scaled(d2, t)))


@njit(cache=True, inline="always")
def unit(v):
    size = max(np.sqrt(dot(v, v)), 1e-300)
    return v[0] / size, v[1] / size, v[2] / size
