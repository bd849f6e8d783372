"""Fixed control-point sets inside the default tank, shared by the steering tests and benchmark."""

from __future__ import annotations

import numpy as np

START = np.array([0.0, 0.2, 0.0])
CONTROL_SETS = (
    np.array([[0.3, 0.2, 0.1], [-0.3, 0.15, -0.1], [0.0, 0.25, 0.15], [0.35, 0.2, -0.15]]),
    np.array([[-0.35, 0.25, 0.15], [0.35, 0.25, 0.15], [0.0, 0.15, -0.15]]),
    np.array([[0.1, 0.2, 0.0], [-0.1, 0.2, 0.0], [0.2, 0.22, 0.1], [-0.2, 0.15, -0.1]]),
)


def frames_to_visit(scheduler, points, planner, radius=0.05, limit=20000) -> int:
    """Frames a one-fish scheduler takes to reach every point in order (``limit`` if not)."""
    scheduler.set_control_points(points, radius, planner)
    n = 0
    while scheduler.target[0] >= 0 and n < limit:
        scheduler.advance()
        n += 1
    return n
