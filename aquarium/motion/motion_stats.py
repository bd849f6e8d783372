"""Per-frame motion statistics, to compare synthesised motion with the library it came from.

For poses at ``fps`` frames per second, from each pair of consecutive frames of one fish:
``speed`` |dG| / dt (m/s), ``turn_rate`` d ry / dt (rad/s, wrapped, positive to the left),
``vertical_speed`` d gy / dt (m/s); and per frame ``pitch`` rz (rad) and ``bend`` a0 + a1 + a2 +
a3 (rad, the tail's total bend). Speeds are in body lengths per second when ``lengths`` are
given, so fish of different sizes compare with the library.
"""

from __future__ import annotations

import numpy as np

from aquarium.motion.library import SegmentLibrary
from aquarium.pose import BENDS, GY, POSITION, RY, RZ, wrap_angle

STATISTICS = ("speed", "turn_rate", "pitch", "vertical_speed", "bend")


def track_statistics(frames: np.ndarray, fps: float) -> dict[str, np.ndarray]:
    """Statistics (name -> (N,) float64) of consecutive frames (F, K, 9) of K fish."""
    frames = np.asarray(frames, dtype=np.float64)
    step = np.diff(frames, axis=0)
    return {
        "speed": np.linalg.norm(step[..., POSITION], axis=-1).reshape(-1) * fps,
        "turn_rate": wrap_angle(step[..., RY]).reshape(-1) * fps,
        "pitch": frames[1:, :, RZ].reshape(-1),
        "vertical_speed": step[..., GY].reshape(-1) * fps,
        "bend": frames[1:, :, BENDS].sum(axis=-1).reshape(-1),
    }


def library_statistics(library: SegmentLibrary) -> dict[str, np.ndarray]:
    """The same statistics over every segment's own frames (consecutive frames of a segment)."""
    parts = [track_statistics(s.poses[:, None, :], library.fps) for s in library.segments]
    return {name: np.concatenate([p[name] for p in parts]) for name in STATISTICS}
