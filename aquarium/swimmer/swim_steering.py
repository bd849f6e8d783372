"""Steering for the procedural swimmer: headings to goals, walls ahead, depth by pitch.

All functions work on K fish at once. Headings follow DESIGN.md: ``psi`` is the rotation about
+y, 0 faces +x and positive turns towards -z (the fish's left).
"""

from __future__ import annotations

import numpy as np


def heading_towards(origin: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """Heading (K,) radians that faces from ``origin`` (K, 3) to ``goal`` (K, 3) seen from above."""
    delta = goal - origin
    return np.arctan2(-delta[:, 2], delta[:, 0])


def wall_ahead(
    position: np.ndarray,
    cos_psi: np.ndarray,
    sin_psi: np.ndarray,
    reach: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
) -> np.ndarray:
    """Whether a fish would leave its horizontal box if it swam ``reach`` (K,) m straight on.

    ``position`` (K, 3) m; the heading psi (K,) comes as its cosine and sine (the caller has
    them); ``lower``, ``upper`` (K, 3) m, the box each fish steers to stay in (only x and z are
    looked at: depth is kept by pitch). Also true for a fish already outside the box.
    Returns (K,) bool.
    """
    x, z = position[:, 0], position[:, 2]
    ahead_x = x + reach * cos_psi
    ahead_z = z - reach * sin_psi
    low_x, low_z = lower[:, 0], lower[:, 2]
    high_x, high_z = upper[:, 0], upper[:, 2]
    inside = (np.minimum(x, ahead_x) >= low_x) & (np.maximum(x, ahead_x) <= high_x)
    inside &= (np.minimum(z, ahead_z) >= low_z) & (np.maximum(z, ahead_z) <= high_z)
    return ~inside


def pitch_for_depth(
    height: np.ndarray,
    goal_height: np.ndarray,
    speed: np.ndarray,
    max_pitch: np.ndarray,
    time_constant: float,
) -> np.ndarray:
    """Pitch (K,) radians that closes the gap to ``goal_height`` (K,) m in about ``time_constant``.

    The wanted climb rate ``(goal - y) / time_constant`` is reached by pitching the swimming
    direction, ``asin(rate / speed)``, limited to ``max_pitch`` (K,) radians; at the goal depth
    the pitch is zero, so the fish levels off. ``speed`` (K,) m/s must be positive.
    """
    climb = (goal_height - height) / time_constant
    sin_pitch = np.clip(climb / speed, -np.sin(max_pitch), np.sin(max_pitch))
    return np.arcsin(sin_pitch)


def raised_cosine_heading(fraction: np.ndarray) -> np.ndarray:
    """Share of a turn's heading change done at ``fraction`` (...,) of its duration, in [0, 1].

    The yaw rate of a turn is a raised cosine, zero at both ends; this is its integral.
    """
    return fraction - np.sin(2.0 * np.pi * fraction) / (2.0 * np.pi)


def turn_shape(change: np.ndarray, samples: int = 4) -> np.ndarray:
    """Points along turns of unit length, (samples, ...) complex, in the turn's start frame.

    A point ``f + 1j * l`` is ``f`` forward and ``l`` to the left. A turn by ``change`` (...,)
    radians with a raised-cosine yaw rate, swum at constant speed, is sampled at ``samples``
    points (midpoint rule), its end point last. A turn of length D at heading psi is this shape
    times ``D * exp(1j * psi)`` in the plane ``x - 1j * z`` (left of +x is -z), so the shapes of
    a fixed set of candidate turns can be computed once. Samples come first so that reducing
    over them is fast.
    """
    fraction = (np.arange(samples) + 0.5) / samples
    heading = np.asarray(change)[None, ...] * raised_cosine_heading(fraction).reshape(
        (samples,) + (1,) * np.ndim(change)
    )
    return np.cumsum(np.exp(1j * heading), axis=0) / samples


def _box_clearance(points: np.ndarray, low_x, high_x, low_z, high_z) -> np.ndarray:
    """Distance of ``points`` (complex ``x - 1j z``) inside a box, negative outside."""
    x, minus_z = points.real, points.imag
    return np.minimum(
        np.minimum(x - low_x, high_x - x), np.minimum(minus_z + high_z, -low_z - minus_z)
    )


def turn_clearance(
    position: np.ndarray,
    psi: np.ndarray,
    shape: np.ndarray,
    change: np.ndarray,
    distance: np.ndarray,
    reach: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
) -> np.ndarray:
    """How far candidate turns keep G inside a box: (M, C) m, negative where they leave it.

    Fish m at ``position`` (M, 3) with heading ``psi`` (M,) swims a turn of ``distance`` (M, C) m
    whose shape (:func:`turn_shape`) is ``shape`` (S, M or 1, C) and whose heading change is
    ``change`` (M or 1, C) radians, then goes straight on for ``reach`` (M,) m (checked at its
    end point). Only x and z count, against the box ``lower``/``upper`` (M, 3). With ``reach``
    (R, M), several straight runs are checked at once and the result is (R, M, C).
    """
    start = (position[:, 0] - 1j * position[:, 2])[:, None]  # (M, 1) in the plane x - i z
    turn = distance * np.exp(1j * psi)[:, None]  # (M, C): scale and rotation of each shape
    path = start + turn * shape  # (S, M, C)
    end = path[-1] + reach[..., None] * np.exp(1j * (psi[:, None] + change))  # ([R,] M, C)
    box = (lower[:, 0, None], upper[:, 0, None], lower[:, 2, None], upper[:, 2, None])
    return np.minimum(_box_clearance(path, *box).min(axis=0), _box_clearance(end, *box))
